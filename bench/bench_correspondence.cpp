// bench_correspondence: the cost and the landmark error of the automatic correspondence stage
// (src/correspondence/) on the shared pairs (against examples/*.pairs) and on generated pairs
// of 5k, 50k and 500k vertices. Prints a Markdown table; every time is the best of `--runs`
// (wall seconds, and the process's CPU seconds of the stage: both threads, what the budget means
// on a busy machine).
//
//   bench_correspondence [--models DIR] [--runs N] [--no-large] [--candidates] [--symmetry]
//                        [--no-refine] [--pair SOURCE TARGET PAIRS]... [--generated N]...
//
// --generated N: only the generated N -> N pair (e.g. 50000 under callgrind or perf).
// --symmetry: the stage with CorrespondenceOptions::symmetry on (the mirror planes).
// --tip-landmarks: the winner's matched tips pull the refinement too (tip_landmarks, off).
// --landmark-weight W: the refinement's landmark pulls (NonrigidOptions::landmark_weight; 0: off).
// --landmark-level K: the stage of K eigenfunctions from which they pull (landmark_level).
// --no-refine: the stage without the non-rigid refinement of the chosen map
// (CorrespondenceOptions::refine off: the map as ZoomOut leaves it).
// --pair SOURCE TARGET PAIRS (repeatable): these pairs only (e.g. bench/cross_pairs.py's
// landmarks.pairs), instead of the shared pairs and the generated ones.
// --refined-choice: near-tied candidates decided by their non-rigid refinement
// (CorrespondenceOptions::refined_choice); --refined-measure fit-then-strain|residual|strain|
// displacement: by which of its scores; --refine-all (with --candidates): every valid candidate
// refined and its scores printed (costly: a refinement each).
// --candidates: after each row, every candidate map's scores and landmark error, and the
// symmetry planes' residuals (what the stage chose from).
// The cost levers of docs/correspondence.md ("Cost", round 3), each a parameter of the stage:
// --screen-samples S T: the start screen's ZoomOut samples (StartScreenOptions, 250 500);
// --screen-steps N: its ZoomOut steps (4); --zoomout-samples S T: the candidates' ZoomOut
// samples (ZoomOutOptions, 600 1200); --zoomout-step N: eigenfunctions added per step (4);
// --eigenpairs N: the basis size (60); --proxy-vertices N: the proxies' size (2500).
// --staged K B: the candidates' ZoomOut in two stages (CorrespondenceOptions::staged, off): all
// to K eigenfunctions, those within B noise bands of the lowest distortion on to the end; with
// --candidates each candidate's distortion after the first stage and its final basis size.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "correspondence/correspondence.h"
#include "embedding/disk_corners.h"
#include "io/pairs_file.h"
#include "mesh/generate.h"
#include "pipeline/input_mesh.h"

using namespace metamorph;
namespace fs = std::filesystem;

