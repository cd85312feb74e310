#include "correspondence/candidate_maps.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "correspondence/affine_alignment.h"
#include "correspondence/functional_map.h"
#include "correspondence/map_distortion.h"
#include "correspondence/map_orientation.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/orientation_operator.h"
#include "correspondence/spectral_descriptors.h"
#include "mesh/point_index.h"
#include "mesh/vertex_normals.h"

namespace metamorph {
namespace {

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

/// Mass-weighted RMS of the wave kernel signature differences between each source vertex and
/// its image, relative to the RMS of the source's signatures.
double descriptor_error(const SpectralShape& src, const SpectralShape& tgt,
                        const std::vector<int>& map) {
  double differences = 0.0, reference = 0.0;
  for (std::size_t v = 0; v < map.size(); ++v) {
    differences +=
        src.mass[v] * (src.descriptors.row(v) - tgt.descriptors.row(map[v])).squaredNorm();
    reference += src.mass[v] * src.descriptors.row(v).squaredNorm();
  }
  return std::sqrt(differences / std::max(1e-300, reference));
}

std::vector<Vec3> unit_vertex_normals(const TriangleMesh& mesh) {
  return metamorph::unit_vertex_normals(mesh.positions, mesh.faces);
}

/// A map as two point sets, each source vertex beside its image, and the images' RMS radius
/// about their centre (the scale the residuals below are measured in).
struct MapPoints {
  Eigen::Matrix3Xd from, to;
  double radius = 0.0;
};
MapPoints map_points(const TriangleMesh& source, const TriangleMesh& target,
                     const std::vector<int>& map) {
  const Eigen::Index n = static_cast<Eigen::Index>(map.size());
  MapPoints p{Eigen::Matrix3Xd(3, n), Eigen::Matrix3Xd(3, n)};
  for (Eigen::Index v = 0; v < n; ++v) p.from.col(v) = source.positions[v];
  for (Eigen::Index v = 0; v < n; ++v) p.to.col(v) = target.positions[map[v]];
  const Vec3 centre = p.to.rowwise().mean();
  p.radius = std::sqrt((p.to.colwise() - centre).squaredNorm() / double(n));
  return p;
}

/// How far the map is from a similarity: the orientation-preserving similarity that best takes
/// the source proxy onto its images (Procrustes), refined by a few rounds of ICP, then the mean
/// point-to-plane distance of the moved source to its nearest target vertices over the target's
/// RMS radius. Point to plane, because the vertex spacing would hide how well the surfaces lie
/// on each other; a remeshed or moved copy scores ~0, its symmetric twin the shape's asymmetry.
double rigid_residual(const TriangleMesh& source, const TriangleMesh& target,
                      const std::vector<Vec3>& target_normals, const PointIndex& index,
                      const std::vector<int>& map) {
  const Eigen::Index n = static_cast<Eigen::Index>(map.size());
  auto [from, to, radius] = map_points(source, target, map);
  std::vector<int> near = map;
  std::vector<Vec3> moved(n);
  for (int round = 0; round < 6; ++round) {
    const Eigen::Matrix4d t = Eigen::umeyama(from, to, true);
    for (Eigen::Index v = 0; v < n; ++v)
      moved[v] = t.topLeftCorner<3, 3>() * from.col(v) + t.topRightCorner<3, 1>();
    near = index.nearest(moved, near);  // the last round's nearest bounds the search
    for (Eigen::Index v = 0; v < n; ++v) to.col(v) = target.positions[near[v]];
  }
  double sum = 0.0;
  for (Eigen::Index v = 0; v < n; ++v)
    sum += std::abs(target_normals[near[v]].dot(moved[v] - target.positions[near[v]]));
  return sum / double(n) / std::max(1e-300, radius);
}

/// How far the map is from an affine map: the mean distance of each image from where the
/// least-squares orientation-preserving affine map (affine_fit) of the whole map puts its source
/// vertex, over the target's RMS radius. No ICP: it judges the map, not the alignment that
/// ICP would find from it. The true map of a copy stretched along any axes scores the snap to
/// the target's vertices; a turned or partly wrong map scores the parts it moves.
double affine_residual(const TriangleMesh& source, const TriangleMesh& target,
                       const std::vector<int>& map) {
  const auto [from, to, radius] = map_points(source, target, map);
  const Eigen::Matrix4d t = affine_fit(from, to);
  const Eigen::Matrix3Xd moved =
      (t.topLeftCorner<3, 3>() * from).colwise() + Vec3(t.topRightCorner<3, 1>());
  return (moved - to).colwise().norm().mean() / std::max(1e-300, radius);
}

void evaluate(Candidate& c, const SpectralShape& src, const SpectralShape& tgt,
              const std::vector<std::array<int, 2>>& seeds) {
  c.flipped = flipped_fraction(src.proxy.mesh, tgt.proxy.mesh, c.map);
  c.distortion = geodesic_distortion(src, tgt, c.map);
  c.descriptor_error = descriptor_error(src, tgt, c.map);
  const std::vector<Vec3> normals = unit_vertex_normals(tgt.proxy.mesh);
  const PointIndex index(tgt.proxy.mesh.positions);
  c.rigid_residual = rigid_residual(src.proxy.mesh, tgt.proxy.mesh, normals, index, c.map);
  c.affine_residual = affine_residual(src.proxy.mesh, tgt.proxy.mesh, c.map);
  c.seed_error = 0.0;
  for (const auto& [s, t] : seeds)
    c.seed_error += geodesic_distances(tgt.graph, c.map[s])[t] / tgt.extremities.diameter;
  if (!seeds.empty()) c.seed_error /= static_cast<double>(seeds.size());
}

/// The candidate's map on every source vertex from its functional map (images among the target
/// samples: the full-resolution map is made for the winner and the runner-up only), and its
/// scores.
void map_and_evaluate(const MapContext& ctx, Candidate& c) {
  c.map = pointwise_map(ctx.src.spectrum.vectors, ctx.source_rows, ctx.tgt.spectrum.vectors,
                        ctx.target_rows, c.fmap, ctx.source_extra, ctx.target_extra);
  evaluate(c, ctx.src, ctx.tgt, ctx.user_seeds);
}

/// The geodesic distortion of the functional map `c` read at the distortion's samples only (the
/// same images as its map on every vertex has there: the same target rows).
double sampled_distortion(const MapContext& ctx, const Eigen::MatrixXd& c) {
  const std::vector<int>& samples = ctx.src.extremities.samples;
  std::vector<int> map(ctx.src.spectrum.vectors.rows(), 0);
  const std::vector<int> images =
      pointwise_map(ctx.src.spectrum.vectors, samples, ctx.tgt.spectrum.vectors, ctx.target_rows, c,
                    ctx.source_extra, ctx.target_extra);
  for (std::size_t i = 0; i < samples.size(); ++i) map[samples[i]] = images[i];
  return geodesic_distortion(ctx.src, ctx.tgt, map);
}

/// ZoomOut from `initial`, then map_and_evaluate. Staged (ctx.staging): only the first stage's
/// steps and the stage distortion; finish_candidates does the rest.
Candidate refined_candidate(const MapContext& ctx, const Eigen::MatrixXd& initial,
                            std::string method) {
  Candidate c;
  c.method = std::move(method);
  const bool planned = initial.rows() == ctx.plan.initial_size;
  const std::size_t all = ctx.plan.phi_s.size();
  const std::size_t first =
      planned && ctx.staging.size > 0 ? steps_to_size(ctx.plan, ctx.staging.size) : all;
  if (planned && first < all) {
    c.fmap = zoomout_steps(initial, ctx.src.spectrum.vectors, ctx.tgt.spectrum.vectors, ctx.plan, 0,
                           first, ctx.source_extra, ctx.target_extra);
    c.zoom_steps = first;
    c.stage_distortion = sampled_distortion(ctx, c.fmap);
    return c;
  }
  c.fmap = planned
               ? zoomout(initial, ctx.src.spectrum.vectors, ctx.tgt.spectrum.vectors, ctx.plan,
                         ctx.source_extra, ctx.target_extra)
               : zoomout(initial, ctx.src.spectrum.vectors, ctx.src.mass, ctx.tgt.spectrum.vectors,
                         ctx.zoom, ctx.source_extra, ctx.target_extra);
  c.zoom_steps = all;
  map_and_evaluate(ctx, c);
  return c;
}

/// The rest of a staged candidate's ZoomOut, its map and scores.
void refine_to_final_size(const MapContext& ctx, Candidate& c) {
  c.fmap = zoomout_steps(c.fmap, ctx.src.spectrum.vectors, ctx.tgt.spectrum.vectors, ctx.plan,
                         c.zoom_steps, ctx.plan.phi_s.size(), ctx.source_extra, ctx.target_extra);
  c.zoom_steps = ctx.plan.phi_s.size();
  map_and_evaluate(ctx, c);
}

bool keeps_the_seeds(const Candidate& c) { return c.seed_error < 0.1; }

/// What the ranking judges the valid candidates against: the lowest distortion among those that
/// keep the seeds (all when none does), and which candidates count for it.
struct RankingReference {
  bool any_keeps = false;
  double lowest = std::numeric_limits<double>::infinity();
  bool counts(const Candidate& c) const { return keeps_the_seeds(c) || !any_keeps; }
};

template <class Valid>
RankingReference ranking_reference(const std::vector<Candidate>& candidates, Valid valid) {
  RankingReference ref;
  ref.any_keeps = std::any_of(candidates.begin(), candidates.end(),
                              [&](const Candidate& c) { return valid(c) && keeps_the_seeds(c); });
  for (const Candidate& c : candidates)
    if (valid(c) && ref.counts(c)) ref.lowest = std::min(ref.lowest, c.distortion);
  return ref;
}

/// A valid, scored candidate left at the stage size within the bands of the lowest valid
/// distortion (among those that keep the seeds, when any does), or null.
Candidate* stopped_within_bands(const MapContext& ctx, std::vector<Candidate>& candidates) {
  auto eligible = [](const Candidate& c) { return !c.map.empty() && c.flipped < 0.5; };
  const RankingReference ref = ranking_reference(candidates, eligible);
  const double bound = ref.lowest + ctx.staging.bands * distortion_noise(ref.lowest);
  for (Candidate& c : candidates)
    if (eligible(c) && ref.counts(c) && !c.pointwise && c.zoom_steps < ctx.plan.phi_s.size() &&
        c.distortion <= bound)
      return &c;
  return nullptr;
}

/// Per proxy vertex its distance to the mirror plane, in RMS radii: 0 along the profile (nose,
/// spine, tail), large on the flanks and limbs, and the same whichever side is left.
Eigen::MatrixXd plane_distances(const SpectralShape& shape) {
  const std::vector<Vec3>& p = shape.proxy.mesh.positions;
  Eigen::MatrixXd out(p.size(), 1);
  for (std::size_t v = 0; v < p.size(); ++v)
    out(v, 0) =
        std::abs(shape.symmetry.normal.dot(p[v] - shape.symmetry.point)) / shape.surface.rms_radius;
  return out;
}

}  // namespace

MapContext map_context(const SpectralShape& src, const SpectralShape& tgt,
                       std::vector<std::array<int, 2>> user_seeds,
                       const CorrespondenceOptions& options) {
  MapContext ctx{src,
                 tgt,
                 std::move(user_seeds),
                 0,
                 options.zoomout,
                 {},
                 {},
                 {},
                 {},
                 affine_floor(tgt.proxy.mesh),
                 {},
                 {},
                 {},
                 {}};
  ctx.staging = options.staged;
  if (options.symmetry && src.symmetry.symmetric && tgt.symmetry.symmetric &&
      options.symmetry_weight > 0.0) {
    ctx.source_extra = plane_distances(src);
    ctx.target_extra = plane_distances(tgt);
    // One factor for both (the distances are already in RMS radii): the source's mass-weighted
    // RMS distance weighs like `symmetry_weight` eigenfunctions (each has unit mass-weighted
    // RMS on the unit-area proxy).
    const double rms = std::sqrt(ctx.source_extra.col(0).cwiseAbs2().dot(src.mass));
    const double factor = std::sqrt(options.symmetry_weight) / std::max(1e-12, rms);
    ctx.source_extra *= factor;
    ctx.target_extra *= factor;
  }
  const int n_eig = std::min<int>(src.spectrum.values.size(), tgt.spectrum.values.size());
  ctx.k = std::min(options.initial_basis, n_eig);
  ctx.zoom.final_size = std::min(ctx.zoom.final_size, n_eig);
  ctx.source_rows.resize(src.spectrum.vectors.rows());
  for (std::size_t v = 0; v < ctx.source_rows.size(); ++v) ctx.source_rows[v] = static_cast<int>(v);
  ctx.target_rows = sample_rows(tgt.spectrum.vectors.rows(), ctx.zoom.target_samples);
  ctx.plan = zoomout_plan(src.spectrum.vectors, tgt.spectrum.vectors.rows(), ctx.k, ctx.zoom);
  // Orientation operators of every tenth energy (they vary slowly with the energy).
  std::vector<Eigen::Index> energies;
  for (Eigen::Index e = 5; e < src.descriptors.cols(); e += 10) energies.push_back(e);
  auto operators = [&](const SpectralShape& shape) {
    Eigen::MatrixXd functions(shape.descriptors.rows(), Eigen::Index(energies.size()));
    for (std::size_t i = 0; i < energies.size(); ++i)
      functions.col(Eigen::Index(i)) = shape.descriptors.col(energies[i]);
    return orientation_operators(shape.proxy.mesh, shape.spectrum.vectors.leftCols(ctx.k),
                                 functions);
  };
  ctx.source_operators = operators(src);
  ctx.target_operators = operators(tgt);
  return ctx;
}

/// A functional map from the descriptors (and the seeds: the user's and `more`), refined.
Candidate seeded_candidate(const MapContext& ctx, const std::vector<std::array<int, 2>>& more,
                           double orientation_sign, std::string method) {
  std::vector<std::array<int, 2>> seeds = ctx.user_seeds;
  seeds.insert(seeds.end(), more.begin(), more.end());
  FunctionalMapOptions fm;
  fm.orientation_sign = orientation_sign;
  Candidate c =
      refined_candidate(ctx, estimate_functional_map(map_terms(ctx, seeds), fm), std::move(method));
  c.seeded = !ctx.user_seeds.empty();
  return c;
}

/// An extrinsic fit as a start: nearest aligned target vertex, its functional map, refined.
Candidate extrinsic_candidate(const MapContext& ctx, const ExtrinsicFit& start,
                              std::string method) {
  const std::vector<int> nearest = nearest_points(start.target, start.source);
  return refined_candidate(ctx,
                           functional_map_of(nearest, ctx.src.spectrum.vectors, ctx.src.mass,
                                             ctx.tgt.spectrum.vectors, ctx.k),
                           std::move(method));
}

std::optional<Candidate> aligned_candidate(const MapContext& ctx, const ExtrinsicFit& start,
                                           std::string method) {
  TriangleMesh aligned_target = ctx.tgt.proxy.mesh;
  aligned_target.positions = start.target;
  // The 12 parameters are pinned by a sample as well as by the whole proxy, at a third of the
  // cost.
  std::vector<Vec3> sample;
  for (int v : sample_rows(Eigen::Index(start.source.size()), ctx.zoom.target_samples))
    sample.push_back(start.source[v]);
  const Eigen::Matrix4d fit = affine_icp(sample, start.target, unit_vertex_normals(aligned_target));
  std::vector<Vec3> moved = start.source;
  for (Vec3& p : moved) p = fit.topLeftCorner<3, 3>() * p + fit.topRightCorner<3, 1>();
  Candidate c;
  c.method = std::move(method);
  c.map = nearest_points(start.target, moved);
  c.affine_residual = affine_residual(ctx.src.proxy.mesh, ctx.tgt.proxy.mesh, c.map);
  if (c.affine_residual > ctx.affine_floor) return std::nullopt;
  c.fmap = functional_map_of(c.map, ctx.src.spectrum.vectors, ctx.src.mass,
                             ctx.tgt.spectrum.vectors, ctx.zoom.final_size);
  c.pointwise = true;
  evaluate(c, ctx.src, ctx.tgt, ctx.user_seeds);
  return c;
}

Candidate anchored_candidate(const MapContext& ctx, const ExtrinsicFit& start, double weight,
                             std::string method) {
  auto coordinates = [](const Eigen::MatrixXd& extra, const std::vector<Vec3>& p) {
    Eigen::MatrixXd out(p.size(), extra.cols() + 3);
    if (extra.cols() > 0) out.leftCols(extra.cols()) = extra;
    for (std::size_t v = 0; v < p.size(); ++v) out.row(v).tail<3>() = p[v].transpose();
    return out;
  };
  MapContext anchored = ctx;
  anchored.staging = {};  // its own embedding: refined in one go
  anchored.source_extra = coordinates(ctx.source_extra, start.source);
  anchored.target_extra = coordinates(ctx.target_extra, start.target);
  // One factor for both: the source's mass-weighted RMS of the aligned coordinates weighs like
  // `weight` eigenfunctions (each has unit mass-weighted RMS on the unit-area proxy).
  const double rms =
      std::sqrt(anchored.source_extra.rightCols(3).rowwise().squaredNorm().dot(ctx.src.mass));
  const double factor = std::sqrt(weight) / std::max(1e-12, rms);
  anchored.source_extra.rightCols(3) *= factor;
  anchored.target_extra.rightCols(3) *= factor;
  Candidate out = extrinsic_candidate(anchored, start, std::move(method));
  out.source_extra = std::move(anchored.source_extra);
  out.target_extra = std::move(anchored.target_extra);
  return out;
}

/// Valid candidates, best first: the seeds kept, then the cue error among the maps of distortion
/// within 20 % (with cues), then the distortion's noise (see the header), then the descriptor
/// error among the alike, else the distortion.
std::vector<const Candidate*> rank(const std::vector<Candidate>& candidates, double snap_floor) {
  auto is_valid = [](const Candidate& c) { return c.flipped < 0.5; };
  std::vector<const Candidate*> valid;
  for (const Candidate& c : candidates)
    if (is_valid(c)) valid.push_back(&c);
  auto keeps_seeds = [](const Candidate* c) { return keeps_the_seeds(*c); };
  // The alike are judged against the best of the candidates that keep the seeds (all when none
  // does), so that the order is a strict weak one.
  const RankingReference ref = ranking_reference(candidates, is_valid);
  const bool any_keeps = ref.any_keeps;
  const double lowest = ref.lowest;
  const double alike = lowest + distortion_noise(lowest);
  // Among the alike, the descriptors decide when they can be compared point by point (the
  // best map's signatures agree to within half their size: a near-isometric pair), else the
  // shapes' rigid overlap (a cow and a horse in the same pose).
  double best_descriptors = std::numeric_limits<double>::infinity();
  for (const Candidate* c : valid)
    if (c->distortion <= alike && (keeps_seeds(c) || !any_keeps))
      best_descriptors = std::min(best_descriptors, c->descriptor_error);
  const bool by_descriptors = best_descriptors < 0.5;
  // An alike map that is affine up to the snap to the target's vertices says the target is the
  // source stretched (and moved): then how affine each map is decides, before the descriptors,
  // which a stretch changes (wave kernel signatures are intrinsic, a stretch is not isometric).
  const bool by_affinity = std::any_of(valid.begin(), valid.end(), [&](const Candidate* c) {
    return c->distortion <= alike && (keeps_seeds(c) || !any_keeps) &&
           c->affine_residual <= snap_floor;
  });
  // With bilateral cues, the maps not clearly worse in distortion (within the 20 % from which
  // the confidence counts a runner-up as clearly worse) are judged by the cues first: part
  // information decides where the whole-shape scores are near each other.
  const double cue_band = lowest + std::max(0.2 * lowest, 0.01);
  auto by_cues = [&](const Candidate* c) {
    return c->cue_error >= 0.0 && c->distortion <= cue_band && (keeps_seeds(c) || !any_keeps);
  };
  std::stable_sort(valid.begin(), valid.end(), [&](const Candidate* a, const Candidate* b) {
    if (keeps_seeds(a) != keeps_seeds(b)) return keeps_seeds(a);
    if (by_cues(a) != by_cues(b)) return by_cues(a);
    if (by_cues(a) && a->cue_error != b->cue_error) return a->cue_error < b->cue_error;
    const bool la = a->distortion <= alike, lb = b->distortion <= alike;
    if (la != lb) return la;
    // A start only the screen chose wins by a distortion below the others' noise band, not by
    // a tie-breaker: among the alike the fit's own starts come first.
    if (la && by_affinity && a->affine_residual != b->affine_residual)
      return a->affine_residual < b->affine_residual;
    if (la && a->screened != b->screened) return !a->screened;
    if (la && by_descriptors) return a->descriptor_error < b->descriptor_error;
    if (la) return a->rigid_residual < b->rigid_residual;
    return a->distortion < b->distortion;
  });
  return valid;
}

double affine_floor(const TriangleMesh& target) {
  // Half the mean distance from a vertex to its nearest neighbour: a point of the surface is
  // about that far from the nearest vertex it snaps to.
  std::vector<double> nearest(target.positions.size(), std::numeric_limits<double>::infinity());
  for (const Face& f : target.faces)
    for (int i = 0; i < 3; ++i) {
      const double d = (target.positions[f[i]] - target.positions[f[(i + 1) % 3]]).norm();
      nearest[f[i]] = std::min(nearest[f[i]], d);
      nearest[f[(i + 1) % 3]] = std::min(nearest[f[(i + 1) % 3]], d);
    }
  double sum = 0.0;
  for (double d : nearest) sum += std::isfinite(d) ? d : 0.0;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : target.positions) centre += p;
  centre /= double(target.positions.size());
  double rms = 0.0;
  for (const Vec3& p : target.positions) rms += (p - centre).squaredNorm();
  rms = std::sqrt(rms / double(target.positions.size()));
  return 0.5 * sum / double(target.positions.size()) / std::max(1e-300, rms);
}

double distortion_noise(double distortion) { return std::max(0.1 * distortion, 0.01); }

void finish_candidates(const MapContext& ctx, std::vector<Candidate>& candidates) {
  auto pending = [](const Candidate& c) { return c.map.empty() && c.stage_distortion >= 0.0; };
  double lowest = std::numeric_limits<double>::infinity();
  for (const Candidate& c : candidates)
    lowest = std::min(lowest, pending(c)        ? c.stage_distortion
                              : c.flipped < 0.5 ? c.distortion
                                                : lowest);
  const double bound = lowest + ctx.staging.bands * distortion_noise(lowest);
  for (Candidate& c : candidates) {
    if (!pending(c)) continue;
    if (c.stage_distortion <= bound)
      refine_to_final_size(ctx, c);
    else
      map_and_evaluate(ctx, c);
  }
  // A reflection (never chosen) can set the lowest above; the valid maps decide the bands.
  while (Candidate* c = stopped_within_bands(ctx, candidates)) refine_to_final_size(ctx, *c);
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

}  // namespace metamorph
