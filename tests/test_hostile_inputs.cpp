// The catalog of hostile inputs: every case runs the real command line on a bad input and
// asserts the exact one-line message (naming the file and the problem), exit code 1, and that
// the folder holds afterwards exactly what it held before (no output folder, no temporary).
// docs/reliability.md lists the cases; the faults a test cannot set up from files alone (a
// full disk, a read-only folder) are in tests/output_faults_test.sh.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "mesh/mesh_repair.h"
#include "mesh/mesh_topology.h"
#include "pipeline/input_mesh.h"
#include "support.h"

namespace metamorph::testing {
namespace {
namespace fs = std::filesystem;

// ---- meshes that are wrong in one way each ------------------------------------------------

TriangleMesh disk() { return make_random_disk(300, 1); }

/// Two copies of `mesh`, the second moved by `shift`; with glued >= 0 the copies share vertex
/// `glued` (the second copy's one is replaced by the first's), so two boundary vertices make a
/// bow-tie; glued < 0: two separate components.
TriangleMesh two_copies(const TriangleMesh& mesh, const Vec3& shift, int glued) {
  TriangleMesh out = mesh;
  std::vector<int> copy(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (v == glued) {
      copy[v] = glued;
      continue;
    }
    copy[v] = out.num_vertices();
    out.positions.push_back(mesh.positions[v] + shift);
  }
  for (Face f : mesh.faces) {
    for (int& v : f) v = copy[v];
    out.faces.push_back(f);
  }
  return out;
}

/// A torus (genus 1) of `around` x `tube` quads split into triangles, oriented outward.
TriangleMesh torus(int around, int tube) {
  TriangleMesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * M_PI * i / around, v = 2 * M_PI * j / tube;
      m.positions.emplace_back((2 + 0.6 * std::cos(v)) * std::cos(u),
                               (2 + 0.6 * std::cos(v)) * std::sin(u), 0.6 * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % around) * tube + (j % tube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// An annulus (open, two boundary loops) of `rings` x `segments` quads split into triangles.
TriangleMesh annulus(int rings, int segments) {
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * M_PI * s / segments, radius = 1.0 + r * 0.2;
      m.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), 0.0);
    }
  auto id = [&](int r, int s) { return r * segments + (s % segments); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({id(r, s), id(r + 1, s), id(r + 1, s + 1)});
      m.faces.push_back({id(r, s), id(r + 1, s + 1), id(r, s + 1)});
    }
  return m;
}

/// The vertex of `mesh` nearest to the direction `d` (meshes around the origin).
int nearest_to_direction(const TriangleMesh& mesh, const Vec3& d) {
  int best = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (mesh.positions[v].normalized().dot(d.normalized()) >
        mesh.positions[best].normalized().dot(d.normalized()))
      best = v;
  return best;
}

const Vec3 kTetrahedron[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};

TriangleMesh sphere_s() { return make_random_closed(300, 3, ClosedShape::sphere); }

/// Every face with its own three vertices, as some OBJ exporters write meshes.
TriangleMesh soup(const TriangleMesh& mesh) {
  TriangleMesh out;
  for (const Face& f : mesh.faces) {
    out.faces.push_back({out.num_vertices(), out.num_vertices() + 1, out.num_vertices() + 2});
    for (int v : f) out.positions.push_back(mesh.positions[v]);
  }
  return out;
}

/// The faces whose centre is above `height` use copies of the vertices they share with the
/// others (appended after the originals), as exporters split meshes along texture seams.
TriangleMesh seam(const TriangleMesh& mesh, double height = 0.3) {
  TriangleMesh out = mesh;
  auto above = [&](const Face& f) {
    return (mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]).z() > 3 * height;
  };
  std::vector<int> in_above(mesh.num_vertices(), 0), in_below(mesh.num_vertices(), 0);
  for (const Face& f : mesh.faces)
    for (int v : f) ++(above(f) ? in_above : in_below)[v];
  std::vector<int> copy(mesh.num_vertices(), -1);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (in_above[v] && in_below[v]) {
      copy[v] = out.num_vertices();
      out.positions.push_back(mesh.positions[v]);
    }
  for (Face& f : out.faces)
    if (above(f))
      for (int& v : f)
        if (copy[v] >= 0) v = copy[v];
  return out;
}

