#include "ground_truth/ground_truth_case.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "core/errors.h"
#include "core/output_files.h"
#include "ground_truth/remesh.h"
#include "ground_truth/spatial_maps.h"
#include "ground_truth/surface_projection.h"
#include "ground_truth/symmetrize.h"
#include "io/mesh_io.h"

namespace metamorph::ground_truth {
namespace {

constexpr std::array<std::pair<CaseKind, std::string_view>, 8> kNames{{
    {CaseKind::remesh_half, "remesh-half"},
    {CaseKind::remesh_double, "remesh-double"},
    {CaseKind::similarity, "similarity"},
    {CaseKind::mirror, "mirror"},
    {CaseKind::mirror_symmetric, "mirror-symmetric"},
    {CaseKind::bend, "bend"},
    {CaseKind::joint, "joint"},
    {CaseKind::stretch, "stretch"},
}};

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

TriangleMesh remeshed(const TriangleMesh& mesh, double factor) {
  return remesh_to_vertex_count(
      mesh, {.target_vertices = static_cast<int>(std::lround(factor * mesh.num_vertices()))});
}

/// Farthest-point samples: the vertex farthest from the centroid, then repeatedly the vertex
/// farthest from those chosen (the shape's tips first).
std::vector<LandmarkPair> farthest_points(const TriangleMesh& mesh, int count) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : mesh.positions) centroid += p;
  centroid /= mesh.num_vertices();
  std::vector<double> distance(mesh.positions.size());
  for (std::size_t v = 0; v < distance.size(); ++v)
    distance[v] = (mesh.positions[v] - centroid).squaredNorm();
  std::vector<LandmarkPair> out;
  for (int k = 0; k < count && k < mesh.num_vertices(); ++k) {
    int best = 0;
    for (std::size_t v = 1; v < distance.size(); ++v)
      if (distance[v] > distance[best]) best = static_cast<int>(v);
    out.push_back({best, -1, "farthest point " + std::to_string(k + 1)});
    for (std::size_t v = 0; v < distance.size(); ++v)
      distance[v] = std::min(distance[v], (mesh.positions[v] - mesh.positions[best]).squaredNorm());
  }
  return out;
}

/// Per source vertex: its closest point on `copy` (the remeshed surface), carried by face and
/// barycentric weights to `target`, which has copy's faces at mapped positions.
std::vector<Vec3> true_images(const TriangleMesh& source, const TriangleMesh& copy,
                              const TriangleMesh& target) {
  const SurfaceProjector projector(copy);
  std::vector<Vec3> out;
  out.reserve(source.positions.size());
  for (const Vec3& p : source.positions) out.push_back(projector.closest(p).on(target));
  return out;
}

/// Closest points on `target` of the source vertices mapped by `map`.
template <class Map>
std::vector<Vec3> projected_images(const TriangleMesh& source, const TriangleMesh& target,
                                   const Map& map) {
  const SurfaceProjector projector(target);
  std::vector<Vec3> out;
  out.reserve(source.positions.size());
  for (const Vec3& p : source.positions) out.push_back(projector.closest(map(p)).position);
  return out;
}

/// The same mesh with its vertices and faces in a random order, so that no matcher can get a
/// remeshed copy right by vertex index (CGAL keeps the slots of vertices it does not touch).
TriangleMesh shuffled(const TriangleMesh& mesh, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> order(mesh.positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);  // order[new] = old
  std::vector<int> new_index(order.size());
  TriangleMesh out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[order[k]] = static_cast<int>(k);
    out.positions.push_back(mesh.positions[order[k]]);
  }
  for (const Face& f : mesh.faces)
    out.faces.push_back({new_index[f[0]], new_index[f[1]], new_index[f[2]]});
  std::shuffle(out.faces.begin(), out.faces.end(), rng);
  return out;
}

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// The mirror-symmetric case: source = the symmetrized shape (remeshed), target = the mirror image
/// of another remeshing of it. Its true map is the identity on the surface.
void make_mirror_symmetric(const TriangleMesh& mesh, const CaseOptions& options,
                           GroundTruthCase& out) {
  const Reflection plane = best_mirror_plane(mesh);
  // Remeshed to the input's vertex count: the cut leaves slivers along the plane.
  const TriangleMesh symmetric = symmetrized(mesh, plane);
  out.source = remesh_to_vertex_count(symmetric, {.target_vertices = mesh.num_vertices()});
  // The target from the cut shape again, at another vertex count: a remeshing of the source would
  // keep most of its triangles.
  const double factor = 1.2 * (options.remesh_factor > 0.0 ? options.remesh_factor : 1.0);
  const TriangleMesh copy = remesh_to_vertex_count(
      symmetric, {.target_vertices = static_cast<int>(std::lround(factor * mesh.num_vertices()))});
  out.target = mapped_mesh(copy, plane, true);
  out.true_map = projected_images(out.source, out.target, [](const Vec3& p) { return p; });
  out.reflected_map =
      projected_images(out.source, out.target, [&](const Vec3& p) { return plane.apply(p); });
  out.parameters["plane"] = {{"point", vec(plane.point)}, {"normal", vec(plane.normal)}};
}

/// How far the true images are from the target surface (0 up to rounding: they are built on
/// it), relative to the target's diagonal; the evaluator refuses a case where this is not tiny.
void record_truth_checks(GroundTruthCase& out) {
  const SurfaceProjector projector(out.target);
  double worst = 0.0;
  for (const Vec3& p : *out.true_map)
    worst = std::max(worst, (projector.closest(p).position - p).norm());
  out.parameters["true_map_max_distance_to_target"] = worst / bounding_box_diagonal(out.target);
}

}  // namespace

