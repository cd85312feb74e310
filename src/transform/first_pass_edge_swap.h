#pragma once
// FirstPassEdgeSwap (paper section 3.3.2, Fig. 5): makes a target edge appear by a sequence of
// valid edge swaps (Sloan's flip insertion; every swap keeps the embedding fold-over free).
// A source vertex lying exactly on the target edge is removed first (the insertion waits for the
// vertex's own removal stamp if that is later). If a source edge that
// crosses the target edge is still protected (its dissolve stamp is later than now), the
// insertion is postponed to that stamp, as the paper prescribes.

#include "transform/transform_context.h"

namespace metamorph {

struct EdgeInsertion {
  bool inserted = false;
  double postpone_to = 0.0;  ///< when !inserted: the stamp to try again at
};

/// \pre a and b are present target vertices and (a, b) is an edge of the target
EdgeInsertion insert_target_edge(TransformContext& ctx, int a, int b);

}  // namespace metamorph
