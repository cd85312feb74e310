#pragma once
// PriorityCalculation() followed by the priority control functions (paper sections 3.3.2 and
// 3.5), on whole meshes: the time stamp of every VRO, VSO, source-edge dissolve and target-edge
// creation. Shared by the disk and the multi-patch pipelines, so a vertex or edge on a patch side
// gets one stamp, whichever patch asks.

#include <array>
#include <vector>

#include "mesh/triangle_mesh.h"
#include "priority/priority_control.h"
#include "transform/edge_table.h"

namespace metamorph {

struct OperationStamps {
  std::vector<double> removal;    ///< per source vertex; kNever for matched ones
  std::vector<double> insertion;  ///< per target vertex; 0 for matched ones
  EdgeTable source_dissolve;      ///< source edge (source ids) -> dissolve stamp
  /// target edge (target ids) -> creation stamp, never before both ends exist
  EdgeTable target_creation;
  std::vector<std::array<int, 2>> target_edges;  ///< unique_edges(target), for callers' loops
};

/// \pre source_to_target / target_to_source are inverse partial maps (-1: unmatched)
OperationStamps stamp_operations(const TriangleMesh& source, const TriangleMesh& target,
                                 const std::vector<int>& source_to_target,
                                 const std::vector<int>& target_to_source,
                                 const PriorityControl& control);

}  // namespace metamorph
