#include "mesh/punch_holes.h"

#include <cmath>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/errors.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// Random unit directions at least `spacing` radians apart.
std::vector<Vec3> hole_centres(int holes, double spacing, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::vector<Vec3> centres;
  for (int attempt = 0; static_cast<int>(centres.size()) < holes && attempt < 100000; ++attempt) {
    const Vec3 d = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
    bool apart = true;
    for (const Vec3& c : centres)
      apart = apart && std::acos(std::clamp(c.dot(d), -1.0, 1.0)) > spacing;
    if (apart) centres.push_back(d);
  }
  return centres;
}

/// Vertices with more than one boundary fan (two holes touching at a vertex).
std::vector<int> pinched_vertices(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, int> count;
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++count[undirected_edge_key(f[k], f[(k + 1) % 3])];
  std::vector<int> boundary_edges(mesh.num_vertices(), 0);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (count[undirected_edge_key(f[k], f[(k + 1) % 3])] == 1) ++boundary_edges[f[k]];
  std::vector<int> out;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (boundary_edges[v] > 1) out.push_back(v);  // outgoing boundary half-edges
  return out;
}

TriangleMesh drop_unused_vertices(const TriangleMesh& mesh) {
  std::vector<int> index(mesh.num_vertices(), -1);
  for (const Face& f : mesh.faces)
    for (int v : f) index[v] = 0;
  TriangleMesh out;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (index[v] == 0) index[v] = out.num_vertices(), out.positions.push_back(mesh.positions[v]);
  for (const Face& f : mesh.faces) out.faces.push_back({index[f[0]], index[f[1]], index[f[2]]});
  return out;
}

}  // namespace

namespace {

TriangleMesh punched(const TriangleMesh& closed, int holes, std::uint64_t seed, double shrink) {
  std::mt19937_64 rng(seed);
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : closed.positions) centre += p;
  centre /= closed.num_vertices();
  const double radius =
      shrink * 0.45 / std::sqrt(std::max(1, holes));  // radians; 5 holes: ~11 degrees
  const std::vector<Vec3> centres = hole_centres(holes, 3.0 * radius, rng);
  TriangleMesh mesh;
  mesh.positions = closed.positions;
  for (const Face& f : closed.faces) {
    const Vec3 d =
        ((closed.positions[f[0]] + closed.positions[f[1]] + closed.positions[f[2]]) / 3.0 - centre)
            .normalized();
    bool inside = false;
    for (const Vec3& c : centres)
      inside = inside || std::acos(std::clamp(c.dot(d), -1.0, 1.0)) < radius;
    if (!inside) mesh.faces.push_back(f);
  }
  for (std::vector<int> pinched = pinched_vertices(mesh); !pinched.empty();
       pinched = pinched_vertices(mesh)) {
    std::vector<char> drop(mesh.num_vertices(), 0);
    for (int v : pinched) drop[v] = 1;
    std::erase_if(mesh.faces,
                  [&](const Face& f) { return drop[f[0]] || drop[f[1]] || drop[f[2]]; });
  }
  return drop_unused_vertices(mesh);
}

}  // namespace

TriangleMesh punch_holes(const TriangleMesh& closed, int holes, std::uint64_t seed) {
  const int genus = validate_mesh(closed, "closed mesh").genus;
  // On a shape with handles a hole can cut through a handle's thin wall (and change the genus)
  // or two holes can merge: further draws of the centres, from the same seed, each with holes
  // a little smaller (a slab of many handles has little wall between them).
  constexpr int kDraws = 16;
  MeshTopology topology;
  for (int draw = 0; draw < kDraws; ++draw) {
    TriangleMesh mesh = punched(closed, holes, seed + 1000003ull * draw, std::pow(0.85, draw));
    if (mesh_problem(mesh)) continue;
    topology = analyze_topology(mesh);
    if (topology.genus == genus && static_cast<int>(topology.boundary_loops.size()) == holes)
      return mesh;
  }
  throw InputError("punched mesh", "has " + std::to_string(topology.boundary_loops.size()) +
                                       " boundary loops and genus " +
                                       std::to_string(topology.genus) + ", not " +
                                       std::to_string(holes) + " and " + std::to_string(genus) +
                                       " (too few vertices for the holes?)");
}

}  // namespace metamorph
