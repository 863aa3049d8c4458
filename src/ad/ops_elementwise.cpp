// Elementwise ops: unary, with-a-scalar, and broadcasting binary. Each op is
// one struct holding its forward F and its derivative next to each other.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "egads/ad/ops.h"
#include "egads/common/error.h"
#include "internal.h"

namespace egads::ad {

namespace {

constexpr int64_t kParallelMin = 1 << 18;  // elements; smaller loops stay serial

// ---------------------------------------------------------------------------
// Unary ops. Op::F(x, farg) is the forward; Op::D(x, y, farg) is dy/dx given
// the input x and output y. Backward: dx += dy * D(x, y).
// ---------------------------------------------------------------------------

template <class Op>
void UnaryBackward(Tape& tape, const Node& n) {
  float* dx = tape.InputGrad(n, 0);
  if (dx == nullptr) return;
  const float* x = tape.input(n, 0).value;
  const float* y = n.value;
  const float* dy = n.grad;
  const float* farg = n.farg.data();
  const int64_t size = n.shape.numel();
  ParallelFor(size, kParallelMin, [&](int64_t i) { dx[i] += dy[i] * Op::D(x[i], y[i], farg); });
}

template <class Op>
Var UnaryOp(Var x, float a0 = 0.0f, float a1 = 0.0f) {
  Tape& tape = *x.tape();
  Var out = tape.AddNode(x.shape(), {x}, &UnaryBackward<Op>);
  Node& n = tape.node(out.id());
  n.farg = {a0, a1, 0.0f, 0.0f};
  const float* xv = tape.node(x.id()).value;
  float* y = n.value;
  const float* farg = n.farg.data();
  const int64_t size = n.shape.numel();
  ParallelFor(size, kParallelMin, [&](int64_t i) { y[i] = Op::F(xv[i], farg); });
  return out;
}

// y = -x
struct NegOp {
  static float F(float x, const float*) { return -x; }
  static float D(float, float, const float*) { return -1.0f; }
};
// y = e^x
struct ExpOp {
  static float F(float x, const float*) { return std::exp(x); }
  static float D(float, float y, const float*) { return y; }
};
// y = log x
struct LogOp {
  static float F(float x, const float*) { return std::log(x); }
  static float D(float x, float, const float*) { return 1.0f / x; }
};
// y = tanh x
struct TanhOp {
  static float F(float x, const float*) { return std::tanh(x); }
  static float D(float, float y, const float*) { return 1.0f - y * y; }
};
// y = 1 / (1 + e^-x)
struct SigmoidOp {
  static float F(float x, const float*) { return 1.0f / (1.0f + std::exp(-x)); }
  static float D(float, float y, const float*) { return y * (1.0f - y); }
};
// y = log(1 + e^x) = max(x, 0) + log1p(e^-|x|)
struct SoftplusOp {
  static float F(float x, const float*) { return std::max(x, 0.0f) + std::log1p(std::exp(-std::abs(x))); }
  static float D(float x, float, const float*) { return 1.0f / (1.0f + std::exp(-x)); }
};
// y = max(x, 0)
struct ReluOp {
  static float F(float x, const float*) { return x > 0.0f ? x : 0.0f; }
  static float D(float x, float, const float*) { return x > 0.0f ? 1.0f : 0.0f; }
};
// y = x (x > 0), alpha (e^x - 1) otherwise; farg[0] = alpha
struct EluOp {
  static float F(float x, const float* a) { return x > 0.0f ? x : a[0] * std::expm1(x); }
  static float D(float x, float y, const float* a) { return x > 0.0f ? 1.0f : y + a[0]; }
};
// y = x^2
struct SquareOp {
  static float F(float x, const float*) { return x * x; }
  static float D(float x, float, const float*) { return 2.0f * x; }
};
// y = sqrt x
struct SqrtOp {
  static float F(float x, const float*) { return std::sqrt(x); }
  static float D(float, float y, const float*) { return 0.5f / y; }
};
// y = |x|
struct AbsOp {
  static float F(float x, const float*) { return std::abs(x); }
  static float D(float x, float, const float*) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f); }
};
// y = log|x|
struct LogAbsOp {
  static float F(float x, const float*) { return std::log(std::abs(x)); }
  static float D(float x, float, const float*) { return 1.0f / x; }
};
// y = atanh x
struct AtanhOp {
  static float F(float x, const float*) { return std::atanh(x); }
  static float D(float x, float, const float*) { return 1.0f / (1.0f - x * x); }
};
// y = min(max(x, lo), hi); farg = {lo, hi}
struct ClampOp {
  static float F(float x, const float* a) { return std::min(std::max(x, a[0]), a[1]); }
  static float D(float x, float, const float* a) { return (x >= a[0] && x <= a[1]) ? 1.0f : 0.0f; }
};
// y = x + c; farg[0] = c
struct AddScalarOp {
  static float F(float x, const float* a) { return x + a[0]; }
  static float D(float, float, const float*) { return 1.0f; }
};
// y = c x; farg[0] = c
struct MulScalarOp {
  static float F(float x, const float* a) { return x * a[0]; }
  static float D(float, float, const float* a) { return a[0]; }
};
// y = c - x; farg[0] = c
struct RSubScalarOp {
  static float F(float x, const float* a) { return a[0] - x; }
  static float D(float, float, const float*) { return -1.0f; }
};
// y = x^p; farg[0] = p
struct PowScalarOp {
  static float F(float x, const float* a) { return std::pow(x, a[0]); }
  static float D(float x, float, const float* a) { return a[0] * std::pow(x, a[0] - 1.0f); }
};

}  // namespace

