// Reading and writing meshes: formats, real-file quirks, exact round trips, clear errors.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "core/errors.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "support.h"

namespace metamorph {
namespace {
namespace fs = std::filesystem;

class MeshIo : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  testing::ScratchFolder scratch_{"metamorph_io"};
  const fs::path& dir_ = scratch_.path();
};

TriangleMesh tetra_with_awkward_coordinates() {
  TriangleMesh m;
  m.positions = {{0.1, 1.0 / 3.0, -2.5e-300},
                 {1e300, 0.30000000000000004, 7.0},
                 {-0.0, 123456789.123456789, 5e-324},
                 {2.0 / 3.0, -1.0 / 7.0, 0.2}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  return m;
}

TEST_F(MeshIo, RoundTripsCoordinatesBitForBit) {
  const TriangleMesh m = tetra_with_awkward_coordinates();
  for (const char* ext : {"obj", "off", "ply"}) {
    const fs::path p = dir_ / (std::string("m.") + ext);
    write_mesh(p, m);
    const TriangleMesh r = read_mesh(p);
    ASSERT_EQ(r.positions.size(), m.positions.size()) << ext;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(std::memcmp(&r.positions[i][c], &m.positions[i][c], sizeof(double)), 0)
            << ext << " vertex " << i;
    EXPECT_EQ(r.faces, m.faces) << ext;
  }
}

TEST_F(MeshIo, RoundTripsAGeneratedDisk) {
  const TriangleMesh m = make_random_disk(500, 9);
  for (const char* ext : {"obj", "off", "ply"}) {
    const fs::path p = dir_ / (std::string("d.") + ext);
    write_mesh(p, m);
    const TriangleMesh r = read_mesh(p);
    EXPECT_EQ(r.positions, m.positions) << ext;
    EXPECT_EQ(r.faces, m.faces) << ext;
  }
}

TEST_F(MeshIo, OffQuirks) {
  // Comments before the keyword, counts on the keyword line, an edge count, blank lines,
  // trailing comments, and two vertices at identical coordinates that must stay two.
  const auto p = write(
      "q.off",
      "# exported by a tool\n\n# another comment\nOFF 5 2 7\n0 0 0\n1 0 0 # comment\n\n0 1 0\n"
      "1 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n");
  const TriangleMesh m = read_mesh(p);
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.num_faces(), 2);
  const auto q = write("q2.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(q).num_faces(), 1);
  const auto c = write(
      "c.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(c).positions[1], Vec3(1, 0, 0));
}

TEST_F(MeshIo, ObjQuirks) {
  const auto p =
      write("q.obj",
            "# comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0 1.0\nvn 0 0 1\nvt 0 0\n"
            "f 1//1 2//1 3//1\nf -3/1/1 -1/1/1 -2/1/1\n");
  const TriangleMesh m = read_mesh(p);
  EXPECT_EQ(m.num_vertices(), 3);
  ASSERT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 2, 1}));
}

TEST_F(MeshIo, PlyAsciiAndBigEndian) {
  const auto a = write(
      "a.ply",
      "ply\nformat ascii 1.0\ncomment hi\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int "
      "vertex_indices\n"
      "end_header\n0 0 0 1\n1 0 0 2\n0 1 0 3\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(a).num_faces(), 1);
  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put_be = [&](const void* data, int size) {
    const char* bytes = static_cast<const char*>(data);
    for (int i = size - 1; i >= 0; --i) big.push_back(bytes[i]);
  };
  const double coords[9] = {0, 0, 0, 1.5, 0, 0, 0, 2.25, 0};
  for (double c : coords) put_be(&c, 8);
  big.push_back(3);
  for (std::uint32_t i : {0u, 1u, 2u}) put_be(&i, 4);
  const TriangleMesh m = read_mesh(write("b.ply", big));
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[2], Vec3(0, 2.25, 0));
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
}

TEST_F(MeshIo, StlAsciiAndBinaryAreWelded) {
  const auto a = write(
      "a.stl",
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 "
      "0\nendloop\n"
      "endfacet\nendsolid x\n");
  const TriangleMesh m = read_mesh(a);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  std::string bin(80, ' ');
  const std::uint32_t n = 2;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0},
                             {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& t : tris) {
    bin.append(reinterpret_cast<const char*>(t), 48);
    bin.append(2, '\0');
  }
  const TriangleMesh b = read_mesh(write("b.stl", bin));
  EXPECT_EQ(b.num_vertices(), 4);
  EXPECT_EQ(b.num_faces(), 2);
}

