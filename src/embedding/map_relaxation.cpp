#include "embedding/map_relaxation.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/uniform_grid.h"

namespace metamorph {

namespace {

/// Point location in one embedded patch: the surface point (and the face) at a domain point,
/// nothing outside the embedding (a probe of the line search may step out of the domain).
class PatchLocator {
 public:
  PatchLocator(const TriangleMesh& mesh, const std::vector<Point2>& domain)
      : mesh_(mesh), domain_(domain) {
    grid_ = UniformGrid(mesh.num_faces(), mesh.faces.size(), [&](int t, Point2& lo, Point2& hi) {
      lo = hi = domain[mesh.faces[t][0]];
      for (int v : mesh.faces[t]) {
        lo = {std::min(lo.x, domain[v].x), std::min(lo.y, domain[v].y)};
        hi = {std::max(hi.x, domain[v].x), std::max(hi.y, domain[v].y)};
      }
    });
  }

  struct Hit {
    int face;
    Vec3 point;
  };

  std::optional<Hit> locate(const Point2& q) const {
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) return std::nullopt;
    for (int t : grid_.bucket(grid_.cell_x(q.x), grid_.cell_y(q.y))) {
      const Face& f = mesh_.faces[t];
      const Point2 &a = domain_[f[0]], &b = domain_[f[1]], &c = domain_[f[2]];
      if (!in_closed_triangle(a, b, c, q)) continue;
      const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      const double wa = ((b.x - q.x) * (c.y - q.y) - (b.y - q.y) * (c.x - q.x)) / area;
      const double wb = ((c.x - q.x) * (a.y - q.y) - (c.y - q.y) * (a.x - q.x)) / area;
      const Vec3 p = wa * mesh_.positions[f[0]] + wb * mesh_.positions[f[1]] +
                     (1.0 - wa - wb) * mesh_.positions[f[2]];
      return Hit{t, p};
    }
    return std::nullopt;
  }

 private:
  const TriangleMesh& mesh_;
  const std::vector<Point2>& domain_;
  UniformGrid grid_;
};

/// A triangle in its own plane: (|e1|, 0), (e1·e2 / |e1|, |e1 × e2| / |e1|); false when
/// degenerate.
bool flatten(const Vec3& a, const Vec3& b, const Vec3& c, double m[4]) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double l = e1.norm();
  const double h = e1.cross(e2).norm();
  if (!(l > 0) || !(h > 0)) return false;
  m[0] = l, m[1] = e1.dot(e2) / l, m[2] = 0, m[3] = h / l;  // columns x1, x2 (row-major)
  return true;
}

constexpr double kHuge = 1e30;

/// The per-triangle part of the energy: the target triangle's flattened inverse and area.
struct TriangleFrame {
  double inverse[4] = {0, 0, 0, 0};  // row-major 2×2
  double area = 0;
};

/// The image triangle a, b, c in the plane normal to `n` (the source surface's normal there):
/// columns (|e1'|, 0) and (e2'·u, e2'·(n × u)) of the projected edges, so a triangle facing
/// against the surface has a negative determinant.
bool flatten_on(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n, double m[4]) {
  const Vec3 e1 = b - a - (b - a).dot(n) * n, e2 = c - a - (c - a).dot(n) * n;
  const double l = e1.norm();
  if (!(l > 0)) return false;
  const Vec3 u = e1 / l;
  m[0] = l, m[1] = e2.dot(u), m[2] = 0, m[3] = e2.dot(n.cross(u));
  return true;
}

/// The conformal (MIPS) distortion |A|² / det A of the linear map A from the moving mesh's
/// triangle to its image (2 for a similarity, whatever the size), times the triangle's area;
/// below a small determinant it goes on as a steep linear wall, so that an image triangle
/// facing against the surface (or degenerate) is pushed out instead of sitting on an infinite
/// plateau.
double triangle_energy(const TriangleFrame& frame, const Vec3 (&images)[3],
                       const Vec3 (&normals)[3]) {
  if (frame.area <= 0) return 0;
  const Vec3 sum = normals[0] + normals[1] + normals[2];
  const double sn = sum.norm();
  double y[4];
  if (!(sn > 0) || !flatten_on(images[0], images[1], images[2], sum / sn, y)) return kHuge;
  const double* x = frame.inverse;
  const double m00 = y[0] * x[0] + y[1] * x[2], m01 = y[0] * x[1] + y[1] * x[3];
  const double m10 = y[2] * x[0] + y[3] * x[2], m11 = y[2] * x[1] + y[3] * x[3];
  const double det = m00 * m11 - m01 * m10;
  const double frob = m00 * m00 + m01 * m01 + m10 * m10 + m11 * m11;
  constexpr double kFloor = 1e-2;  // of the area ratio, both patches scaled to one area
  if (det >= kFloor) return frame.area * frob / det;
  return frame.area * (frob / kFloor + 1e6 * (kFloor - det));
}

