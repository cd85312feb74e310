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
Eigen::MatrixXd seed_descriptors(const SpectralShape& shape, const std::vector<int>& seeds) {
  const Spectrum& s = shape.spectrum;
  const double lambda_mid = s.values[s.values.size() / 2];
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

FunctionalMapTerms map_terms(const SpectralShape& src, const SpectralShape& tgt, int k,
                             const Eigen::MatrixXd& src_seed, const Eigen::MatrixXd& tgt_seed) {
  FunctionalMapTerms terms;
  auto project = [k](const SpectralShape& s, const Eigen::MatrixXd& f) {
    return Eigen::MatrixXd(s.spectrum.vectors.leftCols(k).transpose() * s.mass.asDiagonal() * f);
  };
  // Seeds weigh as much as all the wave kernel energies together.
  const double seed_weight =
      src_seed.cols() ? std::sqrt(double(src.descriptors.cols()) / src_seed.cols()) : 0.0;
  Eigen::MatrixXd fs(src.descriptors.rows(), src.descriptors.cols() + src_seed.cols());
  fs << src.descriptors, seed_weight * src_seed;
  Eigen::MatrixXd ft(tgt.descriptors.rows(), tgt.descriptors.cols() + tgt_seed.cols());
  ft << tgt.descriptors, seed_weight * tgt_seed;
  terms.source_descriptors = project(src, fs);
  terms.target_descriptors = project(tgt, ft);
  terms.source_values = src.spectrum.values.head(k);
  terms.target_values = tgt.spectrum.values.head(k);
  // Orientation operators of every tenth energy (they vary slowly with the energy).
  for (Eigen::Index e = 5; e < src.descriptors.cols(); e += 10) {
    terms.source_operators.push_back(orientation_operator(
        src.proxy.mesh, src.spectrum.vectors.leftCols(k), src.descriptors.col(e)));
    terms.target_operators.push_back(orientation_operator(
        tgt.proxy.mesh, tgt.spectrum.vectors.leftCols(k), tgt.descriptors.col(e)));
  }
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

/// Seeds whose geodesic distances disagree by more than half the diameter contradict.
void check_seed_distances(const SpectralShape& src, const SpectralShape& tgt,
                          const std::vector<std::array<int, 2>>& seeds,
                          const CorrespondenceOptions& options) {
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::vector<double> ds = geodesic_distances(src.graph, seeds[i][0]);
    const std::vector<double> dt = geodesic_distances(tgt.graph, seeds[i][1]);
    for (std::size_t j = i + 1; j < seeds.size(); ++j) {
      const double a = ds[seeds[j][0]] / src.extremities.diameter;
      const double b = dt[seeds[j][1]] / tgt.extremities.diameter;
      if (std::abs(a - b) > 0.5)
        throw InputError(options.seeds_file,
                         describe_pair(int(i), options.seeds[i]) + " and " +
                             describe_pair(int(j), options.seeds[j]) +
                             " contradict each other: their source vertices are " +
                             std::to_string(int(100 * a)) + "% of the shape apart, their " +
                             "targets " + std::to_string(int(100 * b)) + "%");
    }
  }
}

std::vector<Candidate> candidate_maps(const SpectralShape& src, const SpectralShape& tgt,
                                      const ExtrinsicFit& fit,
                                      const std::vector<std::array<int, 2>>& seeds,
                                      const CorrespondenceOptions& options) {
  std::vector<int> ss, ts;
  for (const auto& [s, t] : seeds) ss.push_back(s), ts.push_back(t);
  const int k = std::min<int>(options.initial_basis, src.spectrum.values.size());
  const FunctionalMapTerms terms =
      map_terms(src, tgt, k, seed_descriptors(src, ss), seed_descriptors(tgt, ts));
  ZoomOutOptions zoom = options.zoomout;
  zoom.final_size = std::min<int>({zoom.final_size, int(src.spectrum.values.size()),
                                   int(tgt.spectrum.values.size())});
  std::vector<Candidate> out;
  for (double sign : {1.0, -1.0}) {
    FunctionalMapOptions fm;
    fm.orientation_sign = sign;
    const Eigen::MatrixXd c = estimate_functional_map(terms, fm);
    Candidate candidate;
    candidate.method = sign > 0 ? "functional map (orientation-preserving) + ZoomOut"
                                : "functional map (orientation-reversing) + ZoomOut";
    candidate.fmap = zoomout(c, src.spectrum.vectors, src.mass, tgt.spectrum.vectors, zoom);
    out.push_back(std::move(candidate));
  }
  {
    // The extrinsic fit as a start: nearest aligned target vertex, then ZoomOut.
    Candidate candidate;
    candidate.method = "extrinsic fit + ZoomOut";
    const std::vector<int> nearest = nearest_points(fit.target, fit.source);
    const Eigen::MatrixXd c =
        functional_map_of(nearest, src.spectrum.vectors, src.mass, tgt.spectrum.vectors, k);
    candidate.fmap = zoomout(c, src.spectrum.vectors, src.mass, tgt.spectrum.vectors, zoom);
    out.push_back(std::move(candidate));
  }
  // Judged on every source vertex, with images among ZoomOut's target samples (the final,
  // full-resolution map is made for the winner and the runner-up only).
  std::vector<int> source_rows(src.spectrum.vectors.rows());
  for (std::size_t v = 0; v < source_rows.size(); ++v) source_rows[v] = static_cast<int>(v);
  const std::vector<int> target_rows = sample_rows(tgt.spectrum.vectors.rows(), zoom.target_samples);
  for (Candidate& c : out) {
    c.map = pointwise_map(src.spectrum.vectors, source_rows, tgt.spectrum.vectors, target_rows, c.fmap);
    evaluate(c, src, tgt, fit, seeds);
  }
  return out;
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

/// Confidence of one map: 1 at no geodesic distortion, 0 at a tenth of the diameter.
double map_confidence(const Candidate& c) {
  return std::clamp(1.0 - c.distortion / 0.1, 0.0, 1.0) * std::clamp(1.0 - 2.0 * c.flipped, 0.0, 1.0);
}

/// Per full source vertex the target vertex: through the nearest source proxy vertex, its
/// image on the target proxy, and that proxy vertex's full vertex.
std::vector<int> dense_map(const SpectralShape& src, const SpectralShape& tgt,
                           const std::vector<int>& proxy_map) {
  std::vector<int> out(src.proxy.of_full.size());
  for (std::size_t v = 0; v < out.size(); ++v)
    out[v] = tgt.proxy.full_of[proxy_map[src.proxy.of_full[v]]];
  return out;
}

/// The extremities matched near their dense images, as features.
std::vector<FeatureMatch> matched_tips(const SpectralShape& src, const SpectralShape& tgt,
                                       const std::vector<int>& map,
                                       const TipMatchingOptions& options) {
  const Extremities& se = src.extremities;
  const Extremities& te = tgt.extremities;
  std::vector<std::vector<double>> map_distance, source_between, target_between;
  for (std::size_t i = 0; i < se.tips.size(); ++i) {
    std::vector<double> d = geodesic_distances(tgt.graph, map[se.tips[i]]);
    std::vector<double> row, between;
    for (int t : te.tips) row.push_back(d[t] / te.diameter);
    for (int s : se.tips) between.push_back(se.from_tip[i][s]);
    map_distance.push_back(row);
    source_between.push_back(between);
  }
  for (std::size_t j = 0; j < te.tips.size(); ++j) {
    std::vector<double> between;
    for (int t : te.tips) between.push_back(te.from_tip[j][t]);
    target_between.push_back(between);
  }
  std::vector<FeatureMatch> out;
  for (const TipMatch& m : match_tips(map_distance, source_between, target_between, options))
    out.push_back({src.proxy.full_of[se.tips[m.source_tip]], tgt.proxy.full_of[te.tips[m.target_tip]],
                   std::clamp(1.0 - m.cost / (2.0 * options.unmatched_cost), 0.0, 1.0),
                   "extremity " + std::to_string(m.source_tip + 1)});
  return out;
}

}  // namespace

Correspondence find_correspondence(const TriangleMesh& source, const TriangleMesh& target,
                                   const CorrespondenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SpectralShape shapes[2];
  parallel_for(2, options.threads, [&](std::size_t i) {
    shapes[i] = make_spectral_shape(i == 0 ? source : target, options.shape);
  });
  const bool debug = std::getenv("METAMORPH_DEBUG_CORRESPONDENCE") != nullptr;
  auto lap = [&](const char* what) {
    if (debug)
      std::fprintf(stderr, "  correspondence: %s at %.3f s\n", what,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  lap("shapes");
  const SpectralShape& src = shapes[0];
  const SpectralShape& tgt = shapes[1];
  std::vector<std::array<int, 2>> seeds;
  for (const VertexPair& p : options.seeds)
    seeds.push_back({src.proxy.of_full[p.source], tgt.proxy.of_full[p.target]});
  check_seed_distances(src, tgt, seeds, options);
  const ExtrinsicFit fit = fit_extrinsically(src.proxy.mesh, tgt.proxy.mesh);
  lap("extrinsic fit");
  const std::vector<Candidate> candidates = candidate_maps(src, tgt, fit, seeds, options);
  lap("candidates");
  if (debug)
    for (const Candidate& c : candidates)
      std::fprintf(stderr, "  candidate %s: flipped %.3f distortion %.4f extrinsic %.4f seeds %.3f\n",
                   c.method.c_str(), c.flipped, c.distortion, c.extrinsic, c.seed_error);
  const std::vector<const Candidate*> ranked = rank(candidates);
  if (ranked.empty() || (!seeds.empty() && ranked[0]->seed_error >= 0.1)) {
    std::string names;
    for (std::size_t i = 0; i < options.seeds.size(); ++i)
      names += (i ? ", " : "") + describe_pair(int(i), options.seeds[i]);
    if (!seeds.empty())
      throw InputError(options.seeds_file,
                       names + " ask for a mirrored (orientation-reversing) map or for one the " +
                           "shapes do not support; check left and right");
  }
  Correspondence out;
  const Candidate* best = ranked.empty() ? &candidates[0] : ranked[0];
  auto full_map = [&](const Candidate& c) {
    return dense_map(src, tgt, pointwise_map(src.spectrum.vectors, tgt.spectrum.vectors, c.fmap));
  };
  out.method = best->method + " + geodesic extremities";
  const std::vector<int> best_map =
      pointwise_map(src.spectrum.vectors, tgt.spectrum.vectors, best->fmap);
  out.dense = dense_map(src, tgt, best_map);
  out.confidence = map_confidence(*best);
  if (ranked.size() > 1) {
    out.runner_up_method = ranked[1]->method;
    out.runner_up = full_map(*ranked[1]);
    out.runner_up_confidence = map_confidence(*ranked[1]);
  } else {
    for (const Candidate& c : candidates)
      if (&c != best && out.runner_up.empty()) {
        out.runner_up_method = c.method;
        out.runner_up = full_map(c);
      }
  }
  for (std::size_t i = 0; i < options.seeds.size(); ++i)
    out.features.push_back({options.seeds[i].source, options.seeds[i].target, 1.0,
                            "your pair " + std::to_string(i + 1)});
  for (FeatureMatch& f : matched_tips(src, tgt, best_map, options.tips)) {
    // A tip next to a seed is the seed.
    bool near_seed = false;
    for (const auto& [s, t] : seeds)
      near_seed = near_seed || geodesic_distances(src.graph, s)[src.proxy.of_full[f.source]] <
                                   options.shape.extremities.tip_radius * src.extremities.diameter;
    if (!near_seed) out.features.push_back(f);
  }
  if (ranked.empty()) {
    out.unsure = true;
    out.reason = "every candidate map turns the surface over (a reflection)";
  } else if (out.confidence < 0.5) {
    out.unsure = true;
    out.reason = "the geodesic distances disagree (shapes far from isometric)";
  } else if (ranked.size() > 1 && ranked[1]->distortion < 1.1 * best->distortion &&
             best->method.find("extrinsic") == std::string::npos &&
             ranked[1]->method.find("extrinsic") == std::string::npos) {
    out.unsure = true;
    out.reason = "two candidate maps score alike";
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
