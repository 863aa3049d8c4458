// Reductions and shape ops (reshape, slice, concat, stack, gather, permute).
// Most view x as (outer, n, inner) around one axis.
#include <cstring>
#include <numeric>

#include "egads/ad/ops.h"
#include "internal.h"
#include "egads/common/error.h"

namespace egads::ad {

namespace {

constexpr int64_t kParallelMin = 1 << 18;  // elements; smaller loops stay serial

int NormAxis(int axis, int ndim) {
  const int a = axis < 0 ? axis + ndim : axis;
  EGADS_CHECK(a >= 0 && a < ndim, "axis " << axis << " out of range for " << ndim << "-D tensor");
  return a;
}

// (outer, n, inner) sizes around `axis`.
void SplitAt(const Shape& s, int axis, int64_t* outer, int64_t* n, int64_t* inner) {
  *outer = 1;
  *inner = 1;
  for (int i = 0; i < axis; ++i) *outer *= s[i];
  for (int i = axis + 1; i < s.ndim(); ++i) *inner *= s[i];
  *n = s[axis];
}

Shape WithDim(const Shape& s, int axis, int64_t size) {
  Shape r = s;
  r[axis] = size;
  return r;
}

Shape WithoutDim(const Shape& s, int axis) {
  std::vector<int64_t> d = s.ToVector();
  d.erase(d.begin() + axis);
  return Shape(d);
}

}  // namespace

// ---------------------------------------------------------------------------
// Sum / Mean over one axis. x: (outer, n, inner) -> (outer, inner) scaled by
// farg[0] (1 for Sum, 1/n for Mean). iarg = {outer, n, inner}.
// ---------------------------------------------------------------------------
namespace {
void ReduceBackward(Tape& tape, const Node& node) {
  float* dx = tape.InputGrad(node, 0);
  if (dx == nullptr) return;
  const int64_t outer = node.iarg[0], n = node.iarg[1], inner = node.iarg[2];
  const float scale = node.farg[0];
  const float* dy = node.grad;
  if (inner == 1) {  // reducing the last axis
    ParallelFor(outer, outer * n >= kParallelMin ? 2 : outer + 1, [&](int64_t o) {
      const float g = scale * dy[o];
      float* dxr = dx + o * n;
      for (int64_t j = 0; j < n; ++j) dxr[j] += g;
    });
    return;
  }
  ParallelFor(outer, outer * n * inner >= kParallelMin ? 2 : outer + 1, [&](int64_t o) {
    for (int64_t j = 0; j < n; ++j) {
      float* dxr = dx + (o * n + j) * inner;
      const float* dyr = dy + o * inner;
      for (int64_t i = 0; i < inner; ++i) dxr[i] += scale * dyr[i];
    }
  });
}

Var Reduce(Var x, int axis, bool keepdim, bool mean) {
  Tape& tape = *x.tape();
  const Shape& s = x.shape();
  const int a = NormAxis(axis, s.ndim());
  int64_t outer, n, inner;
  SplitAt(s, a, &outer, &n, &inner);
  Var out = tape.AddNode(keepdim ? WithDim(s, a, 1) : WithoutDim(s, a), {x}, &ReduceBackward);
  Node& node = tape.node(out.id());
  node.iarg = {outer, n, inner, 0, 0, 0, 0, 0};
  node.farg[0] = mean ? 1.0f / static_cast<float>(n) : 1.0f;
  const float* xv = tape.node(x.id()).value;
  float* y = node.value;
  const float scale = node.farg[0];
  if (inner == 1) {  // reducing the last axis: one dot-like sum per row
    ParallelFor(outer, outer * n >= kParallelMin ? 2 : outer + 1, [&](int64_t o) {
      const float* xr = xv + o * n;
      float s = 0.0f;
      for (int64_t j = 0; j < n; ++j) s += xr[j];
      y[o] = s * scale;
    });
    return out;
  }
  ParallelFor(outer, outer * n * inner >= kParallelMin ? 2 : outer + 1, [&](int64_t o) {
    float* yr = y + o * inner;
    for (int64_t i = 0; i < inner; ++i) yr[i] = 0.0f;
    for (int64_t j = 0; j < n; ++j) {
      const float* xr = xv + (o * n + j) * inner;
      for (int64_t i = 0; i < inner; ++i) yr[i] += xr[i];
    }
    for (int64_t i = 0; i < inner; ++i) yr[i] *= scale;
  });
  return out;
}

// x: any -> () scalar = farg[0] * sum(x). Summed in double over fixed
// per-thread ranges, so the result is the same run to run.
void ReduceAllBackward(Tape& tape, const Node& node) {
  float* dx = tape.InputGrad(node, 0);
  if (dx == nullptr) return;
  const float g = node.grad[0] * node.farg[0];
  const int64_t size = tape.input(node, 0).shape.numel();
  ParallelFor(size, kParallelMin, [&](int64_t i) { dx[i] += g; });
}

Var ReduceAll(Var x, bool mean) {
  Tape& tape = *x.tape();
  Var out = tape.AddNode(Shape{}, {x}, &ReduceAllBackward);
  Node& node = tape.node(out.id());
  const int64_t size = x.numel();
  node.farg[0] = mean ? 1.0f / static_cast<float>(size) : 1.0f;
  node.value[0] = static_cast<float>(DeterministicSum(tape.node(x.id()).value, size) * node.farg[0]);
  return out;
}
}  // namespace

Var Sum(Var x, int axis, bool keepdim) { return Reduce(x, axis, keepdim, false); }
Var Mean(Var x, int axis, bool keepdim) { return Reduce(x, axis, keepdim, true); }
Var SumAll(Var x) { return ReduceAll(x, false); }
Var MeanAll(Var x) { return ReduceAll(x, true); }

// ---------------------------------------------------------------------------
// Reshape: x -> shape with equal numel; a view of x's buffer. dx += dy.
// ---------------------------------------------------------------------------
namespace {
void ReshapeBackward(Tape& tape, const Node& node) {
  if (tape.ShareGradWithInput(node, 0)) return;  // dx is dy, no copy
  float* dx = tape.InputGrad(node, 0);
  if (dx == nullptr) return;
  const int64_t size = node.shape.numel();
  const float* dy = node.grad;
  ParallelFor(size, kParallelMin, [&](int64_t i) { dx[i] += dy[i]; });
}
}  // namespace

Var Reshape(Var x, const Shape& shape) {
  Shape s = shape;
  int infer = -1;
  int64_t known = 1;
  for (int i = 0; i < s.ndim(); ++i) {
    if (s[i] == -1) {
      EGADS_CHECK(infer < 0, "Reshape allows one -1, got " << shape.ToString());
      infer = i;
    } else {
      known *= s[i];
    }
  }
  if (infer >= 0) {
    EGADS_CHECK(known > 0 && x.numel() % known == 0,
                "cannot reshape " << x.shape().ToString() << " to " << shape.ToString());
    s[infer] = x.numel() / known;
  }
  EGADS_CHECK(s.numel() == x.numel(), "cannot reshape " << x.shape().ToString() << " to " << shape.ToString());
  Tape& tape = *x.tape();
  Var out = tape.AddNode(s, {x}, &ReshapeBackward, /*alias_value=*/true);
  tape.node(out.id()).value = tape.node(x.id()).value;
  return out;
}

// ---------------------------------------------------------------------------
// Slice: x: (outer, n, inner) -> (outer, end - begin, inner).
// iarg = {outer, n, inner, begin, m}.
// ---------------------------------------------------------------------------
namespace {
void SliceBackward(Tape& tape, const Node& node) {
  float* dx = tape.InputGrad(node, 0);
  if (dx == nullptr) return;
  const int64_t outer = node.iarg[0], n = node.iarg[1], inner = node.iarg[2], begin = node.iarg[3],
                m = node.iarg[4];
  const float* dy = node.grad;
  for (int64_t o = 0; o < outer; ++o) {
    float* dxr = dx + (o * n + begin) * inner;
    const float* dyr = dy + o * m * inner;
    for (int64_t i = 0; i < m * inner; ++i) dxr[i] += dyr[i];
  }
}
}  // namespace

Var Slice(Var x, int axis, int64_t begin, int64_t end) {
  Tape& tape = *x.tape();
  const Shape& s = x.shape();
  const int a = NormAxis(axis, s.ndim());
  EGADS_CHECK(0 <= begin && begin < end && end <= s[a],
              "Slice [" << begin << ", " << end << ") out of range for axis " << a << " of " << s.ToString());
  int64_t outer, n, inner;
  SplitAt(s, a, &outer, &n, &inner);
  const int64_t m = end - begin;
  Var out = tape.AddNode(WithDim(s, a, m), {x}, &SliceBackward);
  Node& node = tape.node(out.id());
  node.iarg = {outer, n, inner, begin, m, 0, 0, 0};
  const float* xv = tape.node(x.id()).value;
  for (int64_t o = 0; o < outer; ++o)
    std::memcpy(node.value + o * m * inner, xv + (o * n + begin) * inner, static_cast<size_t>(m * inner) * 4);
  return out;
}

// ---------------------------------------------------------------------------
// Concat: xs[k]: (outer, n_k, inner) -> (outer, sum n_k, inner).
// iarg = {outer, inner, axis, total}.
// ---------------------------------------------------------------------------
namespace {
void ConcatBackward(Tape& tape, const Node& node) {
  const int64_t outer = node.iarg[0], inner = node.iarg[1], axis = node.iarg[2], total = node.iarg[3];
  int64_t offset = 0;
  for (int k = 0; k < node.num_inputs; ++k) {
    const int64_t nk = tape.input(node, k).shape[static_cast<int>(axis)];
    float* dx = tape.InputGrad(node, k);
    if (dx != nullptr) {
      for (int64_t o = 0; o < outer; ++o) {
        const float* dyr = node.grad + (o * total + offset) * inner;
        float* dxr = dx + o * nk * inner;
        for (int64_t i = 0; i < nk * inner; ++i) dxr[i] += dyr[i];
      }
    }
    offset += nk;
  }
}
}  // namespace

Var Concat(const std::vector<Var>& xs, int axis) {
  EGADS_CHECK(!xs.empty(), "Concat of nothing");
  Tape& tape = *xs[0].tape();
  const Shape& s0 = xs[0].shape();
  const int a = NormAxis(axis, s0.ndim());
  int64_t total = 0;
  for (const Var& x : xs) {
    const Shape& s = x.shape();
    EGADS_CHECK(s.ndim() == s0.ndim(), "Concat of " << s0.ToString() << " and " << s.ToString());
    for (int i = 0; i < s.ndim(); ++i)
      EGADS_CHECK(i == a || s[i] == s0[i],
                  "Concat along " << a << " of " << s0.ToString() << " and " << s.ToString());
    total += s[a];
  }
  int64_t outer, n, inner;
  SplitAt(s0, a, &outer, &n, &inner);
  Var out = tape.AddNode(WithDim(s0, a, total), xs, &ConcatBackward);
  Node& node = tape.node(out.id());
  node.iarg = {outer, inner, a, total, 0, 0, 0, 0};
  int64_t offset = 0;
  for (const Var& x : xs) {
    const int64_t nk = x.shape()[a];
    const float* xv = tape.node(x.id()).value;
    for (int64_t o = 0; o < outer; ++o)
      std::memcpy(node.value + (o * total + offset) * inner, xv + o * nk * inner,
                  static_cast<size_t>(nk * inner) * 4);
    offset += nk;
  }
  return out;
}

// xs[k]: S -> S with a new axis (size xs.size()) at `axis`: reshape + concat.
Var Stack(const std::vector<Var>& xs, int axis) {
  EGADS_CHECK(!xs.empty(), "Stack of nothing");
  const Shape& s0 = xs[0].shape();
  const int a = axis < 0 ? axis + s0.ndim() + 1 : axis;
  EGADS_CHECK(a >= 0 && a <= s0.ndim(), "Stack axis " << axis << " out of range for " << s0.ToString());
  std::vector<int64_t> d = s0.ToVector();
  d.insert(d.begin() + a, 1);
  std::vector<Var> parts;
  parts.reserve(xs.size());
  for (const Var& x : xs) {
    EGADS_CHECK(x.shape() == s0, "Stack of " << s0.ToString() << " and " << x.shape().ToString());
    parts.push_back(Reshape(x, Shape(d)));
  }
  return Concat(parts, a);
}

// ---------------------------------------------------------------------------
// IndexSelect: x: (outer, n, inner), index: (m) -> (outer, m, inner).
// iarg = {outer, n, inner, m}; node.index = the indices.
// Backward scatters: dx[o, index[j], i] += dy[o, j, i].
// ---------------------------------------------------------------------------
namespace {
void IndexSelectBackward(Tape& tape, const Node& node) {
  float* dx = tape.InputGrad(node, 0);
  if (dx == nullptr) return;
  const int64_t outer = node.iarg[0], n = node.iarg[1], inner = node.iarg[2], m = node.iarg[3];
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t j = 0; j < m; ++j) {
      float* dxr = dx + (o * n + node.index[j]) * inner;
      const float* dyr = node.grad + (o * m + j) * inner;
      for (int64_t i = 0; i < inner; ++i) dxr[i] += dyr[i];
    }
}
}  // namespace

