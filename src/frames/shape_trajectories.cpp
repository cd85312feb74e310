#include "frames/shape_trajectories.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <queue>
#include <numeric>

#include "core/errors.h"
#include "frames/geomorph.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

/// Half the cotangent of the angle between u and v, clamped to be non-negative, plus a floor:
/// the weights of the least-squares fit. Any positive weights reproduce a consistent field (the
/// ends) exactly; clamping obtuse angles' negative cotangents keeps the matrix positive
/// definite on any mesh, and the floor keeps needle triangles from decoupling their vertices.
double edge_weight(const Vec3& u, const Vec3& v) {
  const double cross = u.cross(v).norm();
  const double dot = u.dot(v);
  const double floor = 1e-3;
  if (!(cross > 1e-12 * std::abs(dot)) || !(cross > 0.0)) return floor;
  return std::max(0.0, 0.5 * dot / cross) + floor;
}

/// The frame of a triangle: its two edges from corner 0 and its normal, scaled by the square
/// root of its doubled area (so a map between two such frames scales normals like edges).
Eigen::Matrix3d edge_frame(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& fallback) {
  Eigen::Matrix3d m;
  m.col(0) = b - a;
  m.col(1) = c - a;
  const Vec3 n = m.col(0).cross(m.col(1));
  const double area2 = n.norm();
  m.col(2) = area2 > 0.0 ? Vec3(n / std::sqrt(area2)) : fallback;
  return m;
}

