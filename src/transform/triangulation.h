#pragma once
// The evolving triangulation (paper section 3.3.1): one dynamic 2D triangulation of the domain
// in flat arrays, in the spirit of geogram's CDT_2d. Triangles store their vertices counter-
// clockwise and, for each vertex, the neighbour across the opposite edge (-1 on the domain
// boundary). Every edit goes through replace(), which the operation log records and a frame
// replays; the primitive edits (VSO 1:3, 2:4, 1:2, ESO, VRO) are built on it in their own files.

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "core/predicates.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

class Triangulation {
 public:
  struct Triangle {
    std::array<int, 3> v;  ///< vertices, counter-clockwise in the domain
    std::array<int, 3> n;  ///< n[i]: neighbour across edge (v[i+1], v[i+2]); -1 on the boundary
  };
  /// A corner of a triangle: triangle id and local index (0..2).
  struct Corner {
    int tri = -1;
    int i = -1;
  };
  /// Edge opposite corner `i` of triangle `tri`, that is (v[i+1], v[i+2]).
  using EdgeRef = Corner;

  Triangulation() = default;
  /// Builds adjacency for a triangulated disk.
  /// \throw InternalError if `faces` is not a consistently oriented manifold.
  Triangulation(std::vector<Point2> positions, const std::vector<Face>& faces);

  int vertex_capacity() const { return static_cast<int>(positions_.size()); }
  bool has_vertex(int v) const { return vertex_triangle_[v] >= 0; }
  const Point2& position(int v) const { return positions_[v]; }
  int present_vertex_count() const { return present_vertices_; }
  int triangle_capacity() const { return static_cast<int>(triangles_.size()); }
  bool is_alive(int t) const { return alive_[t] != 0; }
  int alive_triangle_count() const { return alive_triangles_; }
  const Triangle& triangle(int t) const { return triangles_[t]; }
  int vertex_triangle(int v) const { return vertex_triangle_[v]; }

  int edge_from(EdgeRef e) const { return triangles_[e.tri].v[(e.i + 1) % 3]; }
  int edge_to(EdgeRef e) const { return triangles_[e.tri].v[(e.i + 2) % 3]; }
  bool is_boundary_edge(EdgeRef e) const { return triangles_[e.tri].n[e.i] < 0; }

  /// Triangles around v, counter-clockwise; for a boundary vertex the fan starts at the
  /// triangle whose clockwise edge is on the boundary.
  void star(int v, std::vector<Corner>& out) const;
  bool is_boundary_vertex(int v) const;
  /// Whether a star computed by star() is an open fan (its vertex lies on the domain boundary).
  bool is_open_fan(const std::vector<Corner>& fan) const {
    return !fan.empty() && triangles_[fan.front().tri].n[(fan.front().i + 2) % 3] < 0;
  }
  /// The edge (a, b) if it exists (in either orientation).
  std::optional<EdgeRef> find_edge(int a, int b) const;

  /// The one generic edit: removes `old_tris` and adds `new_tris` covering the same region.
  /// Adjacency across the region's border is kept, vertex incidences updated, and the ids of
  /// the added triangles written to `new_ids` (allocation is deterministic, so a replay of the
  /// same edits reproduces the same ids).
  void replace(std::span<const int> old_tris, std::span<const Face> new_tris,
               std::vector<int>* new_ids = nullptr);

  /// Where a point is relative to the triangulation.
  struct Location {
    enum class Kind { in_face, on_edge, on_vertex } kind = Kind::in_face;
    int tri = -1;     ///< face, or the triangle of the edge
    int i = -1;       ///< local index of the edge (opposite corner) for on_edge
    int vertex = -1;  ///< for on_vertex
  };
  /// Straight-line walk from vertex `start` to `q` with exact predicates; always terminates.
  /// \pre start is present and q lies in the closed domain.
  Location locate(const Point2& q, int start) const;

  /// Result of tracing segment (a, b) between two present vertices.
  struct Trace {
    bool edge_exists = false;
    int vertex_on_segment = -1;               ///< first vertex strictly inside (a, b), if any
    std::vector<std::array<int, 2>> crossed;  ///< edges properly crossed, ordered from a
  };
  Trace trace_segment(int a, int b) const;

  /// The quadrilateral of an edge e = (p, q): x opposite it in e.tri, y opposite it in the
  /// neighbour (`other`); other = y = -1 on the domain boundary. Counter-clockwise: x, p, y, q.
  struct Quad {
    int x, p, y, q;
    int tri, other;
  };
  Quad quad(EdgeRef e) const;

  /// ESO check/do pair. A flip is valid when both new triangles are strictly positive, i.e. the
  /// quadrilateral is strictly convex. Boundary edges are never flippable.
  bool is_flip_ok(EdgeRef e) const;
  /// \pre is_flip_ok(e). Returns the new edge as (from, to).
  std::array<int, 2> flip(EdgeRef e, std::vector<int>* new_ids = nullptr);

  /// Full check: adjacency symmetric, every triangle strictly counter-clockwise (exact), vertex
  /// incidences valid, every vertex star a single fan, Euler characteristic of a disk.
  /// \throw InternalError describing the first violation.
  void check_consistency() const;
  /// The same checks restricted to the given triangles and their neighbours.
  void check_local(std::span<const int> tris) const;

  /// Faces of the alive triangles (vertex ids as in this triangulation).
  std::vector<Face> faces() const;

 private:
  int allocate_triangle();
  /// The corner at a whose wedge holds the direction a->q (tri = -1 when a vertex lies on that
  /// ray; it is returned in `ray_vertex`).
  Corner walk_start_corner(int a, const Point2& q, int& ray_vertex) const;

  std::vector<Point2> positions_;
  std::vector<int> vertex_triangle_;
  std::vector<Triangle> triangles_;
  std::vector<char> alive_;
  std::vector<int> free_triangles_;
  int present_vertices_ = 0;
  int alive_triangles_ = 0;
};

}  // namespace metamorph
