// mesh/mesh_repair.h on its own: each fault is repaired with the count it has, the result is
// valid and keeps every surviving position bit for bit, the vertex map points at the same
// positions, and damaged or random soups never crash it and never come out half-repaired.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <set>

#include "mesh/generate.h"
#include "mesh/mesh_repair.h"
#include "mesh/mesh_topology.h"
#include "support.h"

namespace metamorph::testing {
namespace {

TriangleMesh repair_disk() { return make_random_disk(200, 11); }

/// The repairs made, as "kind count" strings in order.
std::vector<std::string> kinds(const RepairReport& report) {
  std::vector<std::string> out;
  for (const RepairAction& a : report.repairs)
    out.push_back(a.kind + " " + std::to_string(a.count));
  return out;
}

/// Every repaired vertex is an input position, and the map sends each input vertex to a
/// repaired vertex at its own position (or nowhere).
void expect_positions_kept(const TriangleMesh& input, const TriangleMesh& repaired,
                           const RepairReport& report) {
  ASSERT_EQ(report.vertex_map.size(), input.positions.size());
  std::set<std::array<double, 3>> before;
  for (const Vec3& p : input.positions) before.insert({p.x(), p.y(), p.z()});
  for (const Vec3& p : repaired.positions) EXPECT_TRUE(before.count({p.x(), p.y(), p.z()}));
  for (int v = 0; v < input.num_vertices(); ++v)
    if (const int r = report.vertex_map[v]; r >= 0) {
      ASSERT_LT(r, repaired.num_vertices());
      EXPECT_EQ(repaired.positions[r], input.positions[v]);
    }
}

struct Fault {
  std::string name;
  std::function<void(TriangleMesh&)> damage;
  std::vector<std::string> repairs;
};

TEST(MeshRepair, EachFaultIsRepairedAndCountedAndTheResultIsTheMesh) {
  const TriangleMesh clean = repair_disk();
  const std::vector<Fault> faults = {
      {"duplicate face",
       [](TriangleMesh& m) { m.faces.push_back(m.faces[3]); },
       {"duplicate_faces 1"}},
      {"reversed duplicate face",
       [](TriangleMesh& m) {
         m.faces.push_back({m.faces[3][0], m.faces[3][2], m.faces[3][1]});
       },
       {"duplicate_faces 1"}},
      {"two isolated vertices",
       [](TriangleMesh& m) {
         m.positions.emplace_back(9, 9, 9);
         m.positions.emplace_back(8, 9, 9);
       },
       {"isolated_vertices 2"}},
      {"face repeating a vertex",
       [](TriangleMesh& m) {
         m.faces.push_back({4, 4, 7});
       },
       {"degenerate_faces 1"}},
      {"three faces turned",
       [](TriangleMesh& m) {
         for (int f : {0, 50, 100}) std::swap(m.faces[f][1], m.faces[f][2]);
       },
       {"orientation 3"}},
      {"a soup",
       [](TriangleMesh& m) {
         TriangleMesh s;
         for (const Face& f : m.faces) {
           s.faces.push_back({s.num_vertices(), s.num_vertices() + 1, s.num_vertices() + 2});
           for (int v : f) s.positions.push_back(m.positions[v]);
         }
         m = s;
       },
       {"duplicate_vertices " + std::to_string(3 * clean.num_faces() - clean.num_vertices())}},
  };
  for (const Fault& fault : faults) {
    TriangleMesh m = clean;
    fault.damage(m);
    const TriangleMesh damaged = m;
    ASSERT_TRUE(mesh_problem(damaged)) << fault.name << ": the damage did not break the mesh";
    const RepairReport report = repair_mesh(m);
    EXPECT_EQ(kinds(report), fault.repairs) << fault.name;
    EXPECT_FALSE(mesh_problem(m)) << fault.name << ": " << *mesh_problem(m);
    // Same surface as the clean disk: same positions and faces up to the vertex order.
    EXPECT_EQ(m.num_vertices(), clean.num_vertices()) << fault.name;
    EXPECT_EQ(m.num_faces(), clean.num_faces()) << fault.name;
    expect_positions_kept(damaged, m, report);
  }
}

TEST(MeshRepair, KeepsTheVertexOrderOfTheFile) {
  TriangleMesh m = repair_disk();
  m.faces.push_back(m.faces[0]);
  repair_mesh(m);
  EXPECT_TRUE(identical(m, repair_disk())) << "a repair that only removes a face renumbers nothing";
}

TEST(MeshRepair, DropsOnlySmallExtraComponents) {
  TriangleMesh m = repair_disk();
  const int base = m.num_vertices();
  m.positions.insert(m.positions.end(), {{5, 5, 5}, {6, 5, 5}, {5, 6, 5}});
  m.faces.push_back({base, base + 1, base + 2});
  TriangleMesh speck = m;
  EXPECT_EQ(kinds(repair_mesh(speck)), std::vector<std::string>{"small_components 1"});
  EXPECT_TRUE(identical(speck, repair_disk()));
  // A second disk as large as the first is another object, not a speck: left alone.
  TriangleMesh twin = repair_disk();
  const TriangleMesh other = make_random_disk(200, 12);
  const int offset = twin.num_vertices();
  for (const Vec3& p : other.positions) twin.positions.push_back(p + Vec3(5, 0, 0));
  for (const Face& f : other.faces)
    twin.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const TriangleMesh before = twin;
  EXPECT_TRUE(repair_mesh(twin).repairs.empty());
  EXPECT_TRUE(identical(twin, before));
}

TEST(MeshRepair, FillsOnlySmallHoles) {
  TriangleMesh m = make_random_closed(400, 5, ClosedShape::sphere);
  m.faces.erase(m.faces.begin() + 40);
  const MeshTopology topology = validate_mesh(m, "pinhole");
  ASSERT_EQ(topology.boundary_loops.size(), 1u);
  const std::vector<int> holes = small_holes_to_fill(m, topology.boundary_loops, 0);
  ASSERT_EQ(holes, std::vector<int>{0});
  EXPECT_TRUE(small_holes_to_fill(m, topology.boundary_loops, 1).empty()) << "nothing to close";
  RepairReport report;
  const int vertices = m.num_vertices();
  fill_holes(m, topology.boundary_loops, holes, report);
  EXPECT_EQ(kinds(report), std::vector<std::string>{"holes 1"});
  EXPECT_EQ(m.num_vertices(), vertices) << "no new vertex";
  EXPECT_TRUE(validate_mesh(m, "filled").boundary_loops.empty());
  // A disk's rim is no small hole.
  const TriangleMesh d = repair_disk();
  EXPECT_TRUE(small_holes_to_fill(d, validate_mesh(d, "disk").boundary_loops, 0).empty());
}

TEST(MeshRepair, LeavesMeshesItCannotReadAsTheyAre) {
  TriangleMesh nan = repair_disk();
  nan.positions[3].x() = std::nan("");
  nan.faces.push_back(nan.faces[0]);
  EXPECT_TRUE(repair_mesh(nan).repairs.empty());
  TriangleMesh range = repair_disk();
  range.faces.push_back({0, 1, 99999});
  EXPECT_TRUE(repair_mesh(range).repairs.empty());
  EXPECT_EQ(range.num_faces(), repair_disk().num_faces() + 1);
}

// Damaged disks and random soups (few points, random triangles, coincident and coplanar
// points): the repair never crashes, keeps positions, and when it reports nothing it changed
// nothing.
TEST(MeshRepair, RandomDamageNeverCrashesAndKeepsPositions) {
  std::mt19937 rng(7);
  int valid = 0;
  for (int it = 0; it < 400; ++it) {
    TriangleMesh m;
    if (it % 2 == 0) {
      m = make_random_disk(40 + it % 50, it);
      for (int k = 0; k < 1 + it % 5; ++k) {
        const int f = static_cast<int>(rng() % m.faces.size());
        switch (rng() % 5) {
          case 0:
            std::swap(m.faces[f][1], m.faces[f][2]);
            break;
          case 1:
            m.faces.push_back(m.faces[f]);
            break;
          case 2:
            m.faces[f][1] = m.faces[f][0];
            break;
          case 3:
            m.positions.push_back(m.positions[m.faces[f][0]]);
            m.faces[f][0] = m.num_vertices() - 1;
            break;
          default:
            m.faces.erase(m.faces.begin() + f);
        }
      }
    } else {
      std::uniform_real_distribution<double> u(-1, 1);
      const int n = 4 + static_cast<int>(rng() % 12);
      for (int i = 0; i < n; ++i)
        m.positions.emplace_back(u(rng), u(rng), rng() % 4 ? u(rng) : 0.0);
      m.positions.push_back(m.positions[0]);
      for (int f = 0, count = 1 + static_cast<int>(rng() % 30); f < count; ++f)
        m.faces.push_back({static_cast<int>(rng() % m.positions.size()),
                           static_cast<int>(rng() % m.positions.size()),
                           static_cast<int>(rng() % m.positions.size())});
    }
    const TriangleMesh input = m;
    const RepairReport report = repair_mesh(m);
    expect_positions_kept(input, m, report);
    if (report.repairs.empty()) {
      EXPECT_TRUE(identical(m, input)) << it;
    }
    valid += !mesh_problem(m);
  }
  EXPECT_GT(valid, 100) << "the repair makes few of these valid";
}

}  // namespace
}  // namespace metamorph::testing