/// `mesh` and a small closed tetrahedron beside it (a speck a scanner left).
TriangleMesh with_speck(const TriangleMesh& mesh) {
  TriangleMesh out = mesh;
  const int base = out.num_vertices();
  for (const Vec3& corner : kTetrahedron) out.positions.push_back(Vec3(4, 4, 4) + 0.05 * corner);
  for (const Face& f : std::vector<Face>{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}})
    out.faces.push_back({base + f[0], base + f[1], base + f[2]});
  return out;
}

// ---- the catalog --------------------------------------------------------------------------

struct HostileCase {
  std::string name;
  /// Writes the case's own files into the folder (beside the clean a.off, b.off, s.off, t.off).
  std::function<void(const fs::path&)> prepare;
  /// Arguments after "metamorph"; "{d}" stands for the folder.
  std::string arguments;
  /// The whole expected output after "metamorph: error: "; "{d}" stands for the folder.
  std::string message;
};

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

std::string replace_folder(std::string text, const fs::path& dir) {
  for (std::size_t at; (at = text.find("{d}")) != std::string::npos;)
    text.replace(at, 3, dir.string());
  return text;
}

/// OFF text of `mesh` with `edit` applied to its vertex and face lines.
std::string off_with(
    const TriangleMesh& mesh,
    const std::function<void(std::vector<std::string>&, std::vector<std::string>&)>& edit) {
  std::vector<std::string> vertices, faces;
  for (const Vec3& p : mesh.positions)
    vertices.push_back(format_double(p.x()) + " " + format_double(p.y()) + " " +
                       format_double(p.z()));
  for (const Face& f : mesh.faces) {
    std::ostringstream line;
    line << "3 " << f[0] << ' ' << f[1] << ' ' << f[2];
    faces.push_back(line.str());
  }
  edit(vertices, faces);
  std::ostringstream out;
  out << "OFF\n" << vertices.size() << ' ' << faces.size() << " 0\n";
  for (const auto& v : vertices) out << v << '\n';
  for (const auto& f : faces) out << f << '\n';
  return out.str();
}

auto off_file(const std::string& name, TriangleMesh mesh) {
  return [name, mesh](const fs::path& dir) { write_mesh(dir / name, mesh); };
}
auto text_file(const std::string& name, const std::string& text) {
  return [name, text](const fs::path& dir) { write_text(dir / name, text); };
}

/// 4 pairs near the tetrahedron's corners on the two spheres s.off and t.off.
std::string tetrahedron_pairs() {
  const TriangleMesh s = make_random_closed(300, 3, ClosedShape::sphere);
  const TriangleMesh t = make_random_closed(300, 4, ClosedShape::sphere);
  std::ostringstream out;
  for (const Vec3& d : kTetrahedron)
    out << nearest_to_direction(s, d) << ' ' << nearest_to_direction(t, d) << '\n';
  return out.str();
}

