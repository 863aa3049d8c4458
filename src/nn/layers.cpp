#include "egads/nn/layers.h"

#include <cmath>

#include "egads/common/error.h"

namespace egads::nn {

using ad::Var;

namespace {
void InitUniform(ad::Parameter& p, float bound, ad::Rng& rng) { p.value = ad::Tensor::Uniform(p.value.shape(), rng, -bound, bound); }
}  // namespace

Var Activate(Var x, Activation a) {
  switch (a) {
    case Activation::kNone: return x;
    case Activation::kRelu: return ad::Relu(x);
    case Activation::kElu: return ad::Elu(x);
    case Activation::kTanh: return ad::Tanh(x);
    case Activation::kSigmoid: return ad::Sigmoid(x);
  }
  return x;
}

// ---- Linear: x (B, in) -> (B, out) ----
Linear::Linear(int64_t in, int64_t out, ad::Rng& rng, bool bias) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(in));
  weight_ = &AddParameter("weight", {out, in});
  InitUniform(*weight_, bound, rng);
  if (bias) {
    bias_ = &AddParameter("bias", {out});
    InitUniform(*bias_, bound, rng);
  }
}

Var Linear::Forward(Var x) {
  ad::Tape& t = *x.tape();
  return ad::Linear(x, t.Param(*weight_), bias_ ? t.Param(*bias_) : Var());
}

// ---- Conv2d: x (N, in, H, W) -> (N, out, Ho, Wo) ----
Conv2d::Conv2d(int64_t in, int64_t out, int kernel, int stride, int pad, ad::Rng& rng) : stride_(stride), pad_(pad) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(in * kernel * kernel));
  weight_ = &AddParameter("weight", {out, in, kernel, kernel});
  bias_ = &AddParameter("bias", {out});
  InitUniform(*weight_, bound, rng);
  InitUniform(*bias_, bound, rng);
}

Var Conv2d::Forward(Var x, ad::ConvActivation activation) {
  ad::Tape& t = *x.tape();
  return ad::Conv2d(x, t.Param(*weight_), t.Param(*bias_), stride_, pad_, activation);
}

// ---- ConvTranspose2d: x (N, in, H, W) -> (N, out, Ho, Wo) ----
ConvTranspose2d::ConvTranspose2d(int64_t in, int64_t out, int kernel, int stride, int pad, ad::Rng& rng)
    : stride_(stride), pad_(pad) {
  // PyTorch computes fan_in from weight dim 1 (out) * k * k for transposed convs.
  const float bound = 1.0f / std::sqrt(static_cast<float>(out * kernel * kernel));
  weight_ = &AddParameter("weight", {in, out, kernel, kernel});
  bias_ = &AddParameter("bias", {out});
  InitUniform(*weight_, bound, rng);
  InitUniform(*bias_, bound, rng);
}

Var ConvTranspose2d::Forward(Var x, ad::ConvActivation activation) {
  ad::Tape& t = *x.tape();
  return ad::ConvTranspose2d(x, t.Param(*weight_), t.Param(*bias_), stride_, pad_, activation);
}

// ---- GRUCell: x (B, in), h (B, H) -> (B, H) ----
GRUCell::GRUCell(int64_t in, int64_t hidden, ad::Rng& rng) : hidden_(hidden) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(hidden));
  w_ih_ = &AddParameter("weight_ih", {3 * hidden, in});
  w_hh_ = &AddParameter("weight_hh", {3 * hidden, hidden});
  b_ih_ = &AddParameter("bias_ih", {3 * hidden});
  b_hh_ = &AddParameter("bias_hh", {3 * hidden});
  for (ad::Parameter* p : {w_ih_, w_hh_, b_ih_, b_hh_}) InitUniform(*p, bound, rng);
}

Var GRUCell::Forward(Var x, Var h) {
  EGADS_CHECK(h.shape().ndim() == 2 && h.dim(1) == hidden_ && h.dim(0) == x.dim(0),
              "GRUCell h must be (" << x.dim(0) << ", " << hidden_ << "), got " << h.shape().ToString());
  ad::Tape& t = *x.tape();
  const int64_t hs = hidden_;
  Var gi = ad::Linear(x, t.Param(*w_ih_), t.Param(*b_ih_));  // (B, 3H)
  Var gh = ad::Linear(h, t.Param(*w_hh_), t.Param(*b_hh_));  // (B, 3H)
  Var r = ad::Sigmoid(ad::Slice(gi, 1, 0, hs) + ad::Slice(gh, 1, 0, hs));
  Var z = ad::Sigmoid(ad::Slice(gi, 1, hs, 2 * hs) + ad::Slice(gh, 1, hs, 2 * hs));
  Var n = ad::Tanh(ad::Slice(gi, 1, 2 * hs, 3 * hs) + r * ad::Slice(gh, 1, 2 * hs, 3 * hs));
  return n + z * (h - n);  // (1 - z) n + z h
}

// ---- LayerNorm: x (..., D) -> same ----
LayerNorm::LayerNorm(int64_t features, float eps) : eps_(eps) {
  weight_ = &AddParameter("weight", {features});
  bias_ = &AddParameter("bias", {features});
  weight_->value.Fill(1.0f);
}

Var LayerNorm::Forward(Var x) {
  EGADS_CHECK(x.shape()[-1] == weight_->value.numel(),
              "LayerNorm over " << weight_->value.numel() << " features, got " << x.shape().ToString());
  ad::Tape& t = *x.tape();
  Var xc = x - ad::Mean(x, -1, true);
  Var var = ad::Mean(ad::Square(xc), -1, true);
  return xc / ad::Sqrt(var + eps_) * t.Param(*weight_) + t.Param(*bias_);
}

// ---- Mlp: x (B, in) -> (B, out) ----
Mlp::Mlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, Activation activation, ad::Rng& rng,
         Activation output_activation)
    : activation_(activation), output_activation_(output_activation) {
  int64_t prev = in;
  for (int64_t h : hidden) {
    layers_.push_back(std::make_unique<Linear>(prev, h, rng));
    prev = h;
  }
  layers_.push_back(std::make_unique<Linear>(prev, out, rng));
  for (size_t i = 0; i < layers_.size(); ++i) RegisterModule("layers." + std::to_string(i), *layers_[i]);
}

Var Mlp::Forward(Var x) {
  for (size_t i = 0; i + 1 < layers_.size(); ++i) x = Activate(layers_[i]->Forward(x), activation_);
  return Activate(layers_.back()->Forward(x), output_activation_);
}

}  // namespace egads::nn
