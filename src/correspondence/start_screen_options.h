#pragma once
// The options of the rigid starts' screen (start_screen.h), apart from it so that
// CorrespondenceOptions (correspondence.h) can hold them without including the candidates.

namespace metamorph {

struct StartScreenOptions {
  /// ZoomOut steps after the first functional map (ctx.k eigenfunctions), ctx.zoom.step each:
  /// 2 takes the default 20 to 28, the scale of legs, head and tail.
  int steps = 4;
  /// Samples of the screen's ZoomOut (source, target): a 28-function map is pinned by a few
  /// hundred points (ten or more per coefficient column), at a tenth of the full ZoomOut's cost.
  int source_samples = 250;
  int target_samples = 500;
};

}  // namespace metamorph
