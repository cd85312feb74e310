#pragma once
// Everything the progressive connectivity transformation needs, after embedding, vertex
// matching, priority calculation and priority control: one list of "morph vertices" (every
// vertex that exists at some time), both connectivities in those ids, and the time stamps.

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "core/predicates.h"
#include "mesh/triangle_mesh.h"
#include "transform/edge_table.h"
#include "transform/motion_plan.h"

namespace metamorph {

inline constexpr double kNever = std::numeric_limits<double>::infinity();
/// The earliest stamp an operation can carry: operations at "t = 0" of a control function are
/// stamped here, so the frame at t = 0 is always the untouched source.
inline constexpr double kEarliestStamp = 1.0 / 1099511627776.0;  // 2^-40

struct MorphVertex {
  Point2 domain;            ///< position in the common domain (matched: the target's position)
  Vec3 source;              ///< point on the source surface
  Vec3 target;              ///< point on the target surface
  int source_index = -1;    ///< vertex of the source mesh, or -1 for a VSO-inserted vertex
  int target_index = -1;    ///< vertex of the target mesh, or -1 for a vertex VRO removes
  double insertion = 0.0;   ///< VSO stamp (0 for source vertices)
  double removal = kNever;  ///< VRO stamp (kNever for vertices that survive to the target)
};

/// Per morph vertex, MotionFrame::source_shape and target_shape (see vertex_shapes below).
struct VertexShapes {
  std::vector<Vec3> source, target;
};

struct MorphProblem {
  std::vector<MorphVertex> vertices;  ///< source vertices first (same ids), then inserted ones
  std::vector<Face> source_faces;     ///< in morph ids (equal to source ids)
  std::vector<Face> target_faces;     ///< in morph ids
  std::vector<std::array<int, 2>> target_edges;  ///< in morph ids
  std::vector<double> target_edge_creation;      ///< stamp of each target edge
  EdgeTable source_edge_dissolve;  ///< source edge -> stamp after which it may be swapped away
  EdgeTable target_edge_set;       ///< target edge -> creation stamp
  int source_vertex_count = 0;
  int target_vertex_count = 0;
  int matched_vertices = 0;
  /// How the vertices move: one plan per morph, shared by all its patches (never null).
  std::shared_ptr<const MotionPlan> motion = linear_motion();

  int morph_vertex_count() const { return static_cast<int>(vertices.size()); }
  bool is_target_edge(int a, int b) const { return target_edge_set.contains(a, b); }
  /// Stamp until which a source edge is protected; -inf for edges that are not source edges.
  double dissolve_stamp(int a, int b) const {
    return source_edge_dissolve.get(a, b, -std::numeric_limits<double>::infinity());
  }
  /// Whether an edge may be swapped at time t: not a target edge and not a still-protected
  /// source edge. (Boundary edges are excluded by Triangulation::is_flip_ok.)
  bool is_free_edge(int a, int b, double t) const {
    return !is_target_edge(a, b) && dissolve_stamp(a, b) <= t;
  }
  using MotionFrame = metamorph::MotionFrame;  // (the name callers know it by)
  MotionFrame motion_frame(double t) const { return motion->frame(t); }
  Vec3 position_at(int v, const MotionFrame& f) const {
    if (f.shaped && f.t > 0.0 && f.t < 1.0) return f.shaped[v];
    return f.position(vertices[v].source, vertices[v].target);
  }
  Vec3 position_at(int v, double t) const { return position_at(v, motion_frame(t)); }
  /// The same from the vertices' shapes kept by `shapes` (VertexShapes; may be empty).
  Vec3 position_at(int v, const MotionFrame& f, const VertexShapes& shapes) const {
    if (f.shaped && f.t > 0.0 && f.t < 1.0) return f.shaped[v];
    if (!shapes.source.empty() && f.blends_shapes())
      return f.blend_shapes(shapes.source[v], shapes.target[v]);
    return f.position(vertices[v].source, vertices[v].target);
  }
};

/// Every vertex's MotionFrame shapes under the problem's motion (empty for a linear one), which
/// do not depend on t: a position at t is then one blend (the bits of position_at). For many
/// positions at many times (the frames, the transformation's swap tests).
inline VertexShapes vertex_shapes(const MorphProblem& problem) {
  VertexShapes shapes;
  const MotionFrame mid = problem.motion_frame(0.5);  // (a frame that blends, so `back` is set)
  if (!mid.blends_shapes()) return shapes;
  shapes.source.reserve(problem.vertices.size());
  shapes.target.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) {
    shapes.source.push_back(mid.source_shape(v.source));
    shapes.target.push_back(mid.target_shape(v.target));
  }
  return shapes;
}

}  // namespace metamorph
