#include "correspondence/spectral_nearest.h"

#include <algorithm>

namespace metamorph {
namespace {

constexpr int kRows = 4;    // source rows per block
constexpr int kLanes = 16;  // target rows per block: two 8-float vectors
constexpr float kFar = 3e38f;

typedef float Float8 __attribute__((vector_size(32)));

}  // namespace

/// The kernel on padded column-major blocks: `s` is ns x k (ns a multiple of kRows), `t` is
/// nt x k (nt a multiple of kLanes), `t_norm` the squared row norms of t (kFar on padding).
/// Not static: target_clones makes an ifunc of it. The clones must give the same bits on every
/// processor (the argmins decide the map, and the morph must not depend on the machine), so
/// this file is compiled with -ffp-contract=off (src/CMakeLists.txt): no FMA in the AVX2 clone,
/// one rounding per product and per sum as in the baseline; the summation order is the same.
#if defined(__x86_64__) && defined(__GNUC__)
#define METAMORPH_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define METAMORPH_SIMD_CLONES
#endif
METAMORPH_SIMD_CLONES void nearest_rows_kernel(
    const float* s, long ns, const float* t, long nt, const float* t_norm, int k, int* out) {
  for (long i = 0; i < ns; i += kRows) {
    float best[kRows] = {kFar, kFar, kFar, kFar};
    int arg[kRows] = {0, 0, 0, 0};
    for (long j = 0; j < nt; j += kLanes) {
      Float8 a00 = {}, a01 = {}, a10 = {}, a11 = {}, a20 = {}, a21 = {}, a30 = {}, a31 = {};
      for (int c = 0; c < k; ++c) {
        Float8 t0, t1;
        __builtin_memcpy(&t0, t + c * nt + j, sizeof t0);
        __builtin_memcpy(&t1, t + c * nt + j + 8, sizeof t1);
        const float* sc = s + c * ns + i;
        a00 += sc[0] * t0, a01 += sc[0] * t1;
        a10 += sc[1] * t0, a11 += sc[1] * t1;
        a20 += sc[2] * t0, a21 += sc[2] * t1;
        a30 += sc[3] * t0, a31 += sc[3] * t1;
      }
      float dots[kRows][kLanes];
      __builtin_memcpy(dots[0], &a00, 32), __builtin_memcpy(dots[0] + 8, &a01, 32);
      __builtin_memcpy(dots[1], &a10, 32), __builtin_memcpy(dots[1] + 8, &a11, 32);
      __builtin_memcpy(dots[2], &a20, 32), __builtin_memcpy(dots[2] + 8, &a21, 32);
      __builtin_memcpy(dots[3], &a30, 32), __builtin_memcpy(dots[3] + 8, &a31, 32);
      for (int r = 0; r < kRows; ++r)
        for (int l = 0; l < kLanes; ++l) {
          const float d = t_norm[j + l] - 2.0f * dots[r][l];
          if (d < best[r]) best[r] = d, arg[r] = static_cast<int>(j + l);
        }
    }
    for (int r = 0; r < kRows; ++r) out[i + r] = arg[r];
  }
}

std::vector<int> nearest_rows(const Eigen::MatrixXf& source, const Eigen::MatrixXf& target) {
  const Eigen::Index ns = source.rows(), nt = target.rows(), k = source.cols();
  const Eigen::Index ns_pad = (ns + kRows - 1) / kRows * kRows;
  const Eigen::Index nt_pad = (nt + kLanes - 1) / kLanes * kLanes;
  Eigen::MatrixXf s = Eigen::MatrixXf::Zero(ns_pad, k), t = Eigen::MatrixXf::Zero(nt_pad, k);
  s.topRows(ns) = source;
  t.topRows(nt) = target;
  Eigen::VectorXf t_norm = Eigen::VectorXf::Constant(nt_pad, kFar);
  t_norm.head(nt) = target.rowwise().squaredNorm();
  std::vector<int> out(ns_pad, 0);
  nearest_rows_kernel(s.data(), ns_pad, t.data(), nt_pad, t_norm.data(), static_cast<int>(k),
                      out.data());
  out.resize(ns);
  return out;
}

}  // namespace metamorph
