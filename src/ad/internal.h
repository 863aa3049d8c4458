// Helpers shared by the op implementations (not part of the public API).
#pragma once

#include <omp.h>

#include <Eigen/Core>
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

// for i in [0, n): f(i), over OpenMP threads when n >= min_parallel.
template <class F>
inline void ParallelFor(int64_t n, int64_t min_parallel, F&& f) {
  if (n < min_parallel || omp_get_max_threads() == 1) {
    for (int64_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (int64_t i = 0; i < n; ++i) f(i);
}

// Sum of x[0..n) in double over fixed contiguous per-thread ranges, combined
// in thread order: the same result for the same thread count.
inline double DeterministicSum(const float* x, int64_t n) {
  if (n < (1 << 18)) {
    double s = 0.0;
    for (int64_t i = 0; i < n; ++i) s += x[i];
    return s;
  }
  const int nt = omp_get_max_threads();
  std::vector<double> part(static_cast<size_t>(nt), 0.0);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const int nth = omp_get_num_threads();
    const int64_t lo = n * t / nth, hi = n * (t + 1) / nth;
    double s = 0.0;
    for (int64_t i = lo; i < hi; ++i) s += x[i];
    part[static_cast<size_t>(t)] = s;
  }
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

}  // namespace egads::ad
