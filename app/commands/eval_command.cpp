// `metamorph eval DIR`: the quality report of a morph output folder (evaluation/).

#include <iostream>
#include <memory>

#include "evaluation/evaluation_report.h"
#include "evaluation/morph_evaluation.h"
#include "subcommand.h"

namespace metamorph {
namespace {

struct EvalArgs {
  std::string dir, output;
  int threads = 0;
  bool force = false, quiet = false, faces = false;
};

int run_eval(const EvalArgs& a) {
  const std::filesystem::path json_file = a.output.empty()
                                              ? std::filesystem::path(a.dir) / "eval.json"
                                              : std::filesystem::path(a.output);
  const MorphEvaluation evaluation =
      evaluate_morph_folder(a.dir, {.threads = a.threads, .keep_face_pairs = a.faces});
  write_evaluation(evaluation, json_file, a.force);
  if (!a.quiet) {
    const nlohmann::json s = evaluation_json(evaluation)["summary"];
    std::cout << "metamorph: " << evaluation.frames.size() << " frames evaluated into "
              << json_file.string() << " (interior frames: volume/blend " << s["volume_ratio_min"]
              << ".." << s["volume_ratio_max"]
              << ", median distortion <= " << s["distortion_median_max"] << ", "
              << s["frames_with_self_intersections"] << " with self-intersections, min angle "
              << s["min_angle"] << ", largest step " << s["step_max"] << ")\n";
  }
  return 0;
}

}  // namespace

Subcommand add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand(
      "eval",
      "Measure a morph output folder's frames: volume and area against the straight blend of "
      "the ends, conformal distortion, self-intersections, smallest angles, steps between "
      "frames; writes eval.json and one SVG plot per curve");
  eval->add_option("dir", args->dir,
                   "Output folder of 'metamorph morph' (frame files, "
                   "stats.json, morph.morph)")
      ->required();
  eval->add_option("-o,--output", args->output,
                   "The JSON file to write (default DIR/eval.json); the plots go beside it as "
                   "STEM_volume.svg, STEM_area.svg, STEM_distortion.svg, "
                   "STEM_self_intersections.svg, STEM_angles.svg, STEM_step.svg");
  eval->add_flag("--force", args->force, force_help);
  eval->add_option("--threads", args->threads, "Threads (0: one per core; output is identical)")
      ->check(CLI::Range(0, 256))
      ->default_val(0);
  eval->add_flag("-q,--quiet", args->quiet, "No summary line");
  eval->add_flag("--intersecting-faces", args->faces,
                 "Also list each frame's intersecting triangle pairs (face indices of its file) "
                 "in the JSON, as per_frame[i].intersecting_faces");
  return {eval, [args] { return run_eval(*args); }};
}

}  // namespace metamorph
