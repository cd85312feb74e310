#include "correspondence/correspondence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"
#include "core/parallel.h"
#include "correspondence/functional_map.h"
#include "correspondence/map_orientation.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/orientation_operator.h"
#include "layout/feature_selection.h"

namespace metamorph {
namespace {

/// One candidate map on the proxies.
struct Candidate {
  std::string method;
  Eigen::MatrixXd fmap;       ///< the functional map after ZoomOut
  std::vector<int> map;       ///< source proxy vertex -> target proxy vertex
  double flipped = 0.5;       ///< fraction of turned-over image triangles
  double distortion = 1.0;    ///< mean geodesic disagreement between samples (/ diameter)
  double extrinsic = 0.0;     ///< mean aligned distance to the image (tie-breaker)
  double seed_error = 0.0;    ///< mean distance of the seeds' images to their partners
};

/// Heat kernel columns k_t(p, .) at the seed vertices, three time scales around the spectrum's
/// middle: landmark descriptors that every candidate must preserve.
Eigen::MatrixXd seed_descriptors(const SpectralShape& shape, const std::vector<int>& seeds,
                                 double lambda_mid) {
  const Spectrum& s = shape.spectrum;
  Eigen::MatrixXd out(s.vectors.rows(), 3 * seeds.size());
  int column = 0;
  for (int seed : seeds)
    for (double scale : {0.5, 2.0, 8.0}) {
      const Eigen::VectorXd w = (-(scale / lambda_mid) * s.values.array()).exp().matrix();
      Eigen::VectorXd c = s.vectors * w.cwiseProduct(s.vectors.row(seed).transpose());
      out.col(column++) = c / std::max(1e-300, std::sqrt(c.cwiseProduct(c).dot(shape.mass)));
    }
  return out;
}

/// What every candidate map shares: the two shapes, the fit, the basis sizes, the samples and
/// the orientation operators.
struct MapContext {
  const SpectralShape& src;
  const SpectralShape& tgt;
  const ExtrinsicFit& fit;
  std::vector<std::array<int, 2>> user_seeds;  ///< proxy vertices
  int k = 20;
  ZoomOutOptions zoom;
  std::vector<int> source_rows, target_rows;  ///< every source vertex, the target samples
  std::vector<Eigen::MatrixXd> source_operators, target_operators;
};

MapContext map_context(const SpectralShape& src, const SpectralShape& tgt, const ExtrinsicFit& fit,
                       std::vector<std::array<int, 2>> user_seeds,
                       const CorrespondenceOptions& options) {
  MapContext ctx{src, tgt, fit, std::move(user_seeds), 0, options.zoomout, {}, {}, {}, {}};
  const int n_eig = std::min<int>(src.spectrum.values.size(), tgt.spectrum.values.size());
  ctx.k = std::min(options.initial_basis, n_eig);
  ctx.zoom.final_size = std::min(ctx.zoom.final_size, n_eig);
  ctx.source_rows.resize(src.spectrum.vectors.rows());
  for (std::size_t v = 0; v < ctx.source_rows.size(); ++v) ctx.source_rows[v] = static_cast<int>(v);
  ctx.target_rows = sample_rows(tgt.spectrum.vectors.rows(), ctx.zoom.target_samples);
  // Orientation operators of every tenth energy (they vary slowly with the energy).
  for (Eigen::Index e = 5; e < src.descriptors.cols(); e += 10) {
    ctx.source_operators.push_back(orientation_operator(
        src.proxy.mesh, src.spectrum.vectors.leftCols(ctx.k), src.descriptors.col(e)));
    ctx.target_operators.push_back(orientation_operator(
        tgt.proxy.mesh, tgt.spectrum.vectors.leftCols(ctx.k), tgt.descriptors.col(e)));
  }
  return ctx;
}

/// The functional map terms: wave kernel signatures and, for seeds, landmark heat kernels that
/// weigh as much as all the wave kernel energies together.
FunctionalMapTerms map_terms(const MapContext& ctx, const std::vector<std::array<int, 2>>& seeds) {
  std::vector<int> ss, ts;
  for (const auto& [s, t] : seeds) ss.push_back(s), ts.push_back(t);
  // One time scale for both shapes (unit area): the geometric middle of the shared range.
  const auto [lo, hi] = common_log_range(ctx.src.spectrum, ctx.tgt.spectrum);
  const double lambda_mid = std::exp(0.5 * (lo + hi));
  const Eigen::MatrixXd src_seed = seed_descriptors(ctx.src, ss, lambda_mid);
  const Eigen::MatrixXd tgt_seed = seed_descriptors(ctx.tgt, ts, lambda_mid);
  const int k = ctx.k;
  auto project = [k](const SpectralShape& s, const Eigen::MatrixXd& f) {
    return Eigen::MatrixXd(s.spectrum.vectors.leftCols(k).transpose() * s.mass.asDiagonal() * f);
  };
  const double seed_weight =
      src_seed.cols() ? std::sqrt(double(ctx.src.descriptors.cols()) / src_seed.cols()) : 0.0;
  Eigen::MatrixXd fs(ctx.src.descriptors.rows(), ctx.src.descriptors.cols() + src_seed.cols());
  fs << ctx.src.descriptors, seed_weight * src_seed;
  Eigen::MatrixXd ft(ctx.tgt.descriptors.rows(), ctx.tgt.descriptors.cols() + tgt_seed.cols());
  ft << ctx.tgt.descriptors, seed_weight * tgt_seed;
  FunctionalMapTerms terms;
  terms.source_descriptors = project(ctx.src, fs);
  terms.target_descriptors = project(ctx.tgt, ft);
  terms.source_values = ctx.src.spectrum.values.head(k);
  terms.target_values = ctx.tgt.spectrum.values.head(k);
  terms.source_operators = ctx.source_operators;
  terms.target_operators = ctx.target_operators;
  return terms;
}

/// Mean |d_s(a, b) - d_t(T a, T b)| over the farthest-point samples of the source.
double geodesic_distortion(const SpectralShape& src, const SpectralShape& tgt,
                           const std::vector<int>& map) {
  const std::vector<int>& samples = src.extremities.samples;
  std::vector<std::vector<double>> image_distances;
  for (int s : samples) {
    std::vector<double> d = geodesic_distances(tgt.graph, map[s]);
    for (double& x : d) x /= tgt.extremities.diameter;
    image_distances.push_back(std::move(d));
  }
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    for (std::size_t j = i + 1; j < samples.size(); ++j, ++count)
      sum += std::abs(src.extremities.from_sample[i][samples[j]] -
                      image_distances[i][map[samples[j]]]);
  return count ? sum / count : 0.0;
}

void evaluate(Candidate& c, const SpectralShape& src, const SpectralShape& tgt,
              const ExtrinsicFit& fit, const std::vector<std::array<int, 2>>& seeds) {
  c.flipped = flipped_fraction(src.proxy.mesh, tgt.proxy.mesh, c.map);
  c.distortion = geodesic_distortion(src, tgt, c.map);
  double sum = 0.0;
  for (std::size_t v = 0; v < c.map.size(); ++v)
    sum += (fit.source[v] - fit.target[c.map[v]]).norm();
  c.extrinsic = sum / std::max<std::size_t>(1, c.map.size());
  c.seed_error = 0.0;
  for (const auto& [s, t] : seeds)
    c.seed_error += geodesic_distances(tgt.graph, c.map[s])[t] / tgt.extremities.diameter;
  if (!seeds.empty()) c.seed_error /= static_cast<double>(seeds.size());
}

/// Two seeds contradict when one side has them at (nearly) the same place, 3 % of the
/// diameter or one edge, and the other far apart, a third of it: no continuous map does that. Distances
/// alone cannot say more (the shared horse's tail touches its hock: 8 % apart, while the cow's
/// tail and hoof are 73 % apart).
void check_seed_distances(const SpectralShape& src, const SpectralShape& tgt,
                          const std::vector<std::array<int, 2>>& seeds,
                          const CorrespondenceOptions& options) {
  const double near = 0.03, far = 1.0 / 3.0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::vector<double> ds = geodesic_distances(src.graph, seeds[i][0]);
    const std::vector<double> dt = geodesic_distances(tgt.graph, seeds[i][1]);
    for (std::size_t j = i + 1; j < seeds.size(); ++j) {
      const double a = ds[seeds[j][0]] / src.extremities.diameter;
      const double b = dt[seeds[j][1]] / tgt.extremities.diameter;
      auto adjacent = [](const SpectralShape& shape, int u, int v) {
        const EdgeGraph& g = shape.graph;
        return u == v || std::count(g.neighbours.begin() + g.offsets[u],
                                    g.neighbours.begin() + g.offsets[u + 1], v) > 0;
      };
      const bool source_near = a < near || adjacent(src, seeds[i][0], seeds[j][0]);
      const bool target_near = b < near || adjacent(tgt, seeds[i][1], seeds[j][1]);
      if ((source_near && b > far) || (target_near && a > far))
        throw InputError(options.seeds_file,
                         describe_pair(int(i), options.seeds[i]) + " and " +
                             describe_pair(int(j), options.seeds[j]) +
                             " contradict each other: side by side on the " +
                             (source_near ? "source" : "target") + ", far apart on the " +
                             (source_near ? "target" : "source"));
    }
  }
}

/// ZoomOut from `initial`, the map on every source vertex (images among the target samples:
/// the full-resolution map is made for the winner and the runner-up only), and its scores.
Candidate refined_candidate(const MapContext& ctx, const Eigen::MatrixXd& initial,
                            std::string method) {
  Candidate c;
  c.method = std::move(method);
  c.fmap = zoomout(initial, ctx.src.spectrum.vectors, ctx.src.mass, ctx.tgt.spectrum.vectors,
                   ctx.zoom);
  c.map = pointwise_map(ctx.src.spectrum.vectors, ctx.source_rows, ctx.tgt.spectrum.vectors,
                        ctx.target_rows, c.fmap);
  evaluate(c, ctx.src, ctx.tgt, ctx.fit, ctx.user_seeds);
  return c;
}

/// A functional map from the descriptors (and the seeds: the user's and `more`), refined.
Candidate seeded_candidate(const MapContext& ctx, const std::vector<std::array<int, 2>>& more,
                           double orientation_sign, std::string method) {
  std::vector<std::array<int, 2>> seeds = ctx.user_seeds;
  seeds.insert(seeds.end(), more.begin(), more.end());
  FunctionalMapOptions fm;
  fm.orientation_sign = orientation_sign;
  return refined_candidate(ctx, estimate_functional_map(map_terms(ctx, seeds), fm),
                           std::move(method));
}

/// An extrinsic fit as a start: nearest aligned target vertex, its functional map, refined.
Candidate extrinsic_candidate(const MapContext& ctx, const ExtrinsicFit& start, std::string method) {
  const std::vector<int> nearest = nearest_points(start.target, start.source);
  return refined_candidate(ctx,
                           functional_map_of(nearest, ctx.src.spectrum.vectors, ctx.src.mass,
                                             ctx.tgt.spectrum.vectors, ctx.k),
                           std::move(method));
}

/// Valid candidates (not reflections) by geodesic distortion; within 10 % of each other the
/// extrinsic fit decides. Seeds, when given, are a hard preference: the candidates that keep
/// them (image within a tenth of the diameter) come first.
std::vector<const Candidate*> rank(const std::vector<Candidate>& candidates) {
  std::vector<const Candidate*> valid;
  for (const Candidate& c : candidates)
    if (c.flipped < 0.5) valid.push_back(&c);
  std::sort(valid.begin(), valid.end(), [](const Candidate* a, const Candidate* b) {
    const bool ka = a->seed_error < 0.1, kb = b->seed_error < 0.1;
    if (ka != kb) return ka;
    const double lo = std::min(a->distortion, b->distortion);
    if (std::abs(a->distortion - b->distortion) > 0.1 * lo) return a->distortion < b->distortion;
    return a->extrinsic < b->extrinsic;
  });
  return valid;
}

/// Confidence of one map: 1 at no geodesic distortion, 1/e at a tenth of the diameter, 0 for
/// a map that turns half of the triangles over.
double map_confidence(const Candidate& c) {
  return std::exp(-c.distortion / 0.1) * std::clamp(1.0 - 2.0 * c.flipped, 0.0, 1.0);
}

/// Mean distance between the images of two maps at the samples, relative to the target's
/// bounding-box diagonal.
double map_difference(const SpectralShape& tgt, const std::vector<int>& a,
                      const std::vector<int>& b, const std::vector<int>& samples) {
  const std::vector<Vec3>& p = tgt.proxy.mesh.positions;
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& x : p) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  double sum = 0.0;
  for (int s : samples) sum += (p[a[s]] - p[b[s]]).norm();
  return sum / std::max<std::size_t>(1, samples.size()) / std::max(1e-300, (hi - lo).norm());
}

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
      const double w = 1.0 / std::max(1e-12, (src.proxy.mesh.positions[p] - source.positions[v]).norm());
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

