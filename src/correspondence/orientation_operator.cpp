#include "correspondence/orientation_operator.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <vector>

namespace metamorph {
namespace {

/// A face of positive area with its unit normal and the gradients of its corners' hat
/// functions: n x (opposite edge, counter-clockwise) / 2A.
struct FaceGradients {
  Face corners;
  Vec3 n;
  std::array<Vec3, 3> grad;
  double area2 = 0.0;  ///< twice the area
};

std::vector<FaceGradients> face_gradients(const TriangleMesh& mesh) {
  std::vector<FaceGradients> out;
  out.reserve(mesh.faces.size());
  for (const Face& t : mesh.faces) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    const Vec3 normal2 = (b - a).cross(c - a);  // twice the area times the unit normal
    const double area2 = normal2.norm();
    if (area2 <= 0.0) continue;
    FaceGradients g;
    g.corners = t;
    g.n = normal2 / area2;
    g.area2 = area2;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = mesh.positions[t[(i + 1) % 3]];
      const Vec3& q = mesh.positions[t[(i + 2) % 3]];
      g.grad[i] = g.n.cross(q - p) / area2;
    }
    out.push_back(g);
  }
  return out;
}

/// The operator's entries as triplets, 9 per face in the order (face, column corner i, row
/// corner v): <n, grad f x grad h_i> on the face, a third of it times the face's area to each
/// corner vertex (area-weighted average; <n, grad f x grad h> = <grad h, n x grad f>).
std::vector<Eigen::Triplet<double>> operator_entries(const std::vector<FaceGradients>& faces,
                                                     const Eigen::VectorXd& f) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(9 * faces.size());
  for (const FaceGradients& g : faces) {
    const Face& t = g.corners;
    const Vec3 grad_f = f[t[0]] * g.grad[0] + f[t[1]] * g.grad[1] + f[t[2]] * g.grad[2];
    const Vec3 across = g.n.cross(grad_f);
    for (int i = 0; i < 3; ++i) {
      const double value = g.grad[i].dot(across) * g.area2 / 6.0;
      for (int v = 0; v < 3; ++v) entries.emplace_back(t[v], t[i], value);
    }
  }
  return entries;
}

/// Per triplet, its place in the compressed values of the matrix built from them.
std::vector<int> value_slots(const Eigen::SparseMatrix<double>& w,
                             const std::vector<Eigen::Triplet<double>>& entries) {
  std::vector<int> out;
  out.reserve(entries.size());
  const int* outer = w.outerIndexPtr();
  const int* inner = w.innerIndexPtr();
  for (const Eigen::Triplet<double>& e : entries)
    out.push_back(static_cast<int>(
        std::lower_bound(inner + outer[e.col()], inner + outer[e.col() + 1], e.row()) - inner));
  return out;
}

}  // namespace

Eigen::MatrixXd orientation_operator(const TriangleMesh& mesh, const Eigen::MatrixXd& basis,
                                     const Eigen::VectorXd& f) {
  return orientation_operators(mesh, basis, f).front();
}

std::vector<Eigen::MatrixXd> orientation_operators(const TriangleMesh& mesh,
                                                   const Eigen::MatrixXd& basis,
                                                   const Eigen::MatrixXd& functions) {
  // The operator as a sparse vertex x vertex matrix first (3 x 3 entries per face), then
  // Phi^T (W Phi): two sparse-dense products instead of a k x k update per face corner.
  const std::vector<FaceGradients> faces = face_gradients(mesh);
  Eigen::SparseMatrix<double> w(mesh.num_vertices(), mesh.num_vertices());
  std::vector<int> slots;
  std::vector<char> filled;
  std::vector<Eigen::MatrixXd> out;
  for (Eigen::Index column = 0; column < functions.cols(); ++column) {
    const std::vector<Eigen::Triplet<double>> entries =
        operator_entries(faces, functions.col(column));
    if (column == 0) {
      w.setFromTriplets(entries.begin(), entries.end());
      slots = value_slots(w, entries);
      filled.assign(w.nonZeros(), 0);
    } else {
      // The same pattern: the values as setFromTriplets sums them (duplicates in triplet
      // order, the first one taken as it is), so the bits of a matrix built anew.
      double* value = w.valuePtr();
      std::fill(filled.begin(), filled.end(), 0);
      for (std::size_t e = 0; e < entries.size(); ++e) {
        const int s = slots[e];
        value[s] = filled[s] ? value[s] + entries[e].value() : entries[e].value();
        filled[s] = 1;
      }
    }
    const Eigen::MatrixXd applied = w * basis;
    out.push_back(basis.transpose() * applied);
  }
  return out;
}

}  // namespace metamorph