Var IndexSelect(Var x, int axis, const std::vector<int64_t>& index) {
  Tape& tape = *x.tape();
  const Shape& s = x.shape();
  const int a = NormAxis(axis, s.ndim());
  int64_t outer, n, inner;
  SplitAt(s, a, &outer, &n, &inner);
  const int64_t m = static_cast<int64_t>(index.size());
  EGADS_CHECK(m > 0, "IndexSelect with no indices");
  Var out = tape.AddNode(WithDim(s, a, m), {x}, &IndexSelectBackward);
  int64_t* idx = tape.AllocInts(m);
  for (int64_t j = 0; j < m; ++j) {
    EGADS_CHECK(index[j] >= 0 && index[j] < n, "index " << index[j] << " out of range [0, " << n << ")");
    idx[j] = index[j];
  }
  Node& node = tape.node(out.id());
  node.iarg = {outer, n, inner, m, 0, 0, 0, 0};
  node.index = idx;
  const float* xv = tape.node(x.id()).value;
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t j = 0; j < m; ++j)
      std::memcpy(node.value + (o * m + j) * inner, xv + (o * n + idx[j]) * inner, static_cast<size_t>(inner) * 4);
  return out;
}

// ---------------------------------------------------------------------------
// Permute: x: ndim d -> out.shape[i] = x.shape[perm[i]]. Padded to 4-D;
// iarg[0..3] = out dims, iarg[4..7] = x strides seen from out's axes.
// ---------------------------------------------------------------------------
namespace {
template <bool kBackward>
void PermuteLoop(const Node& node, const float* src, float* dst) {
  const int64_t* d = node.iarg.data();
  const int64_t* st = node.iarg.data() + 4;
  int64_t o = 0;
  for (int64_t i0 = 0; i0 < d[0]; ++i0)
    for (int64_t i1 = 0; i1 < d[1]; ++i1)
      for (int64_t i2 = 0; i2 < d[2]; ++i2) {
        int64_t in = i0 * st[0] + i1 * st[1] + i2 * st[2];
        for (int64_t i3 = 0; i3 < d[3]; ++i3, ++o, in += st[3]) {
          if constexpr (kBackward) {
            dst[in] += src[o];
          } else {
            dst[o] = src[in];
          }
        }
      }
}

void PermuteBackward(Tape& tape, const Node& node) {
  float* dx = tape.InputGrad(node, 0);
  if (dx != nullptr) PermuteLoop<true>(node, node.grad, dx);
}
}  // namespace

