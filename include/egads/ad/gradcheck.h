// Central-difference gradient check of any graph built from Parameters.
//
//   egads::ad::Rng rng(1);
//   egads::ad::Parameter x({3, 4});
//   x.value = egads::ad::Tensor::Randn({3, 4}, rng);
//   auto f = [&](egads::ad::Tape& t) { return egads::ad::Tanh(t.Param(x)); };
//   egads::ad::GradcheckResult r = egads::ad::Gradcheck(f, {&x});
//   REQUIRE(r.ok);  // r.message names the worst element otherwise
//
// The function's output y (any shape) is reduced to L = sum(r * y) with fixed
// random r; analytic dL/dp from one Backward is compared with
// (L(p + eps) - L(p - eps)) / (2 eps) per element, L summed in double.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "egads/ad/tape.h"

namespace egads::ad {

struct GradcheckOptions {
  float eps = 1e-2f;   // finite-difference step (float32 values)
  double atol = 2e-3;  // pass when |analytic - numeric| <= atol + rtol * max(|a|, |n|)
  double rtol = 2e-2;
  uint64_t seed = 7;   // for the projection r
};

struct GradcheckResult {
  bool ok = true;
  double max_abs_error = 0.0;
  int64_t checked = 0;
  std::string message;  // first failing parameter/element, or empty
};

GradcheckResult Gradcheck(const std::function<Var(Tape&)>& f, const std::vector<Parameter*>& params,
                          const GradcheckOptions& options = {});

}  // namespace egads::ad
