// Threaded GEMM on row-major buffers. Work is split coarsely into one
// independent Eigen GEMM per thread (over output columns, output rows, or —
// when the output is small and the inner dimension long — over the inner
// dimension with per-thread partial sums added in thread order). No
// fine-grained synchronisation, and the split depends only on the shapes and
// the thread count, so results are identical run to run.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <vector>

#include "egads/ad/tape.h"
#include "egads/common/error.h"
#include "internal.h"

namespace egads::ad {

namespace {

using Stride = Eigen::OuterStride<>;
using CMap = Eigen::Map<const MatrixRM, 0, Stride>;
using MMap = Eigen::Map<MatrixRM, 0, Stride>;

// op(X) of a row-major buffer: X is (rows, cols) with leading dim ld, or its
// transpose when trans. Returns op(X)[r0:r0+nr, c0:c0+nc] as an Eigen expression.
inline CMap Block(const float* x, int64_t ld, bool trans, int64_t r0, int64_t nr, int64_t c0, int64_t nc) {
  // Stored block: rows [r0, r0+nr) x cols [c0, c0+nc) of op(X); if trans, the
  // stored buffer's rows are op's columns.
  if (!trans) return CMap(x + r0 * ld + c0, nr, nc, Stride(ld));
  return CMap(x + c0 * ld + r0, nc, nr, Stride(ld));
}

void SerialGemm(bool ta, bool tb, int64_t m0, int64_t m, int64_t n0, int64_t n, int64_t k0, int64_t k, const float* a,
                int64_t lda, const float* b, int64_t ldb, float beta, float* c, int64_t ldc) {
  MMap cm(c, m, n, Stride(ldc));
  CMap ab = Block(a, lda, ta, m0, m, k0, k);  // op(A)[m0:, k0:] (stored form)
  CMap bb = Block(b, ldb, tb, k0, k, n0, n);  // op(B)[k0:, n0:] (stored form)
  // ab is the stored block of A; transpose() when ta gives (m, k).
  if (beta == 0.0f) {
    if (!ta && !tb) cm.noalias() = ab * bb;
    if (ta && !tb) cm.noalias() = ab.transpose() * bb;
    if (!ta && tb) cm.noalias() = ab * bb.transpose();
    if (ta && tb) cm.noalias() = ab.transpose() * bb.transpose();
  } else {
    if (beta != 1.0f) cm *= beta;
    if (!ta && !tb) cm.noalias() += ab * bb;
    if (ta && !tb) cm.noalias() += ab.transpose() * bb;
    if (!ta && tb) cm.noalias() += ab * bb.transpose();
    if (ta && tb) cm.noalias() += ab.transpose() * bb.transpose();
  }
}

std::mutex g_log_mutex;
std::atomic<std::vector<GemmCall>*> g_log{nullptr};  // set by GemmRecorder

}  // namespace

GemmRecorder::GemmRecorder(std::vector<GemmCall>* log) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  EGADS_CHECK(g_log.load() == nullptr, "one GemmRecorder at a time");
  g_log.store(log);
}

GemmRecorder::~GemmRecorder() {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_log.store(nullptr);
}

