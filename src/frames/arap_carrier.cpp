#include "frames/arap_carrier.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>

#include "core/errors.h"
#include "frames/geomorph.h"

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

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

/// The live triangle of `tri` holding `domain` point q (walking from `walk_from`).
int triangle_holding(const Triangulation& tri, const Point2& q, int walk_from) {
  const Triangulation::Location at = tri.locate(q, walk_from);
  return at.kind == Triangulation::Location::Kind::on_vertex ? tri.vertex_triangle(at.vertex)
                                                             : at.tri;
}

/// Where point location walks from: the first corner of the first live triangle (for a start
/// triangulation the first source face's, as the single carrier always did).
int first_present_vertex(const Triangulation& tri) {
  for (int t = 0; t < tri.triangle_capacity(); ++t)
    if (tri.is_alive(t)) return tri.triangle(t).v[0];
  return -1;
}

}  // namespace

std::vector<Vec3> target_surface_normals(const SurfaceMorph& morph,
                                         const std::vector<Triangulation>& connectivity) {
  const auto point = [&](int g) -> const Vec3& { return morph.vertices[g].target; };
  std::vector<Vec3> normal(morph.vertices.size(), Vec3::Zero());
  std::vector<char> placed(morph.vertices.size(), 0);
  for (std::size_t p = 0; p < morph.patches.size(); ++p) {
    const std::vector<int>& global = morph.patches[p].global_ids;
    const Triangulation& tri = connectivity[p];
    for (int t = 0; t < tri.triangle_capacity(); ++t) {
      if (!tri.is_alive(t)) continue;
      const Face& f = tri.triangle(t).v;
      const Vec3 n = (point(global[f[1]]) - point(global[f[0]]))
                         .cross(point(global[f[2]]) - point(global[f[0]]));
      for (int k = 0; k < 3; ++k) {
        normal[global[f[k]]] += n;
        placed[global[f[k]]] = 1;
      }
    }
  }
  for (Vec3& n : normal)
    if (n.norm() > 0.0) n.normalize();
  std::vector<Vec3> out = normal;
  for (std::size_t p = 0; p < morph.patches.size(); ++p) {
    const std::vector<int>& global = morph.patches[p].global_ids;
    const Triangulation& tri = connectivity[p];
    int walk_from = first_present_vertex(tri);
    for (int v = 0; v < static_cast<int>(global.size()) && walk_from >= 0; ++v) {
      if (placed[global[v]]) continue;
      const Face& corners = tri.triangle(triangle_holding(tri, tri.position(v), walk_from)).v;
      walk_from = corners[0];
      const std::array<double, 3> w =
          barycentric_weights(tri.position(corners[0]), tri.position(corners[1]),
                              tri.position(corners[2]), tri.position(v));
      out[global[v]] = Vec3::Zero();
      for (int k = 0; k < 3; ++k) out[global[v]] += w[k] * normal[global[corners[k]]];
      placed[global[v]] = 1;
    }
  }
  return out;
}

ArapCarrier::ArapCarrier(const SurfaceMorph& morph, const std::vector<Triangulation>& connectivity,
                         const std::vector<Vec3>* target_normals) {
  const int nv = static_cast<int>(morph.vertices.size());
  carrier_of_.assign(nv, -1);
  global_rotation_ = morph.motion->rotation;
  for (const MorphVertex& v : morph.vertices) {
    morph_source_.push_back(v.source);
    morph_target_.push_back(v.target);
  }
  // The faces: every patch's live triangles in id order, in global ids.
  std::vector<std::vector<int>> face_of_triangle(morph.patches.size());
  for (std::size_t p = 0; p < morph.patches.size(); ++p) {
    const Triangulation& tri = connectivity[p];
    face_of_triangle[p].assign(tri.triangle_capacity(), -1);
    for (int t = 0; t < tri.triangle_capacity(); ++t) {
      if (!tri.is_alive(t)) continue;
      CarrierFace cf;
      for (int k = 0; k < 3; ++k) {
        const int g = morph.patches[p].global_ids[tri.triangle(t).v[k]];
        if (carrier_of_[g] < 0) {
          carrier_of_[g] = static_cast<int>(carrier_vertex_.size());
          carrier_vertex_.push_back(g);
        }
        cf.v[k] = carrier_of_[g];
      }
      face_of_triangle[p][t] = static_cast<int>(faces_.size());
      faces_.push_back(cf);
    }
  }
  for (int g : carrier_vertex_) {
    source_.push_back(morph_source_[g]);
    target_.push_back(morph_target_[g]);
  }
  std::vector<Vec3> surface;  // the target normals per carrier vertex
  if (target_normals)
    for (int g : carrier_vertex_) surface.push_back((*target_normals)[g]);
  for (CarrierFace& f : faces_) make_face(f, target_normals ? &surface : nullptr);
  make_turns_consistent();
  factorize();
  const std::vector<Vec3> start = fit(0.0), end = fit(1.0);
  for (int c = 0; c < vertex_count(); ++c) {
    residual_source_.push_back(source_[c] - start[c]);
    residual_target_.push_back(target_[c] - end[c]);
  }
  place_free_vertices(morph, connectivity, face_of_triangle);
}

