// Differentiable ops on Vars. Each op's forward and backward sit side by side
// in one .cpp (src/ad/ops_*.cpp); the shape contract is in its comment and is
// checked when the graph is built (std::logic_error via EGADS_CHECK).
//
//   using namespace egads::ad;
//   Tape tape;
//   Var x = tape.Constant(images);                        // (B, 3, 64, 64)
//   Var h = Relu(Conv2d(x, tape.Param(w), tape.Param(b), /*stride=*/2, /*pad=*/0));
//   Var y = Linear(Reshape(h, {B, -1}), tape.Param(w2), tape.Param(b2));
//   Var loss = MeanAll(Square(y - target));               // broadcasting ops
//   tape.Backward(loss);
//
// Broadcasting follows NumPy: shapes are right-aligned and size-1 (or
// missing) dimensions stretch. Axes may be negative (-1 = last).
#pragma once

#include <cstdint>
#include <vector>

#include "egads/ad/tape.h"

namespace egads::ad {

// ---- Elementwise binary, broadcasting: a, b -> broadcast(a, b) ----
Var Add(Var a, Var b);
Var Sub(Var a, Var b);
Var Mul(Var a, Var b);
Var Div(Var a, Var b);
Var Maximum(Var a, Var b);  // gradient to a where a >= b, else to b
Var Minimum(Var a, Var b);  // gradient to a where a <= b, else to b

// ---- With a scalar: x -> same shape ----
Var AddScalar(Var x, float c);
Var MulScalar(Var x, float c);
Var RSubScalar(Var x, float c);  // c - x
Var PowScalar(Var x, float p);   // x^p (x > 0 unless p is an integer)

inline Var operator+(Var a, Var b) { return Add(a, b); }
inline Var operator-(Var a, Var b) { return Sub(a, b); }
inline Var operator*(Var a, Var b) { return Mul(a, b); }
inline Var operator/(Var a, Var b) { return Div(a, b); }
inline Var operator+(Var a, float c) { return AddScalar(a, c); }
inline Var operator+(float c, Var a) { return AddScalar(a, c); }
inline Var operator-(Var a, float c) { return AddScalar(a, -c); }
inline Var operator-(float c, Var a) { return RSubScalar(a, c); }
inline Var operator*(Var a, float c) { return MulScalar(a, c); }
inline Var operator*(float c, Var a) { return MulScalar(a, c); }
inline Var operator/(Var a, float c) { return MulScalar(a, 1.0f / c); }

// ---- Elementwise unary: x -> same shape ----
Var Neg(Var x);
Var Exp(Var x);
Var Log(Var x);
Var Tanh(Var x);
Var Sigmoid(Var x);
Var Softplus(Var x);          // log(1 + e^x), stable
Var Relu(Var x);
Var Elu(Var x, float alpha = 1.0f);
Var Square(Var x);
Var Sqrt(Var x);
Var Abs(Var x);
Var LogAbs(Var x);            // log|x|
Var Atanh(Var x);             // |x| < 1
Var Clamp(Var x, float lo, float hi);  // gradient 0 outside [lo, hi]
Var Detach(Var x);            // same value, stops the gradient
inline Var operator-(Var x) { return Neg(x); }

// ---- Reductions ----
// x: (..., n_axis, ...) -> the axis removed (kept as size 1 when keepdim).
Var Sum(Var x, int axis, bool keepdim = false);
Var Mean(Var x, int axis, bool keepdim = false);
// x: any -> () scalar.
Var SumAll(Var x);
Var MeanAll(Var x);

// ---- Shape ----
// x -> shape (same numel; one entry may be -1). Shares x's buffer.
Var Reshape(Var x, const Shape& shape);
// x: (..., n, ...) -> (..., end - begin, ...) along axis.
Var Slice(Var x, int axis, int64_t begin, int64_t end);
// xs[i]: equal except along axis -> sizes summed along axis.
Var Concat(const std::vector<Var>& xs, int axis);
// xs[i]: all shape S -> S with a new axis of size xs.size() inserted at axis.
Var Stack(const std::vector<Var>& xs, int axis);
// x: (..., n, ...) -> (..., index.size(), ...): out[..., j, ...] = x[..., index[j], ...].
Var IndexSelect(Var x, int axis, const std::vector<int64_t>& index);
// x: ndim d -> dims permuted: out.shape[i] = x.shape[perm[i]].
Var Permute(Var x, const std::vector<int>& perm);
// x: (M, N) -> (N, M).
Var Transpose(Var x);

// ---- Linear algebra ----
// a: (M, K), b: (K, N) -> (M, N).
Var MatMul(Var a, Var b);
// x: (B, I), w: (O, I), bias: (O) or invalid Var -> (B, O) = x w^T + bias.
Var Linear(Var x, Var w, Var bias = Var());
// a: (n, n) invertible -> (n, n) inverse.
Var Inverse(Var a);

// ---- Convolution (NCHW, square kernels, im2col + GEMM) ----
// An activation fused into a convolution: kRelu gives Relu(Conv2d(...))'s
// values and gradients bit for bit, without the separate passes over the
// (large) output and its gradient.
enum class ConvActivation { kNone, kRelu };
// x: (N, C, H, W), w: (O, C, k, k), bias: (O) or invalid
//   -> (N, O, (H + 2p - k)/s + 1, (W + 2p - k)/s + 1).
Var Conv2d(Var x, Var w, Var bias, int stride, int pad, ConvActivation activation = ConvActivation::kNone);
// x: (N, C, H, W), w: (C, O, k, k) (PyTorch layout), bias: (O) or invalid
//   -> (N, O, (H - 1)s - 2p + k, (W - 1)s - 2p + k).
Var ConvTranspose2d(Var x, Var w, Var bias, int stride, int pad, ConvActivation activation = ConvActivation::kNone);

// Broadcast result shape of a and b (checks compatibility).
Shape BroadcastShape(const Shape& a, const Shape& b);

}  // namespace egads::ad
