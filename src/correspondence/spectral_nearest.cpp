#include "correspondence/spectral_nearest.h"

#include <algorithm>

namespace metamorph {
namespace {

constexpr int kRows = 4;    // source rows per block
constexpr int kLanes = 16;  // target rows per block: two 8-float vectors
constexpr float kFar = 3e38f;

typedef float Float8 __attribute__((vector_size(32)));
typedef int Int8 __attribute__((vector_size(32)));

/// Per lane, keeps the distance `d` and its target row `row` where `d` is below the lane's best
/// (strict: a lane keeps the first, i.e. lowest, row of its least distance). A bit select, not
/// `?:`, so GCC and Clang compile it alike.
inline void keep_lower(const Float8& d, const Int8& row, Float8& best, Int8& arg) {
  const Int8 lower = d < best;
  best = (Float8)(((Int8)d & lower) | ((Int8)best & ~lower));
  arg = (row & lower) | (arg & ~lower);
}

/// The least of a row's 16 lane minima, ties to the lower target row: what one scan of the rows
/// in order with a strict comparison finds (each lane holds the lowest row of its own least).
inline int lowest_of(const Float8& best0, const Int8& arg0, const Float8& best1, const Int8& arg1) {
  float value[kLanes];
  int row[kLanes];
  __builtin_memcpy(value, &best0, 32), __builtin_memcpy(value + 8, &best1, 32);
  __builtin_memcpy(row, &arg0, 32), __builtin_memcpy(row + 8, &arg1, 32);
  float b = value[0];
  int a = row[0];
  for (int l = 1; l < kLanes; ++l)
    if (value[l] < b || (value[l] == b && row[l] < a)) b = value[l], a = row[l];
  return a;
}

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
METAMORPH_SIMD_CLONES void nearest_rows_kernel(const float* s, long ns, const float* t, long nt,
                                               const float* t_norm, int k, int* out) {
  const Int8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
  for (long i = 0; i < ns; i += kRows) {
    // Per source row and lane the least distance so far and its target row: the argmin is
    // taken in vectors, 16 target rows at a time, and the lanes are reduced once per row.
    Float8 best[kRows][2];
    Int8 arg[kRows][2];
    for (int r = 0; r < kRows; ++r)
      for (int h = 0; h < 2; ++h) best[r][h] = Float8{} + kFar, arg[r][h] = Int8{};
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
      // |t|^2 - 2 s.t: the doubling is exact, so one rounding as in a scalar d = n - 2 * dot.
      Float8 n0, n1;
      __builtin_memcpy(&n0, t_norm + j, sizeof n0);
      __builtin_memcpy(&n1, t_norm + j + 8, sizeof n1);
      const Int8 row0 = lane + static_cast<int>(j), row1 = row0 + 8;
      keep_lower(n0 - 2.0f * a00, row0, best[0][0], arg[0][0]);
      keep_lower(n1 - 2.0f * a01, row1, best[0][1], arg[0][1]);
      keep_lower(n0 - 2.0f * a10, row0, best[1][0], arg[1][0]);
      keep_lower(n1 - 2.0f * a11, row1, best[1][1], arg[1][1]);
      keep_lower(n0 - 2.0f * a20, row0, best[2][0], arg[2][0]);
      keep_lower(n1 - 2.0f * a21, row1, best[2][1], arg[2][1]);
      keep_lower(n0 - 2.0f * a30, row0, best[3][0], arg[3][0]);
      keep_lower(n1 - 2.0f * a31, row1, best[3][1], arg[3][1]);
    }
    for (int r = 0; r < kRows; ++r)
      out[i + r] = lowest_of(best[r][0], arg[r][0], best[r][1], arg[r][1]);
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
