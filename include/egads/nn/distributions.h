// Diagonal Normal and tanh-transformed Normal distributions over the last
// axis; log-probs and entropies sum over it.
//
//   egads::nn::Normal q{mean, std};                  // both (B, D)
//   egads::ad::Var s = q.Sample(rng);                // (B, D), reparameterised
//   egads::ad::Var kl = egads::nn::KlDivergence(q, p);  // (B)
//   egads::nn::TanhNormal pi{mean, std};
//   auto a = pi.Sample(rng);                         // a.action = tanh(a.pre_tanh)
//   egads::ad::Var logp = pi.LogProbPreTanh(a.pre_tanh);  // (B), with tanh correction
#pragma once

#include "egads/ad/ops.h"

namespace egads::nn {

// N(mean, std^2) per element; mean, std: (B, D).
struct Normal {
  ad::Var mean;
  ad::Var std;

  ad::Var Sample(ad::Rng& rng) const;        // mean + std * eps, eps ~ N(0, I) -> (B, D)
  ad::Var SampleWith(ad::Var eps) const;     // eps: (B, D) given noise -> (B, D)
  ad::Var LogProb(ad::Var x) const;          // x: (B, D) -> (B)
  ad::Var Entropy() const;                   // -> (B)
};

// KL(q || p) for diagonal Normals: (B, D) each -> (B).
ad::Var KlDivergence(const Normal& q, const Normal& p);

// a = tanh(u), u ~ N(mean, std^2); mean, std: (B, D).
struct TanhNormal {
  ad::Var mean;
  ad::Var std;

  struct Draw {
    ad::Var action;    // (B, D) in (-1, 1)
    ad::Var pre_tanh;  // (B, D)
  };
  Draw Sample(ad::Rng& rng) const;
  Draw SampleWith(ad::Var eps) const;
  // log p(a) with a = tanh(u): log N(u) - sum log(1 - tanh(u)^2), computed
  // stably as log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)). u: (B, D) -> (B).
  ad::Var LogProbPreTanh(ad::Var u) const;
  // Same for a given action (e.g. an expert's), clipped into |a| <= 1 - clip_eps.
  ad::Var LogProb(ad::Var action, float clip_eps = 1e-6f) const;
  ad::Var Mode() const;  // tanh(mean) -> (B, D)
  // One-sample entropy estimate -log p(a), a ~ this -> (B).
  ad::Var EntropyEstimate(ad::Rng& rng) const;
};

}  // namespace egads::nn
