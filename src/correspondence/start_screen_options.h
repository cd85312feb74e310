#pragma once
// The options of the rigid starts' screen (start_screen.h), apart from it so that
// CorrespondenceOptions (correspondence.h) can hold them without including the candidates.

namespace metamorph {

struct StartScreenOptions {
  /// ZoomOut steps after the first functional map (ctx.k eigenfunctions), ctx.zoom.step each:
  /// 4 takes the default 20 to 36, the scale of legs, head and tail (2, to 28, lets more
  /// starts through: +0.2 G instructions on max-planck -> venus, docs/correspondence.md "Cost").
  int steps = 4;
  /// Samples of the screen's ZoomOut (source, target). Its last least squares fits a
  /// 36-function map (20 + 4 steps of 4), 36 unknowns per column: 150 source samples give
  /// about 4 equations per unknown, enough to rank the starts by parts, at 0.6 of the cost of
  /// the former 250 / 500 (docs/correspondence.md, "Cost", round 3: the same maps on 89
  /// ground-truth cases, 16 cross pairs but one better maximum, the shared pairs; 100 / 200
  /// sends camel -> cow wrong).
  int source_samples = 150;
  int target_samples = 300;
};

}  // namespace metamorph
