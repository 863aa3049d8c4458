// Normalizing flows on (B, D) with log-determinants in both directions.
//
//   egads::nn::FlowStack flow(/*dim=*/30, /*context_dim=*/200, /*steps=*/5, /*hidden=*/128, rng);
//   egads::nn::FlowOutput f = flow.Forward(s0, h);   // f.value = s_K, f.log_det: (B)
//   // log q_K(s_K) = log q_0(s0) - f.log_det
//   egads::nn::FlowOutput b = flow.Inverse(s_K, h);  // b.value = s0, b.log_det = -f.log_det
//
// Every layer maps x: (B, D) (+ context (B, C), or an empty Var) to
// y: (B, D) and log|det dy/dx|: (B). Inverse(y) returns x and log|det dx/dy|.
#pragma once

#include <memory>
#include <vector>

#include "egads/nn/layers.h"

namespace egads::nn {

struct FlowOutput {
  ad::Var value;    // (B, D)
  ad::Var log_det;  // (B)
};

class Flow : public Module {
 public:
  virtual FlowOutput Forward(ad::Var x, ad::Var context) = 0;
  virtual FlowOutput Inverse(ad::Var y, ad::Var context) = 0;
};

// y = x[:, perm]; log-det 0. A fixed random permutation (not trained).
class Permutation : public Flow {
 public:
  Permutation(int64_t dim, ad::Rng& rng);
  FlowOutput Forward(ad::Var x, ad::Var context) override;
  FlowOutput Inverse(ad::Var y, ad::Var context) override;
  const std::vector<int64_t>& perm() const { return perm_; }
  // Replaces the permutation (e.g. to match a reference implementation).
  void set_perm(const std::vector<int64_t>& perm);

 private:
  std::vector<int64_t> perm_, inverse_;
};

// y = x W^T + bias with W = P L (U + diag(sign * exp(log_s))) (Glow's LU
// form): P a fixed permutation matrix, L unit lower triangular ("lower",
// strictly lower part used), U strictly upper ("upper"). log|det| = sum log_s.
// The inverse uses W^-1 (a differentiable Inverse op; D is small).
class LuLinear : public Flow {
 public:
  LuLinear(int64_t dim, ad::Rng& rng);
  FlowOutput Forward(ad::Var x, ad::Var context) override;
  FlowOutput Inverse(ad::Var y, ad::Var context) override;
  ad::Var Weight(ad::Tape& tape);  // W: (D, D)
  // Sets P: P[i, p[i]] = 1 (fixed, not trained).
  void set_permutation(const std::vector<int64_t>& p);

 private:
  int64_t dim_;
  ad::Parameter *lower_, *upper_, *log_s_, *bias_;
  ad::Tensor perm_matrix_, sign_, lower_mask_, upper_mask_, eye_;
};

// Conditioner of the coupling layers: x: (B, in) -> (B, out),
//   h = elu(in(x)); h = h + fc2(elu(fc1(h))); out = out(elu(h)).
class ResidualMlp : public Module {
 public:
  ResidualMlp(int64_t in, int64_t hidden, int64_t out, ad::Rng& rng);
  ad::Var Forward(ad::Var x);
  Linear& output() { return out_; }

 private:
  Linear in_, fc1_, fc2_, out_;
};

// RealNVP affine coupling with mask m (m_i = 1 for i % 2 == parity):
//   [s_raw, t] = conditioner([x * m, context]);  s = tanh(s_raw) (1 - m); t = t (1 - m)
//   y = x * exp(s) + t;  log|det| = sum s.   Inverse: x = (y - t) * exp(-s).
class AffineCoupling : public Flow {
 public:
  AffineCoupling(int64_t dim, int64_t context_dim, int64_t hidden, int parity, ad::Rng& rng);
  FlowOutput Forward(ad::Var x, ad::Var context) override;
  FlowOutput Inverse(ad::Var y, ad::Var context) override;
  ResidualMlp& conditioner() { return conditioner_; }

 private:
  void ScaleShift(ad::Var x_masked_source, ad::Var context, ad::Var* s, ad::Var* t);
  int64_t dim_, context_dim_;
  ad::Tensor mask_, inv_mask_;
  ResidualMlp conditioner_;
};

// Planar flow y = x + u' tanh(w.x + b), with u' = u + (m(w.u) - w.u) w/|w|^2,
// m(a) = -1 + softplus(a), which keeps it invertible; log|det| =
// log|1 + (1 - tanh^2(w.x + b)) w.u'|. Context is ignored. The inverse is
// found by Newton's method on the scalar w.x and is not differentiable with
// respect to y (its log-det is, with respect to the parameters).
class Planar : public Flow {
 public:
  Planar(int64_t dim, ad::Rng& rng);
  FlowOutput Forward(ad::Var x, ad::Var context) override;
  FlowOutput Inverse(ad::Var y, ad::Var context) override;

 private:
  ad::Var UHat(ad::Tape& tape);
  int64_t dim_;
  ad::Parameter *u_, *w_, *b_;
};

// K steps of [Permutation, LuLinear, AffineCoupling], coupling parity
// alternating; children named "steps.<k>.perm|lu|coupling".
class FlowStack : public Flow {
 public:
  FlowStack(int64_t dim, int64_t context_dim, int steps, int64_t hidden, ad::Rng& rng);
  FlowOutput Forward(ad::Var x, ad::Var context) override;
  FlowOutput Inverse(ad::Var y, ad::Var context) override;
  size_t num_layers() const { return layers_.size(); }
  // Layer 3k is step k's Permutation, 3k+1 its LuLinear, 3k+2 its AffineCoupling.
  Flow& layer(size_t i) { return *layers_[i]; }

 private:
  std::vector<std::unique_ptr<Flow>> layers_;
};

}  // namespace egads::nn