void ArapCarrier::make_face(CarrierFace& f, const std::vector<Vec3>* target_normals) {
  const Eigen::Matrix3d back = global_rotation_.conjugate().toRotationMatrix();
  const Vec3 &a = source_[f.v[0]], &b = source_[f.v[1]], &c = source_[f.v[2]];
  f.weight = {edge_weight(b - a, c - a), edge_weight(c - b, a - b), edge_weight(a - c, b - c)};
  const Eigen::Matrix3d from = edge_frame(a, b, c, Vec3::UnitZ());
  Eigen::Matrix3d to = edge_frame(target_[f.v[0]], target_[f.v[1]], target_[f.v[2]],
                                  global_rotation_.toRotationMatrix() * from.col(2));
  bool reoriented = false;
  if (target_normals) {
    const Vec3 n =
        (*target_normals)[f.v[0]] + (*target_normals)[f.v[1]] + (*target_normals)[f.v[2]];
    if (to.col(2).dot(n) < 0.0) {  // a chord turned against the target surface
      to.col(2) = -to.col(2);
      reoriented = true;
      ++reoriented_;
      for (double& w : f.weight) w *= 0.1;
    }
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(from);
  if (!lu.isInvertible()) return;  // a degenerate source triangle: it wants the identity
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(to * lu.inverse(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  Vec3 sigma = svd.singularValues();
  if (u.determinant() * svd.matrixV().determinant() < 0.0) {  // a mirrored image
    u.col(2) = -u.col(2);
    // A reoriented chord keeps its size (the mirror is the chord's, not the surface's); any
    // other mirrored or degenerate image is clamped to a thin but positive stretch. Both are
    // made exact at t = 1 by the blended-in end residual.
    if (!reoriented) sigma(2) = -sigma(2);
  }
  const double thin = 1e-3 * std::max(sigma(0), 1e-300);
  for (int k = 0; k < 3; ++k) f.log_stretch(k) = std::log(std::max(sigma(k), thin));
  f.stretch_axes = svd.matrixV();
  const Eigen::AngleAxisd rest(back * (u * svd.matrixV().transpose()));
  f.turn = rest.angle() * rest.axis();
}

void ArapCarrier::make_turns_consistent() {
  // A rest turn by angle a about axis n is also the turn by a - 2 pi about n: the same at t = 1,
  // but the opposite way in between. Two neighbours near a half turn that took different
  // representatives would swing apart mid-morph and crumple the surface between them, so each
  // triangle takes, breadth first from the least turned one of its component, the
  // representative nearest to the neighbour it was reached from.
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (int i = 0; i < face_count(); ++i)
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
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return faces_[a].turn.norm() < faces_[b].turn.norm(); });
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
        for (const Vec3& other :
             {Vec3(faces_[g].turn - full_turn), Vec3(faces_[g].turn + full_turn)})
          if ((other - faces_[f].turn).norm() < (best - faces_[f].turn).norm()) best = other;
        faces_[g].turn = best;
      }
    }
  }
}

Eigen::Matrix3d ArapCarrier::face_rotation(const CarrierFace& f, const Eigen::Matrix3d& global,
                                           double s) const {
  const double angle = f.turn.norm();
  if (!(angle > 0.0)) return global;
  return global * Eigen::AngleAxisd(s * angle, f.turn / angle).toRotationMatrix();
}