double signed_area_z(const TriangleMesh& m, const Face& f) {
  const Vec3 a = m.positions[f[0]], b = m.positions[f[1]], c = m.positions[f[2]];
  return 0.5 * (b - a).cross(c - a).z();
}

TEST_F(MeshIo, PolygonFacesAreTriangulatedInPlaceWithTheirOrientation) {
  // A quad, then a triangle, then a non-convex hexagon (an L, naming a vertex read later) and a
  // pentagon with a reflex corner, all counter-clockwise in the z = 0 plane.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nv 2 0 0\nf 2 5 3\n"
      "v 0 2 0\nv 2 2 0\nv 2 3 0\nv 3 3 0\nv 3 4 0\nf 6 7 8 9 10 11\nv 0 4 0\n"
      "v 5 0 0\nv 7 0 0\nv 7 2 0\nv 6 0.5 0\nv 5 2 0\nf 12 13 14 15 16\n";
  MeshReadNotes notes;
  const TriangleMesh m = read_mesh(write("polygons.obj", obj), &notes);
  EXPECT_EQ(notes.polygons, 3);
  EXPECT_EQ(notes.polygon_triangles, 2 + 4 + 3);
  EXPECT_EQ(notes.largest_polygon, 6);
  ASSERT_EQ(m.num_faces(), 2 + 1 + 4 + 3);
  EXPECT_EQ(m.faces[2], (Face{1, 4, 2})) << "the triangle keeps its place between the polygons";
  // Each polygon's triangles are positive and add up to its area: a valid triangulation.
  auto area = [&](int first, int count) {
    double sum = 0;
    for (int f = first; f < first + count; ++f) {
      EXPECT_GT(signed_area_z(m, m.faces[f]), 0) << "face " << f;
      sum += signed_area_z(m, m.faces[f]);
    }
    return sum;
  };
  EXPECT_DOUBLE_EQ(area(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(area(3, 4), 5.0);
  EXPECT_DOUBLE_EQ(area(7, 3), 2.5);

  // The same quad as OFF and as PLY; a file of triangles has no notes.
  MeshReadNotes off_notes;
  const TriangleMesh q = read_mesh(
      write("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"), &off_notes);
  EXPECT_EQ(q.num_faces(), 2);
  EXPECT_EQ(off_notes.polygons, 1);
  const TriangleMesh ply = read_mesh(write("quad.ply",
                                           "ply\nformat ascii 1.0\nelement vertex 4\nproperty "
                                           "float x\nproperty float y\nproperty float z\nelement "
                                           "face 1\nproperty list uchar int vertex_indices\n"
                                           "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"));
  EXPECT_EQ(ply.faces, q.faces);
  MeshReadNotes none;
  write_mesh(dir_ / "tri.off", q);
  read_mesh(dir_ / "tri.off", &none);
  EXPECT_EQ(none.polygons, 0);
}

TEST_F(MeshIo, ErrorsNameTheFileAndTheProblem) {
  auto expect_error = [&](const fs::path& p, const std::string& fragment) {
    try {
      read_mesh(p);
      ADD_FAILURE() << p << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  };
  expect_error(dir_ / "missing.obj", "no such file");
  expect_error(write("empty.off", ""), "empty");
  expect_error(write("trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n"), "truncated");
  expect_error(write("trunc2.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "truncated");
  expect_error(write("huge.off", "OFF\n100000000000 1 0\n0 0 0\n"), "truncated");
  expect_error(write("line.off", "OFF\n2 1 0\n0 0 0\n1 0 0\n2 0 1\n"), "at least 3");
  expect_error(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n"),
               "line 5: a face with 4 vertices that cannot be triangulated");
  expect_error(write("bowtie.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n"),
               "cannot be triangulated");
  expect_error(write("repeat.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 1 2 3 1\n"),
               "cannot be triangulated");
  expect_error(write("later.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3 9\n"),
               "line 4: a face refers to vertex 8, which does not exist");
  {
    std::string big = "OFF\n300 1 0\n";
    std::ostringstream text;
    for (int i = 0; i < 300; ++i) text << i << " 0 0\n";
    text << "300";
    for (int i = 0; i < 300; ++i) text << ' ' << i;
    big += text.str();
    expect_error(write("big.off", big + "\n"), "polygons of up to 256");
  }
  expect_error(write("bad.obj", "v 0 zero 0\n"), "line 1");
  expect_error(write("trunc.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n\x01\x02"),
               "truncated");
  expect_error(write("x.stl", "garbage"), "STL");
  expect_error(write("x.xyz", "1 2 3"), "unknown mesh format");
}

}  // namespace
}  // namespace metamorph
