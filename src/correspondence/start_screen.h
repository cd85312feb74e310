#pragma once
// Which of the 24 rigid starts (layout/feature_selection.h) become candidates: each start's
// nearest-point map on the proxies is seen through ZoomOut's first steps (Melzi et al. 2019) on a
// few hundred samples, and the starts whose maps then distort the geodesic distances least are
// refined in full (candidate_maps.h). A raw nearest-point map of two shapes in other proportions
// is right by parts, not by points (a camel's long legs overlap a bull's body), so its distortion
// ranks the starts by noise; projected onto the 20-30 lowest eigenfunctions the map becomes a
// map of parts, which is what the distortion can compare (docs/correspondence.md, "Screening
// the rigid starts through ZoomOut's first steps").

#include <vector>

#include "correspondence/candidate_maps.h"
#include "correspondence/start_screen_options.h"

namespace metamorph {

/// The starts after the first `reference` ones (the extrinsic fit's own candidates) that score
/// below every one of those, least distortion first (a tie keeps the earlier start); each start
/// is scored by the geodesic distortion (map_distortion.h) of its nearest-point map after
/// `options.steps` ZoomOut steps, read at the distortion's samples. A start's distortion stops
/// being computed once it cannot score below the reference.
std::vector<int> zoomout_screened_starts(const MapContext& ctx,
                                         const std::vector<RigidStart>& starts, int reference,
                                         const StartScreenOptions& options = {});

}  // namespace metamorph
