#include "priority/operation_stamps.h"

#include <algorithm>

#include "mesh/mesh_topology.h"
#include "priority/priority_calculation.h"
#include "transform/morph_problem.h"

namespace metamorph {
namespace {

std::vector<int> all_ids(std::size_t n) {
  std::vector<int> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<int>(i);
  return ids;
}

}  // namespace

OperationStamps stamp_operations(const TriangleMesh& sm, const TriangleMesh& tm,
                                 const std::vector<int>& source_to_target,
                                 const std::vector<int>& target_to_source,
                                 const PriorityControl& control) {
  const int m = sm.num_vertices(), n = tm.num_vertices();
  auto stamp = [](double s) { return std::max(kEarliestStamp, s); };
  OperationStamps out;

  // Vertices: source ascending (VRO order), target descending (VSO order).
  out.removal.assign(m, kNever);
  std::vector<int> removed;
  for (int v = 0; v < m; ++v)
    if (source_to_target[v] < 0) removed.push_back(v);
  const std::vector<double> sv_priority =
      normalized_priorities(vertex_feature_measure(sm), removed, true);
  for (std::size_t i = 0; i < removed.size(); ++i)
    out.removal[removed[i]] = stamp(control.source_vertices(sv_priority[i]));

  out.insertion.assign(n, 0.0);
  std::vector<int> inserted;
  for (int j = 0; j < n; ++j)
    if (target_to_source[j] < 0) inserted.push_back(j);
  const std::vector<double> tv_priority =
      normalized_priorities(vertex_feature_measure(tm), inserted, false);
  for (std::size_t i = 0; i < inserted.size(); ++i)
    out.insertion[inserted[i]] = stamp(control.target_vertices(tv_priority[i]));

  // Edges: source ascending (dissolve order), target descending (creation order).
  const std::vector<std::array<int, 2>> source_edges = unique_edges(sm);
  const std::vector<double> se_priority = normalized_priorities(
      edge_feature_measure(sm, source_edges), all_ids(source_edges.size()), true);
  out.source_dissolve = EdgeTable(source_edges.size());
  for (std::size_t e = 0; e < source_edges.size(); ++e)
    out.source_dissolve.set(source_edges[e][0], source_edges[e][1],
                            control.source_edges(se_priority[e]));

  const std::vector<std::array<int, 2>> target_edges = unique_edges(tm);
  const std::vector<double> te_priority = normalized_priorities(
      edge_feature_measure(tm, target_edges), all_ids(target_edges.size()), false);
  out.target_creation = EdgeTable(target_edges.size());
  for (std::size_t e = 0; e < target_edges.size(); ++e) {
    const auto [a, b] = target_edges[e];
    out.target_creation.set(a, b,
                            std::max({stamp(control.target_edges(te_priority[e])), out.insertion[a],
                                      out.insertion[b]}));
  }
  return out;
}

}  // namespace metamorph