std::vector<HostileCase> catalog() {
  const std::string disks = "morph {d}/a.off {d}/b.off -o {d}/out";
  const std::string spheres = "morph {d}/s.off {d}/t.off -o {d}/out";
  auto morph_source = [](const std::string& file) {
    return "morph {d}/" + file + " {d}/b.off -o {d}/out";
  };
  std::vector<HostileCase> c;
  // -- files that are not meshes
  c.push_back({"MissingFile", [](const fs::path&) {}, morph_source("missing.off"),
               "{d}/missing.off: no such file"});
  c.push_back({"EmptyFile", text_file("empty.off", ""), morph_source("empty.off"),
               "{d}/empty.off: the file is empty"});
  c.push_back({"TruncatedOff", text_file("cut.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n"),
               morph_source("cut.off"),
               "{d}/cut.off: truncated: the header announces 4 vertices, the file holds 2"});
  c.push_back({"TruncatedBinaryPly",
               text_file("cut.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float "
                         "x\nproperty float y\nproperty float z\nend_header\n\x01\x02"),
               morph_source("cut.ply"), "{d}/cut.ply: truncated binary PLY body"});
  c.push_back(
      {"TruncatedStl", text_file("cut.stl", std::string(80, 'x') + "\x05"), morph_source("cut.stl"),
       "{d}/cut.stl: neither ascii STL (no 'solid') nor binary STL (size does not match the "
       "triangle count)"});
  c.push_back({"GarbageWithPlyExtension",
               text_file("noise.ply", "\x7f\x45\x4c\x46\x02\x01 garbage"),
               morph_source("noise.ply"), "{d}/noise.ply: not a PLY file (no 'ply' magic)"});
  c.push_back({"GarbageWithObjExtension", text_file("noise.obj", "\x89PNG\r\n\x1a\n\x00\x00 IHDR"),
               morph_source("noise.obj"), "{d}/noise.obj: the mesh has no vertices"});
  c.push_back({"GarbageWithOffExtension", text_file("noise.off", "PK\x03\x04 zip archive"),
               morph_source("noise.off"),
               "{d}/noise.off: line 1: bad OFF header count 'PK\x03\x04'"});
  c.push_back({"UnknownExtension", text_file("mesh.xyz", "1 2 3\n"), morph_source("mesh.xyz"),
               "{d}/mesh.xyz: unknown mesh format '.xyz' (expected .obj, .off, .ply or .stl)"});
  // -- meshes with bad numbers or indices
  c.push_back({"NaNCoordinate",
               text_file("nan.off", off_with(disk(), [](auto& v, auto&) { v[7] = "nan 0 0"; })),
               morph_source("nan.off"), "{d}/nan.off: vertex 7 has a NaN or infinite coordinate"});
  c.push_back({"InfiniteCoordinate",
               text_file("inf.off", off_with(disk(), [](auto& v, auto&) { v[3] = "0 -inf 0"; })),
               morph_source("inf.off"), "{d}/inf.off: vertex 3 has a NaN or infinite coordinate"});
  c.push_back(
      {"FaceIndexOutOfRange",
       text_file("range.off", off_with(disk(), [](auto&, auto& f) { f[5] = "3 0 1 9999"; })),
       morph_source("range.off"),
       "{d}/range.off: face 5 refers to vertex 9999, which does not exist"});
  c.push_back(
      {"NegativeFaceIndex",
       text_file("negative.off", off_with(disk(), [](auto&, auto& f) { f[2] = "3 0 -4 1"; })),
       morph_source("negative.off"), "{d}/negative.off: line 305: bad vertex index"});
  c.push_back({"FaceWithTwoVertices",
               text_file("edge.off", off_with(disk(), [](auto&, auto& f) { f[0] = "2 0 1"; })),
               morph_source("edge.off"),
               "{d}/edge.off: line 303: a face with 2 vertices (a face needs at least 3)"});
  c.push_back({"SelfIntersectingPolygon",
               text_file("bowtie_quad.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n"),
               morph_source("bowtie_quad.obj"),
               "{d}/bowtie_quad.obj: line 5: a face with 4 vertices that cannot be triangulated "
               "(it repeats a vertex, has no area or crosses itself)"});
  // -- meshes that are not clean 2-manifolds
  c.push_back({"ZeroAreaFace",
               off_file("flat.off",
                        [] {
                          TriangleMesh m = disk();
                          m.positions[m.faces[0][1]] = m.positions[m.faces[0][0]];
                          return m;
                        }()),
               morph_source("flat.off"),
               "{d}/flat.off: face 0 has zero area (--repair fixes this)"});
  c.push_back({"DegenerateFaceRepeatsAVertex",
               text_file("repeat.off", off_with(disk(), [](auto&, auto& f) { f[9] = "3 4 4 5"; })),
               morph_source("repeat.off"),
               "{d}/repeat.off: face 9 repeats a vertex (degenerate face) (--repair fixes this)"});
  c.push_back({"DuplicateFace",
               off_file("twice.off",
                        [] {
                          TriangleMesh m = disk();
                          m.faces.push_back(m.faces[10]);
                          return m;
                        }()),
               morph_source("twice.off"),
               "{d}/twice.off: faces 10 and " + std::to_string(disk().num_faces()) +
                   " are the same triangle (a duplicate face) (--repair fixes this)"});
  c.push_back({"IsolatedVertex",
               off_file("lonely.off",
                        [] {
                          TriangleMesh m = disk();
                          m.positions.emplace_back(5, 5, 5);
                          return m;
                        }()),
               morph_source("lonely.off"),
               "{d}/lonely.off: vertex 300 is isolated (in no face) (--repair fixes this)"});
  c.push_back({"TwoComponents", off_file("pair.off", two_copies(disk(), Vec3(3, 0, 0), -1)),
               morph_source("pair.off"),
               "{d}/pair.off: the mesh has 2 connected components; metamorph needs exactly one"});
  c.push_back({"DuplicatedVerticesPerFace", off_file("soup.off", soup(disk())),
               morph_source("soup.off"),
               "{d}/soup.off: the mesh has " + std::to_string(disk().num_faces()) +
                   " connected components; metamorph needs exactly one (--repair fixes this)"});
  c.push_back({"DuplicatedVerticesAlongASeam", off_file("seam.off", seam(sphere_s())),
               "morph {d}/seam.off {d}/t.off -o {d}/out",
               "{d}/seam.off: the mesh has 2 connected components; metamorph needs exactly one "
               "(--repair fixes this)"});
  c.push_back({"ExtraSmallComponent", off_file("speck.off", with_speck(disk())),
               morph_source("speck.off"),
               "{d}/speck.off: the mesh has 2 connected components; metamorph needs exactly one "
               "(--repair fixes this)"});
  c.push_back(
      {"SmallHoleTheOtherMeshHasNot",
       off_file("pinhole.off",
                [] {
                  TriangleMesh m = make_random_closed(300, 4, ClosedShape::sphere);
                  m.faces.erase(m.faces.begin() + 17);
                  return m;
                }()),
       "morph {d}/s.off {d}/pinhole.off -o {d}/out",
       "{d}/pinhole.off: is an open mesh with 1 boundary loop(s) and genus 0 but the source "
       "{d}/s.off is a closed mesh of genus 0; both must be of the same kind (--repair "
       "fixes this)"});
  c.push_back(
      {"NonManifoldEdge",
       off_file("fin.off",
                [] {
                  TriangleMesh m = disk();
                  m.positions.emplace_back(0.1, 0.1, 1.0);
                  m.faces.push_back({m.faces[0][0], m.faces[0][1], m.num_vertices() - 1});
                  return m;
                }()),
       morph_source("fin.off"),
       "{d}/fin.off: non-manifold edge (119, 148) is shared by 3 faces (--repair fixes this)"});
  c.push_back({"NonManifoldVertex", off_file("bowtie.off", two_copies(disk(), Vec3(3, 0, 0), 0)),
               morph_source("bowtie.off"),
               "{d}/bowtie.off: non-manifold vertex 0 joins 2 separate fans of faces"});
  c.push_back(
      {"InconsistentOrientation",
       off_file("flipped.off",
                [] {
                  TriangleMesh m = disk();
                  std::swap(m.faces[0][1], m.faces[0][2]);
                  return m;
                }()),
       morph_source("flipped.off"),
       "{d}/flipped.off: inconsistent orientation: faces 0 and 298 traverse edge (119, 148) "
       "in the same direction (--repair fixes this)"});
  // -- pairs of meshes that cannot be morphed
  c.push_back({"OpenSourceClosedTarget", [](const fs::path&) {},
               "morph {d}/a.off {d}/s.off -o {d}/out",
               "{d}/s.off: is a closed mesh of genus 0 but the source {d}/a.off is an open mesh "
               "with 1 boundary loop(s) and genus 0; both must be of the same kind"});
  c.push_back({"DiskAndAnnulus", off_file("ring.off", annulus(3, 24)),
               "morph {d}/a.off {d}/ring.off -o {d}/out",
               "{d}/ring.off: is an open mesh with 2 boundary loop(s) and genus 0 but the source "
               "{d}/a.off is an open mesh with 1 boundary loop(s) and genus 0; both must be of the "
               "same kind"});
  // Two loops morph (docs/open-meshes.md), but pairs may not tie one loop to two: vertices 0
  // and 1 are on the inner loop, 73 on the outer one.
  c.push_back({"PairsTieOneLoopToTwo",
               [](const fs::path& dir) {
                 write_mesh(dir / "ring.off", annulus(3, 24));
                 write_text(dir / "p.txt", "0 0\n1 73\n");
               },
               "morph {d}/ring.off {d}/ring.off -o {d}/out --pairs {d}/p.txt",
               "{d}/p.txt: pair 0 (0 0) and pair 1 (1 73) tie one source boundary loop to two "
               "target loops"});
  c.push_back(
      {"GenusMismatch", off_file("torus.off", torus(24, 12)),
       "morph {d}/s.off {d}/torus.off -o {d}/out",
       "{d}/torus.off: is a closed mesh of genus 1 but the source {d}/s.off is a closed mesh "
       "of genus 0; both must be of the same kind"});
  // Two tori morph since issue 17 (tests/test_genus.cpp).
  c.push_back(
      {"ClosedTargetInsideOut",
       off_file("inverted.off",
                [] {
                  TriangleMesh m = make_random_closed(300, 4, ClosedShape::sphere);
                  for (Face& f : m.faces) std::swap(f[1], f[2]);
                  return m;
                }()),
       "morph {d}/s.off {d}/inverted.off -o {d}/out",
       "{d}/inverted.off: is oriented inside out relative to the source {d}/s.off (the faces "
       "of one mesh face inwards)"});
  // -- pairs files
  c.push_back({"PairsWithANonNumber", text_file("p.txt", "0 0\n5 x\n10 10\n"),
               disks + " --pairs {d}/p.txt", "{d}/p.txt: line 2: 'x' is not a vertex index"});
  c.push_back({"PairsOutOfRange", text_file("p.txt", "0 0\n5 5\n10 99999\n"),
               disks + " --pairs {d}/p.txt",
               "{d}/p.txt: line 3: target vertex 99999 does not exist (the mesh has 400)"});
  c.push_back({"PairsRepeatAVertex", text_file("p.txt", "0 0\n5 5\n5 10\n"),
               disks + " --pairs {d}/p.txt", "{d}/p.txt: line 3: a vertex appears in two pairs"});
  c.push_back({"PairsWithAnOddTokenCount", text_file("p.txt", "0 0\n5 5 7\n10 10\n"),
               disks + " --pairs {d}/p.txt",
               "{d}/p.txt: line 2: expected 'source_index target_index'"});
  c.push_back({"PairsInInconsistentCyclicOrder", text_file("p.txt", "0 0\n5 10\n10 5\n"),
               disks + " --pairs {d}/p.txt",
               "{d}/p.txt: the pairs are not in the same cyclic order along the two boundary "
               "loops"});
  c.push_back({"DiskPairOffTheBoundary", text_file("p.txt", "0 0\n150 5\n10 10\n"),
               disks + " --pairs {d}/p.txt",
               "{d}/p.txt: source vertex 150 is not on the boundary (a.off)"});
  c.push_back({"TooFewDiskPairs", text_file("p.txt", "0 0\n5 5\n"), disks + " --pairs {d}/p.txt",
               "{d}/p.txt: a disk needs at least 3 corner pairs, the file gives 2"});
  {
    // 1-3 pairs seed the automatic correspondence; two that put one place (two vertices of a
    // face) on two far-apart ones contradict each other.
    const TriangleMesh s = make_random_closed(300, 3, ClosedShape::sphere);
    const TriangleMesh t = make_random_closed(300, 4, ClosedShape::sphere);
    const int a = s.faces[0][0], b = s.faces[0][1];
    int far = 0;
    for (int v = 0; v < t.num_vertices(); ++v)
      if ((t.positions[v] - t.positions[a]).norm() > (t.positions[far] - t.positions[a]).norm())
        far = v;
    const std::string pairs = std::to_string(a) + " " + std::to_string(a) + "\n" +
                              std::to_string(b) + " " + std::to_string(far) + "\n";
    c.push_back({"ContradictingSeedPairs", text_file("p.txt", pairs),
                 spheres + " --pairs {d}/p.txt",
                 "{d}/p.txt: pair 0 (" + std::to_string(a) + " " + std::to_string(a) +
                     ") and pair 1 (" + std::to_string(b) + " " + std::to_string(far) +
                     ") contradict each other: side by side on the source, far apart on the "
                     "target"});
  }
  c.push_back({"LayoutNotASphere",
               [](const fs::path& dir) {
                 write_text(dir / "p.txt", tetrahedron_pairs());
                 write_text(dir / "layout.txt", "0 1 2\n0 2 3\n");
               },
               spheres + " --pairs {d}/p.txt --layout {d}/layout.txt",
               "{d}/layout.txt: 2 triangles for 4 features; a triangulated sphere has 2k - 4 = 4"});
  c.push_back({"FeatureOutsideItsPatch",
               [](const fs::path& dir) {
                 write_text(dir / "p.txt", tetrahedron_pairs());
                 // The source vertex opposite corner 0 (inside patch 1 2 3), the target vertex
                 // opposite corner 1 (inside patch 0 2 3).
                 const TriangleMesh s = make_random_closed(300, 3, ClosedShape::sphere);
                 const TriangleMesh t = make_random_closed(300, 4, ClosedShape::sphere);
                 write_text(dir / "f.txt",
                            std::to_string(nearest_to_direction(s, -kTetrahedron[0])) + " " +
                                std::to_string(nearest_to_direction(t, -kTetrahedron[1])) + "\n");
               },
               spheres + " --pairs {d}/p.txt --features {d}/f.txt",
               "{d}/f.txt: pair 0 (168 82): the source vertex lies in layout patch (1 3 2) but the "
               "target vertex in patch (0 2 3) (patches named by their corner pairs); both must be "
               "inside corresponding patches"});
  c.push_back({"FeaturesOutOfRange", text_file("f.txt", "5 5\n7 9999\n"),
               spheres + " --features {d}/f.txt",
               "{d}/f.txt: line 2: target vertex 9999 does not exist (the mesh has 300)"});
  // -- outputs that must not be written
  c.push_back({"OutputExists", [](const fs::path& dir) { fs::create_directory(dir / "out"); },
               disks, "{d}/out: already exists (pass --force to replace it)"});
  c.push_back({"OutputIsAFile", text_file("out", "not a folder"), disks + " --force",
               "{d}/out: exists and is not a folder (the output must be a folder)"});
  c.push_back({"OutputUnderAFile", text_file("file", "x"),
               "morph {d}/a.off {d}/b.off -o {d}/file/out",
               "{d}/file/out: cannot create the output folder (Not a directory)"});
  c.push_back({"SavedLayoutFolderExists",
               [](const fs::path& dir) { fs::create_directory(dir / "layout"); },
               spheres + " --save-layout {d}/layout",
               "{d}/layout: already exists (pass --force to replace it)"});
  c.push_back({"MorphFileIsAFolder",
               [](const fs::path& dir) { fs::create_directory(dir / "m.morph"); },
               disks + " --morph-file {d}/m.morph --force",
               "{d}/m.morph: is a folder (the output must be a file)"});
  c.push_back({"DamagedMorphFile", text_file("bad.morph", "METAMORPH but not really"),
               "extract {d}/bad.morph --at 0.5 -o {d}/half.ply",
               "{d}/bad.morph: not a metamorph morph file (no METAMORF header)"});
  c.push_back({"ExtractOutputExists",
               [](const fs::path& dir) {
                 write_text(dir / "half.ply", "keep me");
                 write_text(dir / "bad.morph", "x");
               },
               "extract {d}/bad.morph --at 0.5 -o {d}/half.ply",
               "{d}/half.ply: already exists (pass --force to replace it)"});
  return c;
}

