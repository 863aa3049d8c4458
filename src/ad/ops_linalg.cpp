// Matrix ops through Eigen GEMM on Map'd row-major buffers.
#include <Eigen/LU>

#include "egads/ad/ops.h"
#include "egads/common/error.h"
#include "internal.h"

namespace egads::ad {

// ---------------------------------------------------------------------------
// MatMul: a: (M, K), b: (K, N) -> y: (M, N) = a b.
// Backward: da += dy b^T (M, K); db += a^T dy (K, N).
// ---------------------------------------------------------------------------
namespace {
void MatMulBackward(Tape& tape, const Node& node) {
  const Node& na = tape.input(node, 0);
  const Node& nb = tape.input(node, 1);
  const int64_t m = na.shape[0], k = na.shape[1], n = nb.shape[1];
  ConstMapRM dy(node.grad, m, n);
  if (float* da = tape.InputGrad(node, 0)) {
    Gemm(false, true, m, k, n, node.grad, n, nb.value, n, 1.0f, da, k);  // da += dy b^T
    tape.AddFlops(2.0 * m * n * k);
  }
  if (float* db = tape.InputGrad(node, 1)) {
    Gemm(true, false, k, n, m, na.value, k, node.grad, n, 1.0f, db, n);  // db += a^T dy
    tape.AddFlops(2.0 * m * n * k);
  }
}
}  // namespace

Var MatMul(Var a, Var b) {
  const Shape& sa = a.shape();
  const Shape& sb = b.shape();
  EGADS_CHECK(sa.ndim() == 2 && sb.ndim() == 2 && sa[1] == sb[0],
              "MatMul needs (M, K) x (K, N), got " << sa.ToString() << " x " << sb.ToString());
  Tape& tape = *a.tape();
  const int64_t m = sa[0], k = sa[1], n = sb[1];
  Var out = tape.AddNode(Shape{m, n}, {a, b}, &MatMulBackward);
  Gemm(false, false, m, n, k, tape.node(a.id()).value, k, tape.node(b.id()).value, n, 0.0f, tape.node(out.id()).value, n);
  tape.AddFlops(2.0 * m * n * k);
  return out;
}

// ---------------------------------------------------------------------------
// Linear: x: (B, I), w: (O, I), bias: (O) optional -> y: (B, O) = x w^T + bias.
// Backward: dx += dy w (B, I); dw += dy^T x (O, I); dbias += sum_b dy (O).
// ---------------------------------------------------------------------------
namespace {
void LinearBackward(Tape& tape, const Node& node) {
  const Node& nx = tape.input(node, 0);
  const Node& nw = tape.input(node, 1);
  const int64_t b = nx.shape[0], in = nx.shape[1], out = nw.shape[0];
  ConstMapRM dy(node.grad, b, out);
  if (float* dx = tape.InputGrad(node, 0)) {
    Gemm(false, false, b, in, out, node.grad, out, nw.value, in, 1.0f, dx, in);  // dx += dy w
    tape.AddFlops(2.0 * b * in * out);
  }
  if (float* dw = tape.InputGrad(node, 1)) {
    Gemm(true, false, out, in, b, node.grad, out, nx.value, in, 1.0f, dw, in);  // dw += dy^T x
    tape.AddFlops(2.0 * b * in * out);
  }
  if (node.num_inputs > 2) {
    if (float* db = tape.InputGrad(node, 2)) {
      Eigen::Map<RowVec>(db, out) += dy.colwise().sum();
    }
  }
}
}  // namespace

Var Linear(Var x, Var w, Var bias) {
  const Shape& sx = x.shape();
  const Shape& sw = w.shape();
  EGADS_CHECK(sx.ndim() == 2 && sw.ndim() == 2 && sx[1] == sw[1],
              "Linear needs x (B, I), w (O, I), got " << sx.ToString() << ", " << sw.ToString());
  if (bias.valid())
    EGADS_CHECK(bias.shape().ndim() == 1 && bias.shape()[0] == sw[0],
                "Linear bias must be (" << sw[0] << "), got " << bias.shape().ToString());
  Tape& tape = *x.tape();
  const int64_t b = sx[0], in = sx[1], out = sw[0];
  Var y = bias.valid() ? tape.AddNode(Shape{b, out}, {x, w, bias}, &LinearBackward)
                       : tape.AddNode(Shape{b, out}, {x, w}, &LinearBackward);
  MapRM ym(tape.node(y.id()).value, b, out);
  Gemm(false, true, b, out, in, tape.node(x.id()).value, in, tape.node(w.id()).value, in, 0.0f, ym.data(), out);
  if (bias.valid()) ym.rowwise() += Eigen::Map<const RowVec>(tape.node(bias.id()).value, out);
  tape.AddFlops(2.0 * b * in * out);
  return y;
}

// ---------------------------------------------------------------------------
// Inverse: a: (n, n) -> y = a^-1 (n, n). Backward: da += -y^T dy y^T.
// ---------------------------------------------------------------------------
namespace {
void InverseBackward(Tape& tape, const Node& node) {
  float* da = tape.InputGrad(node, 0);
  if (da == nullptr) return;
  const int64_t n = node.shape[0];
  ConstMapRM y(node.value, n, n);
  MatrixRM t = y.transpose() * ConstMapRM(node.grad, n, n);
  MapRM(da, n, n).noalias() -= t * y.transpose();
}
}  // namespace

Var Inverse(Var a) {
  const Shape& s = a.shape();
  EGADS_CHECK(s.ndim() == 2 && s[0] == s[1], "Inverse needs (n, n), got " << s.ToString());
  Tape& tape = *a.tape();
  const int64_t n = s[0];
  Var out = tape.AddNode(s, {a}, &InverseBackward);
  Eigen::PartialPivLU<MatrixRM> lu(ConstMapRM(tape.node(a.id()).value, n, n));
  MapRM(tape.node(out.id()).value, n, n) = lu.inverse();
  return out;
}

}  // namespace egads::ad