Var Permute(Var x, const std::vector<int>& perm) {
  Tape& tape = *x.tape();
  const Shape& s = x.shape();
  const int nd = s.ndim();
  EGADS_CHECK(static_cast<int>(perm.size()) == nd, "Permute of " << s.ToString() << " needs " << nd << " axes");
  std::vector<int64_t> in_stride(static_cast<size_t>(nd));
  int64_t st = 1;
  for (int i = nd - 1; i >= 0; --i) {
    in_stride[static_cast<size_t>(i)] = st;
    st *= s[i];
  }
  std::vector<int64_t> out_dims(static_cast<size_t>(nd));
  std::vector<bool> seen(static_cast<size_t>(nd), false);
  std::array<int64_t, 8> iarg{1, 1, 1, 1, 0, 0, 0, 0};
  for (int i = 0; i < nd; ++i) {
    const int p = perm[static_cast<size_t>(i)];
    EGADS_CHECK(p >= 0 && p < nd && !seen[static_cast<size_t>(p)], "Permute: bad axis list");
    seen[static_cast<size_t>(p)] = true;
    out_dims[static_cast<size_t>(i)] = s[p];
    iarg[static_cast<size_t>(4 - nd + i)] = s[p];
    iarg[static_cast<size_t>(8 - nd + i)] = in_stride[static_cast<size_t>(p)];
  }
  Var out = tape.AddNode(Shape(out_dims), {x}, &PermuteBackward);
  Node& node = tape.node(out.id());
  node.iarg = iarg;
  PermuteLoop<false>(node, tape.node(x.id()).value, node.value);
  return out;
}

Var Transpose(Var x) {
  EGADS_CHECK(x.shape().ndim() == 2, "Transpose needs (M, N), got " << x.shape().ToString());
  return Permute(x, {1, 0});
}

}  // namespace egads::ad
