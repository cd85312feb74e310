#include "frames/trajectory_ends.h"

namespace metamorph {

std::vector<Vec3> trajectory_ends(std::span<const int> morph_ids,
                                  std::span<const std::vector<OverlayTerm>> crossing_terms,
                                  std::span<const Vec3> ends) {
  std::vector<Vec3> out;
  out.reserve(morph_ids.size());
  std::size_t crossing = 0;
  for (int id : morph_ids) {
    if (id >= 0) {
      out.push_back(ends[id]);
      continue;
    }
    Vec3 at = Vec3::Zero();
    for (const OverlayTerm& term : crossing_terms[crossing++])
      at += term.weight * ends[term.vertex];
    out.push_back(at);
  }
  return out;
}

}  // namespace metamorph
