// Helpers shared by the op implementations (not part of the public API).
#pragma once

#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace egads::ad {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MapRM = Eigen::Map<MatrixRM>;
using ConstMapRM = Eigen::Map<const MatrixRM>;
using RowVec = Eigen::Matrix<float, 1, Eigen::Dynamic>;

// C (m, n; ldc) = op(A) op(B) + beta C on row-major buffers, op = transpose
// when ta / tb (A stored (k, m) when ta, else (m, k); B likewise). Threaded
// by a coarse, shape-determined split (gemm.cpp).
void Gemm(bool ta, bool tb, int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b, int64_t ldb,
          float beta, float* c, int64_t ldc);

// for i in [0, n): f(i), over OpenMP threads when n >= min_parallel, in
// blocks handed out dynamically (a thread that loses its core to another
// process does not stall the loop).
template <class F>
inline void ParallelFor(int64_t n, int64_t min_parallel, F&& f) {
  const int nt = omp_get_max_threads();
  if (n < min_parallel || nt == 1) {
    for (int64_t i = 0; i < n; ++i) f(i);
    return;
  }
  const int64_t block = std::max<int64_t>(1, n / (8 * nt));
#pragma omp parallel for schedule(dynamic, block)
  for (int64_t i = 0; i < n; ++i) f(i);
}

// Sum of x[0..n) in double, over fixed blocks whose partial sums are added
// in block order: the result does not depend on the thread count.
inline double DeterministicSum(const float* x, int64_t n) {
  constexpr int64_t kBlock = int64_t{1} << 16;
  const int64_t blocks = (n + kBlock - 1) / kBlock;
  auto block_sum = [&](int64_t b) {
    double s = 0.0;
    const int64_t hi = std::min(n, (b + 1) * kBlock);
    for (int64_t i = b * kBlock; i < hi; ++i) s += x[i];
    return s;
  };
  if (blocks <= 4 || omp_get_max_threads() == 1) {
    double s = 0.0;
    for (int64_t b = 0; b < blocks; ++b) s += block_sum(b);
    return s;
  }
  std::vector<double> part(static_cast<size_t>(blocks));
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t b = 0; b < blocks; ++b) part[static_cast<size_t>(b)] = block_sum(b);
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

}  // namespace egads::ad
