#include "frames/fold_relaxation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace metamorph {
namespace {

Vec3 unit_normal(const std::vector<Vec3>& p, const Face& f) {
  const Vec3 n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
  const double length = n.norm();
  return length > 0.0 ? Vec3(n / length) : Vec3::Zero();
}

/// Per vertex, the largest pull of its faces: 0 while a face is within onset of its expected
/// normal, rising linearly in the cosine to 1 when it faces the opposite way.
std::vector<double> vertex_weights(const TriangleMesh& mesh, const std::vector<Vec3>& expected,
                                   double onset_degrees, int& pulling) {
  const double onset = std::cos(onset_degrees * std::numbers::pi / 180.0);
  std::vector<double> weight(mesh.positions.size(), 0.0);
  pulling = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (expected[f].isZero()) continue;
    const double c = unit_normal(mesh.positions, mesh.faces[f]).dot(expected[f]);
    const double w = std::clamp((onset - c) / (onset + 1.0), 0.0, 1.0);
    if (!(w > 0.0)) continue;
    ++pulling;
    for (int v : mesh.faces[f]) weight[v] = std::max(weight[v], w);
  }
  return weight;
}

}  // namespace

std::vector<Vec3> expected_normals(const TriangleMesh& mesh, const std::vector<Vec3>& source_ends,
                                   const std::vector<Vec3>& target_ends,
                                   const MotionFrame& motion) {
  const double t = std::clamp(motion.t, 0.0, 1.0);
  std::vector<Vec3> out;
  out.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) {
    const Vec3 n0 = unit_normal(source_ends, f);
    const Vec3 n1 = motion.back * unit_normal(target_ends, f);
    const Vec3 blend = motion.turn * ((1.0 - t) * n0 + t * n1);
    const double length = blend.norm();
    // Ends facing nearly opposite ways (a chord against the surface at one end) say nothing.
    out.push_back(length > 0.1 ? Vec3(blend / length) : Vec3::Zero());
  }
  return out;
}

int relax_folds(TriangleMesh& mesh, const std::vector<Vec3>& expected,
                const FoldRelaxationOptions& options) {
  int pulling = 0;
  const std::vector<double> weight = vertex_weights(mesh, expected, options.onset_degrees, pulling);
  if (pulling == 0) return 0;
  std::vector<std::vector<int>> neighbours(mesh.positions.size());
  for (const Face& f : mesh.faces)
    for (int c = 0; c < 3; ++c)
      if (weight[f[c]] > 0.0) {
        neighbours[f[c]].push_back(f[(c + 1) % 3]);
        neighbours[f[c]].push_back(f[(c + 2) % 3]);  // each neighbour twice on a closed fan
      }
  std::vector<Vec3> next = mesh.positions;
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    for (std::size_t v = 0; v < weight.size(); ++v) {
      if (!(weight[v] > 0.0)) continue;
      Vec3 sum = Vec3::Zero();
      for (int w : neighbours[v]) sum += mesh.positions[w];
      const Vec3 centroid = sum / static_cast<double>(neighbours[v].size());
      next[v] = mesh.positions[v] + weight[v] * (centroid - mesh.positions[v]);
    }
    for (std::size_t v = 0; v < weight.size(); ++v)
      if (weight[v] > 0.0) mesh.positions[v] = next[v];
  }
  return pulling;
}

}  // namespace metamorph
