#include "frames/frame_builder.h"

#include <algorithm>

#include "core/errors.h"
#include "frames/overlay_swap.h"
#include "frames/second_pass_edge_swap.h"
#include "frames/trajectory_ends.h"

namespace metamorph {

FrameBuilder::FrameBuilder(const MorphProblem& problem, const OperationLog& log,
                           FrameOptions options, const Geomorph* geomorph,
                           const OverlayGlides* overlays)
    : problem_(problem),
      log_(log),
      options_(options),
      overlays_(overlays && !overlays->empty() ? overlays : nullptr),
      motion_(problem, geomorph, 0.0) {
  if (overlays_)
    for (const OverlayGlide& g : overlays_->glides)
      longest_glide_ = std::max(longest_glide_, g.end - g.begin);
  std::vector<Point2> positions;
  positions.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) positions.push_back(v.domain);
  initial_ = Triangulation(std::move(positions), problem.source_faces);
  replay_ = initial_;
}

const Triangulation& FrameBuilder::connectivity_at(double t) {
  const std::size_t end = log_.end_of_time(t);
  if (end < applied_) {
    replay_ = initial_;
    applied_ = 0;
  }
  for (; applied_ < end; ++applied_) log_.apply(applied_, replay_);
  return replay_;
}

void FrameBuilder::active_glides(double t, std::vector<const OverlayGlide*>& out) const {
  out.clear();
  if (!overlays_ || !(t > 0.0 && t < 1.0)) return;
  const std::vector<OverlayGlide>& glides = overlays_->glides;
  // Glides are in stamp (end) order and at most longest_glide_ long.
  auto it = std::upper_bound(glides.begin(), glides.end(), t,
                             [](double value, const OverlayGlide& g) { return value < g.end; });
  for (; it != glides.end() && it->end - longest_glide_ < t; ++it)
    if (it->begin < t) out.push_back(&*it);
}

Frame FrameBuilder::frame_at(double t, const Vec3* shaped) {
  if (!(t >= 0.0 && t <= 1.0)) throw UsageError("frame time must lie in [0, 1]");
  if (problem_.motion->interpolation == Interpolation::arap && !shaped && t > 0.0 && t < 1.0)
    throw InternalError("an arap frame needs the carrier's positions");
  Triangulation frame = connectivity_at(t);
  std::vector<Vec3> positions(problem_.vertices.size(), Vec3::Zero());
  motion_.reset(t, shaped);
  for (int v = 0; v < frame.vertex_capacity(); ++v)
    if (frame.has_vertex(v)) positions[v] = motion_.position(v);
  std::vector<const OverlayGlide*> glides;
  active_glides(t, glides);
  std::vector<char> frozen;
  std::vector<char> shown(problem_.vertices.size(), 0);  // vertices only a glide shows
  if (!glides.empty()) {
    frozen.assign(frame.triangle_capacity(), 0);
    for (const OverlayGlide* g : glides) {
      for (int tri : overlays_->old_of(*g)) frozen[tri] = 1;
      for (const OverlayPoint& p : overlays_->points_of(*g))
        if (p.vertex >= 0 && !frame.has_vertex(p.vertex)) {
          shown[p.vertex] = 1;
          positions[p.vertex] = motion_.position(p.vertex);
        }
    }
  }
  Frame out;
  out.t = t;
  if (options_.second_pass)
    out.second_pass_swaps =
        second_pass_edge_swap(frame, problem_, t, positions, options_.second_pass_criterion,
                              glides.empty() ? nullptr : &frozen);
  const std::vector<Vec3> point_at = glide_points(glides, t, positions);
  out.morph_ids = output_order(frame, shown, t);
  std::vector<int>& ids = out.morph_ids;
  std::vector<int> index_of(problem_.vertices.size(), -1);
  out.mesh.positions.reserve(ids.size());
  std::size_t k = 0;
  for (const OverlayGlide* g : glides)
    for (const OverlayPoint& p : overlays_->points_of(*g)) {
      if (p.vertex >= 0) positions[p.vertex] = point_at[k];
      ++k;
    }
  for (int i = 0; i < static_cast<int>(ids.size()); ++i) {
    index_of[ids[i]] = i;
    out.mesh.positions.push_back(positions[ids[i]]);
  }
  out.mesh.faces.reserve(frame.alive_triangle_count());
  for (int tri = 0; tri < frame.triangle_capacity(); ++tri) {
    if (!frame.is_alive(tri) || (!frozen.empty() && frozen[tri])) continue;
    const auto& v = frame.triangle(tri).v;
    out.mesh.faces.push_back({index_of[v[0]], index_of[v[1]], index_of[v[2]]});
  }
  append_overlay_faces(glides, t, frame, positions, point_at, index_of, out);
  return out;
}

std::vector<Vec3> FrameBuilder::glide_points(std::span<const OverlayGlide* const> glides, double t,
                                             const std::vector<Vec3>& positions) const {
  std::vector<Vec3> point_at;
  for (const OverlayGlide* g : glides) {
    const double l = overlay_weight(*g, t);
    for (const OverlayPoint& p : overlays_->points_of(*g)) {
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      for (const OverlayTerm& term : overlays_->old_terms(p))
        a += term.weight * positions[term.vertex];
      for (const OverlayTerm& term : overlays_->new_terms(p))
        b += term.weight * positions[term.vertex];
      point_at.push_back((1.0 - l) * a + l * b);
    }
  }
  return point_at;
}

