#pragma once
// One mesh's half of the consistent patch layout (layout/patch_layout.h): which vertices the
// accepted layout paths use, the wedges around the features, the path search (A* on 3D edge
// lengths with a penalty beside accepted paths), region flooding and the Steiner edge splits.
// Internal to layout/: the builder (patch_layout.cpp) holds two of these, one per mesh.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "layout/mesh_paths.h"
#include "layout/patch_layout.h"
#include "mesh/edge_path_search.h"
#include "mesh/mesh_topology.h"
#include "mesh/triangle_mesh.h"

namespace metamorph::layout_internal {

constexpr int kAnyWedge = -2;  // a path may leave / enter a feature anywhere
constexpr int kOnPath = -3;    // the neighbour is itself the first vertex of a layout path

/// Where a new path must leave a free ring vertex beside itself at its two features, so that the
/// corners it creates can still start paths (a corner whose wedge has no free vertex cannot,
/// and would need a Steiner vertex). "Before" is the part of the wedge between the wedge's
/// first path and the new one, counter-clockwise.
struct Room {
  bool before_a = false, after_a = false, before_b = false, after_b = false;
};

/// One mesh's half of the layout: which vertices the accepted paths use, and path search.
class MeshSide {
 public:
  MeshSide(const PatchLayoutInput& input, std::vector<int> feature_vertices,
           std::vector<int> avoided_vertices);

  const TriangleMesh& mesh() const { return *mesh_; }
  const std::filesystem::path& file() const { return file_; }
  double scale() const { return scale_; }
  int feature_vertex(int f) const { return feature_vertex_[f]; }
  const std::vector<std::vector<int>>& paths() const { return paths_; }
  int steiner_vertices() const { return steiner_; }

  /// After the mesh changed (Steiner refinement): rings and per-vertex state again.
  void rebuild();

  Vec3 position(int v) const { return mesh_->positions[v]; }

  /// Ring position at feature f of the first vertex of layout path e (which starts or ends at f).
  int first_step_position(int f, int e) const;

  /// The layout edge that precedes neighbour u of feature f counter-clockwise (u's wedge),
  /// -1 when no path touches f yet, kOnPath when u is the first step of a path.
  int wedge_of(int f, int u, const std::vector<int>& edges_at_f) const;

  /// Whether a path through ring neighbour u of feature f leaves a free ring vertex between u
  /// and the wedge's bounding paths: before u (clockwise side) and/or after u.
  bool keeps_room(int f, int u, const std::vector<int>& edges_at_f, bool before, bool after) const;

  /// Layout edges at f in counter-clockwise order of their first steps.
  std::vector<int> sorted_edges(int f, std::vector<int> edges_at_f) const;

  /// Shortest edge path from feature fa to feature fb through vertices no accepted path uses,
  /// leaving fa in wedge wa and entering fb in wedge wb (kAnyWedge: anywhere).
  std::optional<std::vector<int>> trace(int fa, int wa, int fb, int wb,
                                        const std::vector<std::vector<int>>& edges_at,
                                        double* length, const Room& room = {});

  /// Length of the step v -> u, raised where u touches the inside of an accepted path: paths
  /// that keep a vertex of room between them leave later paths a way through, so the layout
  /// needs fewer Steiner vertices.
  double step_cost(int v, int u, int b) const;

  /// Whether a traced path is still usable (no accepted path took one of its vertices since).
  bool still_free(const std::vector<int>& path) const;

  void accept(std::vector<int> path);

  /// (Both ends of a path edge are blocked: that test spares most lookups.)
  bool is_path_edge(int a, int b) const {
    return is_blocked(a) && is_blocked(b) && path_edges_.contains(undirected_edge_key(a, b));
  }
  bool is_blocked(int v) const { return (flags_[v] & kBlocked) != 0; }
  std::span<const int> ring_of(int v) const { return rings_.ring(v); }

  /// The mesh face in the wedge right after layout edge e at feature f (the face between the
  /// path's first step and the next ring neighbour), or any face at f when e < 0.
  std::array<int, 3> wedge_face(int f, int e) const;

  /// The face holding the directed edge p -> q, or -1: one of the few faces around p (as of the
  /// last rebuild, or touched by a split since).
  int face_of_directed(int p, int q) const;
  /// The mesh face with corners (a, b, c) in this rotation, or -1.
  int find_face(const std::array<int, 3>& corners) const;

  /// Faces of the region containing face `seed`, flooding across edges that are not paths.
  std::vector<int> region_faces(int seed_face, std::vector<int>& label, int id) const;

  /// Splits the mesh edge p -> q at its midpoint (a Steiner vertex on the surface).
  /// \pre p -> q is a directed edge of a face and not a path edge
  void split_edge(int p, int q);

  /// Free vertices reachable (along edges between free vertices) from the free ring vertices
  /// of feature f inside the wedge after layout edge e. (Not the feature itself: its other
  /// wedges belong to other faces.)
  std::vector<char> reachable_from(int f, int e, const std::vector<int>& edges_at_f) const;

  /// Non-path edges (p, q) between two path vertices whose triangle's third vertex x is
  /// reached: the chords that wall a reachable region in.
  std::vector<std::array<int, 2>> chords_facing(const std::vector<char>& reached) const;

  /// Splits the given edges (each by its two ends) and updates the search state.
  void split_edges(const std::vector<std::array<int, 2>>& ends);

 private:
  TriangleMesh* mesh_;
  std::filesystem::path file_;
  std::vector<int> feature_vertex_;
  /// Vertices no path may pass through (the --features inside patches): a feature on a patch
  /// side could not be warped, the side being fixed.
  std::vector<int> avoided_vertices_;
  double scale_ = 1.0;
  VertexRings rings_{TriangleMesh{}};
  /// Per vertex: on an accepted path or a feature (kBlocked), an avoided vertex (kAvoided),
  /// next to the inside of an accepted path (kCrowded). One byte, so the search reads one
  /// array per step (it is most of the layout's time on large meshes).
  static constexpr std::uint8_t kBlocked = 1, kAvoided = 2, kCrowded = 4;
  std::vector<std::uint8_t> flags_;
  /// Per ring entry (VertexRings::offset), the 3D length of the step v -> ring(v)[i].
  std::vector<double> step_length_;
  std::vector<std::vector<int>> paths_;
  std::unordered_set<std::uint64_t> path_edges_;
  EdgePathSearch search_;     ///< reused by every trace (reset by the vertices it reached)
  VertexFaces vertex_faces_;  // faces around each vertex, as of the last rebuild
  std::unordered_map<int, std::vector<int>> faces_since_rebuild_;  // faces a split touched
  int steiner_ = 0;
};

}  // namespace metamorph::layout_internal