// Test logs name the case instead of dumping its bytes.
void PrintTo(const HostileCase& c, std::ostream* out) { *out << c.name; }

class HostileInput : public ::testing::TestWithParam<HostileCase> {};

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.insert(fs::relative(e.path(), dir).string() + (e.is_directory() ? "/" : ""));
  return names;
}

/// The clean a.off, b.off (disks), s.off, t.off (spheres) beside each case's own files.
void write_clean_inputs(const fs::path& dir) {
  write_mesh(dir / "a.off", disk());
  write_mesh(dir / "b.off", make_random_disk(400, 2));
  write_mesh(dir / "s.off", sphere_s());
  write_mesh(dir / "t.off", make_random_closed(300, 4, ClosedShape::sphere));
}

TEST_P(HostileInput, IsOneExactLineExitOneAndLeavesTheFolderAsItWas) {
  const HostileCase& c = GetParam();
  ScratchFolder scratch("metamorph_hostile_" + c.name);
  const fs::path& dir = scratch.path();
  write_clean_inputs(dir);
  c.prepare(dir);
  const std::set<std::string> before = listing(dir);
  std::string out;
  const bool morph = c.arguments.rfind("morph ", 0) == 0;
  EXPECT_EQ(run_cli(replace_folder(c.arguments, dir) + (morph ? " -q" : ""), out), 1) << out;
  EXPECT_EQ(out, "metamorph: error: " + replace_folder(c.message, dir) + "\n");
  EXPECT_EQ(listing(dir), before) << "the run left something behind or removed something";
}