double mesh_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const Face& f : mesh.faces)
    area += 0.5 * (mesh.positions[f[1]] - mesh.positions[f[0]])
                      .cross(mesh.positions[f[2]] - mesh.positions[f[0]])
                      .norm();
  return area;
}

/// The relaxation state of one patch: images of the moving mesh's vertices ("target" here) on
/// the other surface ("source" here, scaled to the moving patch's area).
class Relaxer {
 public:
  Relaxer(const TriangleMesh& source, const std::vector<Point2>& source_domain,
          const TriangleMesh& target, std::vector<Point2>& domain)
      : locator_(source, source_domain), source_(source), target_(target), domain_(domain) {
    const double source_area = mesh_area(source);
    scale_ = source_area > 0 ? std::sqrt(mesh_area(target) / source_area) : 1.0;
    incident_.resize(target.num_vertices());
    frames_.resize(target.num_faces());
    for (int f = 0; f < target.num_faces(); ++f) {
      const Face& face = target.faces[f];
      for (int v : face) incident_[v].push_back(f);
      double x[4];
      if (!flatten(target.positions[face[0]], target.positions[face[1]], target.positions[face[2]],
                   x))
        continue;
      const double det = x[0] * x[3] - x[1] * x[2];
      frames_[f].inverse[0] = x[3] / det, frames_[f].inverse[1] = -x[1] / det;
      frames_[f].inverse[2] = -x[2] / det, frames_[f].inverse[3] = x[0] / det;
      frames_[f].area = 0.5 * det;
    }
    images_.assign(target.num_vertices(), Vec3::Zero());
    normals_.assign(target.num_vertices(), Vec3::Zero());
    for (int v = 0; v < target.num_vertices(); ++v)
      if (const auto hit = locator_.locate(domain_[v])) {
        images_[v] = scale_ * hit->point;
        normals_[v] = normal_of(hit->face);
      }
  }

  /// One Gauss-Seidel step at v: a backtracking line search down the energy's gradient (by
  /// central differences); true when the vertex moved.
  bool relax_vertex(int v, double& step, int halvings) {
    const Point2 p = domain_[v];
    double ring = 0;
    for (int f : incident_[v])
      for (int w : target_.faces[f])
        ring = std::max(ring, std::hypot(domain_[w].x - p.x, domain_[w].y - p.y));
    if (!(ring > 0)) return false;
    if (step <= 0) step = 0.2 * ring;
    const double h = 1e-4 * ring;
    const double e0 = energy_at(v, images_[v], normals_[v]);
    double g[2];
    for (int axis = 0; axis < 2; ++axis) {
      Point2 lo = p, hi = p;
      (axis == 0 ? lo.x : lo.y) -= h;
      (axis == 0 ? hi.x : hi.y) += h;
      const auto a = locator_.locate(lo), b = locator_.locate(hi);
      if (!a || !b) return false;
      g[axis] = (energy_at(v, scale_ * b->point, normal_of(b->face)) -
                 energy_at(v, scale_ * a->point, normal_of(a->face))) /
                (2 * h);
    }
    const double norm = std::hypot(g[0], g[1]);
    if (!(norm > 0) || !std::isfinite(norm)) return false;
    double s = std::min(step, 0.5 * ring);
    for (int k = 0; k <= halvings; ++k, s *= 0.5) {
      const Point2 q{p.x - s * g[0] / norm, p.y - s * g[1] / norm};
      if (!ring_positive(v, q)) continue;
      const auto hit = locator_.locate(q);
      if (!hit) continue;
      const Vec3 image = scale_ * hit->point, normal = normal_of(hit->face);
      if (energy_at(v, image, normal) < e0) {
        domain_[v] = q;
        images_[v] = image;
        normals_[v] = normal;
        step = 1.5 * s;
        return true;
      }
    }
    step = 0.25 * s;
    return false;
  }

