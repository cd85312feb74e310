// `metamorph morph SOURCE TARGET -o DIR`: the options become a MorphJob (pipeline/morph_job.h).

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/mesh_io.h"
#include "pipeline/morph_job.h"
#include "subcommand.h"

namespace metamorph {
namespace {

void print_progress(int done, int total) {
  const int width = 40;
  const int filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r  frames [%.*s%*s] %d/%d", filled,
               "########################################", width - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

/// --format obj|off|ply|glb, comma-separated: at most one frame file format, and glb.
void apply_formats(const std::vector<std::string>& formats, MorphJob& job) {
  job.frame_files = false;
  for (const std::string& format : formats) {
    if (format == "glb") {
      job.glb = true;
    } else {
      if (job.frame_files)
        throw UsageError("--format: give one frame file format (obj, off or ply)");
      job.frame_files = true;
      job.format = mesh_format_from_path("x." + format);
    }
  }
}

/// A --pcf-* curve is checked while parsing, so its error names the option.
const CLI::Validator priority_curve(
    [](std::string& text) {
      try {
        PriorityCurve::parse(text);
        return std::string();
      } catch (const UsageError& e) {
        return std::string(e.what());
      }
    },
    "", "CURVE");

/// The command line as given; `to_job` turns it into the job.
struct MorphArgs {
  MorphJob job;
  std::string source, target, output, pairs, layout, save_layout, features, pcf = "ease";
  std::vector<std::string> pcf_vs, pcf_es, pcf_vt, pcf_et;
  std::vector<std::string> formats = {"ply"};
  std::string interpolation = "auto", method = "progressive", morph_file,
              side_params = "arc-length";
  bool quiet = false, check = false, no_second_pass = false, relax_folds = false, force = false,
       no_geomorph = false, no_overlay_glides = false, relax_map = false, repair = false;
};

void add_input_options(CLI::App* morph, MorphArgs& a) {
  morph->add_option("source", a.source, "Source mesh (OBJ, OFF, PLY or STL)")->required();
  morph->add_option("target", a.target, "Target mesh (OBJ, OFF, PLY or STL)")->required();
  morph->add_option("-o,--output", a.output, "Output folder (created; see --force)")->required();
  morph->add_flag("--force", a.force, force_help);
  morph->add_option(
      "--pairs", a.pairs,
      "Corresponding vertex pairs, one 'source_index target_index' per line (0-based, '#' "
      "comments); "
      "for disks: >= 3 boundary vertices in the same cyclic order; for closed meshes: >= 4 "
      "features (layout corners), or 1-3 that seed the automatic correspondence; with several "
      "boundary loops: a pair of boundary vertices ties their two loops, any other pair is a "
      "layout corner; for closed meshes of genus g >= 1: 1-3 seeds, tried in turn as the "
      "base vertex of the cut loops. Default: chosen automatically");
  morph->add_option(
      "--layout", a.layout,
      "Closed meshes: the patch triangles to realize, one 'a b c' per line (pair "
      "indices, counter-clockwise seen from outside). Default: chosen by path length");
  morph->add_option(
      "--features", a.features,
      "Closed meshes: more corresponding vertex pairs (same format as --pairs) to meet inside "
      "the patches (eyes, mouth corners, hoof tips) without becoming layout corners");
  morph->add_option("--save-layout", a.save_layout,
                    "Closed meshes: write the patch layout (meshes with patch ids and colours as "
                    "PLY and OBJ/MTL, paths as OBJ polylines, layout.txt) into this folder");
}

void add_output_options(CLI::App* morph, MorphArgs& a) {
  morph
      ->add_option("--frames", a.job.frames,
                   "Number of frame intervals N: writes t = i/N for i = 0..N")
      ->check(CLI::Range(1, 1000000))
      ->default_val(50);
  morph->add_option("--at", a.job.at, "Write only the frame at this time in [0, 1] (repeatable)")
      ->check(finite_number)
      ->check(CLI::Range(0.0, 1.0));
  morph
      ->add_option("--format", a.formats,
                   "What to write, comma-separated: one frame file per frame as obj, off or ply, "
                   "and/or glb: the whole morph as one animated glTF file DIR/morph.glb "
                   "(glb,ply: both)")
      ->delimiter(',')
      ->check(CLI::IsMember({"obj", "off", "ply", "glb"}))
      ->default_str("ply");
  morph->add_option("--fps", a.job.glb_options.fps, fps_help)->check(finite_number);
  morph->add_flag("--glb-compress", a.job.glb_options.compress, compress_help);
}

void add_schedule_options(CLI::App* morph, MorphArgs& a) {
  morph->add_option("--pcf", a.pcf, "Priority control preset: linear, ease, split, subdivide")
      ->check(CLI::IsMember(priority_control_presets()))
      ->default_val("ease");
  const std::string curve_help =
      " priority control curve as x:y control points, e.g. 0:0,0.5:0.2,1:1";
  morph->add_option("--pcf-vs", a.pcf_vs, "Source-vertex (VRO order)" + curve_help)
      ->expected(1)
      ->check(priority_curve);
  morph->add_option("--pcf-es", a.pcf_es, "Source-edge (dissolve order)" + curve_help)
      ->expected(1)
      ->check(priority_curve);
  morph->add_option("--pcf-vt", a.pcf_vt, "Target-vertex (VSO order)" + curve_help)
      ->expected(1)
      ->check(priority_curve);
  morph->add_option("--pcf-et", a.pcf_et, "Target-edge (creation order)" + curve_help)
      ->expected(1)
      ->check(priority_curve);
  morph
      ->add_option("--interpolation", a.interpolation,
                   "auto: linear when source and target already have about the same size, "
                   "place and orientation, rigid otherwise; linear: (1-t)*source + t*target (the "
                   "paper); normalized: blend the shapes in "
                   "each mesh's "
                   "own frame (centroid, RMS radius) while size and centre move, for inputs of "
                   "different size or placement; "
                   "rigid: normalized plus the best-fit rotation turning in, for inputs modelled "
                   "along different axes; arap: shape-aware, each triangle's rotation and "
                   "stretch blended (as-rigid-as-possible), so limbs swing instead of shrinking "
                   "(the progressive method only)")
      ->check(CLI::IsMember({"auto", "linear", "normalized", "rigid", "arap"}))
      ->default_val("auto");
  morph->add_flag("--check", a.check, "Validate the triangulation after every operation (slower)");
  morph->add_flag("--no-second-pass", a.no_second_pass, "Skip SecondPassEdgeSwap in the frames");
  morph->add_flag("--relax-folds", a.relax_folds,
                  "In-between triangles turned away from where both ends point them pull their "
                  "corners towards their neighbours (an experiment: the player cannot show it)");
  morph
      ->add_option("--method", a.method,
                   "progressive: the paper's progressive connectivity transformation; overlay: "
                   "the embedding-merging baseline (one common mesh with every source/target "
                   "edge crossing as a vertex, morphed with fixed connectivity), on the same "
                   "layout and embeddings, for comparison")
      ->check(CLI::IsMember({"progressive", "overlay"}))
      ->default_val("progressive");
}

void add_other_options(CLI::App* morph, MorphArgs& a) {
  morph->add_option("--morph-file", a.morph_file,
                    "Also write the compact morph file here (the whole transformation once; "
                    "'metamorph extract' rebuilds any frame from it). It is always written into "
                    "the output folder as morph.morph");
  morph->add_flag("--no-geomorph", a.no_geomorph,
                  "Plain trajectories: inserted and removed vertices do not glide to and from the "
                  "surface (the paper's behaviour; the surface pops at VSOs and VROs)");
  morph->add_flag("--relax-map", a.relax_map,
                  "Experimental: relax the target's patch embeddings so that the map between "
                  "the surfaces stretches the triangles less (boundaries kept, fold-over free; "
                  "docs/trajectories.md)");
  morph
      ->add_option("--side-params", a.side_params,
                   "How the points of a side shared by two patches correspond: arc-length (each "
                   "mesh's normalized arc length, the paper's) or conformal (by the two "
                   "patches' conformal maps onto the domain triangle, so the map between the "
                   "surfaces stretches less; closed genus-0 meshes and meshes with several "
                   "boundary loops; genus g and disks keep arc length; docs/trajectories.md)")
      ->check(CLI::IsMember({"arc-length", "conformal"}));
  morph->add_flag("--no-overlay-glides", a.no_overlay_glides,
                  "Geomorph the inserted and removed vertices only, not the edge swaps: the "
                  "frames keep their connectivity's triangles (no overlay triangles in a glide's "
                  "window) and swaps of more than 0.5 % of the diagonal pop again "
                  "(docs/frame-quality.md)");
  morph
      ->add_option("--geomorph-window", a.job.geomorph_window,
                   "Length of each geomorph glide in morph time")
      ->check(finite_number)
      ->check(CLI::Range(0.0, 1.0))
      ->default_val(0.1);
  morph
      ->add_option("--threads", a.job.threads,
                   "Threads for the frames (0: one per core; output is identical)")
      ->check(CLI::Range(0, 256))
      ->default_val(0);
  morph->add_flag("--repair", a.repair,
                  "Clean the inputs first: merge duplicated vertices (STL-style), remove faces "
                  "repeating a vertex, duplicate and zero-area faces and isolated vertices, turn "
                  "faces against their neighbours, drop tiny extra components (CGAL Polygon Mesh "
                  "Processing); one line per repair, listed in stats.json");
  morph->add_flag("-q,--quiet", a.quiet, "No progress output");
}

void apply_schedule(const MorphArgs& a, MorphJob& job) {
  job.preset = a.pcf;
  job.control = priority_control_preset(a.pcf);
  if (!a.pcf_vs.empty()) job.control.source_vertices = PriorityCurve::parse(a.pcf_vs.back());
  if (!a.pcf_es.empty()) job.control.source_edges = PriorityCurve::parse(a.pcf_es.back());
  if (!a.pcf_vt.empty()) job.control.target_vertices = PriorityCurve::parse(a.pcf_vt.back());
  if (!a.pcf_et.empty()) job.control.target_edges = PriorityCurve::parse(a.pcf_et.back());
  if (!a.pcf_vs.empty() || !a.pcf_es.empty() || !a.pcf_vt.empty() || !a.pcf_et.empty())
    job.preset += "+custom";
  job.check_level = a.check ? CheckLevel::local : CheckLevel::none;
  job.interpolation = a.interpolation == "normalized" ? Interpolation::normalized
                      : a.interpolation == "rigid"    ? Interpolation::rigid
                      : a.interpolation == "linear"   ? Interpolation::linear
                      : a.interpolation == "arap"     ? Interpolation::arap
                                                      : Interpolation::automatic;
  job.second_pass = !a.no_second_pass;
  job.relax_folds = a.relax_folds;
  job.geomorph = !a.no_geomorph;
  job.overlay_glides = !a.no_overlay_glides;
  job.relax_map = a.relax_map;
  job.side_params = a.side_params == "conformal" ? SideParameterization::conformal
                                                 : SideParameterization::arc_length;
  job.method = a.method == "overlay" ? MorphMethod::overlay : MorphMethod::progressive;
}

/// \throw UsageError for options that do not go together
MorphJob to_job(const MorphArgs& a, const CLI::App& morph) {
  MorphJob job = a.job;
  job.source = a.source;
  job.target = a.target;
  job.output = a.output;
  job.force = a.force;
  if (!a.pairs.empty()) job.pairs = a.pairs;
  if (!a.layout.empty()) job.layout = a.layout;
  if (!a.features.empty()) job.features = a.features;
  if (!a.save_layout.empty()) job.save_layout = a.save_layout;
  if (!a.morph_file.empty()) job.morph_file = a.morph_file;
  apply_formats(a.formats, job);
  if (!job.glb && (morph.count("--fps") || job.glb_options.compress))
    throw UsageError("--fps and --glb-compress are for morph.glb: add glb to --format");
  apply_schedule(a, job);
  if (a.repair) job.repair = RepairOptions{};
  job.repaired = [](const std::string& line) {
    std::cerr << "metamorph: repaired " << line << std::endl;
  };
  job.warning = [](const std::string& line) {
    std::cerr << "metamorph: warning: " << line << std::endl;
  };
  if (!a.quiet && ::isatty(STDERR_FILENO)) {
    job.progress = print_progress;
    job.stage = [](const std::string& step) { std::fprintf(stderr, "  %s...\n", step.c_str()); };
  }
  return job;
}

int run_morph(const MorphArgs& a, const CLI::App& morph) {
  const nlohmann::json stats = run_morph_job(to_job(a, morph));
  if (!a.quiet)
    std::cout << "metamorph: " << stats["frames"].size() << " frames in " << a.output << " ("
              << stats["source"]["vertices"] << " -> " << stats["target"]["vertices"]
              << " vertices, " << stats["matched_vertices"] << " matched, " << stats["vro"]
              << " VRO, " << stats["vso"] << " VSO, " << stats["seconds"]["total"].get<double>()
              << " s)\n";
  return 0;
}

}  // namespace

Subcommand add_morph_command(CLI::App& app) {
  auto args = std::make_shared<MorphArgs>();
  CLI::App* morph =
      app.add_subcommand("morph", "Morph SOURCE into TARGET and write the frames into a folder");
  add_input_options(morph, *args);
  add_output_options(morph, *args);
  add_schedule_options(morph, *args);
  add_other_options(morph, *args);
  return {morph, [args, morph] { return run_morph(*args, *morph); }};
}

}  // namespace metamorph