std::string_view case_name(CaseKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  throw InternalError("case_name: unknown kind");
}

CaseKind case_kind(std::string_view name) {
  for (const auto& [k, n] : kNames)
    if (n == name) return k;
  throw UsageError("unknown ground-truth case '" + std::string(name) + "'");
}

std::vector<CaseKind> all_case_kinds() {
  std::vector<CaseKind> out;
  for (const auto& entry : kNames) out.push_back(entry.first);
  return out;
}

GroundTruthCase make_case(const TriangleMesh& source, CaseKind kind,
                          const std::vector<LandmarkPair>& landmarks, const CaseOptions& options) {
  GroundTruthCase out;
  out.kind = kind;
  out.source = source;
  out.parameters["kind"] = std::string(case_name(kind));
  const auto deformed = [&](const auto& map, bool reverses) {
    const TriangleMesh copy =
        options.remesh_factor > 0.0 ? remeshed(source, options.remesh_factor) : source;
    out.target = mapped_mesh(copy, map, reverses);
    // Carried through a reflection, the images are the reflected map: wrong by construction.
    (reverses ? out.reflected_map : out.true_map) = true_images(source, copy, out.target);
  };
  switch (kind) {
    case CaseKind::remesh_half:
    case CaseKind::remesh_double:
      out.target = remeshed(source, kind == CaseKind::remesh_half ? 0.5 : 2.0);
      out.true_map = true_images(source, out.target, out.target);
      break;
    case CaseKind::similarity: {
      const Similarity map = random_similarity(source, options.seed);
      deformed(map, false);
      out.parameters["rotation"] = nlohmann::json::array();
      for (int r = 0; r < 3; ++r) out.parameters["rotation"].push_back(vec(map.rotation.row(r)));
      out.parameters["scale"] = map.scale;
      out.parameters["translation"] = vec(map.translation);
      out.parameters["seed"] = options.seed;
      break;
    }
    case CaseKind::mirror:
      deformed(Reflection{Vec3::Zero(), Vec3::UnitX()}, true);
      break;
    case CaseKind::mirror_symmetric:
      make_mirror_symmetric(source, options, out);
      break;
    case CaseKind::bend: {
      const Bend map = principal_bend(source, radians(options.bend_degrees));
      deformed(map, false);
      out.parameters["bend_degrees"] = options.bend_degrees;
      out.parameters["axis"] = vec(map.axis);
      out.parameters["hinge"] = vec(map.hinge);
      break;
    }
    case CaseKind::joint: {
      const JointTilt map = principal_joint(source, radians(options.joint_degrees));
      deformed(map, false);
      out.parameters["joint_degrees"] = options.joint_degrees;
      out.parameters["up"] = vec(map.up);
      out.parameters["lean"] = vec(map.lean);
      break;
    }
    case CaseKind::stretch: {
      const Vec3 factors(options.stretch_factors[0], options.stretch_factors[1],
                         options.stretch_factors[2]);
      const Stretch map = principal_stretch(source, factors, options.seed);
      deformed(map, false);
      out.parameters["stretch_factors"] = vec(factors);
      out.parameters["axes"] = nlohmann::json::array();
      for (int r = 0; r < 3; ++r) out.parameters["axes"].push_back(vec(map.axes.row(r)));
      out.parameters["seed"] = options.seed;
      break;
    }
  }
  out.target = shuffled(out.target, options.seed);
  if (out.true_map) {
    out.landmarks = kind == CaseKind::mirror_symmetric || landmarks.empty()
                        ? farthest_points(out.source, options.fallback_landmarks)
                        : landmarks;
    for (LandmarkPair& pair : out.landmarks)
      pair.target = nearest_vertex(out.target, (*out.true_map)[pair.source]);
  }
  if (out.true_map) record_truth_checks(out);
  out.parameters["source_vertices"] = out.source.num_vertices();
  out.parameters["target_vertices"] = out.target.num_vertices();
  out.parameters["dense_truth"] = out.true_map.has_value();
  return out;
}

namespace {

std::string map_text(const std::vector<Vec3>& map, std::string_view comment) {
  std::string text = "# " + std::string(comment) + "\n";
  for (const Vec3& p : map)
    text += format_double(p.x()) + " " + format_double(p.y()) + " " + format_double(p.z()) + "\n";
  return text;
}

}  // namespace

void write_case(const std::filesystem::path& folder, const GroundTruthCase& gt_case) {
  std::filesystem::create_directories(folder);
  write_mesh(folder / "source.off", gt_case.source);
  write_mesh(folder / "target.off", gt_case.target);
  if (gt_case.true_map)
    write_bytes(folder / "true_map.txt",
                map_text(*gt_case.true_map, "true image on target.off of each source vertex"));
  if (gt_case.reflected_map)
    write_bytes(
        folder / "reflected_map.txt",
        map_text(*gt_case.reflected_map, "the reflected (wrong) map, for checking checkers"));
  std::string pairs =
      "# source_index target_index: the source landmark and the target vertex "
      "nearest its true image\n";
  for (const LandmarkPair& p : gt_case.landmarks)
    pairs += std::to_string(p.source) + " " + std::to_string(p.target) +
             (p.note.empty() ? "" : "  # " + p.note) + "\n";
  write_bytes(folder / "landmarks.pairs", pairs);
  write_bytes(folder / "case.json", gt_case.parameters.dump(2) + "\n");
}

}  // namespace metamorph::ground_truth
