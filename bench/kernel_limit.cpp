#include "kernel_limit.h"

#include <CGAL/Constrained_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/spatial_sort.h>

#include <chrono>

namespace metamorph {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CT = CGAL::Constrained_triangulation_2<Kernel, CGAL::Default, CGAL::Exact_predicates_tag>;

/// Spatially sorted insertion with the previous vertex as hint (CGAL's fast path for many
/// points); returns each point's vertex handle.
void insert_sorted(CT& ct, const std::vector<std::pair<Kernel::Point_2, int>>& points,
                   std::vector<CT::Vertex_handle>& handle) {
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  using Traits =
      CGAL::Spatial_sort_traits_adapter_2<Kernel,
                                          CGAL::Pointer_property_map<Kernel::Point_2>::type>;
  std::vector<Kernel::Point_2> raw;
  raw.reserve(points.size());
  for (const auto& p : points) raw.push_back(p.first);
  CGAL::spatial_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(raw)));
  CT::Face_handle hint;
  for (std::size_t i : order) {
    const CT::Vertex_handle v = ct.insert(raw[i], hint);
    hint = v->face();
    handle[points[i].second] = v;
  }
}

}  // namespace

KernelLimit cgal_kernel_limit(const SurfaceMorph& morph) {
  KernelLimit out;
  using Clock = std::chrono::steady_clock;
  for (const PatchMorph& patch : morph.patches) {
    const MorphProblem& problem = patch.problem;
    std::vector<std::pair<Kernel::Point_2, int>> source_points, target_points;
    for (int v = 0; v < problem.morph_vertex_count(); ++v) {
      const MorphVertex& mv = problem.vertices[v];
      const Kernel::Point_2 p(mv.domain.x, mv.domain.y);
      (mv.source_index >= 0 ? source_points : target_points).emplace_back(p, v);
    }
    std::vector<CT::Vertex_handle> handle(problem.morph_vertex_count());
    CT ct;
    insert_sorted(ct, source_points, handle);  // the source embedding's vertices (not timed)
    const auto t0 = Clock::now();
    insert_sorted(ct, target_points, handle);
    for (const auto& [a, b] : problem.target_edges) ct.insert_constraint(handle[a], handle[b]);
    out.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    out.vertices += static_cast<long long>(target_points.size());
    out.constraints += static_cast<long long>(problem.target_edges.size());
    if (!ct.is_valid()) throw std::runtime_error("CGAL triangulation is not valid");
  }
  return out;
}

}  // namespace metamorph