Var Neg(Var x) { return UnaryOp<NegOp>(x); }
Var Exp(Var x) { return UnaryOp<ExpOp>(x); }
Var Log(Var x) { return UnaryOp<LogOp>(x); }
Var Tanh(Var x) { return UnaryOp<TanhOp>(x); }
Var Sigmoid(Var x) { return UnaryOp<SigmoidOp>(x); }
Var Softplus(Var x) { return UnaryOp<SoftplusOp>(x); }
Var Relu(Var x) { return UnaryOp<ReluOp>(x); }
Var Elu(Var x, float alpha) { return UnaryOp<EluOp>(x, alpha); }
Var Square(Var x) { return UnaryOp<SquareOp>(x); }
Var Sqrt(Var x) { return UnaryOp<SqrtOp>(x); }
Var Abs(Var x) { return UnaryOp<AbsOp>(x); }
Var LogAbs(Var x) { return UnaryOp<LogAbsOp>(x); }
Var Atanh(Var x) { return UnaryOp<AtanhOp>(x); }
Var Clamp(Var x, float lo, float hi) {
  EGADS_CHECK(lo <= hi, "Clamp needs lo <= hi, got " << lo << " > " << hi);
  return UnaryOp<ClampOp>(x, lo, hi);
}
Var AddScalar(Var x, float c) { return UnaryOp<AddScalarOp>(x, c); }
Var MulScalar(Var x, float c) { return UnaryOp<MulScalarOp>(x, c); }
Var RSubScalar(Var x, float c) { return UnaryOp<RSubScalarOp>(x, c); }
Var PowScalar(Var x, float p) { return UnaryOp<PowScalarOp>(x, p); }

// x -> same shape, no gradient: a new node with no backward.
Var Detach(Var x) {
  Tape& tape = *x.tape();
  Var out = tape.AddNode(x.shape(), {x}, nullptr);
  std::memcpy(tape.node(out.id()).value, tape.node(x.id()).value, static_cast<size_t>(x.numel()) * 4);
  return out;
}

