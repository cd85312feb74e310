#pragma once
// Progressive_Connectivity_Transformations() of the paper (section 3.3.2), computed once as an
// operation log: VROs, VSOs and target-edge insertions are processed in stamp order (at equal
// stamps: removals, then insertions, then edges, as in the paper's loop), postponed insertions
// are restamped, and the result is checked to be exactly the target connectivity.

#include "transform/morph_problem.h"
#include "transform/operation_log.h"
#include "transform/transform_context.h"

namespace metamorph {

struct TransformOptions {
  CheckLevel check_level = CheckLevel::none;
  /// Removals never take the mesh below this many vertices; -1: min(m, n) of the problem.
  int min_present_vertices = -1;
};

struct Transformation {
  OperationLog log;
  TransformationStats stats;
};

/// \throw InternalError if an invariant breaks (a bug) — the end state is verified to be the
///        target triangulation.
Transformation build_transformation(const MorphProblem& problem,
                                    const TransformOptions& options = {});

}  // namespace metamorph