std::vector<int> FrameBuilder::output_order(const Triangulation& frame,
                                            const std::vector<char>& shown, double t) const {
  std::vector<int> ids;
  for (int v = 0; v < frame.vertex_capacity(); ++v)
    if (frame.has_vertex(v) || shown[v]) ids.push_back(v);
  if (t == 1.0) {
    for (int v : ids)
      if (problem_.vertices[v].target_index < 0)
        throw InternalError("a source-only vertex survives to t = 1");
    std::sort(ids.begin(), ids.end(), [&](int a, int b) {
      return problem_.vertices[a].target_index < problem_.vertices[b].target_index;
    });
  }
  return ids;
}

void FrameBuilder::append_overlay_faces(std::span<const OverlayGlide* const> glides, double t,
                                        const Triangulation& frame,
                                        const std::vector<Vec3>& positions,
                                        const std::vector<Vec3>& point_at,
                                        const std::vector<int>& index_of, Frame& out) const {
  std::vector<int>& ids = out.morph_ids;
  std::size_t k = 0;
  // The overlay faces by label (a morph vertex, or ~k: the k-th point of point_at), swapped
  // where flat at t (frames/overlay_swap.h), then in output indices.
  std::vector<Face> overlay_faces;
  std::vector<int> output_of(point_at.size(), -1);  // crossing k -> output index
  for (const OverlayGlide* g : glides) {
    const std::span<const OverlayPoint> points = overlays_->points_of(*g);
    const double l = overlay_weight(*g, t);
    const int first = static_cast<int>(k);
    for (std::size_t i = 0; i < points.size(); ++i, ++k)
      if (points[i].vertex < 0) {
        output_of[k] = static_cast<int>(out.mesh.positions.size());
        out.mesh.positions.push_back(point_at[k]);
        ids.push_back(-1);
        std::vector<OverlayTerm>& terms = out.crossing_terms.emplace_back();
        for (const OverlayTerm& term : overlays_->old_terms(points[i]))
          terms.push_back({term.vertex, (1.0 - l) * term.weight});
        for (const OverlayTerm& term : overlays_->new_terms(points[i]))
          terms.push_back({term.vertex, l * term.weight});
      }
    for (const Face& f : overlays_->faces_of(*g)) {
      Face face;
      for (int c = 0; c < 3; ++c) face[c] = f[c] >= 0 ? f[c] : ~(first + ~f[c]);
      overlay_faces.push_back(face);
    }
  }
  if (options_.second_pass && options_.flat_overlay_swaps && !overlay_faces.empty() &&
      options_.second_pass_criterion == SecondPassCriterion::smallest_angle)
    out.overlay_swaps = swap_flat_overlay_edges(
        overlay_faces, [&](int label) { return label >= 0 ? positions[label] : point_at[~label]; },
        [&](int a, int b) { return frame.find_edge(a, b).has_value(); });
  for (const Face& f : overlay_faces) {
    Face face;
    for (int c = 0; c < 3; ++c) face[c] = f[c] >= 0 ? index_of[f[c]] : output_of[~f[c]];
    out.mesh.faces.push_back(face);
  }
}

SurfaceFrameBuilder::SurfaceFrameBuilder(const SurfaceMorph& morph, FrameOptions options)
    : morph_(morph),
      relax_folds_(options.relax_folds),
      fold_relaxation_(options.fold_relaxation),
      single_disk_(is_single_disk(morph)),
      trajectories_(options.trajectories) {
  if (!trajectories_ && !morph.patches.empty() &&
      morph.motion->interpolation == Interpolation::arap) {
    own_trajectories_ = std::make_shared<const ShapeTrajectories>(morph);
    trajectories_ = own_trajectories_.get();
  }
  patches_.reserve(morph.patches.size());
  for (std::size_t i = 0; i < morph.patches.size(); ++i) {
    const Geomorph* glides = options.geomorph && i < options.geomorph->patches.size()
                                 ? &options.geomorph->patches[i]
                                 : nullptr;
    const OverlayGlides* overlays = options.geomorph && i < options.geomorph->overlays.size()
                                        ? &options.geomorph->overlays[i]
                                        : nullptr;
    patches_.emplace_back(morph.patches[i].problem, morph.patches[i].transformation.log, options,
                          glides, overlays);
  }
}

Frame SurfaceFrameBuilder::frame_at(double t) {
  Frame out = glued_frame_at(t);
  if (!relax_folds_ || !(t > 0.0 && t < 1.0)) return out;
  std::vector<Vec3> source_ends, target_ends;
  source_ends.reserve(morph_.vertices.size());
  target_ends.reserve(morph_.vertices.size());
  for (const MorphVertex& v : morph_.vertices) {
    source_ends.push_back(v.source);
    target_ends.push_back(v.target);
  }
  const std::vector<Vec3> expected = expected_normals(
      out.mesh, trajectory_ends(out.morph_ids, out.crossing_terms, source_ends),
      trajectory_ends(out.morph_ids, out.crossing_terms, target_ends), morph_.motion->frame(t));
  relax_folds(out.mesh, expected, fold_relaxation_);
  return out;
}

