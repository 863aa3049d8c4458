// Basic layers. Initialisation follows PyTorch's defaults
// (uniform(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weights and biases).
//
//   egads::ad::Rng rng(0);
//   egads::nn::Conv2d conv(3, 32, /*kernel=*/4, /*stride=*/2, /*pad=*/0, rng);
//   egads::nn::GRUCell gru(230, 200, rng);
//   egads::nn::Mlp reward(230, {400, 400}, 1, egads::nn::Activation::kElu, rng);
//   egads::ad::Var e = egads::ad::Relu(conv.Forward(images));   // (B, 3, 64, 64) -> (B, 32, 31, 31)
//   egads::ad::Var h = gru.Forward(x, h_prev);                   // (B, 230), (B, 200) -> (B, 200)
#pragma once

#include <memory>
#include <vector>

#include "egads/ad/ops.h"
#include "egads/nn/module.h"

namespace egads::nn {

enum class Activation { kNone, kRelu, kElu, kTanh, kSigmoid };
ad::Var Activate(ad::Var x, Activation a);

// x: (B, in) -> (B, out) = x W^T + b; weight (out, in), bias (out).
class Linear : public Module {
 public:
  Linear(int64_t in, int64_t out, ad::Rng& rng, bool bias = true);
  ad::Var Forward(ad::Var x);
  ad::Parameter& weight() { return *weight_; }
  ad::Parameter* bias() { return bias_; }

 private:
  ad::Parameter* weight_;
  ad::Parameter* bias_ = nullptr;
};

// x: (N, in, H, W) -> (N, out, (H + 2p - k)/s + 1, ...); weight (out, in, k, k).
class Conv2d : public Module {
 public:
  Conv2d(int64_t in, int64_t out, int kernel, int stride, int pad, ad::Rng& rng);
  // activation: a ReLU fused into the convolution (see ad::ConvActivation).
  ad::Var Forward(ad::Var x, ad::ConvActivation activation = ad::ConvActivation::kNone);

 private:
  ad::Parameter* weight_;
  ad::Parameter* bias_;
  int stride_, pad_;
};

// x: (N, in, H, W) -> (N, out, (H - 1)s - 2p + k, ...); weight (in, out, k, k).
class ConvTranspose2d : public Module {
 public:
  ConvTranspose2d(int64_t in, int64_t out, int kernel, int stride, int pad, ad::Rng& rng);
  // activation: a ReLU fused into the convolution (see ad::ConvActivation).
  ad::Var Forward(ad::Var x, ad::ConvActivation activation = ad::ConvActivation::kNone);

 private:
  ad::Parameter* weight_;
  ad::Parameter* bias_;
  int stride_, pad_;
};

// x: (B, in), h: (B, hidden) -> h': (B, hidden), PyTorch's GRUCell:
//   r = sigmoid(W_ir x + b_ir + W_hr h + b_hr)
//   z = sigmoid(W_iz x + b_iz + W_hz h + b_hz)
//   n = tanh(W_in x + b_in + r * (W_hn h + b_hn))
//   h' = (1 - z) * n + z * h
// weight_ih (3 hidden, in), weight_hh (3 hidden, hidden), gates ordered r, z, n.
class GRUCell : public Module {
 public:
  GRUCell(int64_t in, int64_t hidden, ad::Rng& rng);
  ad::Var Forward(ad::Var x, ad::Var h);
  int64_t hidden() const { return hidden_; }

 private:
  int64_t hidden_;
  ad::Parameter *w_ih_, *w_hh_, *b_ih_, *b_hh_;
};

// x: (..., D) -> same, normalised over the last axis, then * weight + bias (D).
class LayerNorm : public Module {
 public:
  explicit LayerNorm(int64_t features, float eps = 1e-5f);
  ad::Var Forward(ad::Var x);

 private:
  ad::Parameter *weight_, *bias_;
  float eps_;
};

// x: (B, in) -> (B, out): Linear + activation per hidden size, then a final
// Linear (with `output_activation`, none by default). Layers are "layers.<i>".
class Mlp : public Module {
 public:
  Mlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, Activation activation, ad::Rng& rng,
      Activation output_activation = Activation::kNone);
  ad::Var Forward(ad::Var x);
  Linear& layer(size_t i) { return *layers_[i]; }
  size_t num_layers() const { return layers_.size(); }

 private:
  std::vector<std::unique_ptr<Linear>> layers_;
  Activation activation_, output_activation_;
};

}  // namespace egads::nn