INSTANTIATE_TEST_SUITE_P(Catalog, HostileInput, ::testing::ValuesIn(catalog()),
                         [](const ::testing::TestParamInfo<HostileCase>& test) {
                           return test.param.name;
                         });

// ---- --repair: every case whose message says "--repair fixes this" morphs with it -----------

bool repair_fixes(const HostileCase& c) { return c.message.ends_with("(--repair fixes this)"); }

std::vector<HostileCase> repairable_cases() {
  std::vector<HostileCase> cases;
  for (const HostileCase& c : catalog())
    if (repair_fixes(c)) cases.push_back(c);
  return cases;
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::vector<fs::path> frame_files(const fs::path& folder) {
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename().string().rfind("frame_", 0) == 0) frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  return frames;
}

class RepairableInput : public ::testing::TestWithParam<HostileCase> {};

// The same file that fails without --repair (the catalog test above) morphs with it: one line per
// repair naming the file, stats.json lists them, frame 0 is the repaired source exactly (the
// library's repair of the pair, which must itself be valid), the last frame is the target
// exactly, and every frame is a clean manifold of the inputs' kind. With ../shared/tools the
// independent verify_morph.py checks the same against the repaired source written out.
TEST_P(RepairableInput, MorphsWithRepairAndEveryFrameIsClean) {
  const HostileCase& c = GetParam();
  ScratchFolder scratch("metamorph_repair_" + c.name);
  const fs::path& dir = scratch.path();
  write_clean_inputs(dir);
  c.prepare(dir);
  const std::vector<std::string> args = words(replace_folder(c.arguments, dir));
  const fs::path source = args.at(1), target = args.at(2), out = dir / "out";
  std::string log;
  ASSERT_EQ(run_cli(replace_folder(c.arguments, dir) + " --repair --frames 4 -q", log), 0) << log;
  std::ifstream stats_file(out / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  const std::size_t repairs = stats["repairs"]["source"].size() + stats["repairs"]["target"].size();
  ASSERT_GE(repairs, 1u) << stats["repairs"].dump();
  std::istringstream lines(log);
  std::size_t line_count = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("metamorph: warning: the automatic correspondence", 0) == 0) continue;
    ++line_count;
    EXPECT_TRUE(line.rfind("metamorph: repaired " + source.string() + ": ", 0) == 0 ||
                line.rfind("metamorph: repaired " + target.string() + ": ", 0) == 0)
        << line;
  }
  EXPECT_EQ(line_count, repairs) << "one line per repair: " << log;

  // The library's repair of the pair: each file, then the holes the other mesh has not.
  const InputOptions with_repair{.repair = RepairOptions{}};
  InputMesh repaired_source = load_input_mesh(source, with_repair);
  InputMesh repaired_target = load_input_mesh(target, with_repair);
  fill_holes_to_match(repaired_source, repaired_target, RepairOptions{});
  EXPECT_EQ(repaired_source.repair.repairs.size(), stats["repairs"]["source"].size());
  EXPECT_EQ(repaired_target.repair.repairs.size(), stats["repairs"]["target"].size());
  const TriangleMesh& repaired = repaired_source.mesh;
  const MeshTopology topology = validate_mesh(repaired, source);
  const std::vector<fs::path> frames = frame_files(out);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_TRUE(identical(read_mesh(frames.front()), repaired))
      << "frame 0 is not the repaired source";
  EXPECT_TRUE(identical(read_mesh(frames.back()), repaired_target.mesh))
      << "the last frame is not the (repaired) target";
  for (const fs::path& frame : frames) {
    const MeshTopology t = validate_mesh(read_mesh(frame), frame);
    EXPECT_EQ(t.euler_characteristic, topology.euler_characteristic) << frame;
    EXPECT_EQ(t.boundary_loops.size(), topology.boundary_loops.size()) << frame;
  }
  if (const fs::path verify = shared_tool("verify_morph.py"); !verify.empty()) {
    write_mesh(dir / "repaired_source.off", repaired);
    write_mesh(dir / "repaired_target.off", repaired_target.mesh);
    EXPECT_EQ(
        run_python(verify, {dir / "repaired_source.off", dir / "repaired_target.off", out}, log), 0)
        << log;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, RepairableInput, ::testing::ValuesIn(repairable_cases()),
                         [](const ::testing::TestParamInfo<HostileCase>& test) {
                           return test.param.name;
                         });

