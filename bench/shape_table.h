#pragma once
// The shape-quality section of bench/paper_tables (issue 18): each pair morphed with each kind of
// trajectories, the folder measured by `metamorph eval` (src/evaluation/), one Markdown table and
// one plot per curve and pair with a series per trajectory kind.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/morph_job.h"

namespace metamorph::bench {

/// The pairs of issue 18's shape-quality goals, in the direction its text names them.
struct EvalPair {
  const char* source;
  const char* target;
  const char* pairs;  ///< examples/ file, written source -> target
};
inline const EvalPair kEvalPairs[] = {{"cow.off", "horse.off", "cow-horse.pairs"},
                                      {"pig.off", "triceratops.off", "pig-triceratops.pairs"},
                                      {"bunny.off", "horse.off", "bunny-horse.pairs"},
                                      {"max-planck.obj", "venus.off", "max-planck-venus.pairs"}};

/// The trajectories compared by `metamorph eval`; the first is the default, "linear" the
/// paper's (the others are compared with it frame by frame).
struct EvalInterpolation {
  const char* label;
  Interpolation interpolation;
};
inline const EvalInterpolation kEvalInterpolations[] = {
    {"default (auto)", Interpolation::automatic},
    {"linear", Interpolation::linear},
    {"rigid", Interpolation::rigid}};

struct ShapeRun {
  const EvalInterpolation* interpolation;
  nlohmann::json eval;        ///< eval.json
  std::string resolved;       ///< stats.json "interpolation" (what auto chose)
  double eval_seconds = 0.0;  ///< CPU seconds of the evaluation (process clock, all threads)
};

/// `metamorph morph` (the job, with `how`'s trajectories, into a temporary folder) then
/// `metamorph eval` on the folder as written.
/// \throw what the job and the evaluation throw; InternalError without rest shapes
ShapeRun run_shape_job(const std::string& name, MorphJob job, const EvalInterpolation& how);

using ShapeRuns = std::vector<std::pair<std::string, std::vector<ShapeRun>>>;

/// The Markdown section (heading, legend, table) to stdout.
void print_shape_table(const ShapeRuns& pairs);

/// out_dir/shape_<name>_<curve>.svg for volume, distortion, self_intersections, angles.
void write_shape_plots(const std::filesystem::path& out_dir, const std::string& name,
                       const std::vector<ShapeRun>& runs);

}  // namespace metamorph::bench
