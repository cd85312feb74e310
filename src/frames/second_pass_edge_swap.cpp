#include "frames/second_pass_edge_swap.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "frames/frame_vector_math.h"
#include "transform/transform_context.h"

namespace metamorph {

namespace {
// The pass refines narrow triangles (the paper: interpolation "may result in several narrow
// triangles"); an edge between two triangles that are both at least this good is left alone,
// which skips most edges of a frame without looking them up: aspect ratio 0.35, for the angle
// criterion frame_math::kNarrowAngle.
constexpr double kNarrowAspect = 0.35;

using frame_math::cross;
using frame_math::D3;
using frame_math::dot;
using frame_math::kNarrowAngle;
using frame_math::minus;
}  // namespace

double smallest_angle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const D3 ab = minus(b, a), bc = minus(c, b), ca = minus(a, c);
  const double lab = std::sqrt(dot(ab, ab)), lbc = std::sqrt(dot(bc, bc)),
               lca = std::sqrt(dot(ca, ca));
  if (!(lab > 0.0 && lbc > 0.0 && lca > 0.0)) return 0.0;
  // The cosine at each corner; the largest belongs to the smallest angle.
  const double at_a = -dot(ab, ca) / (lab * lca);
  const double at_b = -dot(ab, bc) / (lab * lbc);
  const double at_c = -dot(bc, ca) / (lbc * lca);
  return 1.0 - std::max(std::max(at_a, at_b), at_c);
}

bool is_flat_swap(const Vec3& x, const Vec3& p, const Vec3& y, const Vec3& q, double flatness) {
  const D3 old_diagonal = minus(q, p), new_diagonal = minus(y, x);
  const D3 normal = cross(old_diagonal, new_diagonal);
  const double height = std::abs(dot(minus(x, p), normal));  // times |normal|
  return height <=
         flatness * (std::sqrt(dot(new_diagonal, new_diagonal)) * std::sqrt(dot(normal, normal)));
}

int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions, SecondPassCriterion criterion,
                          const std::vector<char>* frozen) {
  const bool by_angle = criterion == SecondPassCriterion::smallest_angle;
  auto quality = [&](int a, int b, int c) {
    return by_angle ? smallest_angle_quality(positions[a], positions[b], positions[c])
                    : triangle_quality(positions[a], positions[b], positions[c]);
  };
  // The end frames are the inputs' connectivity: nothing to refine, and nothing may change.
  if (by_angle && !(t > 0.0 && t < 1.0)) return 0;
  const double narrow = by_angle ? kNarrowAngle : kNarrowAspect;
  const int capacity = frame.triangle_capacity();
  std::vector<double> triangle_quality_of(capacity, 1.0);
  auto update_quality = [&](int tri) {
    const auto& v = frame.triangle(tri).v;
    triangle_quality_of[tri] = quality(v[0], v[1], v[2]);
  };
  for (int tri = 0; tri < capacity; ++tri)
    if (frame.is_alive(tri)) update_quality(tri);

  std::vector<std::array<int, 2>> stack;  // edges exposed by a swap, tried again
  std::vector<int> new_ids;
  int swaps = 0;
  // Tries one edge; on a swap, queues the four edges of its quadrilateral.
  auto attempt = [&](Triangulation::EdgeRef e) {
    const Triangulation::Quad k = frame.quad(e);
    if (k.other < 0 || std::min(triangle_quality_of[k.tri], triangle_quality_of[k.other]) >= narrow)
      return;
    // (A flip keeps the ids of a frozen triangle's neighbours alive, so `frozen` stays valid.)
    if (frozen && ((*frozen)[k.tri] || (*frozen)[k.other])) return;
    // (The tests have no side effects, so their order changes no decision: the edge tables'
    // lookups, random reads, come after the tests that reject most attempts.)
    if (!by_angle && !problem.is_free_edge(k.p, k.q, t)) return;  // protected edges stay
    if (!frame.is_flip_ok(e)) return;
    // A smallest-angle quality does not depend on the corner the triangle starts at (the same
    // three cosines), so the two current triangles' are the stored ones.
    const bool improves =
        by_angle ? flip_improves(std::min(triangle_quality_of[k.tri], triangle_quality_of[k.other]),
                                 k.x, k.p, k.y, k.q, quality)
                 : flip_improves(k.x, k.p, k.y, k.q, quality);
    if (!improves) return;
    if (by_angle && !problem.is_free_edge(k.p, k.q, t) &&
        !is_flat_swap(positions[k.x], positions[k.p], positions[k.y], positions[k.q],
                      kProtectedFlatness))
      return;
    frame.flip(e, &new_ids);
    for (int id : new_ids) update_quality(id);
    ++swaps;
    for (const auto& edge : {std::array<int, 2>{k.q, k.x}, {k.y, k.q}, {k.p, k.y}, {k.x, k.p}})
      stack.push_back(edge);
  };
  auto drain = [&](std::size_t budget) {
    for (std::size_t attempts = 0; !stack.empty() && attempts < budget; ++attempts) {
      const auto [p, q] = stack.back();
      stack.pop_back();
      if (const auto e = frame.find_edge(p, q)) attempt(*e);
    }
    stack.clear();
  };
  // One sweep over the triangles in id order (a fixed order, so the result depends only on the
  // frame's state), each interior edge once, following up on the edges each swap exposes.
  for (int tri = 0; tri < capacity; ++tri) {
    for (int i = 0; i < 3; ++i) {
      if (!frame.is_alive(tri)) break;
      const int nb = frame.triangle(tri).n[i];
      // (The narrow test first: it is what skips most edges, before quad() is built.)
      if (nb > tri && std::min(triangle_quality_of[tri], triangle_quality_of[nb]) < narrow)
        attempt({tri, i});
      if (!stack.empty()) drain(64);
    }
  }
  return swaps;
}

}  // namespace metamorph
