// The paper's Tables 1 and 2 and its Fig. 8 on the real pairs of ../shared/models, beside the
// embedding-merging baseline (--method overlay) and the popping measure with and without
// geomorphs. Every run is a `metamorph morph` job (writing 50 binary PLY frames), checked before
// it is reported: end frames exact for the progressive method, vertex counts within
// [min(m, n), m + n - k] (k plus Steiner vertices), overlay frames of constant size.
//
// usage: paper_tables [--frames N] [--out DIR] [--models DIR]
// Prints Markdown to stdout; writes DIR/fig8_<pair>.svg (vertex count against t per priority
// control preset and for the overlay) and DIR/popping_<pair>.svg (largest jump per frame with
// and without geomorphs).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "embedding/disk_corners.h"
#include "io/mesh_io.h"
#include "io/pairs_file.h"
#include "mesh/mesh_topology.h"
#include "pipeline/morph_job.h"
#include "shape_table.h"

using namespace metamorph;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct PaperPair {
  const char* figure;
  const char* source;
  const char* target;
  const char* pairs;         ///< examples/ file, written source -> target
  bool reverse_pairs;        ///< the file lists the pair the other way round
  const char* paper_table1;  ///< the paper's Table 1 row, for comparison
  const char* paper_table2;
};

const PaperPair kPairs[] = {
    {"Fig. 11", "cow.off", "horse.off", "cow-horse.pairs", false,
     "2703 / 7881 | 2982 / 8607 | 1557 | 2000 | 1146 | 1425 | 1489 | 6551 | 2031 | 22.62",
     "2703~2982 / 5402~5960 (Fig. 7e)"},
    {"Fig. 12", "triceratops.off", "pig.off", "pig-triceratops.pairs", true,
     "2637 / 8229 | 2795 / 8979 | 1819 | 1558 | 818 | 976 | 1169 | 7038 | 1966 | 19.56",
     "2637~3613 / 5270~7236 (Fig. 7c)"},
    {"Fig. 13", "max-planck.obj", "venus.off", "max-planck-venus.pairs", false,
     "1954 / 5856 | 50002 / 150000 | 1954 | 254 | 0 | 48048 | 0 | 143380 | 43052 | 598.95",
     "1954~50002 / 3849~100000 (Fig. 7e)"},
    {"Fig. 14", "bunny.off", "horse.off", "bunny-horse.pairs", false,
     "10002 / 30000 | 2982 / 8940 | 1836 | 977 | 8166 | 1146 | 10697 | 40220 | 10891 | 107.54",
     "2982~10002 / 5960~20000 (Fig. 7e)"},
};

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "paper_tables: %s\n", message.c_str());
  std::exit(1);
}

struct Run {
  nlohmann::json stats;
  double wall = 0.0;
};

/// One checked `metamorph morph` job.
Run run_job(const std::string& name, MorphJob job) {
  job.output = fs::temp_directory_path() / ("metamorph_paper_tables_" + std::to_string(::getpid()));
  const auto t0 = Clock::now();
  Run run{run_morph_job(job), 0.0};
  run.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& st = run.stats;
  const int m = st["source"]["vertices"], n = st["target"]["vertices"], k = st["matched_vertices"];
  const int steiner =
      st["steiner_vertices"]["source"].get<int>() + st["steiner_vertices"]["target"].get<int>();
  const bool overlay = job.method == MorphMethod::overlay;
  char last[32];
  std::snprintf(last, sizeof last, "frame_%04d.ply", job.frames);
  if (!overlay && (!same_mesh(read_mesh(job.output / "frame_0000.ply"), read_mesh(job.source)) ||
                   !same_mesh(read_mesh(job.output / last), read_mesh(job.target))))
    fail(name + ": an end frame is not exact");
  for (const auto& f : st["frames"]) {
    const int v = f["vertices"];
    if (overlay ? v != st["overlay"]["vertices"].get<int>()
                : (v < std::min(m, n) || v > m + n + steiner - k))
      fail(name + ": a frame has " + std::to_string(v) + " vertices, outside the bounds");
  }
  fs::remove_all(job.output);
  return run;
}