double TimeGemms(const std::vector<GemmCall>& calls) {
  // Scratch operands as large as the largest call; the values do not matter
  // for the time (no denormals: all ones).
  int64_t max_a = 1, max_b = 1, max_c = 1;
  for (const GemmCall& g : calls) {
    max_a = std::max(max_a, g.m * g.k);
    max_b = std::max(max_b, g.k * g.n);
    max_c = std::max(max_c, g.m * g.n);
  }
  std::vector<float> a(static_cast<size_t>(max_a), 1.0f), b(static_cast<size_t>(max_b), 1.0f);
  const int nt = omp_get_max_threads();
  std::vector<std::vector<float>> c(static_cast<size_t>(nt), std::vector<float>(static_cast<size_t>(max_c)));
  auto run = [&](const GemmCall& g, float* out) {
    Gemm(g.ta, g.tb, g.m, g.n, g.k, a.data(), g.ta ? g.m : g.k, b.data(), g.tb ? g.k : g.n, 0.0f, out, g.n);
  };
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < calls.size();) {
    if (!calls[i].in_parallel) {
      run(calls[i++], c[0].data());
      continue;
    }
    size_t end = i;
    while (end < calls.size() && calls[end].in_parallel) ++end;
    const int64_t lo = static_cast<int64_t>(i), hi = static_cast<int64_t>(end);
#pragma omp parallel for schedule(dynamic, 1)
    for (int64_t q = lo; q < hi; ++q) run(calls[static_cast<size_t>(q)], c[static_cast<size_t>(omp_get_thread_num())].data());
    i = end;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Gemm(bool ta, bool tb, int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b, int64_t ldb,
          float beta, float* c, int64_t ldc) {
  if (g_log.load(std::memory_order_relaxed) != nullptr) {  // benchmarks only; one relaxed load otherwise
    std::lock_guard<std::mutex> lock(g_log_mutex);
    if (std::vector<GemmCall>* log = g_log.load()) log->push_back({ta, tb, m, n, k, omp_in_parallel() != 0});
  }
  const int nt = omp_get_max_threads();
  const double flops = 2.0 * m * n * k;
  // Below ~0.3 ms a parallel region costs more than it saves; inside one
  // (a convolution's tile on its thread) the caller is already parallel.
  if (nt == 1 || flops < 3e7 || omp_in_parallel()) {
    SerialGemm(ta, tb, 0, m, 0, n, 0, k, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  // A few chunks per thread, handed out dynamically: a thread that loses its
  // core to another process does not hold the others up. Each chunk's result
  // does not depend on which thread computes it.
  const int64_t kMinChunk = 128;
  auto chunks_for = [&](int64_t len, int64_t min_chunk) {
    return static_cast<int>(std::min<int64_t>(4 * nt, std::max<int64_t>(1, len / min_chunk)));
  };
  if (n >= m && n >= 2 * kMinChunk) {  // split output columns
    const int nc = chunks_for(n, kMinChunk);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int q = 0; q < nc; ++q) {
      const int64_t lo = (n * q / nc) / 16 * 16, hi = q + 1 == nc ? n : (n * (q + 1) / nc) / 16 * 16;
      if (hi > lo) SerialGemm(ta, tb, 0, m, lo, hi - lo, 0, k, a, lda, b, ldb, beta, c + lo, ldc);
    }
  } else if (m >= 2 * kMinChunk) {  // split output rows
    const int nc = chunks_for(m, kMinChunk);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int q = 0; q < nc; ++q) {
      const int64_t lo = (m * q / nc) / 16 * 16, hi = q + 1 == nc ? m : (m * (q + 1) / nc) / 16 * 16;
      if (hi > lo) SerialGemm(ta, tb, lo, hi - lo, 0, n, 0, k, a, lda, b, ldb, beta, c + lo * ldc, ldc);
    }
  } else if (k >= 8 * kMinChunk) {  // small output, long inner dimension
    const int nc = chunks_for(k, 4 * kMinChunk);
    thread_local std::vector<float, CacheAlignedAllocator<float>> partial;  // aligned: see tensor.h
    partial.resize(static_cast<size_t>((nc - 1) * m * n));
    float* part = partial.data();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int q = 0; q < nc; ++q) {
      const int64_t lo = k * q / nc, hi = k * (q + 1) / nc;
      if (q == 0) {
        SerialGemm(ta, tb, 0, m, 0, n, lo, hi - lo, a, lda, b, ldb, beta, c, ldc);
      } else {
        SerialGemm(ta, tb, 0, m, 0, n, lo, hi - lo, a, lda, b, ldb, 0.0f, part + (q - 1) * m * n, n);
      }
    }
    MMap cm(c, m, n, Stride(ldc));
    for (int q = 1; q < nc; ++q) cm += ConstMapRM(part + (q - 1) * m * n, m, n);  // fixed order
  } else {
    SerialGemm(ta, tb, 0, m, 0, n, 0, k, a, lda, b, ldb, beta, c, ldc);
  }
}

}  // namespace egads::ad