TEST(RepairCatalog, CoversEveryFaultTheRepairIsFor) {
  std::set<std::string> names;
  for (const HostileCase& c : repairable_cases()) names.insert(c.name);
  for (const char* name :
       {"DuplicatedVerticesPerFace", "DuplicatedVerticesAlongASeam", "DuplicateFace",
        "DegenerateFaceRepeatsAVertex", "ZeroAreaFace", "InconsistentOrientation", "IsolatedVertex",
        "ExtraSmallComponent", "SmallHoleTheOtherMeshHasNot"})
    EXPECT_TRUE(names.count(name)) << name << " does not say that --repair fixes it";
  // Not repairs: a second object of its own size, a pinched vertex joining two such.
  EXPECT_FALSE(names.count("TwoComponents"));
  EXPECT_FALSE(names.count("NonManifoldVertex"));
}

// --repair on clean inputs changes nothing: no line, no repair listed, frame 0 is the file.
TEST(Repair, LeavesACleanMeshExactlyAsItIs) {
  ScratchFolder scratch("metamorph_repair_clean");
  const fs::path& dir = scratch.path();
  write_mesh(dir / "a.off", disk());
  write_mesh(dir / "b.off", make_random_disk(400, 2));
  TriangleMesh m = disk();
  const RepairReport report = repair_mesh(m);
  EXPECT_TRUE(report.repairs.empty());
  EXPECT_TRUE(identical(m, disk()));
  std::string log;
  const std::string d = dir.string();
  ASSERT_EQ(
      run_cli("morph " + d + "/a.off " + d + "/b.off -o " + d + "/out --repair --frames 2 -q", log),
      0)
      << log;
  EXPECT_EQ(log, "");
  EXPECT_TRUE(identical(read_mesh(dir / "out" / "frame_0000.ply"), read_mesh(dir / "a.off")));
}

