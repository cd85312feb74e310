#include "evaluation/evaluation_report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/errors.h"
#include "core/interrupt_cleanup.h"
#include "core/output_files.h"
#include "evaluation/svg_plot.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

const char* const kCurves[] = {"volume", "area", "distortion", "self_intersections",
                               "angles", "step"};

nlohmann::json optional_number(const std::optional<double>& value) {
  return value && std::isfinite(*value) ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::optional<double> ratio(double value, const std::optional<double>& blend) {
  if (!blend || *blend == 0.0) return std::nullopt;
  return value / *blend;
}

std::optional<double> volume_ratio(const FrameEvaluation& e) {
  return e.shape.closed ? ratio(e.shape.volume, e.volume_blend) : std::nullopt;
}

nlohmann::json frame_json(const FrameEvaluation& e) {
  nlohmann::json row = {
      {"t", e.t},
      {"file", e.file.filename().string()},
      {"vertices", e.vertices},
      {"faces", e.faces},
      {"closed", e.shape.closed},
      {"volume", e.shape.closed ? nlohmann::json(e.shape.volume) : nlohmann::json(nullptr)},
      {"volume_blend", optional_number(e.volume_blend)},
      {"volume_ratio", optional_number(volume_ratio(e))},
      {"area", e.shape.area},
      {"area_blend", e.area_blend},
      {"area_ratio", optional_number(ratio(e.shape.area, e.area_blend))},
      {"self_intersecting_pairs", e.intersections.pairs},
      {"degenerate_faces", e.intersections.degenerate_faces},
      {"min_angle", e.angles.min_degrees},
      {"p1_angle", e.angles.p1_degrees},
      {"step", e.step}};
  row["distortion"] = e.distortion ? nlohmann::json{{"median", e.distortion->median},
                                                    {"p99", e.distortion->p99},
                                                    {"max", e.distortion->max},
                                                    {"degenerate", e.distortion->degenerate}}
                                   : nlohmann::json(nullptr);
  row["self_intersection_kinds"] =
      e.census ? nlohmann::json{{"near", e.census->near},
                                {"distant", e.census->distant},
                                {"at_fold", e.census->at_fold},
                                {"turned_over", e.census->turned_over},
                                {"fold_triangles", e.census->fold_triangles},
                                {"turned_triangles", e.census->turned_triangles}}
               : nlohmann::json(nullptr);
  return row;
}

/// How far outside [min, max] of the two ends' volumes a frame's volume goes, relative to the
/// nearer bound (0 inside).
double range_excess(double volume, double v0, double v1) {
  const double lo = std::min(v0, v1), hi = std::max(v0, v1);
  if (volume > hi) return hi > 0.0 ? volume / hi - 1.0 : INFINITY;
  if (volume < lo) return lo > 0.0 ? 1.0 - volume / lo : INFINITY;
  return 0.0;
}

/// Extremes over the interior frames (0 < t < 1), which are what a morph adds to its inputs.
nlohmann::json summary_json(const MorphEvaluation& ev) {
  const FrameEvaluation &first = ev.frames.front(), &last = ev.frames.back();
  double min_angle = 180.0, p1_angle = 180.0, step = 0.0, step_t = 0.0;
  double median = 0.0, p99 = 0.0, excess = 0.0, vmin = INFINITY, vmax = -INFINITY;
  double amin = INFINITY, amax = -INFINITY;
  long long with = 0, most = 0, interior = 0;
  const bool volumes = ev.ends_present && first.shape.closed && last.shape.closed;
  for (const FrameEvaluation& e : ev.frames) {
    if (e.step > step) step = e.step, step_t = e.t;
    if (const auto r = volume_ratio(e)) vmin = std::min(vmin, *r), vmax = std::max(vmax, *r);
    if (const auto r = ratio(e.shape.area, e.area_blend))
      amin = std::min(amin, *r), amax = std::max(amax, *r);
    if (volumes)
      excess = std::max(excess, e.shape.closed ? range_excess(e.shape.volume, first.shape.volume,
                                                              last.shape.volume)
                                               : INFINITY);
    if (e.t <= 0.0 || e.t >= 1.0) continue;
    ++interior;
    min_angle = std::min(min_angle, e.angles.min_degrees);
    p1_angle = std::min(p1_angle, e.angles.p1_degrees);
    with += e.intersections.pairs > 0;
    most = std::max(most, e.intersections.pairs);
    if (e.distortion) median = std::max(median, e.distortion->median);
    if (e.distortion) p99 = std::max(p99, e.distortion->p99);
  }
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  auto ends = [&](auto value) { return nlohmann::json::array({value(first), value(last)}); };
  nlohmann::json s = {{"interior_frames", interior},
                      {"volume_ratio_min", finite(vmin)},
                      {"volume_ratio_max", finite(vmax)},
                      {"volume_range_excess", volumes ? finite(excess) : nlohmann::json()},
                      {"area_ratio_min", finite(amin)},
                      {"area_ratio_max", finite(amax)},
                      {"frames_with_self_intersections", with},
                      {"self_intersecting_pairs_max", most},
                      {"min_angle", interior ? nlohmann::json(min_angle) : nlohmann::json()},
                      {"p1_angle_min", interior ? nlohmann::json(p1_angle) : nlohmann::json()},
                      {"step_max", step},
                      {"step_max_t", step_t}};
  s["distortion_median_max"] =
      ev.rest != RestSource::none ? nlohmann::json(median) : nlohmann::json();
  s["distortion_p99_max"] = ev.rest != RestSource::none ? nlohmann::json(p99) : nlohmann::json();
  s["ends"] = {{"t", ends([](const FrameEvaluation& e) { return e.t; })},
               {"volume", ends([](const FrameEvaluation& e) {
                  return e.shape.closed ? nlohmann::json(e.shape.volume) : nlohmann::json();
                })},
               {"area", ends([](const FrameEvaluation& e) { return e.shape.area; })},
               {"self_intersecting_pairs",
                ends([](const FrameEvaluation& e) { return e.intersections.pairs; })},
               {"min_angle", ends([](const FrameEvaluation& e) { return e.angles.min_degrees; })},
               {"p1_angle", ends([](const FrameEvaluation& e) { return e.angles.p1_degrees; })}};
  return s;
}

PlotSeries series(const MorphEvaluation& ev, const std::string& name,
                  double (*value)(const FrameEvaluation&)) {
  PlotSeries s{name, {}, {}};
  for (const FrameEvaluation& e : ev.frames) s.x.push_back(e.t), s.y.push_back(value(e));
  return s;
}

std::vector<Plot> plots(const MorphEvaluation& ev) {
  std::vector<Plot> out(std::size(kCurves));
  out[0] = {"Volume", "t", "volume", {}, false};
  out[0].series = {
      series(ev, "frame",
             [](const FrameEvaluation& e) { return e.shape.closed ? e.shape.volume : NAN; }),
      series(ev, "straight blend of the ends",
             [](const FrameEvaluation& e) { return e.volume_blend.value_or(NAN); })};
  out[1] = {"Area", "t", "area", {}, false};
  out[1].series = {series(ev, "frame", [](const FrameEvaluation& e) { return e.shape.area; }),
                   series(ev, "straight blend of the ends", [](const FrameEvaluation& e) {
                     return e.area_blend > 0.0 ? e.area_blend : NAN;
                   })};
  out[2] = {"Conformal distortion against the nearer end", "t", "tr(AᵀA)/det A − 2", {}, true};
  out[2].series = {
      series(ev, "median",
             [](const FrameEvaluation& e) { return e.distortion ? e.distortion->median : NAN; }),
      series(ev, "99th percentile",
             [](const FrameEvaluation& e) { return e.distortion ? e.distortion->p99 : NAN; })};
  out[3] = {"Self-intersecting triangle pairs", "t", "pairs", {}, true};
  out[3].series = {series(ev, "pairs", [](const FrameEvaluation& e) {
    return static_cast<double>(e.intersections.pairs);
  })};
  out[4] = {"Smallest angles", "t", "degrees", {}, true};
  out[4].series = {
      series(ev, "1st percentile of the triangles' smallest angle",
             [](const FrameEvaluation& e) { return e.angles.p1_degrees; }),
      series(ev, "smallest", [](const FrameEvaluation& e) { return e.angles.min_degrees; })};
  out[5] = {"Step from the previous frame", "t", "distance / bounding-box diagonal", {}, true};
  out[5].series = {series(ev, "largest surface step", [](const FrameEvaluation& e) {
    return e.t > 0.0 || e.step > 0.0 ? e.step : NAN;
  })};
  return out;
}

}  // namespace