std::pair<int, int> range_of(const nlohmann::json& frames, const char* key) {
  int lo = 1 << 30, hi = 0;
  for (const auto& f : frames) {
    lo = std::min(lo, f[key].get<int>());
    hi = std::max(hi, f[key].get<int>());
  }
  return {lo, hi};
}

struct Series {
  std::string label;
  std::string colour;
  std::vector<double> x, y;
  bool dashed = false;
};

/// A small line plot as SVG: axes with a few ticks, one polyline per series, a legend.
void write_svg(const fs::path& file, const std::string& title, const std::string& x_label,
               const std::string& y_label, const std::vector<Series>& series) {
  double y_max = 0.0;
  for (const Series& s : series)
    for (double y : s.y) y_max = std::max(y_max, y);
  if (y_max <= 0.0) y_max = 1.0;
  y_max *= 1.05;
  const double left = 80, right = 620, top = 40, bottom = 340;
  auto px = [&](double x) { return left + x * (right - left); };
  auto py = [&](double y) { return bottom - y / y_max * (bottom - top); };
  std::ofstream out(file);
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='820' height='400' "
         "font-family='sans-serif' font-size='12'>\n"
      << "<rect width='820' height='400' fill='white'/>\n"
      << "<text x='350' y='22' text-anchor='middle' font-size='14'>" << title << "</text>\n"
      << "<line x1='" << left << "' y1='" << bottom << "' x2='" << right << "' y2='" << bottom
      << "' stroke='black'/>\n"
      << "<line x1='" << left << "' y1='" << top << "' x2='" << left << "' y2='" << bottom
      << "' stroke='black'/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double x = i / 4.0, y = y_max * i / 4.0;
    char label[32];
    std::snprintf(label, sizeof label, "%.2f", x);
    out << "<text x='" << px(x) << "' y='" << bottom + 16 << "' text-anchor='middle'>" << label
        << "</text>\n";
    std::snprintf(label, sizeof label, y_max >= 100 ? "%.0f" : "%.2g", y);
    out << "<text x='" << left - 6 << "' y='" << py(y) + 4 << "' text-anchor='end'>" << label
        << "</text>\n"
        << "<line x1='" << left << "' y1='" << py(y) << "' x2='" << right << "' y2='" << py(y)
        << "' stroke='#ddd'/>\n";
  }
  out << "<text x='" << (left + right) / 2 << "' y='" << bottom + 36 << "' text-anchor='middle'>"
      << x_label << "</text>\n"
      << "<text x='20' y='" << (top + bottom) / 2 << "' transform='rotate(-90 20 "
      << (top + bottom) / 2 << ")' text-anchor='middle'>" << y_label << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    out << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='2'"
        << (s.dashed ? " stroke-dasharray='6 4'" : "") << " points='";
    for (std::size_t i = 0; i < s.x.size(); ++i) out << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
    out << "'/>\n";
    const double ly = top + 18.0 * static_cast<double>(k);
    out << "<line x1='640' y1='" << ly << "' x2='670' y2='" << ly << "' stroke='" << s.colour
        << "' stroke-width='2'" << (s.dashed ? " stroke-dasharray='6 4'" : "") << "/>\n"
        << "<text x='676' y='" << ly + 4 << "'>" << s.label << "</text>\n";
  }
  out << "</svg>\n";
  if (!out) fail("cannot write " + file.string());
}

std::string slug(const PaperPair& p) {
  return fs::path(p.source).stem().string() + "-" + fs::path(p.target).stem().string();
}

/// The 1, 5 and 15 minute load averages, "a b c" (the seconds columns are wall time, which a
/// busy machine inflates; the page says how busy it was).
std::string load_average() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

/// A Markdown image of a written figure, relative to the folder above DIR (the page printed
/// to stdout lives there: `--out docs/figures` for docs/paper-tables.md).
std::string image_link(const fs::path& out_dir, const fs::path& figure) {
  const std::string name = figure.filename().string();
  const fs::path dir = out_dir.has_filename() ? out_dir : out_dir.parent_path();  // "figures/"
  return "![" + name + "](" + (dir.filename() / name).string() + ")";
}

