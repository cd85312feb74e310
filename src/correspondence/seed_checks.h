#pragma once
// The user's 1-3 seeds (`--pairs` with fewer than four pairs) checked before and after the
// candidate maps: seeds no continuous map can keep, and seeds only a reflection keeps, are
// refused with one line naming them; one seed no map keeps is pulled in and flagged.

#include <array>
#include <vector>

#include "correspondence/candidate_maps.h"
#include "correspondence/correspondence.h"

namespace metamorph {

/// Two seeds contradict when one side has them at (nearly) the same place, 3 % of the
/// diameter or one edge, and the other far apart, a third of it: no continuous map does that.
/// \p seeds are proxy vertex pairs, in the order of options.seeds.
/// \throw InputError naming options.seeds_file and both pairs.
void check_seed_distances(const SpectralShape& src, const SpectralShape& tgt,
                          const std::vector<std::array<int, 2>>& seeds,
                          const CorrespondenceOptions& options);

/// What the ranked candidates (rank(), best first) say of the seeds.
enum class SeedsVerdict {
  kept,            ///< no seeds, or the best candidate keeps them
  lone_seed_moved  ///< one seed, kept by no candidate: the refinement pulls it, flagged unsure
};

/// \throw InputError naming options.seeds_file and the pairs when two or more seeds are kept by
///        no orientation-preserving candidate (a reflection, or a map the shapes do not support).
SeedsVerdict judge_seeds(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked,
                         const CorrespondenceOptions& options);

}  // namespace metamorph
