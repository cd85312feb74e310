#include "evaluation/morph_evaluation.h"

#include <algorithm>

#include "core/errors.h"
#include "core/parallel.h"
#include "evaluation/surface_step.h"
#include "frames/fold_relaxation.h"
#include "io/mesh_io.h"

namespace metamorph {
namespace {

double bounding_diagonal(const TriangleMesh& mesh) {
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

std::vector<TriangleMesh> read_frames(const MorphFolder& folder, int threads) {
  std::vector<TriangleMesh> meshes(folder.frames.size());
  parallel_for(meshes.size(), threads, [&](std::size_t k) {
    meshes[k] = read_mesh(folder.frames[k].file);
    if (meshes[k].faces.empty()) throw InputError(folder.frames[k].file, "has no faces");
  });
  return meshes;
}

/// Everything that needs only the frame itself (and its rest shape).
FrameEvaluation measure_frame(const FrameFile& file, const TriangleMesh& mesh,
                              const RestShapes& rest, std::size_t k, bool keep_face_pairs) {
  FrameEvaluation e;
  e.t = file.t;
  e.file = file.file;
  e.vertices = mesh.num_vertices();
  e.faces = mesh.num_faces();
  e.shape = measure_shape(mesh);
  e.angles = measure_angles(mesh);
  e.intersections = find_self_intersections(mesh, file.file);
  if (rest.source != RestSource::none) {
    e.distortion = measure_distortion(mesh, rest.rest_positions(k, file.t));
    const std::vector<Vec3> expected = expected_normals(
        mesh, rest.rest_positions(k, 0.0), rest.rest_positions(k, 1.0), rest.motion->frame(file.t));
    e.census = census_intersections(mesh, e.intersections.face_pairs, expected);
  }
  if (!keep_face_pairs) e.intersections.face_pairs = {};
  return e;
}

/// The straight blend of the two end frames' volume and area.
void add_blends(MorphEvaluation& evaluation) {
  const FrameEvaluation &first = evaluation.frames.front(), &last = evaluation.frames.back();
  evaluation.ends_present = first.t == 0.0 && last.t == 1.0;
  if (!evaluation.ends_present) return;
  for (FrameEvaluation& e : evaluation.frames) {
    e.area_blend = (1.0 - e.t) * first.shape.area + e.t * last.shape.area;
    if (first.shape.closed && last.shape.closed)
      e.volume_blend = (1.0 - e.t) * first.shape.volume + e.t * last.shape.volume;
  }
}

}  // namespace

MorphEvaluation evaluate_morph_folder(const std::filesystem::path& dir,
                                      const EvaluationOptions& options) {
  const MorphFolder folder = open_morph_folder(dir);
  const std::vector<TriangleMesh> meshes = read_frames(folder, options.threads);
  const RestShapes rest = find_rest_shapes(folder, meshes, options.threads);
  MorphEvaluation evaluation;
  evaluation.dir = dir;
  evaluation.rest = rest.source;
  evaluation.face_pairs_kept = options.keep_face_pairs;
  evaluation.diagonal =
      std::max(bounding_diagonal(meshes.front()), bounding_diagonal(meshes.back()));
  evaluation.frames.resize(meshes.size());
  parallel_for(meshes.size(), options.threads, [&](std::size_t k) {
    evaluation.frames[k] =
        measure_frame(folder.frames[k], meshes[k], rest, k, options.keep_face_pairs);
  });
  add_blends(evaluation);
  // The step to 1e-4 of the diagonal: far finer than anything it is compared with (popping
  // goals of 0.5 %), and the bound keeps the cost near that of the self-intersection test.
  const double error_bound = 1e-4 * (evaluation.diagonal > 0.0 ? evaluation.diagonal : 1.0);
  parallel_for(meshes.size() - 1, options.threads, [&](std::size_t k) {
    const double step = surface_step(meshes[k], folder.frames[k].file, meshes[k + 1],
                                     folder.frames[k + 1].file, error_bound);
    evaluation.frames[k + 1].step = evaluation.diagonal > 0.0 ? step / evaluation.diagonal : 0.0;
  });
  return evaluation;
}

}  // namespace metamorph