struct Options {
  int frames = 50;
  fs::path out_dir = "paper_tables";
  fs::path models = METAMORPH_SHARED_MODELS;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      o.frames = std::atoi(argv[++i]);
    else if (a == "--out" && i + 1 < argc)
      o.out_dir = argv[++i];
    else if (a == "--models" && i + 1 < argc)
      o.models = argv[++i];
    else
      fail("usage: paper_tables [--frames N] [--out DIR] [--models DIR]");
  }
  return o;
}

/// One pair's runs: every priority-control preset (geomorph on), ease without geomorphs, and
/// the embedding-merging baseline.
struct Result {
  const PaperPair* pair;
  std::map<std::string, Run> presets;  // progressive, geomorph on
  Run plain;                           // ease, --no-geomorph
  Run overlay;                         // ease layout, --method overlay
};

Result run_paper_pair(const PaperPair& p, const Options& o, const fs::path& scratch) {
  const fs::path examples = METAMORPH_EXAMPLES;
  MorphJob base;
  base.source = o.models / p.source;
  base.target = o.models / p.target;
  base.frames = o.frames;
  base.pairs = examples / p.pairs;
  if (p.reverse_pairs) {
    // The example lists the pair the other way round: swap its columns.
    const auto pairs = read_vertex_pairs(examples / p.pairs, 1 << 30, 1 << 30);
    base.pairs = scratch / (slug(p) + ".pairs");
    std::ofstream f(*base.pairs);
    for (const VertexPair& v : pairs) f << v.target << ' ' << v.source << '\n';
  }
  Result r{&p, {}, {}, {}};
  for (const std::string& preset : priority_control_presets()) {
    MorphJob job = base;
    job.preset = preset;
    job.control = priority_control_preset(preset);
    r.presets[preset] = run_job(slug(p) + " " + preset, job);
  }
  MorphJob plain = base;
  plain.geomorph = false;
  r.plain = run_job(slug(p) + " no geomorph", plain);
  MorphJob overlay = base;
  overlay.method = MorphMethod::overlay;
  r.overlay = run_job(slug(p) + " overlay", overlay);
  return r;
}

void print_table1(const std::vector<Result>& results, int frames) {
  std::printf("## Table 1\n\n");
  std::printf(
      "| figure | pair | source V / E | target V / E | matched V | matched E | VRO | VSO | ESO in "
      "VRO | ESO 1st pass | ESO 2nd pass | seconds (%d frames) |\n",
      frames);
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Result& r : results) {
    const auto& st = r.presets.at("ease").stats;
    std::printf("| %s | %s | %d / %d | %d / %d | %d | %d | %d | %d | %d | %d | %lld | %.3f |\n",
                r.pair->figure, slug(*r.pair).c_str(), st["source"]["vertices"].get<int>(),
                st["source"]["edges"].get<int>(), st["target"]["vertices"].get<int>(),
                st["target"]["edges"].get<int>(), st["matched_vertices"].get<int>(),
                st["matched_edges"].get<int>(), st["vro"].get<int>(), st["vso"].get<int>(),
                st["eso_vro"].get<int>(), st["eso_first_pass"].get<int>(),
                st["eso_second_pass"].get<long long>(), r.presets.at("ease").wall);
    std::printf("| %s | paper | %s |\n", r.pair->figure, r.pair->paper_table1);
  }
}

