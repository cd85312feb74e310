#include "correspondence/refinement_score.h"

#include <algorithm>
#include <cmath>

#include "mesh/point_index.h"
#include "mesh/vertex_normals.h"

namespace metamorph {
namespace {

/// Mean edge length of a mesh (each edge once per face side: interior edges count twice, which
/// does not change a mean over a closed mesh).
double mean_edge_length(const TriangleMesh& mesh) {
  double sum = 0.0;
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i)
      sum += (mesh.positions[f[i]] - mesh.positions[f[(i + 1) % 3]]).norm();
  return sum / std::max<std::size_t>(1, 3 * mesh.faces.size());
}

/// Mass-weighted mean point-to-plane distance from each of `from` to the tangent plane of the
/// nearest of `to` (normals `to_normals`): the snap to the nearest vertex along the surface,
/// which every map pays alike, does not count.
double mean_plane_distance(const std::vector<Vec3>& from, const Eigen::VectorXd& mass,
                           const std::vector<Vec3>& to, const std::vector<Vec3>& to_normals) {
  const PointIndex index(to);
  const std::vector<int> near = index.nearest(from);
  double sum = 0.0, weight = 0.0;
  for (std::size_t v = 0; v < from.size(); ++v) {
    const double m = mass[static_cast<Eigen::Index>(v)];
    sum += m * std::abs(to_normals[near[v]].dot(from[v] - to[near[v]]));
    weight += m;
  }
  return sum / std::max(1e-300, weight);
}

double rms_radius(const std::vector<Vec3>& p) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& x : p) centre += x;
  centre /= double(std::max<std::size_t>(1, p.size()));
  double sum = 0.0;
  for (const Vec3& x : p) sum += (x - centre).squaredNorm();
  return std::sqrt(sum / double(std::max<std::size_t>(1, p.size())));
}

}  // namespace

RefinementScore refinement_score(const SpectralShape& source, const SpectralShape& target,
                                 const RefinedMap& refined) {
  const TriangleMesh& s = source.proxy.mesh;
  const TriangleMesh& t = target.proxy.mesh;
  RefinementScore out;
  const double spacing = std::max(1e-300, mean_edge_length(t));
  const std::vector<Vec3> target_normals = unit_vertex_normals(t.positions, t.faces);
  const std::vector<Vec3> deformed_normals = unit_vertex_normals(refined.deformed, s.faces);
  out.residual =
      0.5 *
      (mean_plane_distance(refined.deformed, source.mass, t.positions, target_normals) +
       mean_plane_distance(t.positions, target.mass, refined.deformed, deformed_normals)) /
      spacing;
  double strain = 0.0, length = 0.0;
  for (const Face& f : s.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      const double l0 = (refined.start[a] - refined.start[b]).norm();
      const double l = (refined.deformed[a] - refined.deformed[b]).norm();
      if (l0 <= 0.0) continue;
      strain += l0 * std::abs(std::log(std::max(1e-12, l) / l0));
      length += l0;
    }
  out.strain = strain / std::max(1e-300, length);
  double moved = 0.0, mass = 0.0;
  for (std::size_t v = 0; v < refined.start.size(); ++v) {
    const double m = source.mass[static_cast<Eigen::Index>(v)];
    moved += m * (refined.deformed[v] - refined.start[v]).squaredNorm();
    mass += m;
  }
  out.displacement =
      std::sqrt(moved / std::max(1e-300, mass)) / std::max(1e-300, rms_radius(t.positions));
  return out;
}

double measured(const RefinementScore& score, RefinedMeasure measure) {
  switch (measure) {
    case RefinedMeasure::strain:
      return score.strain;
    case RefinedMeasure::displacement:
      return score.displacement;
    case RefinedMeasure::fit_then_strain:
    case RefinedMeasure::residual:
      break;
  }
  return score.residual;
}

bool better_refinement(const RefinementScore& a, const RefinementScore& b,
                       const RefinedChoiceOptions& options) {
  if (options.measure != RefinedMeasure::fit_then_strain)
    return measured(a, options.measure) < measured(b, options.measure);
  const bool fits_a = a.residual < options.fitted, fits_b = b.residual < options.fitted;
  if (fits_a != fits_b) return fits_a;
  return fits_a ? a.strain < b.strain : a.residual < b.residual;
}

bool clearly_better(const RefinementScore& a, const RefinementScore& b,
                    const RefinedChoiceOptions& options) {
  const double keep = 1.0 - options.margin;
  if (options.measure != RefinedMeasure::fit_then_strain)
    return measured(a, options.measure) < keep * measured(b, options.measure);
  const bool fits_a = a.residual < options.fitted, fits_b = b.residual < options.fitted;
  if (fits_a != fits_b) return fits_a;
  return fits_a ? a.strain < keep * b.strain : a.residual < keep * b.residual;
}

}  // namespace metamorph
