#pragma once
// Validation and topological facts of an input mesh (boundary loops, genus, edges).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct MeshTopology {
  int vertices = 0;
  int edges = 0;
  int faces = 0;
  int euler_characteristic = 0;
  int genus = 0;
  /// Each loop lists its vertices in the direction of the boundary half-edges, so the mesh
  /// interior lies to the left of every step.
  std::vector<std::vector<int>> boundary_loops;
};

/// The first reason `mesh` is not a clean, consistently oriented, connected triangle
/// 2-manifold (the problems validate_mesh lists), or nothing.
std::optional<std::string> mesh_problem(const TriangleMesh& mesh);

/// Checks that `mesh` is a clean, consistently oriented, connected triangle 2-manifold and
/// returns its topology.
/// \throw InputError naming `file` and the first problem found: face index out of range,
///        degenerate (repeated-vertex) face, non-manifold edge, inconsistent orientation,
///        non-manifold vertex, zero-area face, isolated vertex, several components,
///        NaN/inf coordinate, empty mesh.
MeshTopology validate_mesh(const TriangleMesh& mesh, const std::filesystem::path& file);

/// Topology of a mesh already known to be valid (no checks beyond what counting needs).
MeshTopology analyze_topology(const TriangleMesh& mesh);

/// The faces around each vertex (compressed rows): faces[offsets[v] .. offsets[v + 1]).
struct VertexFaces {
  std::vector<int> offsets;
  std::vector<int> faces;
};
VertexFaces vertex_faces(const TriangleMesh& mesh);

/// The same faces up to the rotation of each face and the order of the list (orientation kept).
bool same_faces(std::vector<Face> a, std::vector<Face> b);

/// The same positions bit for bit, in the same order, and the same faces (same_faces): what
/// "frame 0 is the source" means.
bool same_mesh(const TriangleMesh& a, const TriangleMesh& b);

/// The enclosed volume (positive when the faces face outwards; closed meshes).
double signed_volume(const TriangleMesh& mesh);

/// Sorted, de-duplicated undirected edges (a < b) of the mesh.
std::vector<std::array<int, 2>> unique_edges(const TriangleMesh& mesh);

/// Per vertex, its neighbours across the mesh's edges (in unique_edges order).
std::vector<std::vector<int>> vertex_neighbours(const TriangleMesh& mesh);

/// Splits edge p -> q at its midpoint (a Steiner vertex on the surface) and returns the new
/// vertex. Faces f (holding p -> q) and g (holding q -> p) are rewritten in place; their other
/// halves are appended as faces num_faces() and num_faces() + 1, split from f and g.
/// \pre f holds the directed edge p -> q and g the directed edge q -> p
int split_edge_at_midpoint(TriangleMesh& mesh, int f, int g, int p, int q);

}  // namespace metamorph