// --pairs indices refer to the file as given: a pair naming a seam copy means its original.
TEST(Repair, PairsIntoTheFileGoThroughTheRepairVertexMap) {
  ScratchFolder scratch("metamorph_repair_pairs");
  const fs::path& dir = scratch.path();
  const TriangleMesh sphere = sphere_s();
  // The seam through the first pair's source vertex, so that the file names it by its copy.
  const TriangleMesh split =
      seam(sphere, sphere.positions[nearest_to_direction(sphere, kTetrahedron[0])].z());
  write_mesh(dir / "seam.off", split);
  write_mesh(dir / "t.off", make_random_closed(300, 4, ClosedShape::sphere));
  std::vector<int> copy_of(sphere.num_vertices(), -1);
  for (int v = sphere.num_vertices(); v < split.num_vertices(); ++v)
    for (int u = 0; u < sphere.num_vertices(); ++u)
      if (split.positions[u] == split.positions[v]) copy_of[u] = v;
  std::istringstream pairs(tetrahedron_pairs());
  std::ostringstream through_copies;
  std::set<int> originals;
  int copies = 0;
  for (int s, t; pairs >> s >> t;) {
    originals.insert(s);
    copies += copy_of[s] >= 0;
    through_copies << (copy_of[s] >= 0 ? copy_of[s] : s) << ' ' << t << '\n';
  }
  ASSERT_GE(copies, 1) << "no pair on the seam's top: the test checks nothing";
  write_text(dir / "p.txt", through_copies.str());
  TriangleMesh repaired = split;
  const RepairReport report = repair_mesh(repaired);
  ASSERT_EQ(report.vertex_map.size(), std::size_t(split.num_vertices()));
  EXPECT_TRUE(identical(repaired, sphere)) << "merging the seam gives back the sphere";
  std::string log;
  const std::string d = dir.string();
  ASSERT_EQ(run_cli("morph " + d + "/seam.off " + d + "/t.off -o " + d + "/out --repair --pairs " +
                        d + "/p.txt --frames 2 -q",
                    log),
            0)
      << log;
  std::ifstream stats_file(dir / "out" / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  std::set<int> corners;
  for (const auto& pair : stats["corners"]) corners.insert(pair[0].get<int>());
  EXPECT_EQ(corners, originals) << stats["corners"].dump();
}

TEST(HostileInputCatalog, HasAtLeastThirtyDistinctCases) {
  std::set<std::string> names, messages;
  for (const HostileCase& c : catalog()) {
    names.insert(c.name);
    messages.insert(c.message);
  }
  EXPECT_GE(names.size(), 30u);
  EXPECT_EQ(names.size(), catalog().size());
  EXPECT_EQ(messages.size(), catalog().size()) << "two cases expect the same message";
}

}  // namespace
}  // namespace metamorph::testing
