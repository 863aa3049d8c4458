#include "egads/nn/flows.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "egads/common/error.h"

namespace egads::nn {

using ad::Var;

namespace {
void CheckInput(Var x, int64_t dim) {
  EGADS_CHECK(x.shape().ndim() == 2 && x.dim(1) == dim, "flow input must be (B, " << dim << "), got " << x.shape().ToString());
}
// (B) zeros plus a scalar: broadcast a per-flow log-det to the batch.
Var PerRow(Var scalar, int64_t batch) { return scalar + scalar.tape()->Zeros({batch}); }
}  // namespace

// ---- Permutation ----
Permutation::Permutation(int64_t dim, ad::Rng& rng) : perm_(static_cast<size_t>(dim)), inverse_(static_cast<size_t>(dim)) {
  std::iota(perm_.begin(), perm_.end(), 0);
  std::shuffle(perm_.begin(), perm_.end(), rng.engine());
  for (int64_t i = 0; i < dim; ++i) inverse_[static_cast<size_t>(perm_[static_cast<size_t>(i)])] = i;
}

void Permutation::set_perm(const std::vector<int64_t>& perm) {
  EGADS_CHECK(perm.size() == perm_.size(), "permutation of " << perm_.size() << " expected, got " << perm.size());
  std::vector<int64_t> inv(perm.size(), -1);
  for (size_t i = 0; i < perm.size(); ++i) {
    EGADS_CHECK(perm[i] >= 0 && perm[i] < static_cast<int64_t>(perm.size()) && inv[static_cast<size_t>(perm[i])] < 0,
                "not a permutation");
    inv[static_cast<size_t>(perm[i])] = static_cast<int64_t>(i);
  }
  perm_ = perm;
  inverse_ = inv;
}

FlowOutput Permutation::Forward(Var x, Var) {
  CheckInput(x, static_cast<int64_t>(perm_.size()));
  return {ad::IndexSelect(x, 1, perm_), x.tape()->Zeros({x.dim(0)})};
}

FlowOutput Permutation::Inverse(Var y, Var) {
  CheckInput(y, static_cast<int64_t>(perm_.size()));
  return {ad::IndexSelect(y, 1, inverse_), y.tape()->Zeros({y.dim(0)})};
}

// ---- LuLinear ----
LuLinear::LuLinear(int64_t dim, ad::Rng& rng)
    : dim_(dim),
      perm_matrix_({dim, dim}),
      sign_({dim}, 1.0f),
      lower_mask_({dim, dim}),
      upper_mask_({dim, dim}),
      eye_({dim, dim}) {
  lower_ = &AddParameter("lower", {dim, dim});
  upper_ = &AddParameter("upper", {dim, dim});
  log_s_ = &AddParameter("log_s", {dim});
  bias_ = &AddParameter("bias", {dim});
  const float scale = 0.3f / std::sqrt(static_cast<float>(dim));
  lower_->value = ad::Tensor::Randn({dim, dim}, rng, scale);
  upper_->value = ad::Tensor::Randn({dim, dim}, rng, scale);
  log_s_->value = ad::Tensor::Randn({dim}, rng, 0.05f);
  std::vector<int64_t> p(static_cast<size_t>(dim));
  std::iota(p.begin(), p.end(), 0);
  std::shuffle(p.begin(), p.end(), rng.engine());
  for (int64_t i = 0; i < dim; ++i) {
    perm_matrix_.at(i, p[static_cast<size_t>(i)]) = 1.0f;
    eye_.at(i, i) = 1.0f;
    for (int64_t j = 0; j < dim; ++j) {
      lower_mask_.at(i, j) = j < i ? 1.0f : 0.0f;
      upper_mask_.at(i, j) = j > i ? 1.0f : 0.0f;
    }
  }
}

void LuLinear::set_permutation(const std::vector<int64_t>& p) {
  EGADS_CHECK(static_cast<int64_t>(p.size()) == dim_, "permutation of " << dim_ << " expected, got " << p.size());
  perm_matrix_.Fill(0.0f);
  for (int64_t i = 0; i < dim_; ++i) perm_matrix_.at(i, p[static_cast<size_t>(i)]) = 1.0f;
}

Var LuLinear::Weight(ad::Tape& t) {
  Var eye = t.Constant(eye_);
  Var l = t.Param(*lower_) * t.Constant(lower_mask_) + eye;                          // (D, D)
  Var diag = Reshape(t.Constant(sign_) * ad::Exp(t.Param(*log_s_)), {1, dim_});     // (1, D)
  Var u = t.Param(*upper_) * t.Constant(upper_mask_) + eye * diag;                    // (D, D)
  return ad::MatMul(t.Constant(perm_matrix_), ad::MatMul(l, u));
}

FlowOutput LuLinear::Forward(Var x, Var) {
  CheckInput(x, dim_);
  ad::Tape& t = *x.tape();
  Var y = ad::Linear(x, Weight(t), t.Param(*bias_));
  return {y, PerRow(ad::SumAll(t.Param(*log_s_)), x.dim(0))};
}

FlowOutput LuLinear::Inverse(Var y, Var) {
  CheckInput(y, dim_);
  ad::Tape& t = *y.tape();
  Var x = ad::Linear(y - t.Param(*bias_), ad::Inverse(Weight(t)));
  return {x, PerRow(-ad::SumAll(t.Param(*log_s_)), y.dim(0))};
}

// ---- ResidualMlp ----
ResidualMlp::ResidualMlp(int64_t in, int64_t hidden, int64_t out, ad::Rng& rng)
    : in_(in, hidden, rng), fc1_(hidden, hidden, rng), fc2_(hidden, hidden, rng), out_(hidden, out, rng) {
  RegisterModule("in", in_);
  RegisterModule("fc1", fc1_);
  RegisterModule("fc2", fc2_);
  RegisterModule("out", out_);
}

Var ResidualMlp::Forward(Var x) {
  Var h = ad::Elu(in_.Forward(x));                     // (B, hidden)
  h = h + fc2_.Forward(ad::Elu(fc1_.Forward(h)));      // residual block
  return out_.Forward(ad::Elu(h));                     // (B, out)
}

// ---- AffineCoupling ----
AffineCoupling::AffineCoupling(int64_t dim, int64_t context_dim, int64_t hidden, int parity, ad::Rng& rng)
    : dim_(dim),
      context_dim_(context_dim),
      mask_({dim}),
      inv_mask_({dim}),
      conditioner_(dim + context_dim, hidden, 2 * dim, rng) {
  RegisterModule("conditioner", conditioner_);
  for (int64_t i = 0; i < dim; ++i) {
    mask_[i] = (i % 2 == parity) ? 1.0f : 0.0f;
    inv_mask_[i] = 1.0f - mask_[i];
  }
}

void AffineCoupling::ScaleShift(Var source, Var context, Var* s, Var* t) {
  ad::Tape& tape = *source.tape();
  Var xm = source * tape.Constant(mask_);  // (B, D), the untouched half
  Var in = xm;
  if (context_dim_ > 0) {
    EGADS_CHECK(context.valid() && context.shape().ndim() == 2 && context.dim(0) == source.dim(0) &&
                    context.dim(1) == context_dim_,
                "coupling context must be (" << source.dim(0) << ", " << context_dim_ << ")");
    in = ad::Concat({xm, context}, 1);  // (B, D + C)
  }
  Var st = conditioner_.Forward(in);    // (B, 2D)
  Var inv = tape.Constant(inv_mask_);
  *s = ad::Tanh(ad::Slice(st, 1, 0, dim_)) * inv;
  *t = ad::Slice(st, 1, dim_, 2 * dim_) * inv;
}

FlowOutput AffineCoupling::Forward(Var x, Var context) {
  CheckInput(x, dim_);
  Var s, t;
  ScaleShift(x, context, &s, &t);
  return {x * ad::Exp(s) + t, ad::Sum(s, 1)};
}

FlowOutput AffineCoupling::Inverse(Var y, Var context) {
  CheckInput(y, dim_);
  Var s, t;
  ScaleShift(y, context, &s, &t);  // y * m == x * m
  return {(y - t) * ad::Exp(-s), -ad::Sum(s, 1)};
}

// ---- Planar ----
Planar::Planar(int64_t dim, ad::Rng& rng) : dim_(dim) {
  u_ = &AddParameter("u", {dim});
  w_ = &AddParameter("w", {dim});
  b_ = &AddParameter("b", {1});
  const float scale = 1.0f / std::sqrt(static_cast<float>(dim));
  u_->value = ad::Tensor::Randn({dim}, rng, scale);
  w_->value = ad::Tensor::Randn({dim}, rng, scale);
}

Var Planar::UHat(ad::Tape& t) {
  Var u = t.Param(*u_), w = t.Param(*w_);
  Var wu = ad::SumAll(w * u);                                    // ()
  Var m = ad::Softplus(wu) - 1.0f;                               // ()
  return u + (m - wu) * w / ad::SumAll(ad::Square(w));           // (D)
}

FlowOutput Planar::Forward(Var x, Var) {
  CheckInput(x, dim_);
  ad::Tape& t = *x.tape();
  Var w = t.Param(*w_);
  Var uh = UHat(t);
  Var a = ad::Linear(x, ad::Reshape(w, {1, dim_}), t.Param(*b_));  // (B, 1)
  Var th = ad::Tanh(a);
  Var y = x + th * uh;                                             // (B, D)
  Var wuh = ad::SumAll(w * uh);
  Var log_det = ad::LogAbs((1.0f - ad::Square(th)) * wuh + 1.0f);  // (B, 1)
  return {y, ad::Reshape(log_det, {x.dim(0)})};
}

FlowOutput Planar::Inverse(Var y, Var context) {
  CheckInput(y, dim_);
  ad::Tape& t = *y.tape();
  ad::Tensor uh_t;
  {
    ad::NoGradGuard no_grad;
    uh_t = UHat(t).ToTensor();
  }
  const float* w = w_->value.data();
  const float b = b_->value[0];
  float wuh = 0.0f;
  for (int64_t i = 0; i < dim_; ++i) wuh += w[i] * uh_t[i];
  const int64_t batch = y.dim(0);
  ad::Tensor x({batch, dim_});
  const float* yv = y.data();
  for (int64_t r = 0; r < batch; ++r) {
    // Solve w.y = a + wuh tanh(a + b) for a = w.x (monotone since wuh >= -1).
    float wy = 0.0f;
    for (int64_t i = 0; i < dim_; ++i) wy += w[i] * yv[r * dim_ + i];
    float a = wy;
    for (int it = 0; it < 100; ++it) {
      const float th = std::tanh(a + b);
      const float f = a + wuh * th - wy;
      const float df = 1.0f + wuh * (1.0f - th * th);
      const float step = f / std::max(df, 1e-6f);
      a -= step;
      if (std::abs(step) < 1e-7f * (1.0f + std::abs(a))) break;
    }
    const float th = std::tanh(a + b);
    for (int64_t i = 0; i < dim_; ++i) x.at(r, i) = yv[r * dim_ + i] - uh_t[i] * th;
  }
  Var xv = t.Constant(x);
  return {xv, -Forward(xv, context).log_det};
}

// ---- FlowStack ----
FlowStack::FlowStack(int64_t dim, int64_t context_dim, int steps, int64_t hidden, ad::Rng& rng) {
  for (int k = 0; k < steps; ++k) {
    const std::string prefix = "steps." + std::to_string(k) + ".";
    layers_.push_back(std::make_unique<Permutation>(dim, rng));
    RegisterModule(prefix + "perm", *layers_.back());
    layers_.push_back(std::make_unique<LuLinear>(dim, rng));
    RegisterModule(prefix + "lu", *layers_.back());
    layers_.push_back(std::make_unique<AffineCoupling>(dim, context_dim, hidden, k % 2, rng));
    RegisterModule(prefix + "coupling", *layers_.back());
  }
}

FlowOutput FlowStack::Forward(Var x, Var context) {
  Var log_det;
  for (auto& layer : layers_) {
    FlowOutput o = layer->Forward(x, context);
    x = o.value;
    log_det = log_det.valid() ? log_det + o.log_det : o.log_det;
  }
  return {x, log_det};
}

FlowOutput FlowStack::Inverse(Var y, Var context) {
  Var log_det;
  for (auto it = layers_.rbegin(); it != layers_.rend(); ++it) {
    FlowOutput o = (*it)->Inverse(y, context);
    y = o.value;
    log_det = log_det.valid() ? log_det + o.log_det : o.log_det;
  }
  return {y, log_det};
}

}  // namespace egads::nn