void print_table2(const std::vector<Result>& results) {
  std::printf("\n## Table 2: vertices / faces over the in-between meshes\n\n");
  std::printf("| figure | source V / F | target V / F |");
  for (const std::string& preset : priority_control_presets()) std::printf(" %s |", preset.c_str());
  std::printf(" overlay (embedding merging) | paper |\n|---|---|---|");
  for (std::size_t i = 0; i < priority_control_presets().size(); ++i) std::printf("---|");
  std::printf("---|---|\n");
  for (const Result& r : results) {
    const auto& st = r.presets.at("ease").stats;
    std::printf("| %s | %d / %d | %d / %d |", r.pair->figure, st["source"]["vertices"].get<int>(),
                st["source"]["faces"].get<int>(), st["target"]["vertices"].get<int>(),
                st["target"]["faces"].get<int>());
    for (const std::string& preset : priority_control_presets()) {
      const auto& frames_json = r.presets.at(preset).stats["frames"];
      const auto [vlo, vhi] = range_of(frames_json, "vertices");
      const auto [flo, fhi] = range_of(frames_json, "faces");
      std::printf(" %d~%d / %d~%d |", vlo, vhi, flo, fhi);
    }
    std::printf(" %d / %d | %s |\n", r.overlay.stats["overlay"]["vertices"].get<int>(),
                r.overlay.stats["overlay"]["faces"].get<int>(), r.pair->paper_table2);
  }
}

void print_popping_table(const std::vector<Result>& results) {
  std::printf(
      "\n## Popping and triangle quality\n\nPopping: the largest jump of the surface at one "
      "operation beyond the smooth motion, relative to the bounding-box diagonal (quantiles over "
      "all operations; `stats.json` → `popping`). An operation counts with the operations of its "
      "stamp on connected triangles, which happen at the same instant (no frame shows the state "
      "between them; docs/frame-quality.md), so the per-kind maxima (max VSO, VRO, ESO) include "
      "the swaps of the same group. Min angle: the smallest triangle angle over all "
      "frames (degrees); aspect p1: the smallest 1st-percentile aspect ratio of any frame "
      "(1 = equilateral).\n\n");
  std::printf(
      "| figure | method | popping p50 | p90 | p99 | max | max VSO | max VRO | max ESO | min "
      "angle | aspect p1 | seconds |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  auto quality = [](const nlohmann::json& st) {
    double p1 = 1.0;
    for (const auto& f : st["frames"]) p1 = std::min(p1, f["aspect"]["p1"].get<double>());
    return std::make_pair(st["quality"]["min_angle"].get<double>(), p1);
  };
  for (const Result& r : results) {
    for (const auto& [label, run] : {std::make_pair("progressive, geomorph", &r.presets.at("ease")),
                                     std::make_pair("progressive, no geomorph", &r.plain)}) {
      const auto& pop = run->stats["popping"];
      const auto [angle, p1] = quality(run->stats);
      std::printf(
          "| %s | %s | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %.3f | %.3f | %.3f |\n",
          r.pair->figure, label, pop["p50"].get<double>(), pop["p90"].get<double>(),
          pop["p99"].get<double>(), pop["max"].get<double>(), pop["max_vso"].get<double>(),
          pop["max_vro"].get<double>(), pop["max_swap"].get<double>(), angle, p1, run->wall);
    }
    const auto [angle, p1] = quality(r.overlay.stats);
    std::printf("| %s | overlay | 0 | 0 | 0 | 0 | - | - | - | %.3f | %.3f | %.3f |\n",
                r.pair->figure, angle, p1, r.overlay.wall);
  }
}

/// Issue 18's shape quality: metamorph eval on each trajectory kind.
bench::ShapeRuns run_shape_quality(const Options& o) {
  const fs::path examples = METAMORPH_EXAMPLES;
  bench::ShapeRuns shapes;
  for (const bench::EvalPair& p : bench::kEvalPairs) {
    if (!fs::exists(o.models / p.source) || !fs::exists(o.models / p.target)) continue;
    MorphJob job;
    job.source = o.models / p.source;
    job.target = o.models / p.target;
    job.frames = o.frames;
    job.pairs = examples / p.pairs;
    const std::string name =
        fs::path(p.source).stem().string() + "-" + fs::path(p.target).stem().string();
    std::vector<bench::ShapeRun> runs;
    for (const bench::EvalInterpolation& how : bench::kEvalInterpolations)
      runs.push_back(bench::run_shape_job(name + " " + how.label, job, how));
    bench::write_shape_plots(o.out_dir, name, runs);
    shapes.emplace_back(name, std::move(runs));
    std::fprintf(stderr, "evaluated %s\n", name.c_str());
  }
  return shapes;
}

