#include "evaluation/rest_shapes.h"

#include <algorithm>
#include <mutex>

#include "core/errors.h"
#include "core/number_format.h"
#include "frames/frame_sequence.h"
#include "frames/morph_file.h"
#include "frames/trajectory_ends.h"

namespace metamorph {
namespace {

double bounding_diagonal(const TriangleMesh& mesh) {
  if (mesh.positions.empty()) return 0.0;
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

/// The frame morph.morph makes at the file's time must be the file (up to the digits a text
/// format keeps): else its vertex ids would name other vertices.
void check_same_frame(const FrameFile& file, const TriangleMesh& read, const Frame& made) {
  bool same = read.faces == made.mesh.faces && read.positions.size() == made.mesh.positions.size();
  const double tolerance = 1e-9 * bounding_diagonal(made.mesh);
  for (std::size_t i = 0; same && i < read.positions.size(); ++i)
    same = (read.positions[i] - made.mesh.positions[i]).norm() <= tolerance;
  if (!same)
    throw InputError(file.file, "is not the frame morph.morph makes at t = " +
                                    format_double(file.t) + " (frames of another run?)");
}

RestShapes from_morph_file(const MorphFolder& folder, const std::vector<TriangleMesh>& meshes,
                           int threads) {
  const LoadedMorph loaded = read_morph_file(folder.morph_file);
  std::vector<double> times;
  for (const FrameFile& f : folder.frames) times.push_back(f.t);
  RestShapes rest;
  rest.source = RestSource::morph_file;
  rest.ids.resize(times.size());
  rest.crossing_terms.resize(times.size());
  const FrameOptions options{.second_pass = loaded.options.second_pass,
                             .second_pass_criterion = loaded.options.second_pass_criterion,
                             .flat_overlay_swaps = loaded.options.version >= 6,
                             .geomorph = loaded.options.geomorph ? &loaded.glides : nullptr,
                             .relax_folds = loaded.options.relax_folds};
  for_each_frame(loaded.morph, times, options, threads, [&](std::size_t k, Frame&& frame) {
    check_same_frame(folder.frames[k], meshes[k], frame);
    const auto count = static_cast<int>(loaded.morph.vertices.size());
    const auto crossings =
        static_cast<std::size_t>(std::count(frame.morph_ids.begin(), frame.morph_ids.end(), -1));
    for (int id : frame.morph_ids)
      if (id < -1 || id >= count) throw InternalError("a frame vertex without a morph vertex");
    if (crossings != frame.crossing_terms.size())
      throw InternalError("a crossing vertex without its terms");
    rest.ids[k] = std::move(frame.morph_ids);
    rest.crossing_terms[k] = std::move(frame.crossing_terms);
  });
  rest.motion = loaded.morph.motion;
  for (const MorphVertex& v : loaded.morph.vertices) {
    rest.source_end.push_back(v.source);
    rest.target_end.push_back(v.target);
  }
  return rest;
}

RestShapes from_fixed_connectivity(const MorphFolder& folder,
                                   const std::vector<TriangleMesh>& meshes) {
  RestShapes rest;
  for (const TriangleMesh& mesh : meshes)
    if (mesh.faces != meshes.front().faces || mesh.positions.size() != meshes[0].positions.size())
      return rest;
  // The ends are the frames at t = 0 and t = 1; without both there is no rest shape.
  if (folder.frames.front().t != 0.0 || folder.frames.back().t != 1.0) return rest;
  rest.source = RestSource::fixed_connectivity;
  std::vector<int> identity(meshes.front().positions.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int>(i);
  rest.ids.assign(meshes.size(), identity);
  rest.source_end = meshes.front().positions;
  rest.target_end = meshes.back().positions;
  return rest;
}

}  // namespace

std::vector<Vec3> RestShapes::rest_positions(std::size_t frame, double t) const {
  // Fixed-connectivity rest shapes have no crossings, and no crossing_terms at all.
  const std::span<const std::vector<OverlayTerm>> crossings =
      frame < crossing_terms.size() ? std::span(crossing_terms[frame])
                                    : std::span<const std::vector<OverlayTerm>>();
  return trajectory_ends(ids[frame], crossings, t <= 0.5 ? source_end : target_end);
}

RestShapes find_rest_shapes(const MorphFolder& folder, const std::vector<TriangleMesh>& meshes,
                            int threads) {
  if (!folder.morph_file.empty()) return from_morph_file(folder, meshes, threads);
  return from_fixed_connectivity(folder, meshes);
}

const char* rest_source_name(RestSource source) {
  switch (source) {
    case RestSource::morph_file:
      return "morph.morph trajectory end points";
    case RestSource::fixed_connectivity:
      return "same vertex in the first and last frame (fixed connectivity)";
    case RestSource::none:
      break;
  }
  return "none";
}

}  // namespace metamorph
