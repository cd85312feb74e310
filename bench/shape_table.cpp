#include "shape_table.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "core/errors.h"
#include "evaluation/evaluation_report.h"
#include "evaluation/morph_evaluation.h"
#include "evaluation/svg_plot.h"

namespace metamorph::bench {
namespace fs = std::filesystem;
namespace {

/// Interior frames where `run`'s median distortion is below `linear`'s (same times).
int frames_below_linear(const ShapeRun& run, const ShapeRun& linear) {
  int below = 0;
  const auto &a = run.eval["per_frame"], &b = linear.eval["per_frame"];
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double t = a[i]["t"];
    if (t > 0.0 && t < 1.0 &&
        a[i]["distortion"]["median"].get<double>() < b[i]["distortion"]["median"].get<double>())
      ++below;
  }
  return below;
}

std::string value_or_dash(const nlohmann::json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

}  // namespace

ShapeRun run_shape_job(const std::string& name, MorphJob job, const EvalInterpolation& how) {
  job.interpolation = how.interpolation;
  job.output = fs::temp_directory_path() / ("metamorph_paper_eval_" + std::to_string(::getpid()));
  job.force = true;
  const nlohmann::json stats = run_morph_job(job);
  const std::clock_t c0 = std::clock();
  const MorphEvaluation evaluation = evaluate_morph_folder(job.output);
  ShapeRun run{&how, evaluation_json(evaluation), stats.value("interpolation", ""),
               static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
  if (evaluation.rest != RestSource::morph_file)
    throw InternalError(name + ": no rest shapes from morph.morph");
  fs::remove_all(job.output);
  return run;
}

void print_shape_table(const ShapeRuns& pairs) {
  std::printf(
      "\n## Shape quality (`metamorph eval`)\n\nEach pair with its `examples/` pairs file, the "
      "default trajectories against `--interpolation linear` (the paper's) and `rigid`; every "
      "number from `metamorph eval` on the morph's folder (docs/evaluation.md). Volume: frame "
      "volume / straight blend (1 − t)·V(0) + t·V(1), min–max over the frames; outside: how far "
      "a frame's volume leaves the range of the two ends' volumes (0 inside; issue 18: ≤ 0.10). "
      "Distortion: conformal distortion tr(AᵀA)/det A − 2 against the nearer trajectory end, the "
      "largest per-frame median and 99th percentile over the interior frames; < linear: interior "
      "frames whose median is below linear's. Self-int.: interior frames with self-intersecting "
      "triangle pairs / largest count (the ends' counts in brackets). Angles: smallest and "
      "smallest 1st-percentile angle of the interior frames (the ends' in brackets). Step: the "
      "largest surface step between consecutive frames / bounding-box diagonal.\n\n");
  std::printf(
      "| pair | trajectories | volume | outside | area | distortion median | p99 | < linear | "
      "self-int. frames / max (ends) | min angle (ends) | p1 angle (ends) | step | eval s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [slug_name, runs] : pairs) {
    const ShapeRun* linear = nullptr;
    for (const ShapeRun& r : runs)
      if (r.interpolation->interpolation == Interpolation::linear) linear = &r;
    for (const ShapeRun& r : runs) {
      const nlohmann::json& s = r.eval["summary"];
      const nlohmann::json& ends = s["ends"];
      std::string label = r.interpolation->label;
      if (r.interpolation->interpolation == Interpolation::automatic) label += " → " + r.resolved;
      const std::string below = linear && linear != &r
                                    ? std::to_string(frames_below_linear(r, *linear)) + "/" +
                                          std::to_string(s["interior_frames"].get<int>())
                                    : "-";
      std::printf(
          "| %s | %s | %s–%s | %s | %s–%s | %s | %s | %s | %d / %lld (%lld, %lld) | %s (%.2f, "
          "%.2f) | %s (%.2f, %.2f) | %s | %.1f |\n",
          slug_name.c_str(), label.c_str(), value_or_dash(s["volume_ratio_min"], "%.3f").c_str(),
          value_or_dash(s["volume_ratio_max"], "%.3f").c_str(),
          value_or_dash(s["volume_range_excess"], "%.3f").c_str(),
          value_or_dash(s["area_ratio_min"], "%.3f").c_str(),
          value_or_dash(s["area_ratio_max"], "%.3f").c_str(),
          value_or_dash(s["distortion_median_max"], "%.3f").c_str(),
          value_or_dash(s["distortion_p99_max"], "%.1f").c_str(), below.c_str(),
          s["frames_with_self_intersections"].get<int>(),
          s["self_intersecting_pairs_max"].get<long long>(),
          ends["self_intersecting_pairs"][0].get<long long>(),
          ends["self_intersecting_pairs"][1].get<long long>(),
          value_or_dash(s["min_angle"], "%.3f").c_str(), ends["min_angle"][0].get<double>(),
          ends["min_angle"][1].get<double>(), value_or_dash(s["p1_angle_min"], "%.2f").c_str(),
          ends["p1_angle"][0].get<double>(), ends["p1_angle"][1].get<double>(),
          value_or_dash(s["step_max"], "%.2e").c_str(), r.eval_seconds);
    }
  }
}

/// One plot per curve and pair, one series per trajectory kind.
void write_shape_plots(const fs::path& out_dir, const std::string& slug_name,
                       const std::vector<ShapeRun>& runs) {
  struct Curve {
    const char* file;
    const char* title;
    const char* y_label;
    double (*value)(const nlohmann::json& row);
  };
  const Curve curves[] = {
      {"volume", "volume / straight blend of the ends", "ratio",
       [](const nlohmann::json& row) {
         return row["volume_ratio"].is_number() ? row["volume_ratio"].get<double>() : NAN;
       }},
      {"distortion", "median conformal distortion", "tr(AᵀA)/det A − 2",
       [](const nlohmann::json& row) { return row["distortion"]["median"].get<double>(); }},
      {"self_intersections", "self-intersecting triangle pairs", "pairs",
       [](const nlohmann::json& row) { return row["self_intersecting_pairs"].get<double>(); }},
      {"angles", "1st percentile of the triangles' smallest angle", "degrees",
       [](const nlohmann::json& row) { return row["p1_angle"].get<double>(); }}};
  for (const Curve& c : curves) {
    Plot plot{slug_name + ": " + c.title, "t", c.y_label, {}, std::string(c.file) != "volume"};
    for (const ShapeRun& r : runs) {
      PlotSeries series{r.interpolation->label, {}, {}};
      for (const auto& row : r.eval["per_frame"]) {
        series.x.push_back(row["t"].get<double>());
        series.y.push_back(c.value(row));
      }
      plot.series.push_back(std::move(series));
    }
    std::ofstream(out_dir / ("shape_" + slug_name + "_" + c.file + ".svg"))
        << render_svg_plot(plot);
  }
}

}  // namespace metamorph::bench
