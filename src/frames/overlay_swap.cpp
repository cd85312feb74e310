#include "frames/overlay_swap.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "frames/frame_vector_math.h"
#include "frames/second_pass_edge_swap.h"

namespace metamorph {

namespace {
constexpr int kSwapsPerFace = 4;

using frame_math::cross;
using frame_math::D3;
using frame_math::dot;
using frame_math::kNarrowAngle;
using frame_math::minus;

std::uint64_t key(int a, int b) {
  return (std::uint64_t{static_cast<std::uint32_t>(a)} << 32) | static_cast<std::uint32_t>(b);
}
}  // namespace

bool is_consistent_swap(const Vec3& x, const Vec3& p, const Vec3& y, const Vec3& q) {
  const D3 a = cross(minus(p, x), minus(q, x)), b = cross(minus(p, q), minus(y, q));
  const D3 old_normal{a.x + b.x, a.y + b.y, a.z + b.z};
  const D3 n1 = cross(minus(p, x), minus(y, x)), n2 = cross(minus(y, x), minus(q, x));
  return dot(n1, n2) > 0.0 && dot(n1, old_normal) > 0.0 && dot(n2, old_normal) > 0.0;
}

int swap_flat_overlay_edges(std::vector<Face>& faces, const std::function<Vec3(int)>& position,
                            const std::function<bool(int, int)>& edge_elsewhere) {
  const int n = static_cast<int>(faces.size());
  if (n < 2) return 0;
  std::unordered_map<std::uint64_t, int> face_of;  // directed edge -> overlay face
  face_of.reserve(3 * faces.size());
  std::vector<double> quality(faces.size());
  auto quality_of = [&](const Face& f) {
    return smallest_angle_quality(position(f[0]), position(f[1]), position(f[2]));
  };
  for (int f = 0; f < n; ++f) {
    for (int i = 0; i < 3; ++i) face_of[key(faces[f][i], faces[f][(i + 1) % 3])] = f;
    quality[f] = quality_of(faces[f]);
  }
  int swaps = 0;
  // Edge (a, b) of face f = (a, b, x), against g = (b, a, y): swapped to (x, a, y), (x, y, b).
  auto attempt = [&](int f, int i) {
    const int a = faces[f][i], b = faces[f][(i + 1) % 3], x = faces[f][(i + 2) % 3];
    const auto found = face_of.find(key(b, a));
    if (found == face_of.end()) return false;  // the region's boundary
    const int g = found->second;
    const double before = std::min(quality[f], quality[g]);
    if (before >= kNarrowAngle) return false;
    const int j = faces[g][0] == b ? 0 : (faces[g][1] == b ? 1 : 2);
    const int y = faces[g][(j + 2) % 3];
    if (face_of.count(key(x, y)) || face_of.count(key(y, x))) return false;
    const Vec3 px = position(x), pa = position(a), py = position(y), pb = position(b);
    const double after =
        std::min(smallest_angle_quality(px, pa, py), smallest_angle_quality(px, py, pb));
    if (!(after > before * (1.0 + 1e-9) + 1e-15)) return false;
    if (!is_consistent_swap(px, pa, py, pb) || !is_flat_swap(px, pa, py, pb, kOverlayFlatness))
      return false;
    if (x >= 0 && y >= 0 && edge_elsewhere(x, y)) return false;
    for (int k = 0; k < 3; ++k) {
      face_of.erase(key(faces[f][k], faces[f][(k + 1) % 3]));
      face_of.erase(key(faces[g][k], faces[g][(k + 1) % 3]));
    }
    faces[f] = {x, a, y};
    faces[g] = {x, y, b};
    for (const int h : {f, g}) {
      for (int k = 0; k < 3; ++k) face_of[key(faces[h][k], faces[h][(k + 1) % 3])] = h;
      quality[h] = quality_of(faces[h]);
    }
    ++swaps;
    return true;
  };
  for (int f = 0; f < n; ++f) {
    int done = 0;
    for (int i = 0; i < 3 && done < kSwapsPerFace; ++i)
      if (attempt(f, i)) {
        ++done;
        i = -1;  // the face's edges are new: try them all again
      }
  }
  return swaps;
}

}  // namespace metamorph