Series series_of(const nlohmann::json& frames_json, const char* key) {
  Series s;
  for (const auto& f : frames_json) {
    s.x.push_back(f["t"].get<double>());
    s.y.push_back(f[key].get<double>());
  }
  return s;
}

/// Fig. 8 (vertex count against t per preset and for the overlay) and the popping per frame.
void write_pair_figures(const Result& r, const fs::path& out_dir) {
  const char* colours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#555555"};
  std::vector<Series> counts;
  int c = 0;
  for (const std::string& preset : priority_control_presets()) {
    Series s = series_of(r.presets.at(preset).stats["frames"], "vertices");
    s.label = preset;
    s.colour = colours[c++ % 6];
    counts.push_back(std::move(s));
  }
  Series o = series_of(r.overlay.stats["frames"], "vertices");
  o.label = "overlay";
  o.colour = colours[5];
  o.dashed = true;
  counts.push_back(std::move(o));
  const fs::path fig8 = out_dir / ("fig8_" + slug(*r.pair) + ".svg");
  write_svg(fig8, std::string(r.pair->figure) + " " + slug(*r.pair) + ": vertices of M(t)", "t",
            "vertices", counts);
  Series with = series_of(r.presets.at("ease").stats["frames"], "popping");
  with.label = "geomorph";
  with.colour = colours[1];
  Series without = series_of(r.plain.stats["frames"], "popping");
  without.label = "no geomorph";
  without.colour = colours[2];
  without.dashed = true;
  const fs::path pop = out_dir / ("popping_" + slug(*r.pair) + ".svg");
  write_svg(pop, std::string(r.pair->figure) + " " + slug(*r.pair) + ": largest jump per frame",
            "t", "jump / bbox diagonal", {without, with});
  std::printf("- %s: %s, %s\n", r.pair->figure, image_link(out_dir, fig8).c_str(),
              image_link(out_dir, pop).c_str());
}

void print_figures(const std::vector<Result>& results, const bench::ShapeRuns& shapes,
                   const fs::path& out_dir) {
  std::printf("\n## Figures\n\n");
  for (const Result& r : results) write_pair_figures(r, out_dir);
  for (const auto& [name, runs] : shapes) {
    std::printf("- %s (shape quality):", name.c_str());
    for (const char* curve : {"volume", "distortion", "self_intersections", "angles"})
      std::printf("%s %s", curve[0] == 'v' ? "" : ",",
                  image_link(out_dir, out_dir / ("shape_" + name + "_" + curve + ".svg")).c_str());
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string load_before = load_average();
  const Options options = parse_options(argc, argv);
  fs::create_directories(options.out_dir);
  const fs::path scratch =
      fs::temp_directory_path() / ("metamorph_paper_pairs_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::vector<Result> results;
  for (const PaperPair& p : kPairs) {
    if (!fs::exists(options.models / p.source) || !fs::exists(options.models / p.target)) {
      std::fprintf(stderr, "skipping %s: %s or %s not in %s\n", p.figure, p.source, p.target,
                   options.models.c_str());
      continue;
    }
    results.push_back(run_paper_pair(p, options, scratch));
    std::fprintf(stderr, "done %s\n", p.figure);
  }
  fs::remove_all(scratch);
  if (results.empty()) fail("no pair found in " + options.models.string());

  std::printf("# The paper's tables on ../shared/models\n\n");
  std::printf(
      "Pairs as in the paper's figures, with the feature pairs of `examples/`; %d frames written "
      "as binary PLY; priority control `ease` (Fig. 7e) unless stated.\n\n",
      options.frames);
  print_table1(results, options.frames);
  print_table2(results);
  print_popping_table(results);
  const bench::ShapeRuns shapes = run_shape_quality(options);
  bench::print_shape_table(shapes);
  print_figures(results, shapes, options.out_dir);
  std::printf(
      "\nLoad average (1/5/15 min) before the runs %s, after them %s: every seconds column is "
      "wall time at that load.\n",
      load_before.c_str(), load_average().c_str());
  return 0;
}
