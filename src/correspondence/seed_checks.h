#pragma once
// The user's 1-3 seeds (`--pairs` with fewer than four pairs) checked before and after the
// candidate maps: seeds no continuous map can keep, and seeds that ask for a reflection (a
// reflected fit keeps one clearly better than the map the surfaces alone choose,
// seed_reflection.h), are refused with one line naming them; other seeds no candidate keeps are
// pulled in and flagged unsure.

#include <array>
#include <string>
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
  kept,        ///< no seeds, or the best candidate keeps them
  seeds_moved  ///< kept by no candidate, nor asking for a reflection: pulled in, flagged unsure
};

struct SeedJudgement {
  /// A seed asks for a reflection when the reflected fit sends it at most this fraction as far
  /// from its partner as the unseeded map does (a quarter nearer).
  double reflection_ratio = 0.75;
};

/// \pre source and target are the full meshes of ctx's proxies; ranked are ctx's candidates
/// \throw InputError naming options.seeds_file and the pairs when two or more seeds ask for a
///        reflection (a reflected fit, seed_reflection.h, keeps one clearly better than the
///        unseeded map), or when every candidate is a reflection.
SeedsVerdict judge_seeds(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked, const MapContext& ctx,
                         const TriangleMesh& source, const TriangleMesh& target,
                         const CorrespondenceOptions& options, const SeedJudgement& judgement = {});

/// The warning of SeedsVerdict::seeds_moved, naming the pairs.
std::string moved_seeds_reason(const CorrespondenceOptions& options);

}  // namespace metamorph
