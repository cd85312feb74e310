// Validation of input meshes: every problem is reported in one line naming the file.

#include <gtest/gtest.h>

#include <limits>

#include "core/errors.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

TriangleMesh square() {  // two triangles, one boundary loop
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

void expect_invalid(const TriangleMesh& m, const std::string& fragment) {
  try {
    validate_mesh(m, "mesh.obj");
    ADD_FAILURE() << "accepted; expected: " << fragment;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("mesh.obj: ", 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(Validation, AcceptsCleanMeshesAndComputesTopology) {
  const MeshTopology t = validate_mesh(square(), "square");
  EXPECT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].size(), 4u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.euler_characteristic, 1);
  const MeshTopology d = validate_mesh(make_random_disk(300, 2), "disk");
  EXPECT_EQ(d.boundary_loops.size(), 1u);
  EXPECT_EQ(d.genus, 0);
  // The loop runs with the interior on its left: consecutive loop vertices form a face edge in
  // the same direction.
  TriangleMesh m = square();
  const auto& loop = t.boundary_loops[0];
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const int a = loop[i], b = loop[(i + 1) % loop.size()];
    bool found = false;
    for (const Face& f : m.faces)
      for (int k = 0; k < 3; ++k) found |= f[k] == a && f[(k + 1) % 3] == b;
    EXPECT_TRUE(found);
  }
}

TEST(Validation, RejectsEachProblem) {
  TriangleMesh m = square();
  m.faces.push_back({0, 1, 3});
  m.positions.push_back({2, 2, 2});
  expect_invalid(m, "");  // something (several problems)

  m = square();
  m.positions.push_back({5, 5, 5});
  expect_invalid(m, "isolated");

  m = square();
  m.faces[1] = {0, 3, 2};
  expect_invalid(m, "orientation");

  m = square();
  m.positions.push_back({0.5, -1, 0});
  m.positions.push_back({0.5, 0.5, 1});
  m.faces.push_back({0, 4, 1});
  m.faces.push_back({1, 0, 5});
  expect_invalid(m, "non-manifold edge");

  m = square();  // two triangles touching at one vertex only
  m.positions.push_back({-1, -1, 0});
  m.positions.push_back({-1, -0.5, 0.3});
  m.faces.push_back({0, 4, 5});
  expect_invalid(m, "non-manifold vertex");

  m = square();
  m.positions[2] = {2, 0, 0};  // face 0 becomes collinear
  expect_invalid(m, "zero area");

  m = square();
  m.faces[0] = {0, 0, 2};
  expect_invalid(m, "repeats a vertex");

  m = square();
  m.faces[0] = {0, 1, 9};
  expect_invalid(m, "does not exist");

  m = square();
  m.positions[1].x() = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(m, "NaN");

  m = square();
  m.positions.push_back({5, 5, 0});
  m.positions.push_back({6, 5, 0});
  m.positions.push_back({5, 6, 0});
  m.faces.push_back({4, 5, 6});
  expect_invalid(m, "components");

  expect_invalid(TriangleMesh{}, "no vertices");
}

}  // namespace
}  // namespace metamorph