/// The matched tips as features, except those next to a user seed (the seed is that feature).
void add_tip_features(const SpectralShape& src, const SpectralShape& tgt, const TipAssignment& a,
                      const std::vector<std::array<int, 2>>& seeds, double radius,
                      const TipMatchingOptions& options, std::vector<FeatureMatch>& features) {
  for (std::size_t i = 0; i < a.target_of.size(); ++i) {
    if (a.target_of[i] < 0) continue;
    const int s = src.extremities.tips[i];
    bool near_seed = false;
    for (const auto& seed : seeds)
      near_seed = near_seed || geodesic_distances(src.graph, seed[0])[s] < radius;
    if (near_seed) continue;
    features.push_back({src.proxy.full_of[s],
                        tgt.proxy.full_of[tgt.extremities.tips[a.target_of[i]]],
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

void debug_print(const std::vector<Candidate>& candidates) {
  if (!std::getenv("METAMORPH_DEBUG_CORRESPONDENCE")) return;
  for (const Candidate& c : candidates)
    std::fprintf(stderr, "  candidate %s: flipped %.3f distortion %.4f extrinsic %.4f seeds %.3f\n",
                 c.method.c_str(), c.flipped, c.distortion, c.extrinsic, c.seed_error);
}

}  // namespace

Correspondence find_correspondence(const TriangleMesh& source, const TriangleMesh& target,
                                   const CorrespondenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SpectralShape shapes[2];
  parallel_for(2, options.threads, [&](std::size_t i) {
    shapes[i] = make_spectral_shape(i == 0 ? source : target, options.shape);
  });
  add_wave_kernels(shapes[0], shapes[1], options.shape.wave_kernel);
  const SpectralShape& src = shapes[0];
  const SpectralShape& tgt = shapes[1];
  std::vector<std::array<int, 2>> seeds;
  for (const VertexPair& p : options.seeds)
    seeds.push_back({src.proxy.of_full[p.source], tgt.proxy.of_full[p.target]});
  check_seed_distances(src, tgt, seeds, options);
  const std::vector<ExtrinsicFit> fits =
      extrinsic_fits(src.proxy.mesh, tgt.proxy.mesh, options.extrinsic_starts);
  const ExtrinsicFit& fit = fits.front();
  const MapContext ctx = map_context(src, tgt, fit, seeds, options);

  // Candidates from the descriptors alone (both orientations) and from the extrinsic fit.
  std::vector<Candidate> candidates;
  candidates.push_back(
      seeded_candidate(ctx, {}, 1.0, "functional map (orientation-preserving) + ZoomOut"));
  // The best few rigid starts, refined intrinsically: the geodesic distortion, not the
  // extrinsic fit, chooses among them (a head's face and back fit a sphere alike).
  for (std::size_t f = 0; f < fits.size(); ++f)
    candidates.push_back(extrinsic_candidate(ctx, fits[f], "extrinsic fit " + std::to_string(f + 1) + " + ZoomOut"));
  const std::vector<const Candidate*> prior_ranked = rank(candidates);
  const Candidate& prior = prior_ranked.empty() ? candidates[0] : *prior_ranked[0];
  // Candidates seeded by the best tip assignments: the mirrored assignment seeds a map that
  // turns triangles over and is never chosen.
  const std::vector<TipAssignment> assignments =
      tip_assignments(src, tgt, prior.map, 1.0, options.tips);
  std::vector<int> assignment_of(candidates.size(), -1);
  if (std::getenv("METAMORPH_DEBUG_CORRESPONDENCE")) {
    for (int t : src.extremities.tips) std::fprintf(stderr, " s%d", src.proxy.full_of[t]);
    std::fprintf(stderr, "\n");
    for (int t : tgt.extremities.tips) std::fprintf(stderr, " t%d", tgt.proxy.full_of[t]);
    std::fprintf(stderr, "\n");
    for (const TipAssignment& a : assignments) {
      std::fprintf(stderr, "  assignment cost %.3f:", a.cost);
      for (std::size_t i = 0; i < a.target_of.size(); ++i)
        if (a.target_of[i] >= 0)
          std::fprintf(stderr, " %d->%d", src.proxy.full_of[src.extremities.tips[i]],
                       tgt.proxy.full_of[tgt.extremities.tips[a.target_of[i]]]);
      std::fprintf(stderr, "\n");
    }
  }
  for (std::size_t a = 0; a < assignments.size(); ++a) {
    candidates.push_back(seeded_candidate(ctx, tip_seeds(src, tgt, assignments[a]), 1.0,
                                          "extremities " + std::to_string(a + 1) +
                                              " + functional map + ZoomOut"));
    assignment_of.push_back(static_cast<int>(a));
  }
  debug_print(candidates);
  const std::vector<const Candidate*> ranked = rank(candidates);
  if (!seeds.empty() && (ranked.empty() || ranked[0]->seed_error >= 0.1)) {
    std::string names;
    for (std::size_t i = 0; i < options.seeds.size(); ++i)
      names += (i ? ", " : "") + describe_pair(int(i), options.seeds[i]);
    throw InputError(options.seeds_file,
                     names + " ask for a mirrored (orientation-reversing) map or for one the " +
                         "shapes do not support; check left and right");
  }
  Correspondence out;
  // With every candidate a reflection (nothing orientation-preserving fits), the least turned
  // one, flagged unsure below.
  const Candidate* best = ranked.empty()
                              ? &*std::min_element(candidates.begin(), candidates.end(),
                                                   [](const Candidate& a, const Candidate& b) {
                                                     return a.flipped < b.flipped;
                                                   })
                              : ranked[0];
  if (const char* forced = std::getenv("METAMORPH_DEBUG_CANDIDATE")) best = &candidates[std::atoi(forced)];
  // The runner-up at the samples' resolution (it is shown, not used).
  auto full_map = [&](const Candidate& c) { return dense_map(source, target, src, tgt, c.map, false); };
  const std::vector<int> best_map =
      pointwise_map(src.spectrum.vectors, tgt.spectrum.vectors, best->fmap);
  out.method = best->method;
  out.dense = dense_map(source, target, src, tgt, best_map);
  // The runner-up is the best candidate that is a different map (a tenth of the diagonal
  // apart on average: the mirror, the head turned round), not one that converged alike.
  const Candidate* runner = nullptr;
  for (const Candidate* c : ranked)
    if (!runner && c != best && map_difference(tgt, best->map, c->map, src.extremities.samples) > 0.1)
      runner = c;
  if (!runner)  // else the best reflected one, for `metamorph pick` to offer
    for (const Candidate& c : candidates)
      if (!runner && &c != best && c.flipped >= 0.5) runner = &c;
  if (runner) {
    out.runner_up_method = runner->method;
    out.runner_up = full_map(*runner);
    out.runner_up_confidence = map_confidence(*runner);
  }
  // Confidence: the map's own quality, halved when a different, valid map scores as well.
  const double margin =
      runner && runner->flipped < 0.5
          ? std::clamp((runner->distortion - best->distortion) / (0.2 * best->distortion), 0.0, 1.0)
          : 1.0;
  out.confidence = map_confidence(*best) * (0.5 + 0.5 * margin);
  for (std::size_t i = 0; i < options.seeds.size(); ++i)
    out.features.push_back({options.seeds[i].source, options.seeds[i].target, 1.0,
                            "your pair " + std::to_string(i + 1)});
  // The best map's own tips: those of the assignment that seeded it, else the tips matched
  // near its images.
  const int index = static_cast<int>(best - candidates.data());
  const double radius = options.shape.extremities.tip_radius * src.extremities.diameter;
  if (assignment_of[index] >= 0) {
    add_tip_features(src, tgt, assignments[assignment_of[index]], seeds, radius, options.tips,
                     out.features);
  } else {
    const auto own = tip_assignments(src, tgt, best_map, 1.0, options.tips);
    if (!own.empty()) add_tip_features(src, tgt, own[0], seeds, radius, options.tips, out.features);
  }
  add_dense_tip_features(src, tgt, best_map, radius, out.features);
  for (std::size_t i = 0; i < src.extremities.samples.size(); ++i) {
    const int s = src.extremities.samples[i];
    const std::vector<double> ds = geodesic_distances(src.graph, s, radius);
    const bool near_feature = std::any_of(out.features.begin(), out.features.end(),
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
  if (ranked.empty()) {
    out.unsure = true;
    out.reason = "every candidate map turns the surface over (a reflection)";
  } else if (margin < 0.5) {
    out.unsure = true;
    out.reason = "two different candidate maps score alike";
  } else if (out.confidence < 0.1) {
    out.unsure = true;
    out.reason = "the geodesic distances disagree (shapes far from isometric)";
  }
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

}  // namespace metamorph