// ---------------------------------------------------------------------------
// Binary broadcasting ops. Op::F(a, b) is the forward; Op::Da / Op::Db are
// dy/da and dy/db. Shapes are right-aligned into 4-D; a broadcast input has
// stride 0 along stretched dims, so its gradient sums over them.
// ---------------------------------------------------------------------------

Shape BroadcastShape(const Shape& a, const Shape& b) {
  const int nd = std::max(a.ndim(), b.ndim());
  std::vector<int64_t> dims(static_cast<size_t>(nd));
  for (int i = 0; i < nd; ++i) {
    const int ia = a.ndim() - nd + i, ib = b.ndim() - nd + i;
    const int64_t da = ia >= 0 ? a[ia] : 1, db = ib >= 0 ? b[ib] : 1;
    EGADS_CHECK(da == db || da == 1 || db == 1,
                "cannot broadcast " << a.ToString() << " with " << b.ToString());
    dims[static_cast<size_t>(i)] = std::max(da, db);
  }
  return Shape(dims);
}

namespace {

// 4-D view of the output with the strides of one input into it.
struct Broadcast4 {
  int64_t dims[4];
  int64_t sa[4];
  int64_t sb[4];
};

Broadcast4 MakeBroadcast(const Shape& a, const Shape& b, const Shape& out) {
  Broadcast4 bc{};
  const int nd = out.ndim();
  auto strides = [&](const Shape& s, int64_t* st) {
    int64_t stride = 1;
    for (int i = 3; i >= 0; --i) {
      const int oi = nd - 4 + i;     // index in out
      const int si = s.ndim() - 4 + i;  // index in s
      const int64_t d = si >= 0 ? s[si] : 1;
      const int64_t od = oi >= 0 ? out[oi] : 1;
      st[i] = (d == 1 && od != 1) ? 0 : stride;
      stride *= d;
    }
  };
  for (int i = 0; i < 4; ++i) {
    const int oi = nd - 4 + i;
    bc.dims[i] = oi >= 0 ? out[oi] : 1;
  }
  strides(a, bc.sa);
  strides(b, bc.sb);
  return bc;
}

template <class Op>
void BinaryBackward(Tape& tape, const Node& n) {
  float* da = tape.InputGrad(n, 0);
  float* db = tape.InputGrad(n, 1);
  const Node& na = tape.input(n, 0);
  const Node& nb = tape.input(n, 1);
  const float* a = na.value;
  const float* b = nb.value;
  const float* y = n.value;
  const float* dy = n.grad;
  const int64_t size = n.shape.numel();
  if (na.shape == n.shape && nb.shape == n.shape) {  // no broadcasting
    if (da != nullptr) {
      ParallelFor(size, kParallelMin, [&](int64_t i) { da[i] += dy[i] * Op::Da(a[i], b[i], y[i]); });
    }
    if (db != nullptr) {
      ParallelFor(size, kParallelMin, [&](int64_t i) { db[i] += dy[i] * Op::Db(a[i], b[i], y[i]); });
    }
    return;
  }
  const Broadcast4 bc = MakeBroadcast(na.shape, nb.shape, n.shape);
  int64_t o = 0;
  for (int64_t i0 = 0; i0 < bc.dims[0]; ++i0)
    for (int64_t i1 = 0; i1 < bc.dims[1]; ++i1)
      for (int64_t i2 = 0; i2 < bc.dims[2]; ++i2) {
        int64_t oa = i0 * bc.sa[0] + i1 * bc.sa[1] + i2 * bc.sa[2];
        int64_t ob = i0 * bc.sb[0] + i1 * bc.sb[1] + i2 * bc.sb[2];
        for (int64_t i3 = 0; i3 < bc.dims[3]; ++i3, ++o, oa += bc.sa[3], ob += bc.sb[3]) {
          if (da != nullptr) da[oa] += dy[o] * Op::Da(a[oa], b[ob], y[o]);
          if (db != nullptr) db[ob] += dy[o] * Op::Db(a[oa], b[ob], y[o]);
        }
      }
}

template <class Op>
Var BinaryOp(Var a, Var b) {
  EGADS_CHECK(a.valid() && b.valid(), "binary op on an empty Var");
  Tape& tape = *a.tape();
  const Shape out_shape = BroadcastShape(a.shape(), b.shape());
  Var out = tape.AddNode(out_shape, {a, b}, &BinaryBackward<Op>);
  const Node& na = tape.node(a.id());
  const Node& nb = tape.node(b.id());
  float* y = tape.node(out.id()).value;
  const float* av = na.value;
  const float* bv = nb.value;
  const int64_t size = out_shape.numel();
  if (na.shape == out_shape && nb.shape == out_shape) {
    ParallelFor(size, kParallelMin, [&](int64_t i) { y[i] = Op::F(av[i], bv[i]); });
    return out;
  }
  const Broadcast4 bc = MakeBroadcast(na.shape, nb.shape, out_shape);
  ParallelFor(bc.dims[0] * bc.dims[1], size >= kParallelMin ? 2 : bc.dims[0] * bc.dims[1] + 1, [&](int64_t i01) {
    const int64_t i0 = i01 / bc.dims[1], i1 = i01 % bc.dims[1];
    for (int64_t i2 = 0; i2 < bc.dims[2]; ++i2) {
        int64_t o = ((i0 * bc.dims[1] + i1) * bc.dims[2] + i2) * bc.dims[3];
        int64_t oa = i0 * bc.sa[0] + i1 * bc.sa[1] + i2 * bc.sa[2];
        int64_t ob = i0 * bc.sb[0] + i1 * bc.sb[1] + i2 * bc.sb[2];
        for (int64_t i3 = 0; i3 < bc.dims[3]; ++i3, ++o, oa += bc.sa[3], ob += bc.sb[3])
          y[o] = Op::F(av[oa], bv[ob]);
      }
  });
  return out;
}

// y = a + b
struct AddOp {
  static float F(float a, float b) { return a + b; }
  static float Da(float, float, float) { return 1.0f; }
  static float Db(float, float, float) { return 1.0f; }
};
// y = a - b
struct SubOp {
  static float F(float a, float b) { return a - b; }
  static float Da(float, float, float) { return 1.0f; }
  static float Db(float, float, float) { return -1.0f; }
};
// y = a b
struct MulOp {
  static float F(float a, float b) { return a * b; }
  static float Da(float, float b, float) { return b; }
  static float Db(float a, float, float) { return a; }
};
// y = a / b
struct DivOp {
  static float F(float a, float b) { return a / b; }
  static float Da(float, float b, float) { return 1.0f / b; }
  static float Db(float, float b, float y) { return -y / b; }
};
// y = max(a, b); ties go to a
struct MaximumOp {
  static float F(float a, float b) { return a >= b ? a : b; }
  static float Da(float a, float b, float) { return a >= b ? 1.0f : 0.0f; }
  static float Db(float a, float b, float) { return a >= b ? 0.0f : 1.0f; }
};
// y = min(a, b); ties go to a
struct MinimumOp {
  static float F(float a, float b) { return a <= b ? a : b; }
  static float Da(float a, float b, float) { return a <= b ? 1.0f : 0.0f; }
  static float Db(float a, float b, float) { return a <= b ? 0.0f : 1.0f; }
};

}  // namespace

Var Add(Var a, Var b) { return BinaryOp<AddOp>(a, b); }
Var Sub(Var a, Var b) { return BinaryOp<SubOp>(a, b); }
Var Mul(Var a, Var b) { return BinaryOp<MulOp>(a, b); }
Var Div(Var a, Var b) { return BinaryOp<DivOp>(a, b); }
Var Maximum(Var a, Var b) { return BinaryOp<MaximumOp>(a, b); }
Var Minimum(Var a, Var b) { return BinaryOp<MinimumOp>(a, b); }

}  // namespace egads::ad
