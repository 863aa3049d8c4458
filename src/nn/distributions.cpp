#include "egads/nn/distributions.h"

#include <cmath>

#include "egads/common/error.h"

namespace egads::nn {

using ad::Var;

namespace {
constexpr float kHalfLog2Pi = 0.91893853320467274f;  // 0.5 log(2 pi)
constexpr float kLog2 = 0.69314718055994531f;
void CheckParams(Var mean, Var std) {
  EGADS_CHECK(mean.valid() && std.valid() && mean.shape() == std.shape(),
              "distribution mean and std must have one shape");
}
}  // namespace

Var Normal::Sample(ad::Rng& rng) const { return SampleWith(mean.tape()->Randn(mean.shape(), rng)); }

Var Normal::SampleWith(Var eps) const {
  CheckParams(mean, std);
  EGADS_CHECK(eps.shape() == mean.shape(), "noise " << eps.shape().ToString() << " vs " << mean.shape().ToString());
  return mean + std * eps;
}

// log N(x; m, s) = -((x - m)/s)^2 / 2 - log s - log(2 pi)/2, summed over D.
Var Normal::LogProb(Var x) const {
  CheckParams(mean, std);
  Var z = (x - mean) / std;
  return ad::Sum(ad::Square(z) * -0.5f - ad::Log(std) - kHalfLog2Pi, -1);
}

// H = sum(1/2 + log(2 pi)/2 + log s).
Var Normal::Entropy() const {
  CheckParams(mean, std);
  return ad::Sum(ad::Log(std) + (0.5f + kHalfLog2Pi), -1);
}

// KL(q||p) = sum(log(sp/sq) + (sq^2 + (mq - mp)^2) / (2 sp^2) - 1/2).
Var KlDivergence(const Normal& q, const Normal& p) {
  CheckParams(q.mean, q.std);
  CheckParams(p.mean, p.std);
  Var var_ratio = ad::Square(q.std / p.std);
  Var t = ad::Square((q.mean - p.mean) / p.std);
  return ad::Sum((var_ratio + t - 1.0f - ad::Log(var_ratio)) * 0.5f, -1);
}

TanhNormal::Draw TanhNormal::Sample(ad::Rng& rng) const { return SampleWith(mean.tape()->Randn(mean.shape(), rng)); }

TanhNormal::Draw TanhNormal::SampleWith(Var eps) const {
  Var u = Normal{mean, std}.SampleWith(eps);
  return {ad::Tanh(u), u};
}

Var TanhNormal::LogProbPreTanh(Var u) const {
  Var log_det = (kLog2 - u - ad::Softplus(u * -2.0f)) * 2.0f;  // log(1 - tanh(u)^2)
  return Normal{mean, std}.LogProb(u) - ad::Sum(log_det, -1);
}

Var TanhNormal::LogProb(Var action, float clip_eps) const {
  return LogProbPreTanh(ad::Atanh(ad::Clamp(action, -1.0f + clip_eps, 1.0f - clip_eps)));
}

Var TanhNormal::Mode() const { return ad::Tanh(mean); }

Var TanhNormal::EntropyEstimate(ad::Rng& rng) const { return -LogProbPreTanh(Sample(rng).pre_tanh); }

}  // namespace egads::nn