void ArapCarrier::factorize() {
  const int nc = vertex_count();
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
    throw InternalError(
        "the carrier's Laplacian for the arap trajectories is not positive definite");
}

std::vector<Vec3> ArapCarrier::fit(double s) const {
  const int nc = vertex_count();
  const Eigen::Matrix3d global =
      Eigen::Quaterniond::Identity().slerp(s, global_rotation_).toRotationMatrix();
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(solver_.rows(), 3);
  for (const CarrierFace& f : faces_) {
    const Vec3 size = (s * f.log_stretch).array().exp();
    const Eigen::Matrix3d map = face_rotation(f, global, s) * f.stretch_axes * size.asDiagonal() *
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
    mean[k] =
        (1.0 - s) * centroid_source_[k] + s * centroid_target_[k] - mean[k] / component_size_[k];
  for (int c = 0; c < nc; ++c) p[c] += mean[component_[c]];
  return p;
}

void ArapCarrier::place_free_vertices(const SurfaceMorph& morph,
                                      const std::vector<Triangulation>& connectivity,
                                      const std::vector<std::vector<int>>& face_of_triangle) {
  free_.assign(morph.vertices.size(), Placement{});
  std::vector<char> placed(morph.vertices.size(), 0);
  const Eigen::Matrix3d global = global_rotation_.toRotationMatrix();
  for (std::size_t patch = 0; patch < morph.patches.size(); ++patch) {
    const std::vector<int>& global_ids = morph.patches[patch].global_ids;
    const Triangulation& tri = connectivity[patch];
    int walk_from = first_present_vertex(tri);
    for (int v = 0; v < static_cast<int>(global_ids.size()) && walk_from >= 0; ++v) {
      const int g = global_ids[v];
      if (carrier_of_[g] >= 0 || placed[g]) continue;
      const int holder = triangle_holding(tri, tri.position(v), walk_from);
      const Face& corners = tri.triangle(holder).v;
      walk_from = corners[0];
      Placement& p = free_[g];
      p.face = face_of_triangle[patch][holder];
      const CarrierFace& f = faces_[p.face];
      // the carrier face of a live triangle has its corners in the same order
      p.weight = barycentric_weights(tri.position(corners[0]), tri.position(corners[1]),
                                     tri.position(corners[2]), tri.position(v));
      Vec3 base_source = Vec3::Zero(), base_target = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        base_source += p.weight[k] * source_[f.v[k]];
        base_target += p.weight[k] * target_[f.v[k]];
      }
      p.source_offset = morph_source_[g] - base_source;
      const double size = std::exp(f.log_stretch.sum() / 3.0);
      p.target_offset =
          face_rotation(f, global, 1.0).transpose() * (morph_target_[g] - base_target) / size;
      placed[g] = 1;
    }
  }
}

std::vector<Vec3> ArapCarrier::positions_at(double s) const {
  const std::vector<Vec3> fitted = fit(s);
  std::vector<Vec3> carrier(fitted.size());
  for (std::size_t c = 0; c < fitted.size(); ++c)
    carrier[c] = fitted[c] + (1.0 - s) * residual_source_[c] + s * residual_target_[c];
  const Eigen::Matrix3d global =
      Eigen::Quaterniond::Identity().slerp(s, global_rotation_).toRotationMatrix();
  std::vector<Vec3> out(free_.size());
  for (std::size_t g = 0; g < free_.size(); ++g) {
    if (const int c = carrier_of_[g]; c >= 0) {
      out[g] = carrier[c];
      continue;
    }
    const Placement& p = free_[g];
    if (p.face < 0) {  // in no patch (cannot happen for a built morph): the straight line
      out[g] = (1.0 - s) * morph_source_[g] + s * morph_target_[g];
      continue;
    }
    const CarrierFace& f = faces_[p.face];
    Vec3 base = Vec3::Zero();
    for (int k = 0; k < 3; ++k) base += p.weight[k] * carrier[f.v[k]];
    const double size = std::exp(s * f.log_stretch.sum() / 3.0);
    out[g] = base + size * (face_rotation(f, global, s) *
                            ((1.0 - s) * p.source_offset + s * p.target_offset));
  }
  return out;
}

}  // namespace metamorph