nlohmann::json evaluation_json(const MorphEvaluation& evaluation) {
  nlohmann::json out = {{"folder", evaluation.dir.string()},
                        {"frames", evaluation.frames.size()},
                        {"rest_shapes", rest_source_name(evaluation.rest)},
                        {"diagonal", evaluation.diagonal},
                        {"step_relative_to", "larger bounding-box diagonal of the two ends"}};
  out["summary"] = summary_json(evaluation);
  out["per_frame"] = nlohmann::json::array();
  for (const FrameEvaluation& e : evaluation.frames) {
    out["per_frame"].push_back(frame_json(e));
    if (evaluation.face_pairs_kept)
      out["per_frame"].back()["intersecting_faces"] = e.intersections.face_pairs;
  }
  return out;
}

std::vector<fs::path> plot_files(const fs::path& json_file) {
  std::vector<fs::path> out;
  for (const char* curve : kCurves)
    out.push_back(json_file.parent_path() / (json_file.stem().string() + "_" + curve + ".svg"));
  return out;
}

void write_evaluation(const MorphEvaluation& evaluation, const fs::path& json_file, bool force) {
  std::vector<std::pair<fs::path, std::string>> outputs;
  outputs.emplace_back(json_file, evaluation_json(evaluation).dump(1) + "\n");
  const std::vector<fs::path> files = plot_files(json_file);
  const std::vector<Plot> curves = plots(evaluation);
  for (std::size_t i = 0; i < files.size(); ++i)
    outputs.emplace_back(files[i], render_svg_plot(curves[i]));
  for (const auto& [file, bytes] : outputs) check_output_path(file, OutputKind::file, force);
  // All temporaries first, then the renames (with interrupts deferred): never a mix of old and
  // new outputs unless a rename itself fails.
  std::vector<std::unique_ptr<RemoveOnInterrupt>> cleanups;
  std::vector<fs::path> temporaries;
  try {
    for (const auto& [file, bytes] : outputs) {
      const fs::path temporary = file.parent_path() / (".tmp-" + std::to_string(::getpid()) + "-" +
                                                       file.filename().string());
      cleanups.push_back(std::make_unique<RemoveOnInterrupt>(temporary));
      temporaries.push_back(temporary);
      write_bytes(temporary, bytes);
    }
  } catch (...) {
    std::error_code ignored;
    for (const fs::path& temporary : temporaries) fs::remove(temporary, ignored);
    throw;
  }
  const DeferInterrupts defer;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    std::error_code ec;
    fs::rename(temporaries[i], outputs[i].first, ec);
    if (ec) {
      std::error_code ignored;
      for (std::size_t j = i; j < outputs.size(); ++j) fs::remove(temporaries[j], ignored);
      throw InputError(outputs[i].first, "cannot be written (" + ec.message() + ")");
    }
  }
}

}  // namespace metamorph