 private:
  /// The energy of v's triangles with v's image (and the source normal there) as given.
  double energy_at(int v, const Vec3& image, const Vec3& normal) const {
    double e = 0;
    for (int f : incident_[v]) {
      const Face& face = target_.faces[f];
      Vec3 images[3], normals[3];
      for (int i = 0; i < 3; ++i) {
        images[i] = face[i] == v ? image : images_[face[i]];
        normals[i] = face[i] == v ? normal : normals_[face[i]];
      }
      e += triangle_energy(frames_[f], images, normals);
    }
    return e;
  }

  Vec3 normal_of(int face) const {
    const Face& g = source_.faces[face];
    const Vec3 n = (source_.positions[g[1]] - source_.positions[g[0]])
                       .cross(source_.positions[g[2]] - source_.positions[g[0]]);
    const double l = n.norm();
    return l > 0 ? Vec3(n / l) : Vec3::Zero();
  }

  /// Every triangle around v strictly counter-clockwise with v at q (exact).
  bool ring_positive(int v, const Point2& q) const {
    for (int f : incident_[v]) {
      const Face& face = target_.faces[f];
      auto at = [&](int i) -> const Point2& { return face[i] == v ? q : domain_[face[i]]; };
      if (orient2d(at(0), at(1), at(2)) <= 0) return false;
    }
    return true;
  }

  PatchLocator locator_;
  const TriangleMesh& source_;
  const TriangleMesh& target_;
  std::vector<Point2>& domain_;
  double scale_ = 1.0;
  std::vector<std::vector<int>> incident_;
  std::vector<TriangleFrame> frames_;
  std::vector<Vec3> images_, normals_;
};

double aspect(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double l = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double area2 = (b - a).cross(c - a).norm();
  return area2 > 0 ? l / area2 : kHuge;
}

}  // namespace

double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

int relax_embedding(const TriangleMesh& other, const std::vector<Point2>& other_domain,
                    const TriangleMesh& moving, const BoundaryLayout& layout,
                    const std::vector<int>& fixed, std::vector<Point2>& moving_domain,
                    const MapRelaxationOptions& options) {
  std::vector<char> frozen(moving.num_vertices(), 0);
  for (int v : fixed) frozen[v] = 1;
  for (int v = 0; v < moving.num_vertices(); ++v)
    if (layout.is_boundary(v)) frozen[v] = 1;
  Relaxer relaxer(other, other_domain, moving, moving_domain);
  std::vector<double> steps(moving.num_vertices(), 0.0);
  int moves = 0;
  for (int sweep = 0; sweep < options.sweeps; ++sweep)
    for (int v = 0; v < moving.num_vertices(); ++v)
      if (!frozen[v]) moves += relaxer.relax_vertex(v, steps[v], options.halvings);
  return moves;
}

void add_map_stretch(const TriangleMesh& mesh, const std::vector<Point2>& mesh_domain,
                     const TriangleMesh& other, const std::vector<Point2>& other_domain,
                     MapStretch& out) {
  const PatchLocator locator(other, other_domain);
  std::vector<Vec3> images(mesh.num_vertices(), Vec3::Zero());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (const auto hit = locator.locate(mesh_domain[v])) images[v] = hit->point;
  for (const Face& f : mesh.faces) {
    ++out.triangles;
    out.own_aspects.push_back(
        aspect(mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]));
    const Vec3 &a = images[f[0]], &b = images[f[1]], &c = images[f[2]];
    out.aspects.push_back(aspect(a, b, c));
    const Point2 centre{(mesh_domain[f[0]].x + mesh_domain[f[1]].x + mesh_domain[f[2]].x) / 3,
                        (mesh_domain[f[0]].y + mesh_domain[f[1]].y + mesh_domain[f[2]].y) / 3};
    const auto hit = locator.locate(centre);
    if (!hit) continue;
    const Face& g = other.faces[hit->face];
    const Vec3 normal = (other.positions[g[1]] - other.positions[g[0]])
                            .cross(other.positions[g[2]] - other.positions[g[0]]);
    if ((b - a).cross(c - a).dot(normal) < 0) ++out.against;
  }
}

}  // namespace metamorph
