#include "frames/morph_glb.h"

#include <utility>

#include "frames/frame_sequence.h"

namespace metamorph {

std::string encode_loaded_morph_glb(const LoadedMorph& loaded, const std::vector<double>& times,
                                    const GlbOptions& options, int threads) {
  glb_frame_seconds(options, times.size());
  std::vector<GlbFrame> frames(times.size());
  const FrameOptions frame_options{.second_pass = loaded.options.second_pass,
                                   .second_pass_criterion = loaded.options.second_pass_criterion,
                                   .flat_overlay_swaps = loaded.options.version >= 6,
                                   .geomorph = loaded.options.geomorph ? &loaded.glides : nullptr,
                                   .relax_folds = loaded.options.relax_folds};
  for_each_frame(loaded.morph, times, frame_options, threads, [&](std::size_t k, Frame&& frame) {
    frames[k] = make_glb_frame(times[k], frame.mesh);
  });
  return encode_morph_glb(std::move(frames), options);
}

}  // namespace metamorph
