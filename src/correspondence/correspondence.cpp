// Over 500 lines: the stage's one entry point (find_correspondence: candidates, choice,
// refinement, confidence, features) and the helpers it alone uses (the dense map, the tip
// assignments and features), which share this file's anonymous namespace.
#include "correspondence/correspondence.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/parallel.h"
#include "core/stopwatch.h"
#include "correspondence/candidate_maps.h"
#include "correspondence/map_distortion.h"
#include "correspondence/map_orientation.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/orientation_operator.h"
#include "correspondence/refined_choice.h"
#include "correspondence/seed_checks.h"
#include "correspondence/start_screen.h"
#include "layout/feature_selection.h"

namespace metamorph {
namespace {

/// Per full source vertex the target vertex. On a mesh that is its own proxy, the map itself;
/// else the images of the source vertex's 4 nearest proxy vertices, averaged with inverse
/// distance weights and snapped to the nearest full target vertex: the full map then varies as
/// smoothly as the surface (a nearest-proxy-vertex map would send a whole neighbourhood onto
/// one point and turn the triangles between such neighbourhoods over).
std::vector<int> dense_map(const TriangleMesh& source, const TriangleMesh& target,
                           const SpectralShape& src, const SpectralShape& tgt,
                           const std::vector<int>& proxy_map, bool smooth = true) {
  const std::size_t n = source.positions.size();
  if (!smooth || src.proxy.mesh.num_vertices() == source.num_vertices()) {
    std::vector<int> out(n);
    for (std::size_t v = 0; v < n; ++v) out[v] = tgt.proxy.full_of[proxy_map[src.proxy.of_full[v]]];
    return out;
  }
  constexpr int k = 4;
  const std::vector<int> near = nearest_points(src.proxy.mesh.positions, source.positions, k);
  std::vector<Vec3> images(n);
  for (std::size_t v = 0; v < n; ++v) {
    Vec3 sum = Vec3::Zero();
    double weights = 0.0;
    for (int j = 0; j < k; ++j) {
      const int p = near[v * k + j];
      const double w =
          1.0 / std::max(1e-12, (src.proxy.mesh.positions[p] - source.positions[v]).norm());
      sum += w * tgt.proxy.mesh.positions[proxy_map[p]];
      weights += w;
    }
    images[v] = sum / weights;
  }
  return nearest_points(target.positions, images);
}

/// Tip assignments: unary = how unlike the two tips' prominence (average geodesic distance,
/// diameter units) is, plus how far the prior map puts one from the other (weighted by the
/// prior's own confidence: a poor map should not decide).
std::vector<TipAssignment> tip_assignments(const SpectralShape& src, const SpectralShape& tgt,
                                           const std::vector<int>& prior, double prior_weight,
                                           const TipMatchingOptions& options) {
  const Extremities& se = src.extremities;
  const Extremities& te = tgt.extremities;
  std::vector<std::vector<double>> unary, source_between, target_between;
  for (std::size_t i = 0; i < se.tips.size(); ++i) {
    const std::vector<double> d = geodesic_distances(tgt.graph, prior[se.tips[i]]);
    std::vector<double> row, between;
    for (int t : te.tips)
      row.push_back(std::abs(se.average[se.tips[i]] - te.average[t]) +
                    prior_weight * d[t] / te.diameter);
    for (int s : se.tips) between.push_back(se.from_tip[i][s]);
    unary.push_back(row);
    source_between.push_back(between);
  }
  for (std::size_t j = 0; j < te.tips.size(); ++j) {
    std::vector<double> between;
    for (int t : te.tips) between.push_back(te.from_tip[j][t]);
    target_between.push_back(between);
  }
  return match_tips(unary, source_between, target_between, options);
}

std::vector<std::array<int, 2>> tip_seeds(const SpectralShape& src, const SpectralShape& tgt,
                                          const TipAssignment& a) {
  std::vector<std::array<int, 2>> out;
  for (std::size_t i = 0; i < a.target_of.size(); ++i)
    if (a.target_of[i] >= 0)
      out.push_back({src.extremities.tips[i], tgt.extremities.tips[a.target_of[i]]});
  return out;
}

/// The matched tips of `a` that `map` does not send onto *another* target tip (farther than a
/// tip radius from their partner, within one of another tip): per such tip its index in the
/// source's tips and the (source, target) proxy vertices. The map that an assignment seeded can
/// put a swapped pair of hooves right (ZoomOut, the refinement), and the assignment's pair would
/// then contradict it (bull -> cow: hind hooves swapped as corners, right in the map). A tip the
/// map sends onto no tip keeps its partner: tips are parts that correspond (tips_kept), and a
/// map that puts a tail on a rump is wrong there, not the assignment (bull -> cow's tail).
std::vector<std::pair<int, std::array<int, 2>>> agreeing_tips(const SpectralShape& src,
                                                              const SpectralShape& tgt,
                                                              const TipAssignment& a,
                                                              const std::vector<int>& map,
                                                              double radius) {
  const double target_radius = radius / src.extremities.diameter * tgt.extremities.diameter;
  std::vector<std::pair<int, std::array<int, 2>>> out;
  for (std::size_t i = 0; i < a.target_of.size(); ++i) {
    if (a.target_of[i] < 0) continue;
    const int s = src.extremities.tips[i];
    const int partner = tgt.extremities.tips[a.target_of[i]];
    std::vector<int> others = {partner};
    for (int t : tgt.extremities.tips)
      if (t != partner) others.push_back(t);
    const std::vector<double> d = geodesic_distances_to(tgt.graph, map[s], others);
    const bool onto_another =
        d[0] > target_radius &&
        std::any_of(d.begin() + 1, d.end(), [&](double x) { return x < target_radius; });
    if (!onto_another) out.push_back({static_cast<int>(i), {s, partner}});
  }
  return out;
}

/// The target's tips other than `tip`.
std::vector<int> rivals_of(const SpectralShape& tgt, int tip) {
  std::vector<int> out;
  for (int t : tgt.extremities.tips)
    if (t != tip) out.push_back(t);
  return out;
}

/// Whether source proxy vertex `s` is within `radius` of a user seed (the seed is that feature).
bool near_a_seed(const SpectralShape& src, const std::vector<std::array<int, 2>>& seeds, int s,
                 double radius) {
  return std::any_of(seeds.begin(), seeds.end(), [&](const std::array<int, 2>& seed) {
    return geodesic_distances(src.graph, seed[0], radius)[s] < radius;
  });
}

/// The agreeing tips (above) as features, except those next to a user seed (the seed is that
/// feature); the others are left to add_dense_tip_features.
void add_tip_features(const SpectralShape& src, const SpectralShape& tgt, const TipAssignment& a,
                      const std::vector<int>& map, const std::vector<std::array<int, 2>>& seeds,
                      double radius, const TipMatchingOptions& options,
                      std::vector<FeatureMatch>& features) {
  for (const auto& [i, pair] : agreeing_tips(src, tgt, a, map, radius)) {
    if (near_a_seed(src, seeds, pair[0], radius)) continue;
    features.push_back({src.proxy.full_of[pair[0]], tgt.proxy.full_of[pair[1]],
                        std::clamp(1.0 - a.cost_of[i] / (2.0 * options.unmatched_cost), 0.0, 1.0),
                        "extremity " + std::to_string(i + 1)});
  }
}

/// The source tips no assignment matched, sent by the dense map: features that agree with
/// the map, used after the matched ones (a layout needs at least four), unless their image is
/// within a tip radius of a feature already there.
void add_dense_tip_features(const SpectralShape& src, const SpectralShape& tgt,
                            const std::vector<int>& map, double radius,
                            std::vector<FeatureMatch>& features) {
  for (std::size_t i = 0; i < src.extremities.tips.size(); ++i) {
    const int s = src.extremities.tips[i];
    const int image = map[s];
    const std::vector<double> ds = geodesic_distances(src.graph, s, radius);
    const std::vector<double> dt = geodesic_distances(tgt.graph, image, radius);
    const bool taken = std::any_of(features.begin(), features.end(), [&](const FeatureMatch& f) {
      return ds[src.proxy.of_full[f.source]] < radius || dt[tgt.proxy.of_full[f.target]] < radius;
    });
    if (taken) continue;
    features.push_back({src.proxy.full_of[s], tgt.proxy.full_of[image], 0.5,
                        "extremity " + std::to_string(i + 1) + " (dense map)"});
  }
}

/// The candidates: from the descriptors alone, from the best rigid starts, and seeded by the
/// best tip assignments (`assignment_of`: per candidate its assignment, or -1).
/// With bilateral cues on both shapes (`cues`, else null) their rigid start is one more candidate
/// and every candidate gets its cue error (how far it sends the patches from the patches).
std::vector<Candidate> all_candidates(const MapContext& ctx, const std::vector<ExtrinsicFit>& fits,
                                      const std::vector<ExtrinsicFit>& symmetric,
                                      const BilateralCues* cues,
                                      const CorrespondenceOptions& options,
                                      std::vector<TipAssignment>& assignments,
                                      std::vector<int>& assignment_of) {
  std::vector<Candidate> candidates;
  if (cues)
    candidates.push_back(anchored_candidate(
        ctx,
        fit_applied_to(bilateral_fit(cues[0], cues[1]), ctx.src.proxy.mesh, ctx.tgt.proxy.mesh),
        options.cue_weight, "bilateral cues (cheeks) + ZoomOut"));
  // The best few rigid starts, refined intrinsically: the geodesic distortion, not the
  // extrinsic fit, chooses among them (a head's face and back fit a sphere alike).
  // The first `extrinsic_starts` are the fit's best, the rest the screen's (find_correspondence).
  for (std::size_t f = 0; f < fits.size(); ++f) {
    candidates.push_back(
        extrinsic_candidate(ctx, fits[f], "extrinsic fit " + std::to_string(f + 1) + " + ZoomOut"));
    candidates.back().screened = static_cast<int>(f) >= options.extrinsic_starts;
  }
  // Every start (the fit's own and the screened) brought on by affine ICP, kept only when the
  // target is then an affine image of the source to within the snap (a stretched copy, where
  // ZoomOut drifts: the basis is not kept by a stretch). Elsewhere ZoomOut's map is what the
  // stage trusts: kept always, such maps won on distortion where they were wrong (max-planck ->
  // venus 0.097 -> 0.440, horse -> camel 0.040 -> 0.098; docs/correspondence.md, "Stretched
  // copies").
  for (std::size_t f = 0; f < fits.size(); ++f) {
    std::optional<Candidate> aligned =
        aligned_candidate(ctx, fits[f], "extrinsic fit " + std::to_string(f + 1) + " (aligned)");
    if (aligned) candidates.push_back(std::move(*aligned));
  }
  for (std::size_t f = 0; f < symmetric.size(); ++f)
    candidates.push_back(extrinsic_candidate(
        ctx, symmetric[f], "symmetry-plane fit " + std::to_string(f + 1) + " + ZoomOut"));
  finish_candidates(ctx, candidates);  // staged ZoomOut: the first batch's maps and scores
  auto mark = [&](std::size_t from) {
    for (std::size_t c = from; cues && c < candidates.size(); ++c)
      candidates[c].cue_error =
          bilateral_cue_error(candidates[c].map, ctx.tgt.proxy.mesh, cues[0], cues[1]);
  };
  mark(0);
  const std::size_t before_tips = candidates.size();
  const std::vector<const Candidate*> prior_ranked = rank(candidates, ctx.affine_floor);
  const Candidate& prior = prior_ranked.empty() ? candidates[0] : *prior_ranked[0];
  // Candidates seeded by the best tip assignments: the mirrored assignment seeds a map that
  // turns triangles over and is never chosen.
  // The prior weighs by its own confidence (what tip_assignments says and, until 2026-12-16,
  // did not do): a rigid start that is wrong on the hind legs (bull -> cow, confidence 0.2)
  // otherwise steers the tips onto its own mistake, and the pair taken the other way round,
  // whose prior is right, is matched differently (docs/correspondence.md, "Round 4").
  assignments = tip_assignments(ctx.src, ctx.tgt, prior.map, map_confidence(prior), options.tips);
  assignment_of.assign(candidates.size(), -1);
  for (std::size_t a = 0; a < assignments.size(); ++a) {
    candidates.push_back(
        seeded_candidate(ctx, tip_seeds(ctx.src, ctx.tgt, assignments[a]), 1.0,
                         "extremities " + std::to_string(a + 1) + " + functional map + ZoomOut"));
    assignment_of.push_back(static_cast<int>(a));
  }
  finish_candidates(ctx, candidates);
  mark(before_tips);
  return candidates;
}

/// The features (the user's seeds, the best map's tips, the other tips through the map, at
/// least four) and the dense-map samples away from them.
void add_features(const SpectralShape& src, const SpectralShape& tgt,
                  const std::vector<int>& best_map, const TipAssignment* seeding,
                  const std::vector<std::array<int, 2>>& seeds,
                  const CorrespondenceOptions& options, Correspondence& out) {
  for (std::size_t i = 0; i < options.seeds.size(); ++i)
    out.features.push_back({options.seeds[i].source, options.seeds[i].target, 1.0,
                            "your pair " + std::to_string(i + 1)});
  // The best map's own tips: those of the assignment that seeded it, else the tips matched
  // near its images.
  const double radius = options.shape.extremities.tip_radius * src.extremities.diameter;
  if (seeding) {
    add_tip_features(src, tgt, *seeding, best_map, seeds, radius, options.tips, out.features);
  } else {
    const auto own = tip_assignments(src, tgt, best_map, 1.0, options.tips);
    if (!own.empty())
      add_tip_features(src, tgt, own[0], best_map, seeds, radius, options.tips, out.features);
  }
  add_dense_tip_features(src, tgt, best_map, radius, out.features);
  for (std::size_t i = 0; i < src.extremities.samples.size(); ++i) {
    const int s = src.extremities.samples[i];
    const std::vector<double> ds = geodesic_distances(src.graph, s, radius);
    const bool near_feature = std::any_of(
        out.features.begin(), out.features.end(),
        [&](const FeatureMatch& f) { return ds[src.proxy.of_full[f.source]] < radius; });
    if (!near_feature)
      out.samples.push_back({src.proxy.full_of[s], tgt.proxy.full_of[best_map[s]], out.confidence,
                             "dense map sample " + std::to_string(i + 1)});
  }
  // A layout needs four features: a round shape with few tips takes dense-map samples.
  while (out.features.size() < 4 && !out.samples.empty()) {
    out.features.push_back(out.samples.front());
    out.samples.erase(out.samples.begin());
  }
}

/// The two shapes' spectra (in parallel), their wave kernels, and the bilateral cues when asked.
struct ShapePair {
  SpectralShape shape[2];
  BilateralCues cues[2];
};

ShapePair make_shape_pair(const TriangleMesh& source, const TriangleMesh& target,
                          const CorrespondenceOptions& options) {
  ShapePair out;
  SpectralShapeOptions shape_options = options.shape;
  // The bilateral cues need the mirror planes; the user's seeds, when given, decide instead.
  const bool use_cues = options.bilateral && options.seeds.empty();
  shape_options.mirror_plane = options.symmetry || use_cues;
  parallel_for(2, options.threads, [&](std::size_t i) {
    out.shape[i] = make_spectral_shape(i == 0 ? source : target, shape_options);
    if (use_cues)
      out.cues[i] = bilateral_cues(out.shape[i].proxy.mesh, out.shape[i].mass,
                                   out.shape[i].symmetry, out.shape[i].surface, options.cues);
  });
  add_wave_kernels(out.shape[0], out.shape[1], options.shape.wave_kernel);
  return out;
}

/// What the result reports of the two shapes (their mirror planes and cues).
Correspondence shapes_report(const ShapePair& shapes) {
  Correspondence out;
  out.source_symmetric = shapes.shape[0].symmetry.symmetric;
  out.target_symmetric = shapes.shape[1].symmetry.symmetric;
  out.source_symmetry_residual = shapes.shape[0].symmetry.residual;
  out.target_symmetry_residual = shapes.shape[1].symmetry.residual;
  out.cues = shapes.cues[0].found && shapes.cues[1].found;
  out.source_cues = shapes.cues[0];
  out.target_cues = shapes.cues[1];
  return out;
}

/// The extrinsic fits the candidates start from, on the full meshes (their vertices spread with
/// the area; the proxies' gather where the shape has detail and would pull the fit there). All 24
/// rigid starts, best extrinsic residual first: the first `extrinsic_starts`, and the
/// `intrinsic_starts` of least geodesic distortion (screened before their affine ICP) that the
/// screen rates above all of the fit's own: where the extrinsic residual and the distortion
/// agree nothing more is refined.
std::vector<ExtrinsicFit> candidate_fits(const TriangleMesh& source, const TriangleMesh& target,
                                         const MapContext& ctx,
                                         const CorrespondenceOptions& options) {
  const std::vector<RigidStart> starts = rigid_starts(source, target);
  std::vector<int> chosen;
  for (int f = 0; f < options.extrinsic_starts && f < int(starts.size()); ++f) chosen.push_back(f);
  if (options.intrinsic_starts > 0) {
    const std::vector<int> better =
        zoomout_screened_starts(ctx, starts, options.extrinsic_starts, options.screen);
    for (std::size_t i = 0; i < better.size() && i < std::size_t(options.intrinsic_starts); ++i)
      chosen.push_back(better[i]);
  }
  std::vector<ExtrinsicFit> full_fits;
  for (int f : chosen) full_fits.push_back(refined_fit(source, target, starts[f]));
  return full_fits;
}

/// Two mirror-symmetric shapes (options.symmetry): starts that put the symmetry planes on each
/// other, on the proxies.
std::vector<ExtrinsicFit> symmetric_plane_fits(const SpectralShape& src, const SpectralShape& tgt,
                                               const CorrespondenceOptions& options) {
  std::vector<ExtrinsicFit> symmetric;
  if (options.symmetry && src.symmetry.symmetric && tgt.symmetry.symmetric)
    for (const ExtrinsicFit& f :
         symmetric_fits(src.surface, src.symmetry, tgt.surface, tgt.symmetry,
                        options.symmetric_starts, options.symmetric))
      symmetric.push_back(fit_applied_to(f, src.proxy.mesh, tgt.proxy.mesh));
  return symmetric;
}

/// --candidates: every candidate's refinement and its scores beside its report.
void report_refinements(const TriangleMesh& source, const TriangleMesh& target,
                        const MapContext& ctx, const std::vector<Candidate>& candidates,
                        const std::vector<RefinedContender>& contenders,
                        const CorrespondenceOptions& options, Correspondence& out) {
  const SpectralShape& src = ctx.src;
  const SpectralShape& tgt = ctx.tgt;
  const std::vector<RefinedContender> refined = candidate_refinements(
      ctx, candidates, contenders, options.nonrigid, options.score_every_refinement);
  for (std::size_t i = 0; i < refined.size(); ++i) {
    if (refined[i].refined.map.empty()) continue;
    Correspondence::CandidateReport& r = out.candidates[i];
    r.refined_dense = dense_map(source, target, src, tgt, refined[i].refined.map, false);
    r.refined_residual = refined[i].score.residual;
    r.refined_strain = refined[i].score.strain;
    r.refined_displacement = refined[i].score.displacement;
  }
}

/// The pairs the stage has decided that pull the deformation: the user's seeds and, with
/// tip_landmarks, the tips that the map agrees with (those the features will keep), so a part's
/// tip lands on the tip it was matched to (a tail on the tail, not on the hock). `matched`: the
/// best candidate's own tip assignment, if it has one.
std::vector<Landmark> refinement_landmarks(const SpectralShape& src, const SpectralShape& tgt,
                                           const std::vector<std::array<int, 2>>& seeds,
                                           const TipAssignment* matched,
                                           const std::vector<int>& best_map,
                                           const CorrespondenceOptions& options) {
  std::vector<Landmark> landmarks;
  for (const auto& [from, to] : seeds) landmarks.push_back({from, to});
  if (!options.tip_landmarks) return landmarks;
  std::vector<TipAssignment> own;
  const TipAssignment* tips = matched;
  if (!tips) {
    own = tip_assignments(src, tgt, best_map, 1.0, options.tips);
    if (!own.empty()) tips = &own[0];
  }
  // A tip pulls once the deformed source tip is within a tip radius of its partner (in the
  // target's units; Euclidean, so at most that far along the surface).
  const double radius = options.shape.extremities.tip_radius * src.extremities.diameter;
  const double reach = options.shape.extremities.tip_radius * tgt.extremities.diameter;
  if (tips)
    for (const auto& [i, pair] : agreeing_tips(src, tgt, *tips, best_map, radius))
      if (!near_a_seed(src, seeds, pair[0], radius))
        landmarks.push_back({pair[0], pair[1], reach, rivals_of(tgt, pair[1])});
  return landmarks;
}

/// The runner-up: the best candidate that is a different map (a tenth of the diagonal apart on
/// average: the mirror, the head turned round), not one that converged alike; else the best
/// reflected one, for `metamorph pick` to offer; null when there is none.
const Candidate* runner_up_of(const SpectralShape& src, const SpectralShape& tgt,
                              const std::vector<Candidate>& candidates,
                              const std::vector<const Candidate*>& ranked, const Candidate* best) {
  for (const Candidate* c : ranked)
    if (c != best && map_difference(tgt, best->map, c->map, src.extremities.samples) > 0.1)
      return c;
  for (const Candidate& c : candidates)
    if (&c != best && c.flipped >= 0.5) return &c;
  return nullptr;
}

/// How far the best map is ahead of a different, valid runner-up (the confidence is halved when
/// it scores as well): 0 at the same distortion, 1/2 at the edge of the ranking's noise band (the
/// runner-up still alike: unsure), 1 from twice the band. Until 2026-12-16 the band here was 10 %
/// of the distortion without the ranking's floor of 0.01: a stretched copy's wrong map (0.035)
/// was called sure against a different map at 0.041, which the ranking itself called alike. A
/// map that is affine to within the snap (a stretched copy) was chosen by that: then the
/// runner-up is alike only when it is alike by both measures, as affine (within the floor) and
/// as distorting (within the noise): either one separates them.
double runner_margin(const Candidate& best, const Candidate* runner, bool affine_copy,
                     double snap_floor) {
  if (!runner || runner->flipped >= 0.5) return 1.0;
  double margin = std::clamp(
      (runner->distortion - best.distortion) / (2.0 * distortion_noise(best.distortion)), 0.0, 1.0);
  if (affine_copy)
    margin = std::max(
        margin, std::clamp((runner->affine_residual - best.affine_residual) / (2.0 * snap_floor),
                           0.0, 1.0));
  return margin;
}

/// Why a valid map is unsure ("" when it is not): a runner-up alike, geodesics that disagree,
/// or extremities sent onto no extremity (`parts_map`: where the surfaces alone put them).
std::string unsure_reason(const SpectralShape& src, const SpectralShape& tgt,
                          const std::vector<int>& parts_map, double margin, double confidence,
                          bool affine_copy, const CorrespondenceOptions& options) {
  if (margin < 0.5) return "two different candidate maps score alike";
  if (confidence < 0.1) return "the geodesic distances disagree (shapes far from isometric)";
  // (An affine copy's extremities are the same parts stretched, but a stretch moves the maxima
  // of the average geodesic distance: the test of parts is not for it.) Fewer than a third:
  // measured 0.17 on bunny -> horse (wrong), 0.40-0.86 on nine right or nearly right quadruped
  // pairs (docs/correspondence.md, "Honest about parts").
  if (const double kept = tips_kept(src, tgt, parts_map, options.shape.extremities.tip_radius);
      !affine_copy && kept < 1.0 / 3.0)
    return "the map sends " + std::to_string(int(std::lround(100.0 * (1.0 - kept)))) +
           " % of the extremities (feet, head, tail, ears) onto no extremity";
  return "";
}

}  // namespace

Correspondence find_correspondence(const TriangleMesh& source, const TriangleMesh& target,
                                   const CorrespondenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ShapePair shapes = make_shape_pair(source, target, options);
  const bool both_cues = shapes.cues[0].found && shapes.cues[1].found;
  const BilateralCues* cues = shapes.cues;
  const SpectralShape& src = shapes.shape[0];
  const SpectralShape& tgt = shapes.shape[1];
  std::vector<std::array<int, 2>> seeds;
  for (const VertexPair& p : options.seeds)
    seeds.push_back({src.proxy.of_full[p.source], tgt.proxy.of_full[p.target]});
  check_seed_distances(src, tgt, seeds, options);
  const MapContext ctx = map_context(src, tgt, seeds, options);
  std::vector<ExtrinsicFit> full_fits = candidate_fits(source, target, ctx, options);
  std::vector<ExtrinsicFit> fits;
  for (const ExtrinsicFit& f : full_fits)
    fits.push_back(fit_applied_to(f, src.proxy.mesh, tgt.proxy.mesh));
  const std::vector<ExtrinsicFit> symmetric = symmetric_plane_fits(src, tgt, options);

  std::vector<TipAssignment> assignments;
  std::vector<int> assignment_of;
  const std::vector<Candidate> candidates = all_candidates(
      ctx, fits, symmetric, both_cues ? cues : nullptr, options, assignments, assignment_of);
  const double snap_floor = ctx.affine_floor;
  const std::vector<const Candidate*> ranked = rank(candidates, snap_floor);
  const SeedsVerdict seeds_verdict = judge_seeds(seeds, ranked, ctx, source, target, options);
  Correspondence out = shapes_report(shapes);
  if (options.report_candidates)
    for (const Candidate& c : candidates) {
      out.candidates.push_back({c.method, c.flipped, c.distortion, c.descriptor_error,
                                c.rigid_residual, c.affine_residual, c.cue_error, -1, -1, -1,
                                dense_map(source, target, src, tgt, c.map, false)});
      out.candidates.back().stage_distortion = c.stage_distortion;
      out.candidates.back().basis = static_cast<int>(c.fmap.rows());
    }
  out.extrinsic_fit = std::move(full_fits.front());
  // With every candidate a reflection (nothing orientation-preserving fits), the least turned
  // one, flagged unsure below.
  const Candidate* best = ranked.empty()
                              ? &*std::min_element(candidates.begin(), candidates.end(),
                                                   [](const Candidate& a, const Candidate& b) {
                                                     return a.flipped < b.flipped;
                                                   })
                              : ranked[0];
  // Near-ties of a map and its turned twin: each refined, the one the deformation fits best wins
  // (refined_choice.h). Not with seeds (they decide) nor for an affine copy (its residual does).
  std::vector<RefinedContender> contenders;
  if (options.refine && options.refined_choice && !ranked.empty() && seeds.empty() &&
      ranked[0]->affine_residual > snap_floor) {
    contenders = refined_contenders(ctx, ranked, {}, options.nonrigid, options.refined);
    best = contenders[0].candidate;
  }
  if (options.report_candidates)
    report_refinements(source, target, ctx, candidates, contenders, options, out);
  // The runner-up at the samples' resolution (it is shown, not used).
  auto full_map = [&](const Candidate& c) {
    return dense_map(source, target, src, tgt, c.map, false);
  };
  std::vector<int> best_map =
      contenders.empty() ? candidate_point_map(ctx, *best) : std::move(contenders[0].start_map);
  out.method = best->method;
  // The deformation keeps the orientation by construction (a rotation, then a smooth field);
  // a refined map that turns the surface over all the same is not taken.
  const int index = static_cast<int>(best - candidates.data());
  // The map whose parts the extremities test reads: the refinement's landmarks put their tips
  // onto tips by construction, so the test reads where the surfaces alone put them.
  std::vector<int> parts_map = best_map;
  if (options.refine && !ranked.empty()) {
    const std::vector<Landmark> landmarks = refinement_landmarks(
        src, tgt, seeds, assignment_of[index] >= 0 ? &assignments[assignment_of[index]] : nullptr,
        best_map, options);
    // The winner of the refined choice was refined already, without landmarks.
    RefinedMap refined = contenders.size() > 1 && landmarks.empty()
                             ? std::move(contenders[0].refined)
                             : refine_nonrigid(src, tgt, best_map, landmarks, options.nonrigid);
    if (flipped_fraction(src.proxy.mesh, tgt.proxy.mesh, refined.map) < 0.5) {
      best_map = std::move(refined.map);
      parts_map = std::move(refined.unpulled);
      out.method += " + non-rigid ICP";
    }
  }
  out.dense = dense_map(source, target, src, tgt, best_map);
  const Candidate* runner = runner_up_of(src, tgt, candidates, ranked, best);
  if (runner) {
    out.runner_up_method = runner->method;
    out.runner_up = full_map(*runner);
    out.runner_up_confidence = map_confidence(*runner);
  }
  const bool affine_copy = !ranked.empty() && best->affine_residual <= snap_floor;
  const double margin = runner_margin(*best, runner, affine_copy, snap_floor);
  // The map's own quality is read on the map returned, after the refinement: the spectral map
  // of a thin-legged pair turns many triangles over that the deformation puts right (camel ->
  // bull: 0.48 of them before, 0.13 after), and a confidence of the map not returned said
  // "unsure" of a right one.
  Candidate returned = *best;
  if (!ranked.empty()) {
    returned.flipped = flipped_fraction(src.proxy.mesh, tgt.proxy.mesh, best_map);
    returned.distortion = geodesic_distortion(src, tgt, best_map);
  }
  out.confidence = map_confidence(returned) * (0.5 + 0.5 * margin);
  add_features(src, tgt, best_map,
               assignment_of[index] >= 0 ? &assignments[assignment_of[index]] : nullptr, seeds,
               options, out);
  if (seeds_verdict == SeedsVerdict::seeds_moved) {
    out.unsure = true;
    out.reason = moved_seeds_reason(options);
  } else if (ranked.empty()) {
    out.unsure = out.reflected = true;
    out.reason = "every candidate map turns the surface over (a reflection)";
  } else {
    out.reason = unsure_reason(src, tgt, parts_map, margin, out.confidence, affine_copy, options);
    out.unsure = !out.reason.empty();
  }
  out.seconds = seconds_since(start);
  return out;
}

std::vector<VertexPair> feature_pairs(const Correspondence& correspondence) {
  std::vector<VertexPair> out;
  for (const FeatureMatch& f : correspondence.features) {
    const bool used = std::any_of(out.begin(), out.end(), [&](const VertexPair& p) {
      return p.source == f.source || p.target == f.target;
    });
    if (!used) out.push_back({f.source, f.target});
  }
  return out;
}

std::vector<VertexPair> runner_up_pairs(const Correspondence& correspondence) {
  std::vector<VertexPair> out;
  if (correspondence.runner_up.empty()) return out;
  for (const VertexPair& p : feature_pairs(correspondence)) {
    const int image = correspondence.runner_up[p.source];
    if (std::none_of(out.begin(), out.end(),
                     [&](const VertexPair& q) { return q.target == image; }))
      out.push_back({p.source, image});
  }
  return out;
}

}  // namespace metamorph