/// Per global morph vertex: the target surface's normal at its target point (unit, or zero
/// where the surface has no area). The target connectivity is the patch's log replayed to its
/// end (a morph read from a file keeps no target faces, and one path serves both). A vertex of
/// the end connectivity takes its faces' area-weighted normals (the end points are the target
/// surface's vertices); a vertex removed on the way takes the barycentric blend of the normals of
/// the end triangle that holds its domain position.
std::vector<Vec3> target_normals(const SurfaceMorph& morph) {
  std::vector<Vec3> normal(morph.vertices.size(), Vec3::Zero());
  std::vector<char> placed(morph.vertices.size(), 0);
  std::vector<Triangulation> ends;
  for (const PatchMorph& patch : morph.patches) {
    std::vector<Point2> domain;
    domain.reserve(patch.problem.vertices.size());
    for (const MorphVertex& v : patch.problem.vertices) domain.push_back(v.domain);
    Triangulation& end = ends.emplace_back(std::move(domain), patch.problem.source_faces);
    const OperationLog& log = patch.transformation.log;
    for (std::size_t i = 0; i < log.size(); ++i) log.apply(i, end);
    for (int t = 0; t < end.triangle_capacity(); ++t) {
      if (!end.is_alive(t)) continue;
      const Face& f = end.triangle(t).v;
      const Vec3& a = morph.vertices[patch.global_ids[f[0]]].target;
      const Vec3 n = (morph.vertices[patch.global_ids[f[1]]].target - a)
                         .cross(morph.vertices[patch.global_ids[f[2]]].target - a);
      for (int k = 0; k < 3; ++k) {
        normal[patch.global_ids[f[k]]] += n;
        placed[patch.global_ids[f[k]]] = 1;
      }
    }
  }
  for (Vec3& n : normal)
    if (n.norm() > 0.0) n.normalize();
  std::vector<Vec3> out = normal;
  for (std::size_t p = 0; p < morph.patches.size(); ++p) {
    const PatchMorph& patch = morph.patches[p];
    const Triangulation& end = ends[p];
    int walk_from = -1;
    for (int v = 0; v < end.vertex_capacity() && walk_from < 0; ++v)
      if (end.has_vertex(v)) walk_from = v;
    for (int v = 0; v < patch.problem.morph_vertex_count() && walk_from >= 0; ++v) {
      const int g = patch.global_ids[v];
      if (placed[g]) continue;
      const Triangulation::Location at = end.locate(end.position(v), walk_from);
      const int tri = at.kind == Triangulation::Location::Kind::on_vertex
                          ? end.vertex_triangle(at.vertex)
                          : at.tri;
      const Face& corners = end.triangle(tri).v;
      walk_from = corners[0];
      const std::array<double, 3> w =
          barycentric_weights(end.position(corners[0]), end.position(corners[1]),
                              end.position(corners[2]), end.position(v));
      out[g] = Vec3::Zero();
      for (int k = 0; k < 3; ++k) out[g] += w[k] * normal[patch.global_ids[corners[k]]];
      placed[g] = 1;
    }
  }
  return out;
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

ShapeTrajectories::ShapeTrajectories(const SurfaceMorph& morph) {
  const int nv = static_cast<int>(morph.vertices.size());
  carrier_of_.assign(nv, -1);
  global_rotation_ = morph.motion->rotation;
  // The carrier: every patch's start faces in global ids (the patches tile the source).
  for (const PatchMorph& patch : morph.patches)
    for (const Face& f : patch.problem.source_faces) {
      CarrierFace cf;
      for (int k = 0; k < 3; ++k) {
        const int g = patch.global_ids[f[k]];
        if (carrier_of_[g] < 0) {
          carrier_of_[g] = static_cast<int>(carrier_vertex_.size());
          carrier_vertex_.push_back(g);
        }
        cf.v[k] = carrier_of_[g];
      }
      faces_.push_back(cf);
    }
  const int nc = carrier_vertex_count();
  for (int g : carrier_vertex_) {
    source_.push_back(morph.vertices[g].source);
    target_.push_back(morph.vertices[g].target);
  }

  // Per triangle: weights and the polar parts of its end map.
  const Eigen::Matrix3d back = global_rotation_.conjugate().toRotationMatrix();
  const bool use_normals = std::getenv("ARAP_NORMALS") != nullptr;
  const double flipw = std::getenv("ARAP_FLIPW") ? std::atof(std::getenv("ARAP_FLIPW")) : 1.0;
  std::vector<Vec3> surface;
  if (use_normals) {
    const std::vector<Vec3> all = target_normals(morph);
    for (int g : carrier_vertex_) surface.push_back(all[g]);
  }
  int flipped_count = 0;
  for (CarrierFace& f : faces_) {
    const Vec3 &a = source_[f.v[0]], &b = source_[f.v[1]], &c = source_[f.v[2]];
    f.weight = {edge_weight(b - a, c - a), edge_weight(c - b, a - b), edge_weight(a - c, b - c)};
    const Eigen::Matrix3d from = edge_frame(a, b, c, Vec3::UnitZ());
    Eigen::Matrix3d to =
        edge_frame(target_[f.v[0]], target_[f.v[1]], target_[f.v[2]],
                   global_rotation_.toRotationMatrix() * from.col(2));
    if (use_normals &&
        to.col(2).dot(surface[f.v[0]] + surface[f.v[1]] + surface[f.v[2]]) < 0.0) {
      to.col(2) = -to.col(2);
      ++flipped_count;
      for (double& w : f.weight) w *= flipw;
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(from);
    if (!lu.isInvertible()) continue;  // a degenerate source triangle: it wants the identity
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(to * lu.inverse(),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d u = svd.matrixU();
    Vec3 sigma = svd.singularValues();
    if (u.determinant() * svd.matrixV().determinant() < 0.0) {  // a flipped image
      u.col(2) = -u.col(2);
      sigma(2) = std::getenv("ARAP_ABS") ? sigma(2) : -sigma(2);
    }
    // A flipped or degenerate image is clamped to a thin but positive stretch: the log-scale
    // blend needs positive sizes, and the blended-in end residual makes t = 1 exact anyway.
    const double thin = 1e-3 * std::max(sigma(0), 1e-300);
    for (int k = 0; k < 3; ++k) f.log_stretch(k) = std::log(std::max(sigma(k), thin));
    f.stretch_axes = svd.matrixV();
    const Eigen::AngleAxisd rest(back * (u * svd.matrixV().transpose()));
    f.turn = rest.angle() * rest.axis();
  }

  if (std::getenv("ARAP_DEBUG")) std::fprintf(stderr, "arap: %d of %zu carrier faces flipped on the target\n", flipped_count, faces_.size());
  make_turns_consistent();

  // Connected components (each gets its own fixed vertex and its own centroid line).
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  for (const CarrierFace& f : faces_)
    for (int k = 1; k < 3; ++k) parent[find_root(parent, f.v[k])] = find_root(parent, f.v[0]);
  component_.assign(nc, -1);
  unknown_.assign(nc, -1);
  std::vector<int> component_of_root(nc, -1);
  int unknowns = 0;
  for (int c = 0; c < nc; ++c) {
    const int root = find_root(parent, c);
    if (component_of_root[root] < 0) {  // the component's first vertex is held fixed
      component_of_root[root] = static_cast<int>(component_size_.size());
      component_size_.push_back(0);
      centroid_source_.push_back(Vec3::Zero());
      centroid_target_.push_back(Vec3::Zero());
    } else {
      unknown_[c] = unknowns++;
    }
    const int k = component_[c] = component_of_root[root];
    ++component_size_[k];
    centroid_source_[k] += source_[c];
    centroid_target_[k] += target_[c];
  }
  for (std::size_t k = 0; k < component_size_.size(); ++k) {
    centroid_source_[k] /= component_size_[k];
    centroid_target_[k] /= component_size_[k];
  }

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(faces_.size() * 12);
  for (const CarrierFace& f : faces_)
    for (int k = 0; k < 3; ++k) {
      const int i = unknown_[f.v[(k + 1) % 3]], j = unknown_[f.v[(k + 2) % 3]];
      const double w = f.weight[k];
      if (i >= 0) entries.emplace_back(i, i, w);
      if (j >= 0) entries.emplace_back(j, j, w);
      if (i >= 0 && j >= 0) {
        entries.emplace_back(i, j, -w);
        entries.emplace_back(j, i, -w);
      }
    }
  Eigen::SparseMatrix<double> laplacian(unknowns, unknowns);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  solver_.compute(laplacian);
  if (solver_.info() != Eigen::Success)
    throw InternalError("the carrier's Laplacian for the arap trajectories is not positive definite");

  const std::vector<Vec3> start = fit(0.0), end = fit(1.0);
  for (int c = 0; c < nc; ++c) {
    residual_source_.push_back(source_[c] - start[c]);
    residual_target_.push_back(target_[c] - end[c]);
  }
  morph_source_.reserve(nv);
  morph_target_.reserve(nv);
  for (const MorphVertex& v : morph.vertices) {
    morph_source_.push_back(v.source);
    morph_target_.push_back(v.target);
  }
  place_free_vertices(morph);
}

void ShapeTrajectories::make_turns_consistent() {
  // A rest turn by angle a about axis n is also the turn by a - 2 pi about n: the same at t = 1,
  // but the opposite way in between. Two neighbours near a half turn that took different
  // representatives would swing apart mid-morph and crumple the surface between them, so each
  // triangle takes, breadth first from the least turned one of its component, the
  // representative nearest to the neighbour it was reached from.
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (int i = 0; i < carrier_face_count(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int a = faces_[i].v[k], b = faces_[i].v[(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  std::vector<std::vector<int>> neighbours(faces_.size());
  for (const auto& [edge, around] : edge_faces)
    for (int f : around)
      for (int g : around)
        if (f != g) neighbours[f].push_back(g);
  std::vector<int> order(faces_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return faces_[a].turn.norm() < faces_[b].turn.norm();
  });
  std::vector<char> done(faces_.size(), 0);
  std::queue<int> queue;
  for (int seed : order) {
    if (done[seed]) continue;
    done[seed] = 1;
    queue.push(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int g : neighbours[f]) {
        if (done[g]) continue;
        done[g] = 1;
        queue.push(g);
        const double angle = faces_[g].turn.norm();
        if (!(angle > 0.0)) continue;
        const Vec3 full_turn = faces_[g].turn * (2.0 * M_PI / angle);
        Vec3 best = faces_[g].turn;
        for (const Vec3& other : {Vec3(faces_[g].turn - full_turn), Vec3(faces_[g].turn + full_turn)})
          if ((other - faces_[f].turn).norm() < (best - faces_[f].turn).norm()) best = other;
        faces_[g].turn = best;
      }
    }
  }
}

Eigen::Matrix3d ShapeTrajectories::face_rotation(const CarrierFace& f,
                                                 const Eigen::Matrix3d& global, double t) const {
  const double angle = f.turn.norm();
  if (!(angle > 0.0)) return global;
  return global * Eigen::AngleAxisd(t * angle, f.turn / angle).toRotationMatrix();
}

std::vector<Vec3> ShapeTrajectories::fit(double t) const {
  const int nc = carrier_vertex_count();
  const Eigen::Matrix3d global =
      Eigen::Quaterniond::Identity().slerp(t, global_rotation_).toRotationMatrix();
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(solver_.rows(), 3);
  for (const CarrierFace& f : faces_) {
    const Vec3 size = (t * f.log_stretch).array().exp();
    const Eigen::Matrix3d map = face_rotation(f, global, t) * f.stretch_axes * size.asDiagonal() *
                                f.stretch_axes.transpose();
    for (int k = 0; k < 3; ++k) {
      const int a = f.v[(k + 1) % 3], b = f.v[(k + 2) % 3];
      const Vec3 g = f.weight[k] * (map * (source_[b] - source_[a]));
      if (unknown_[b] >= 0) rhs.row(unknown_[b]) += g.transpose();
      if (unknown_[a] >= 0) rhs.row(unknown_[a]) -= g.transpose();
    }
  }
  const Eigen::MatrixX3d x = solver_.solve(rhs);
  std::vector<Vec3> p(nc, Vec3::Zero());
  std::vector<Vec3> mean(component_size_.size(), Vec3::Zero());
  for (int c = 0; c < nc; ++c) {
    if (unknown_[c] >= 0) p[c] = x.row(unknown_[c]).transpose();
    mean[component_[c]] += p[c];
  }
  for (std::size_t k = 0; k < mean.size(); ++k)
    mean[k] = (1.0 - t) * centroid_source_[k] + t * centroid_target_[k] - mean[k] / component_size_[k];
  for (int c = 0; c < nc; ++c) p[c] += mean[component_[c]];
  return p;
}

void ShapeTrajectories::place_free_vertices(const SurfaceMorph& morph) {
  free_.assign(morph.vertices.size(), Placement{});
  std::vector<char> placed(morph.vertices.size(), 0);
  const Eigen::Matrix3d global = global_rotation_.toRotationMatrix();
  int face_offset = 0;
  for (const PatchMorph& patch : morph.patches) {
    const MorphProblem& problem = patch.problem;
    std::vector<Point2> domain;
    domain.reserve(problem.vertices.size());
    for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
    const Triangulation start(domain, problem.source_faces);
    int walk_from = problem.source_faces.empty() ? -1 : problem.source_faces.front()[0];
    for (int v = 0; v < problem.morph_vertex_count(); ++v) {
      const int g = patch.global_ids[v];
      if (carrier_of_[g] >= 0 || placed[g] || walk_from < 0) continue;
      const Triangulation::Location at = start.locate(domain[v], walk_from);
      const int tri = at.kind == Triangulation::Location::Kind::on_vertex
                          ? start.vertex_triangle(at.vertex)
                          : at.tri;
      const Face& corners = start.triangle(tri).v;
      walk_from = corners[0];
      Placement& p = free_[g];
      p.face = face_offset + tri;
      const CarrierFace& f = faces_[p.face];
      const std::array<double, 3> w = barycentric_weights(
          domain[corners[0]], domain[corners[1]], domain[corners[2]], domain[v]);
      // start's triangle `tri` is source face `tri`, so its corners are f.v in the same order.
      p.weight = w;
      Vec3 base_source = Vec3::Zero(), base_target = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        base_source += w[k] * source_[f.v[k]];
        base_target += w[k] * target_[f.v[k]];
      }
      p.source_offset = morph.vertices[g].source - base_source;
      const double size = std::exp(f.log_stretch.sum() / 3.0);
      p.target_offset = face_rotation(f, global, 1.0).transpose() *
                        (morph.vertices[g].target - base_target) / size;
      placed[g] = 1;
    }
    face_offset += static_cast<int>(problem.source_faces.size());
  }
}

std::vector<Vec3> ShapeTrajectories::positions_at(double t) const {
  const std::vector<Vec3> fitted = fit(t);
  std::vector<Vec3> carrier(fitted.size());
  for (std::size_t c = 0; c < fitted.size(); ++c)
    carrier[c] = fitted[c] + (1.0 - t) * residual_source_[c] + t * residual_target_[c];
  const Eigen::Matrix3d global =
      Eigen::Quaterniond::Identity().slerp(t, global_rotation_).toRotationMatrix();
  std::vector<Vec3> out(free_.size());
  for (std::size_t g = 0; g < free_.size(); ++g) {
    if (const int c = carrier_of_[g]; c >= 0) {
      out[g] = carrier[c];
      continue;
    }
    const Placement& p = free_[g];
    if (p.face < 0) {  // in no patch (cannot happen for a built morph): the straight line
      out[g] = (1.0 - t) * morph_source_[g] + t * morph_target_[g];
      continue;
    }
    const CarrierFace& f = faces_[p.face];
    Vec3 base = Vec3::Zero();
    for (int k = 0; k < 3; ++k) base += p.weight[k] * carrier[f.v[k]];
    const double size = std::exp(t * f.log_stretch.sum() / 3.0);
    out[g] = base + size * (face_rotation(f, global, t) *
                            ((1.0 - t) * p.source_offset + t * p.target_offset));
  }
  return out;
}

}  // namespace metamorph
