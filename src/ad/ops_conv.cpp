// Convolutions as im2col + GEMM (and col2im for the way back), NCHW.
//
// The batch is folded into the GEMM: a tile of nb images becomes one column
// matrix col (C k k, nb P) with P = Ho Wo output pixels per image. Tiles are
// sized so that a tile's column matrix and GEMM output stay in a core's L2:
// im2col writes the columns, the GEMM reads them and the result is scattered
// back before they leave the cache. (A column matrix is 4-16x the size of
// its images; written to memory and read back, it made the convolutions
// memory-bound, and a second thread sped them up little.) Each thread runs
// whole tiles on its own contiguous share of the images, with serial GEMMs:
// one parallel region per op and no hand-off between threads. The split
// depends only on N and the thread count, and per-thread weight-gradient
// partial sums are added in thread order, so results are identical run to
// run.
#include <algorithm>
#include <cstring>
#include <type_traits>

#include "egads/ad/ops.h"
#include "egads/common/error.h"
#include "internal.h"

namespace egads::ad {

namespace {

// Geometry of one convolution seen from the image side:
// image (c, h, w) --kernel k, stride s, pad p--> output (ho, wo).
struct ConvGeom {
  int64_t c, h, w, k, s, p, ho, wo;
  int64_t rows() const { return c * k * k; }  // K of the GEMM
  int64_t pixels() const { return ho * wo; }  // P per image
};

// Images per tile: a tile's scratch (floats_per_image each: its columns and
// its GEMM output) stays near kTileFloats, inside a core's L2 cache.
constexpr int64_t kTileFloats = int64_t{3} << 16;  // 768 KiB
int64_t TileImages(int64_t floats_per_image, int64_t n) {
  return std::clamp<int64_t>(kTileFloats / std::max<int64_t>(floats_per_image, 1), 1, std::max<int64_t>(n, 1));
}

// How many threads run the tiles of n images: one per tile at most, and one
// inside a parallel region (the caller is already parallel).
int TileThreads(int64_t n, int64_t tile) {
  const int64_t tiles = (n + tile - 1) / tile;
  return omp_in_parallel() ? 1 : static_cast<int>(std::clamp<int64_t>(tiles, 1, omp_get_max_threads()));
}

// body(thread, n0, nb) over tiles of at most `tile` of the n images; thread t
// of nt takes images [n t / nt, n (t + 1) / nt).
template <class F>
void ForEachTile(int64_t n, int64_t tile, int nt, F&& body) {
  auto run = [&](int t) {
    const int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
    for (int64_t n0 = lo; n0 < hi; n0 += tile) body(t, n0, std::min(tile, hi - n0));
  };
  if (nt <= 1) {
    run(0);
    return;
  }
#pragma omp parallel num_threads(nt)
  run(omp_get_thread_num());
}

// Weight-gradient accumulators for nt threads: thread 0 adds into dw itself,
// thread t > 0 into a zeroed partial of its own; AddPartials adds those in
// thread order.
struct WeightGradPartials {
  float* dw;
  float* partials = nullptr;  // (nt - 1) x size
  int64_t size;
  int nt;
  WeightGradPartials(Tape& tape, float* dw_, int64_t size_, int nt_) : dw(dw_), size(size_), nt(nt_) {
    if (dw == nullptr || nt <= 1) return;
    partials = tape.AllocFloats((nt - 1) * size);
    std::fill(partials, partials + (nt - 1) * size, 0.0f);
  }
  float* For(int thread) const { return thread == 0 ? dw : partials + (thread - 1) * size; }
  void AddPartials() const {
    if (partials == nullptr) return;
    for (int t = 1; t < nt; ++t) {
      const float* p = For(t);
      for (int64_t i = 0; i < size; ++i) dw[i] += p[i];
    }
  }
};

// Reused scratch of the calling thread (ops run one at a time on a thread,
// a tile at a time in it); grows to the largest need.
float* Scratch(int slot, int64_t n) {
  thread_local std::vector<float, CacheAlignedAllocator<float>> bufs[4];  // aligned: see tensor.h
  auto& b = bufs[slot];
  if (static_cast<int64_t>(b.size()) < n) b.resize(static_cast<size_t>(n));
  return b.data();
}

// out[ow] = in[ow * s] for ow in [lo, hi); S > 0 fixes the stride at compile
// time so the loop vectorises.
template <int S>
inline void GatherRow(const float* __restrict in, float* __restrict out, int64_t lo, int64_t hi, int64_t s) {
  const int64_t st = S > 0 ? S : s;
  for (int64_t ow = lo; ow < hi; ++ow) out[ow] = in[ow * st];
}
// out[ow * s] += in[ow] for ow in [lo, hi).
template <int S>
inline void ScatterAddRow(const float* __restrict in, float* __restrict out, int64_t lo, int64_t hi, int64_t s) {
  const int64_t st = S > 0 ? S : s;
  for (int64_t ow = lo; ow < hi; ++ow) out[ow * st] += in[ow];
}

// Output columns ow whose input column ow*s - p + kj lies inside [0, w).
void ValidRange(const ConvGeom& g, int64_t kj, int64_t* lo, int64_t* hi) {
  const int64_t a = g.p - kj;          // need ow*s >= a
  const int64_t b = g.w - 1 + g.p - kj;  // need ow*s <= b
  *lo = a <= 0 ? 0 : (a + g.s - 1) / g.s;
  *hi = b < 0 ? 0 : b / g.s + 1;
  *lo = std::min(*lo, g.wo);
  *hi = std::max(*lo, std::min(*hi, g.wo));
}

// col[r, off + oh*wo + ow] = img[c, oh*s - p + ki, ow*s - p + kj] (0 outside),
// r = (c*k + ki)*k + kj. img: (c, h, w); col: (rows, ld).
void Im2Col(const ConvGeom& g, const float* img, float* col, int64_t ld, int64_t off) {
  for (int64_t c = 0; c < g.c; ++c)
    for (int64_t ki = 0; ki < g.k; ++ki)
      for (int64_t kj = 0; kj < g.k; ++kj) {
        float* row = col + ((c * g.k + ki) * g.k + kj) * ld + off;
        // valid ow: 0 <= ow*s - p + kj < w
        int64_t ow_lo, ow_hi;
        ValidRange(g, kj, &ow_lo, &ow_hi);
        for (int64_t oh = 0; oh < g.ho; ++oh) {
          float* out = row + oh * g.wo;
          const int64_t ih = oh * g.s - g.p + ki;
          if (ih < 0 || ih >= g.h) {
            std::fill(out, out + g.wo, 0.0f);
            continue;
          }
          const float* in = img + (c * g.h + ih) * g.w - g.p + kj;
          for (int64_t ow = 0; ow < ow_lo; ++ow) out[ow] = 0.0f;
          if (g.s == 1) {
            GatherRow<1>(in, out, ow_lo, ow_hi, 1);
          } else if (g.s == 2) {
            GatherRow<2>(in, out, ow_lo, ow_hi, 2);
          } else {
            GatherRow<0>(in, out, ow_lo, ow_hi, g.s);
          }
          for (int64_t ow = ow_hi; ow < g.wo; ++ow) out[ow] = 0.0f;
        }
      }
}

// Adjoint of Im2Col: img[c, ih, iw] += col[r, off + oh*wo + ow].
void Col2Im(const ConvGeom& g, const float* col, int64_t ld, int64_t off, float* img) {
  for (int64_t c = 0; c < g.c; ++c)
    for (int64_t ki = 0; ki < g.k; ++ki)
      for (int64_t kj = 0; kj < g.k; ++kj) {
        const float* row = col + ((c * g.k + ki) * g.k + kj) * ld + off;
        int64_t ow_lo, ow_hi;
        ValidRange(g, kj, &ow_lo, &ow_hi);
        for (int64_t oh = 0; oh < g.ho; ++oh) {
          const int64_t ih = oh * g.s - g.p + ki;
          if (ih < 0 || ih >= g.h) continue;
          const float* in = row + oh * g.wo;
          float* out = img + (c * g.h + ih) * g.w - g.p + kj;
          if (g.s == 1) {
            ScatterAddRow<1>(in, out, ow_lo, ow_hi, 1);
          } else if (g.s == 2) {
            ScatterAddRow<2>(in, out, ow_lo, ow_hi, 2);
          } else {
            ScatterAddRow<0>(in, out, ow_lo, ow_hi, g.s);
          }
        }
      }
}

// Narrow outputs (the deep encoder layers, 6 and 2 pixels a row; the
// decoder's 5) go through an index table instead: a row of 2-6 floats costs
// Im2Col's per-row work (window bounds, zero fill, stride dispatch) for
// little copying, so those layers ran several times slower per float than
// the wide ones. Without padding every window lies inside the image, so
// output pixel j = (n, oh, ow) of a tile reads tap (ki, kj) of channel c at
// c h w + ki w + kj + table[j]: one flat loop over the tile's nb P columns
// per (c, ki, kj). Col2Im's scatter through the table adds each column's
// entries in the row code's order, so both paths give the same bits.
constexpr int64_t kTableMaxWidth = 8;
bool UsesIndexTable(const ConvGeom& g, int64_t nb, int64_t img) {
  return g.p == 0 && g.wo <= kTableMaxWidth && nb * img < (int64_t{1} << 31);
}

// table[n P + oh wo + ow] = n img + oh s w + ow s (this thread's, reused).
const int32_t* IndexTable(const ConvGeom& g, int64_t nb, int64_t img) {
  thread_local std::vector<int32_t> table;
  const int64_t pix = g.pixels();
  table.resize(static_cast<size_t>(nb * pix));
  for (int64_t n = 0; n < nb; ++n)
    for (int64_t oh = 0; oh < g.ho; ++oh)
      for (int64_t ow = 0; ow < g.wo; ++ow)
        table[static_cast<size_t>((n * g.ho + oh) * g.wo + ow)] = static_cast<int32_t>(n * img + (oh * g.w + ow) * g.s);
  return table.data();
}

// Wide outputs of a strided convolution without padding read (and Col2Im
// adds into) an image whose rows are split into their stride phases:
// columns 0, s, 2s, ... first, then 1, s + 1, ..., and so on. Tap kj of
// output column ow is input column ow s + kj, which is entry ow + kj / s of
// phase kj % s: every output row becomes a contiguous copy (or add) instead
// of a strided gather, and the split and its merge back cost one pass over
// an image that is in cache. Same values, same order of adds.
bool UsesPhaseSplit(const ConvGeom& g) { return g.p == 0 && g.s >= 2; }

// Where phase q of a row of w columns starts in the split row.
int64_t PhaseStart(int64_t w, int64_t s, int64_t q) {
  int64_t start = 0;
  for (int64_t r = 0; r < q; ++r) start += (w - r + s - 1) / s;
  return start;
}

// split[row, PhaseStart(q) + i] = img[row, q + i s] (kMerge: the way back).
// Stride 2, the model's, interleaves two phases in one loop that vectorises.
template <bool kMerge>
void SplitPhases(const ConvGeom& g, const float* from, float* to) {
  const int64_t rows = g.c * g.h, w = g.w;
  if (g.s == 2) {
    const int64_t e = (w + 1) / 2;  // even columns
    for (int64_t r = 0; r < rows; ++r) {
      const float* __restrict in = from + r * w;
      float* __restrict out = to + r * w;
      for (int64_t i = 0; i < w / 2; ++i) {
        if constexpr (kMerge) {
          out[2 * i] = in[i];
          out[2 * i + 1] = in[e + i];
        } else {
          out[i] = in[2 * i];
          out[e + i] = in[2 * i + 1];
        }
      }
      if (w % 2 == 1) {
        if constexpr (kMerge) {
          out[w - 1] = in[e - 1];
        } else {
          out[e - 1] = in[w - 1];
        }
      }
    }
    return;
  }
  for (int64_t q = 0; q < g.s; ++q) {
    const int64_t start = PhaseStart(w, g.s, q), len = (w - q + g.s - 1) / g.s;
    for (int64_t r = 0; r < rows; ++r) {
      const float* __restrict in = from + r * w;
      float* __restrict out = to + r * w;
      for (int64_t i = 0; i < len; ++i) {
        if constexpr (kMerge) {
          out[q + i * g.s] = in[start + i];
        } else {
          out[start + i] = in[q + i * g.s];
        }
      }
    }
  }
}

// The image's first row of tap (c, ki, kj) in the split layout.
inline int64_t SplitTap(const ConvGeom& g, int64_t c, int64_t ki, int64_t kj) {
  return (c * g.h + ki) * g.w + PhaseStart(g.w, g.s, kj % g.s) + kj / g.s;
}

// Both directions between nb images img floats apart and col (rows, nb P),
// image n at column n P: kToCols gathers the images' taps into col (Im2Col),
// otherwise col is added back into the images (Col2Im, its adjoint). Narrow
// outputs go through the index table, wide strided ones through the phase
// split, the rest row by row.
template <bool kToCols>
void MoveTaps(const ConvGeom& g, std::conditional_t<kToCols, const float*, float*> imgs, int64_t img, int64_t nb,
              std::conditional_t<kToCols, float*, const float*> col) {
  const int64_t pix = g.pixels(), cols = nb * pix;
  if (UsesIndexTable(g, nb, img)) {
    const int32_t* __restrict table = IndexTable(g, nb, img);
    for (int64_t c = 0; c < g.c; ++c)
      for (int64_t ki = 0; ki < g.k; ++ki)
        for (int64_t kj = 0; kj < g.k; ++kj) {
          auto* __restrict row = col + ((c * g.k + ki) * g.k + kj) * cols;
          auto* __restrict tap = imgs + (c * g.h + ki) * g.w + kj;
          for (int64_t j = 0; j < cols; ++j) {
            if constexpr (kToCols) {
              row[j] = tap[table[j]];
            } else {
              tap[table[j]] += row[j];  // one column per pixel of a row: no clash
            }
          }
        }
  } else if (UsesPhaseSplit(g)) {
    float* split = Scratch(3, img);
    for (int64_t n = 0; n < nb; ++n) {
      SplitPhases<false>(g, imgs + n * img, split);
      for (int64_t c = 0; c < g.c; ++c)
        for (int64_t ki = 0; ki < g.k; ++ki)
          for (int64_t kj = 0; kj < g.k; ++kj) {
            auto* row = col + ((c * g.k + ki) * g.k + kj) * cols + n * pix;
            float* tap = split + SplitTap(g, c, ki, kj);
            for (int64_t oh = 0; oh < g.ho; ++oh) {
              if constexpr (kToCols) {
                std::memcpy(row + oh * g.wo, tap + oh * g.s * g.w, static_cast<size_t>(g.wo) * 4);
              } else {
                const float* __restrict in = row + oh * g.wo;
                float* __restrict out = tap + oh * g.s * g.w;
                for (int64_t ow = 0; ow < g.wo; ++ow) out[ow] += in[ow];
              }
            }
          }
      if constexpr (!kToCols) SplitPhases<true>(g, split, imgs + n * img);
    }
  } else {
    for (int64_t n = 0; n < nb; ++n) {
      if constexpr (kToCols) {
        Im2Col(g, imgs + n * img, col, cols, n * pix);
      } else {
        Col2Im(g, col, cols, n * pix, imgs + n * img);
      }
    }
  }
}

// Im2Col of nb images into col (rows, nb P), and Col2Im back.
void Im2ColImages(const ConvGeom& g, const float* imgs, int64_t img, int64_t nb, float* col) {
  MoveTaps<true>(g, imgs, img, nb, col);
}
void Col2ImImages(const ConvGeom& g, const float* col, int64_t nb, float* imgs, int64_t img) {
  MoveTaps<false>(g, imgs, img, nb, col);
}

// (nb, ch, P) block of a batch tensor <-> (ch, nb*P) GEMM layout.
void BatchToCols(const float* x, int64_t nb, int64_t ch, int64_t pix, float* cols) {
  for (int64_t n = 0; n < nb; ++n)
    for (int64_t c = 0; c < ch; ++c)
      std::memcpy(cols + c * nb * pix + n * pix, x + (n * ch + c) * pix, static_cast<size_t>(pix) * 4);
}
// x[n, c, :] (+)= cols[c, n*P:] (+ bias[c]), then max(0, .) when kRelu.
template <bool kAccumulate, bool kRelu = false>
void ColsToBatch(const float* cols, int64_t nb, int64_t ch, int64_t pix, const float* bias, float* x) {
  static_assert(!(kAccumulate && kRelu), "a fused ReLU follows a plain write");
  for (int64_t n = 0; n < nb; ++n)
    for (int64_t c = 0; c < ch; ++c) {
      const float* src = cols + c * nb * pix + n * pix;
      float* dst = x + (n * ch + c) * pix;
      const float b = bias != nullptr ? bias[c] : 0.0f;
      for (int64_t i = 0; i < pix; ++i) {
        if constexpr (kAccumulate) {
          dst[i] += src[i] + b;
        } else if constexpr (kRelu) {
          const float v = src[i] + b;
          dst[i] = v > 0.0f ? v : 0.0f;
        } else {
          dst[i] = src[i] + b;
        }
      }
    }
}

// ReLU's backward for one image: out[c * out_stride + i] = dy[c, i] where
// y[c, i] > 0, else 0 (dy, y: (ch, pix)); part[c] gets each channel's float
// sum, for the bias gradient (BiasFromParts).
void MaskImageGrad(const float* dy, const float* y, int64_t ch, int64_t pix, float* out, int64_t out_stride,
                   float* part) {
  for (int64_t c = 0; c < ch; ++c) {
    float s = 0.0f;
    for (int64_t i = 0; i < pix; ++i) {
      const float g = y[c * pix + i] > 0.0f ? dy[c * pix + i] : 0.0f;
      out[c * out_stride + i] = g;
      s += g;
    }
    part[c] = s;
  }
}
// The same for a (nb, ch, P) block, written in the (ch, nb*P) GEMM layout as
// BatchToCols does; part: (nb, ch).
void MaskedGradToCols(const float* dy, const float* y, int64_t nb, int64_t ch, int64_t pix, float* cols,
                      float* part) {
  for (int64_t n = 0; n < nb; ++n)
    MaskImageGrad(dy + n * ch * pix, y + n * ch * pix, ch, pix, cols + n * pix, nb * pix, part + n * ch);
}

// y = max(0, y) in place, for one image.
void ReluInPlace(float* y, int64_t n) {
  for (int64_t i = 0; i < n; ++i) y[i] = y[i] > 0.0f ? y[i] : 0.0f;
}

// dbias[c] += sum_{n, i} dy[n, c, i]; dy: (n, ch, pix). Fixed order.
void BiasGrad(const float* dy, int64_t n, int64_t ch, int64_t pix, float* db) {
  ParallelFor(ch, n * ch * pix >= (1 << 20) ? 2 : ch + 1, [&](int64_t c) {
    double s = 0.0;
    for (int64_t i = 0; i < n; ++i) {
      const float* r = dy + (i * ch + c) * pix;
      float part = 0.0f;
      for (int64_t j = 0; j < pix; ++j) part += r[j];
      s += part;
    }
    db[c] += static_cast<float>(s);
  });
}
// The same from per-(image, channel) float sums part (n, ch), summed in the
// order BiasGrad sums them, so a fused ReLU gives BiasGrad's bits.
void BiasFromParts(const float* part, int64_t n, int64_t ch, float* db) {
  for (int64_t c = 0; c < ch; ++c) {
    double s = 0.0;
    for (int64_t i = 0; i < n; ++i) s += part[i * ch + c];
    db[c] += static_cast<float>(s);
  }
}

// A conv node's fused activation (farg[0]: 1 = ReLU on the output).
bool FusedRelu(const Node& node) { return node.farg[0] != 0.0f; }

// iarg layout shared by both convs: {N, C, H, W, O, k, stride, pad}.
ConvGeom Conv2dGeom(const Node& node) {
  const int64_t h = node.iarg[2], w = node.iarg[3], k = node.iarg[5], s = node.iarg[6], p = node.iarg[7];
  return {node.iarg[1], h, w, k, s, p, (h + 2 * p - k) / s + 1, (w + 2 * p - k) / s + 1};
}

}  // namespace

// ---------------------------------------------------------------------------
// Conv2d: x: (N, C, H, W), w: (O, C, k, k), bias: (O) -> y: (N, O, Ho, Wo),
// Ho = (H + 2p - k)/s + 1. Per tile of nb images (K = C k k, P = Ho Wo):
//   forward   col (K, nb P) = im2col(x)           ; Y (O, nb P) = W (O, K) col
//             y[n, o, :] = Y[o, n P:] + bias[o]
//   backward  dY (O, nb P) <- dy                   ; dbias[o] += sum dy[:, o]
//             col = im2col(x) (built again: see Conv2d)
//             dW (O, K) += dY col^T               ; dcol (K, nb P) = W^T dY
//             dx += col2im(dcol)
// ---------------------------------------------------------------------------
namespace {
void Conv2dBackward(Tape& tape, const Node& node) {
  const Node& nx = tape.input(node, 0);
  const Node& nw = tape.input(node, 1);
  const ConvGeom g = Conv2dGeom(node);
  const int64_t n_total = node.iarg[0], o = node.iarg[4], kk = g.rows(), pix = g.pixels();
  float* dx = tape.InputGrad(node, 0);
  float* dw = tape.InputGrad(node, 1);
  float* db = node.num_inputs > 2 ? tape.InputGrad(node, 2) : nullptr;
  const bool relu = FusedRelu(node);
  if (db != nullptr && !relu) BiasGrad(node.grad, n_total, o, pix, db);
  if (dx == nullptr && dw == nullptr && (db == nullptr || !relu)) return;
  // With a fused ReLU, dY is masked by the output while it is copied into
  // the GEMM layout, and the bias gradient is summed from the masked rows.
  float* parts = relu ? tape.AllocFloats(n_total * o) : nullptr;
  const int64_t img = g.c * g.h * g.w, tile = TileImages((o + kk) * pix, n_total);
  const int nt = TileThreads(n_total, tile);
  const WeightGradPartials dws(tape, dw, o * kk, nt);
  ForEachTile(n_total, tile, nt, [&](int t, int64_t n0, int64_t nb) {
    const int64_t cols = nb * pix;
    float* dyc = Scratch(0, o * cols);                              // dY: (O, nb P)
    if (relu) {
      MaskedGradToCols(node.grad + n0 * o * pix, node.value + n0 * o * pix, nb, o, pix, dyc, parts + n0 * o);
    } else {
      BatchToCols(node.grad + n0 * o * pix, nb, o, pix, dyc);
    }
    float* col = Scratch(1, kk * cols);                             // col: (K, nb P)
    if (dw != nullptr) {
      Im2ColImages(g, nx.value + n0 * img, img, nb, col);
      Gemm(false, true, o, kk, cols, dyc, cols, col, cols, 1.0f, dws.For(t), kk);  // dW (O, K) += dY col^T
    }
    if (dx != nullptr) {
      Gemm(true, false, kk, cols, o, nw.value, kk, dyc, cols, 0.0f, col, cols);  // dcol (K, nb P) = W^T dY
      Col2ImImages(g, col, nb, dx + n0 * img, img);
    }
  });
  dws.AddPartials();
  tape.AddFlops(2.0 * o * kk * pix * n_total * ((dw != nullptr) + (dx != nullptr)));
  if (db != nullptr && relu) BiasFromParts(parts, n_total, o, db);
}
}  // namespace

Var Conv2d(Var x, Var w, Var bias, int stride, int pad, ConvActivation activation) {
  const Shape& sx = x.shape();
  const Shape& sw = w.shape();
  EGADS_CHECK(sx.ndim() == 4, "Conv2d x must be (N, C, H, W), got " << sx.ToString());
  EGADS_CHECK(sw.ndim() == 4 && sw[1] == sx[1] && sw[2] == sw[3],
              "Conv2d w must be (O, " << sx[1] << ", k, k), got " << sw.ToString());
  EGADS_CHECK(stride >= 1 && pad >= 0, "Conv2d stride " << stride << ", pad " << pad);
  if (bias.valid())
    EGADS_CHECK(bias.shape().ndim() == 1 && bias.shape()[0] == sw[0],
                "Conv2d bias must be (" << sw[0] << "), got " << bias.shape().ToString());
  const int64_t n_total = sx[0], o = sw[0], k = sw[2];
  const ConvGeom g{sx[1], sx[2], sx[3], k, stride, pad, (sx[2] + 2 * pad - k) / stride + 1,
                   (sx[3] + 2 * pad - k) / stride + 1};
  EGADS_CHECK(g.ho >= 1 && g.wo >= 1, "Conv2d output would be empty for " << sx.ToString() << ", k " << k);
  Tape& tape = *x.tape();
  const Shape out_shape{n_total, o, g.ho, g.wo};
  Var y = bias.valid() ? tape.AddNode(out_shape, {x, w, bias}, &Conv2dBackward)
                       : tape.AddNode(out_shape, {x, w}, &Conv2dBackward);
  Node& node = tape.node(y.id());
  node.iarg = {n_total, g.c, g.h, g.w, o, k, stride, pad};
  node.farg[0] = activation == ConvActivation::kRelu ? 1.0f : 0.0f;
  const float* xv = tape.node(x.id()).value;
  const float* bv = bias.valid() ? tape.node(bias.id()).value : nullptr;
  const float* wv = tape.node(w.id()).value;                        // W: (O, K)
  const int64_t kk = g.rows(), pix = g.pixels();
  float* yv = node.value;
  // The backward pass builds the columns again, tile by tile: cheaper than
  // keeping them (K N P floats, 4-16x the images) in memory until then.
  const int64_t tile = TileImages((o + kk) * pix, n_total);
  ForEachTile(n_total, tile, TileThreads(n_total, tile), [&](int, int64_t n0, int64_t nb) {
    const int64_t cols = nb * pix;
    float* col = Scratch(1, kk * cols);                             // col: (K, nb P)
    Im2ColImages(g, xv + n0 * g.c * g.h * g.w, g.c * g.h * g.w, nb, col);
    float* yc = Scratch(0, o * cols);                               // Y: (O, nb P)
    Gemm(false, false, o, cols, kk, wv, kk, col, cols, 0.0f, yc, cols);  // Y (O, nb P) = W col
    if (activation == ConvActivation::kRelu) {
      ColsToBatch<false, true>(yc, nb, o, pix, bv, yv + n0 * o * pix);  // y: (nb, O, Ho, Wo)
    } else {
      ColsToBatch<false>(yc, nb, o, pix, bv, yv + n0 * o * pix);
    }
  });
  tape.AddFlops(2.0 * o * kk * pix * n_total);
  return y;
}

// ---------------------------------------------------------------------------
// ConvTranspose2d: x: (N, C, H, W), w: (C, O, k, k), bias: (O)
//   -> y: (N, O, Ho, Wo), Ho = (H - 1)s - 2p + k. It is the adjoint of a
// Conv2d from y-space (O, Ho, Wo) to x-space (C, H, W); g below is that
// conv's geometry (K = O k k rows, P = H W pixels). Per tile of nb images:
//   forward   X (C, nb P) <- x                     ; col (K, nb P) = W^T (K, C) X
//             y = col2im(col) + bias
//   backward  dcol (K, nb P) = im2col(dy)          ; dbias[o] += sum dy[:, o]
//             dX (C, nb P) = W (C, K) dcol -> dx  ; dW (C, K) += X dcol^T
// A 1 x 1 input without padding (the decoder's first layer) skips the
// column matrices: see StampsOneKernel.
// ---------------------------------------------------------------------------
namespace {
ConvGeom ConvTGeom(const Node& node) {
  // iarg = {N, C, H, W, O, k, s, p}; g is the conv from (O, Ho, Wo) to (H, W).
  const int64_t h = node.iarg[2], w = node.iarg[3], o = node.iarg[4], k = node.iarg[5], s = node.iarg[6],
                p = node.iarg[7];
  return {o, (h - 1) * s - 2 * p + k, (w - 1) * s - 2 * p + k, k, s, p, h, w};
}

// A 1 x 1 input without padding stamps one kernel per image, without
// overlap: y (N, O k k) = x (N, C) W (C, O k k), a dense layer. The general
// path would shuffle single pixels in and out of column matrices for it.
bool StampsOneKernel(const Node& node) { return node.iarg[2] == 1 && node.iarg[3] == 1 && node.iarg[7] == 0; }

void ConvTranspose2dBackward(Tape& tape, const Node& node) {
  const Node& nx = tape.input(node, 0);
  const Node& nw = tape.input(node, 1);
  const ConvGeom g = ConvTGeom(node);
  const int64_t n_total = node.iarg[0], c = node.iarg[1], kk = g.rows(), pix = g.pixels();
  const int64_t out_img = g.c * g.h * g.w;  // O Ho Wo
  float* dx = tape.InputGrad(node, 0);
  float* dw = tape.InputGrad(node, 1);
  float* db = node.num_inputs > 2 ? tape.InputGrad(node, 2) : nullptr;
  const bool relu = FusedRelu(node);
  if (db != nullptr && !relu) BiasGrad(node.grad, n_total, g.c, g.h * g.w, db);
  if (dx == nullptr && dw == nullptr && (db == nullptr || !relu)) return;
  // With a fused ReLU, each image's dy is first masked by the output (in a
  // per-thread buffer of one image, so it stays in cache for im2col).
  float* parts = relu ? tape.AllocFloats(n_total * g.c) : nullptr;
  if (StampsOneKernel(node)) {  // out_img == kk
    const float* dy = node.grad;
    if (relu) {
      float* masked = tape.AllocFloats(n_total * kk);
      ParallelFor(n_total, n_total * kk >= (1 << 18) ? 2 : n_total + 1, [&](int64_t n) {
        MaskImageGrad(node.grad + n * kk, node.value + n * kk, g.c, g.h * g.w, masked + n * kk, g.h * g.w,
                      parts + n * g.c);
      });
      if (db != nullptr) BiasFromParts(parts, n_total, g.c, db);
      dy = masked;
    }
    if (dw != nullptr) Gemm(true, false, c, kk, n_total, nx.value, c, dy, kk, 1.0f, dw, kk);  // dW += x^T dy
    if (dx != nullptr) Gemm(false, true, n_total, c, kk, dy, kk, nw.value, kk, 1.0f, dx, c);  // dx += dy W^T
    tape.AddFlops(2.0 * c * kk * n_total * ((dw != nullptr) + (dx != nullptr)));
    return;
  }
  const int64_t tile = TileImages((c + kk) * pix, n_total);
  const int nt = TileThreads(n_total, tile);
  const WeightGradPartials dws(tape, dw, c * kk, nt);
  ForEachTile(n_total, tile, nt, [&](int t, int64_t n0, int64_t nb) {
    const int64_t cols = nb * pix;
    float* dcol = Scratch(1, kk * cols);                            // dcol: (K, nb P)
    const float* dy = node.grad + n0 * out_img;
    if (relu) {
      float* masked = Scratch(2, nb * out_img);  // this thread's
      for (int64_t n = 0; n < nb; ++n)
        MaskImageGrad(dy + n * out_img, node.value + (n0 + n) * out_img, g.c, g.h * g.w, masked + n * out_img, g.h * g.w,
                      parts + (n0 + n) * g.c);
      dy = masked;
    }
    Im2ColImages(g, dy, out_img, nb, dcol);
    float* xc = Scratch(0, c * cols);                               // X / dX: (C, nb P)
    if (dw != nullptr) {
      BatchToCols(nx.value + n0 * c * pix, nb, c, pix, xc);
      Gemm(false, true, c, kk, cols, xc, cols, dcol, cols, 1.0f, dws.For(t), kk);  // dW (C, K) += X dcol^T
    }
    if (dx != nullptr) {
      Gemm(false, false, c, cols, kk, nw.value, kk, dcol, cols, 0.0f, xc, cols);  // dX (C, nb P) = W dcol
      ColsToBatch<true>(xc, nb, c, pix, nullptr, dx + n0 * c * pix);
    }
  });
  dws.AddPartials();
  tape.AddFlops(2.0 * c * kk * pix * n_total * ((dw != nullptr) + (dx != nullptr)));
  if (db != nullptr && relu) BiasFromParts(parts, n_total, g.c, db);
}
}  // namespace

Var ConvTranspose2d(Var x, Var w, Var bias, int stride, int pad, ConvActivation activation) {
  const Shape& sx = x.shape();
  const Shape& sw = w.shape();
  EGADS_CHECK(sx.ndim() == 4, "ConvTranspose2d x must be (N, C, H, W), got " << sx.ToString());
  EGADS_CHECK(sw.ndim() == 4 && sw[0] == sx[1] && sw[2] == sw[3],
              "ConvTranspose2d w must be (" << sx[1] << ", O, k, k), got " << sw.ToString());
  EGADS_CHECK(stride >= 1 && pad >= 0, "ConvTranspose2d stride " << stride << ", pad " << pad);
  if (bias.valid())
    EGADS_CHECK(bias.shape().ndim() == 1 && bias.shape()[0] == sw[1],
                "ConvTranspose2d bias must be (" << sw[1] << "), got " << bias.shape().ToString());
  Tape& tape = *x.tape();
  const int64_t n_total = sx[0], c = sx[1], h = sx[2], w_in = sx[3], o = sw[1], k = sw[2];
  const int64_t ho = (h - 1) * stride - 2 * pad + k, wo = (w_in - 1) * stride - 2 * pad + k;
  EGADS_CHECK(ho >= 1 && wo >= 1, "ConvTranspose2d output would be empty");
  const Shape out_shape{n_total, o, ho, wo};
  Var y = bias.valid() ? tape.AddNode(out_shape, {x, w, bias}, &ConvTranspose2dBackward)
                       : tape.AddNode(out_shape, {x, w}, &ConvTranspose2dBackward);
  Node& node = tape.node(y.id());
  node.iarg = {n_total, c, h, w_in, o, k, stride, pad};
  const bool relu = activation == ConvActivation::kRelu;
  node.farg[0] = relu ? 1.0f : 0.0f;
  const ConvGeom g = ConvTGeom(node);
  const int64_t kk = g.rows(), pix = g.pixels(), out_img = o * ho * wo;
  const float* xv = tape.node(x.id()).value;
  const float* bv = bias.valid() ? tape.node(bias.id()).value : nullptr;
  const float* wv = tape.node(w.id()).value;                        // W: (C, K)
  float* yv = node.value;
  tape.AddFlops(2.0 * c * kk * pix * n_total);
  if (StampsOneKernel(node)) {  // y (N, O k k) = x (N, C) W (C, O k k) + bias
    Gemm(false, false, n_total, kk, c, xv, c, wv, kk, 0.0f, yv, kk);
    if (bv != nullptr || relu)
      ParallelFor(n_total, n_total * kk >= (1 << 18) ? 2 : n_total + 1, [&](int64_t n) {
        if (bv != nullptr)
          for (int64_t oc = 0; oc < o; ++oc) {
            float* img = yv + n * out_img + oc * ho * wo;
            for (int64_t i = 0; i < ho * wo; ++i) img[i] += bv[oc];
          }
        if (relu) ReluInPlace(yv + n * out_img, out_img);
      });
    return y;
  }
  const int64_t tile = TileImages((c + kk) * pix, n_total);
  ForEachTile(n_total, tile, TileThreads(n_total, tile), [&](int, int64_t n0, int64_t nb) {
    const int64_t cols = nb * pix;
    float* xc = Scratch(0, c * cols);                               // X: (C, nb P)
    BatchToCols(xv + n0 * c * pix, nb, c, pix, xc);
    float* col = Scratch(1, kk * cols);                             // col: (K, nb P)
    Gemm(true, false, kk, cols, c, wv, kk, xc, cols, 0.0f, col, cols);  // col (K, nb P) = W^T X
    float* imgs = yv + n0 * out_img;                                // nb x (O, Ho, Wo)
    for (int64_t n = 0; n < nb; ++n)
      for (int64_t oc = 0; oc < o; ++oc)
        std::fill(imgs + n * out_img + oc * ho * wo, imgs + n * out_img + (oc + 1) * ho * wo, bv ? bv[oc] : 0.0f);
    Col2ImImages(g, col, nb, imgs, out_img);
    if (relu) ReluInPlace(imgs, nb * out_img);                      // while the tile is in cache
  });
  return y;
}

}  // namespace egads::ad