Frame SurfaceFrameBuilder::glued_frame_at(double t) {
  if (!(t >= 0.0 && t <= 1.0)) throw UsageError("frame time must lie in [0, 1]");
  const std::optional<TriangleMesh>* end_mesh =
      t == 0.0 ? &morph_.source_mesh : (t == 1.0 ? &morph_.target_mesh : nullptr);
  if (end_mesh && *end_mesh) {
    const TriangleMesh& unrefined = **end_mesh;
    // The input mesh itself (see SurfaceMorph::source_mesh).
    Frame out;
    out.t = t;
    out.mesh = unrefined;
    out.morph_ids.assign(unrefined.positions.size(), -1);
    for (int g = 0; g < static_cast<int>(morph_.vertices.size()); ++g) {
      const int i = t == 0.0 ? morph_.vertices[g].source_index : morph_.vertices[g].target_index;
      if (i >= 0 && i < static_cast<int>(out.morph_ids.size())) out.morph_ids[i] = g;
    }
    return out;
  }
  std::vector<Vec3> shaped;  // by global id
  if (trajectories_ && t > 0.0 && t < 1.0) shaped = trajectories_->positions_at(t);
  if (single_disk_)  // global ids = local ids
    return patches_.front().frame_at(t, shaped.empty() ? nullptr : shaped.data());
  const int nv = static_cast<int>(morph_.vertices.size());
  std::vector<Vec3>& local_shaped = local_shaped_;
  positions_.resize(nv);  // (members: their storage is reused from frame to frame)
  present_.assign(nv, 0);
  faces_.clear();
  std::vector<Vec3> crossings;  // global id nv + i; patch-interior, so never shared
  Frame out;
  out.t = t;
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    const std::vector<int>& global = morph_.patches[p].global_ids;
    if (!shaped.empty()) {
      local_shaped.resize(global.size());
      for (std::size_t v = 0; v < global.size(); ++v) local_shaped[v] = shaped[global[v]];
    }
    Frame local = patches_[p].frame_at(t, shaped.empty() ? nullptr : local_shaped.data());
    glue_patch(global, local, crossings, out);
  }
  assemble_glued(t, crossings, out);
  return out;
}

void SurfaceFrameBuilder::glue_patch(const std::vector<int>& global, Frame& local,
                                     std::vector<Vec3>& crossings, Frame& out) {
  const int nv = static_cast<int>(morph_.vertices.size());
  out.second_pass_swaps += local.second_pass_swaps;
  out.overlay_swaps += local.overlay_swaps;
  std::vector<int>& global_of_frame = global_of_frame_;
  global_of_frame.resize(local.morph_ids.size());
  std::size_t crossing = 0;
  for (std::size_t i = 0; i < local.morph_ids.size(); ++i) {
    if (local.morph_ids[i] < 0) {
      global_of_frame[i] = nv + static_cast<int>(crossings.size());
      crossings.push_back(local.mesh.positions[i]);
      std::vector<OverlayTerm>& terms = out.crossing_terms.emplace_back();
      terms = std::move(local.crossing_terms[crossing++]);
      for (OverlayTerm& term : terms) term.vertex = global[term.vertex];
      continue;
    }
    const int g = global[local.morph_ids[i]];
    global_of_frame[i] = g;
    present_[g] = 1;
    positions_[g] = local.mesh.positions[i];
  }
  for (const Face& f : local.mesh.faces)
    faces_.push_back({global_of_frame[f[0]], global_of_frame[f[1]], global_of_frame[f[2]]});
}

void SurfaceFrameBuilder::assemble_glued(double t, const std::vector<Vec3>& crossings, Frame& out) {
  const int nv = static_cast<int>(morph_.vertices.size());
  std::vector<int>& ids = out.morph_ids;
  for (int v = 0; v < nv; ++v)
    if (present_[v]) ids.push_back(v);
  if (t == 1.0)
    std::sort(ids.begin(), ids.end(), [&](int a, int b) {
      return morph_.vertices[a].target_index < morph_.vertices[b].target_index;
    });
  std::vector<int>& index_of = index_of_;
  index_of.assign(nv + crossings.size(), -1);
  out.mesh.positions.reserve(ids.size() + crossings.size());
  for (int i = 0; i < static_cast<int>(ids.size()); ++i) {
    index_of[ids[i]] = i;
    out.mesh.positions.push_back(positions_[ids[i]]);
  }
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    index_of[nv + i] = static_cast<int>(out.mesh.positions.size());
    out.mesh.positions.push_back(crossings[i]);
    ids.push_back(-1);
  }
  out.mesh.faces.reserve(faces_.size());
  for (const Face& f : faces_)
    out.mesh.faces.push_back({index_of[f[0]], index_of[f[1]], index_of[f[2]]});
}

}  // namespace metamorph