namespace {

struct Row {
  std::string name;
  TriangleMesh source, target;
  std::vector<VertexPair> landmarks;
};

double diagonal(const TriangleMesh& m) {
  Vec3 lo = m.positions[0], hi = lo;
  for (const Vec3& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

bool report_candidates = false;
bool use_symmetry = false;
bool refine = true;
bool cues = false;              // --cues: CorrespondenceOptions::bilateral on
bool tip_landmarks = false;     // --tip-landmarks: CorrespondenceOptions::tip_landmarks on
int landmark_level = -1;        // --landmark-level K: NonrigidOptions::landmark_level (-1: default)
double landmark_weight = -1.0;  // --tip-landmarks: the winner's matched tips pull the refinement
                                // too (tip_landmarks, off).
// --landmark-weight W: NonrigidOptions::landmark_weight (-1: default)
bool refined_choice = false;  // --refined-choice
bool refine_all = false;      // --refine-all
int refined_measure = -1;     // --refined-measure: RefinedMeasure (-1: the default)
int contenders = -1;          // --contenders N: RefinedChoiceOptions::contenders (-1: the default)
int seed_count = 0;
int starts = 0;
int intrinsic = -1;  // --intrinsic N: CorrespondenceOptions::intrinsic_starts (-1: the default)  //
                     // --starts N: CorrespondenceOptions::extrinsic_starts (0: the default)  //
                     // --seeds N: the first N landmarks seed the stage
int screen_samples[2] = {-1, -1};   // --screen-samples S T (-1: the defaults)
int screen_steps = -1;              // --screen-steps N
int zoomout_samples[2] = {-1, -1};  // --zoomout-samples S T
int zoomout_step = -1;              // --zoomout-step N
int eigenpairs = -1;                // --eigenpairs N
int proxy_vertices = -1;            // --proxy-vertices N
int staged_size = -1;               // --staged K B
double staged_bands = -1.0;

std::string landmark_error(const Row& row, const std::vector<int>& dense) {
  if (row.landmarks.empty()) return "-";
  std::vector<double> e;
  const double d = diagonal(row.target);
  for (const VertexPair& p : row.landmarks)
    e.push_back((row.target.positions[dense[p.source]] - row.target.positions[p.target]).norm() /
                d);
  std::string each;  // every landmark's error, in the file's order
  char buffer[64];
  if (report_candidates)
    for (double x : e) {
      std::snprintf(buffer, sizeof buffer, each.empty() ? "%.3f" : " %.3f", x);
      each += buffer;
    }
  std::sort(e.begin(), e.end());
  std::snprintf(buffer, sizeof buffer, "%.3f / %.3f", e[e.size() / 2], e.back());
  std::string out = buffer;
  if (!each.empty()) out.append(" (").append(each).append(")");
  return out;
}

void print_candidates(const Correspondence& c) {
  std::printf("|   symmetry residual source %.4f%s, target %.4f%s | | | | | | | | |\n",
              c.source_symmetry_residual, c.source_symmetric ? " (symmetric)" : "",
              c.target_symmetry_residual, c.target_symmetric ? " (symmetric)" : "");
  for (const BilateralCues* k : {&c.source_cues, &c.target_cues})
    std::printf("|   bilateral cues %s: flatness %.4f, next pair %.4f | | | | | | | | |\n",
                k->found ? "found" : "none", k->flatness, k->next_flatness);
}

void run(const Row& row, int runs) {
  Correspondence best;
  double seconds = 1e300, cpu = 1e300;
  CorrespondenceOptions options;
  options.report_candidates = report_candidates;
  options.symmetry = use_symmetry;
  options.refine = refine;
  options.bilateral = cues;
  if (landmark_weight >= 0.0) options.nonrigid.landmark_weight = landmark_weight;
  options.tip_landmarks = tip_landmarks;
  options.refined_choice = refined_choice;
  options.score_every_refinement = refine_all;
  if (refined_measure >= 0) options.refined.measure = static_cast<RefinedMeasure>(refined_measure);
  if (contenders > 0) options.refined.contenders = contenders;
  if (landmark_level >= 0) options.nonrigid.landmark_level = landmark_level;
  if (starts > 0) options.extrinsic_starts = starts;
  if (intrinsic >= 0) options.intrinsic_starts = intrinsic;
  if (screen_samples[0] > 0) options.screen.source_samples = screen_samples[0];
  if (screen_samples[1] > 0) options.screen.target_samples = screen_samples[1];
  if (screen_steps > 0) options.screen.steps = screen_steps;
  if (zoomout_samples[0] > 0) options.zoomout.source_samples = zoomout_samples[0];
  if (zoomout_samples[1] > 0) options.zoomout.target_samples = zoomout_samples[1];
  if (zoomout_step > 0) options.zoomout.step = zoomout_step;
  if (eigenpairs > 0) options.shape.eigenpairs = eigenpairs;
  if (proxy_vertices > 0) options.shape.proxy.vertices = proxy_vertices;
  if (staged_size >= 0) options.staged.size = staged_size;
  if (staged_bands >= 0.0) options.staged.bands = staged_bands;
  for (int i = 0; i < seed_count && i < static_cast<int>(row.landmarks.size()); ++i)
    options.seeds.push_back(row.landmarks[i]);
  for (int r = 0; r < runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    Correspondence c = find_correspondence(row.source, row.target, options);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu = std::min(cpu, double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    if (s < seconds) seconds = s, best = std::move(c);
  }
  const std::string landmarks = landmark_error(row, best.dense);
  std::printf("| %s | %d | %d | %.3f | %.3f | %zu | %.2f%s | %s | %s |\n", row.name.c_str(),
              row.source.num_vertices(), row.target.num_vertices(), seconds, cpu,
              best.features.size(), best.confidence, best.unsure ? " (unsure)" : "",
              landmarks.c_str(), best.method.c_str());
  if (report_candidates) {
    print_candidates(best);
    for (const auto& k : best.candidates)
      std::printf(
          "|   flipped %.2f distortion %.3f descriptors %.3f rigid %.3f affine %.4f cues %.3f "
          "refined residual %.3f strain %.4f displacement %.4f stage %.3f basis %d | | | | | | | "
          "%s -> %s | %s |\n",
          k.flipped, k.distortion, k.descriptor_error, k.rigid_residual, k.affine_residual,
          k.cue_error, k.refined_residual, k.refined_strain, k.refined_displacement,
          k.stage_distortion, k.basis, landmark_error(row, k.dense).c_str(),
          k.refined_dense.empty() ? "-" : landmark_error(row, k.refined_dense).c_str(),
          k.method.c_str());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path models = METAMORPH_SHARED_MODELS;
  if (!fs::exists(models)) models = "/work/shared/models";
  int runs = 3;
  bool large = true;
  std::vector<std::array<std::string, 3>> pairs;  // --pair S T PAIRS: instead of the shared pairs
  std::vector<int> generated;  // --generated N: only the generated N -> N pair (profiling)
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--models") && i + 1 < argc)
      models = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-large"))
      large = false;
    else if (!std::strcmp(argv[i], "--candidates"))
      report_candidates = true;
    else if (!std::strcmp(argv[i], "--symmetry"))
      use_symmetry = true;
    else if (!std::strcmp(argv[i], "--no-refine"))
      refine = false;
    else if (!std::strcmp(argv[i], "--landmark-weight") && i + 1 < argc)
      landmark_weight = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--landmark-level") && i + 1 < argc)
      landmark_level = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--tip-landmarks"))
      tip_landmarks = true;
    else if (!std::strcmp(argv[i], "--refined-choice"))
      refined_choice = true;
    else if (!std::strcmp(argv[i], "--contenders") && i + 1 < argc)
      contenders = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--refine-all"))
      refine_all = true;
    else if (!std::strcmp(argv[i], "--refined-measure") && i + 1 < argc) {
      const std::string m = argv[++i];
      refined_measure = m == "residual" ? 1 : m == "strain" ? 2 : m == "displacement" ? 3 : 0;
    } else if (!std::strcmp(argv[i], "--cues"))
      cues = true;
    else if (!std::strcmp(argv[i], "--intrinsic") && i + 1 < argc)
      intrinsic = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--starts") && i + 1 < argc)
      starts = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seed_count = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--screen-samples") && i + 2 < argc)
      screen_samples[0] = std::atoi(argv[i + 1]), screen_samples[1] = std::atoi(argv[i + 2]),
      i += 2;
    else if (!std::strcmp(argv[i], "--screen-steps") && i + 1 < argc)
      screen_steps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--zoomout-samples") && i + 2 < argc)
      zoomout_samples[0] = std::atoi(argv[i + 1]), zoomout_samples[1] = std::atoi(argv[i + 2]),
      i += 2;
    else if (!std::strcmp(argv[i], "--zoomout-step") && i + 1 < argc)
      zoomout_step = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--eigenpairs") && i + 1 < argc)
      eigenpairs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--proxy-vertices") && i + 1 < argc)
      proxy_vertices = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--staged") && i + 2 < argc)
      staged_size = std::atoi(argv[i + 1]), staged_bands = std::atof(argv[i + 2]), i += 2;
    else if (!std::strcmp(argv[i], "--generated") && i + 1 < argc)
      generated.push_back(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--pair") && i + 3 < argc)
      pairs.push_back({argv[i + 1], argv[i + 2], argv[i + 3]}), i += 3;
    else {
      std::fprintf(stderr,
                   "usage: bench_correspondence [--models DIR] [--runs N] [--no-large] "
                   "[--candidates] [--symmetry] [--no-refine] [--cues] [--pair SOURCE TARGET "
                   "PAIRS]... [--generated N]... [--seeds N] [--starts N] [--intrinsic N] "
                   "[--screen-samples S T] [--screen-steps N] [--zoomout-samples S T] "
                   "[--zoomout-step N] [--eigenpairs N] [--proxy-vertices N] [--staged K B]\n");
      return 2;
    }
  }
  std::printf(
      "| pair | source vertices | target vertices | seconds | CPU seconds | features | "
      "confidence | landmarks median / max | method |\n|---|---|---|---|---|---|---|---|---|\n");
  const char* shared[][3] = {{"cow.off", "horse.off", "cow-horse.pairs"},
                             {"pig.off", "triceratops.off", "pig-triceratops.pairs"},
                             {"bunny.off", "horse.off", "bunny-horse.pairs"},
                             {"max-planck.obj", "venus.off", "max-planck-venus.pairs"}};
  for (const auto& [s, t, p] : pairs) {
    Row row{fs::path(s).stem().string() + " -> " + fs::path(t).stem().string(),
            load_input_mesh(s).mesh,
            load_input_mesh(t).mesh,
            {}};
    row.landmarks = read_vertex_pairs(p, row.source.num_vertices(), row.target.num_vertices());
    run(row, runs);
  }
  if (!pairs.empty()) return 0;
  for (const auto& [s, t, p] : shared) {
    if (!generated.empty()) break;
    if (!fs::exists(models / s) || !fs::exists(models / t)) continue;
    Row row{std::string(s) + " -> " + t,
            load_input_mesh(models / s).mesh,
            load_input_mesh(models / t).mesh,
            {}};
    row.landmarks = read_vertex_pairs(fs::path(METAMORPH_EXAMPLES) / p, row.source.num_vertices(),
                                      row.target.num_vertices());
    run(row, runs);
  }
  std::vector<int> sizes = {5000, 50000};
  if (large) sizes.push_back(500000);
  if (!generated.empty()) sizes = generated;
  for (int n : sizes) {
    Row row{"blobby " + std::to_string(n / 1000) + "k -> blobby",
            make_random_closed(n, 1, ClosedShape::blobby),
            make_random_closed(n, 2, ClosedShape::blobby),
            {}};
    run(row, n > 100000 ? 1 : runs);
  }
  return 0;
}
