#include "egads/ad/gradcheck.h"

#include <cmath>
#include <sstream>

#include "egads/ad/ops.h"

namespace egads::ad {

GradcheckResult Gradcheck(const std::function<Var(Tape&)>& f, const std::vector<Parameter*>& params,
                          const GradcheckOptions& options) {
  GradcheckResult result;
  Tape tape;
  // Analytic gradient of L = sum(r * y).
  for (Parameter* p : params) p->grad.Fill(0.0f);
  Var y = f(tape);
  Rng rng(options.seed);
  Tensor r = Tensor::Randn(y.shape(), rng);
  Var loss = SumAll(Mul(y, tape.Constant(r)));
  tape.Backward(loss);
  std::vector<Tensor> analytic;
  for (Parameter* p : params) analytic.push_back(p->grad);

  auto eval = [&]() {
    NoGradGuard no_grad;
    Tape t;
    Var out = f(t);
    const float* v = out.data();
    double s = 0.0;
    for (int64_t i = 0; i < out.numel(); ++i) s += static_cast<double>(r[i]) * v[i];
    return s;
  };
  for (size_t pi = 0; pi < params.size(); ++pi) {
    Tensor& value = params[pi]->value;
    for (int64_t i = 0; i < value.numel(); ++i) {
      const float orig = value[i];
      value[i] = orig + options.eps;
      const double lp = eval();
      value[i] = orig - options.eps;
      const double lm = eval();
      value[i] = orig;
      const double numeric = (lp - lm) / (2.0 * static_cast<double>(options.eps));
      const double a = analytic[pi][i];
      const double err = std::abs(a - numeric);
      result.max_abs_error = std::max(result.max_abs_error, err);
      ++result.checked;
      if (result.ok && err > options.atol + options.rtol * std::max(std::abs(a), std::abs(numeric))) {
        result.ok = false;
        std::ostringstream os;
        os << "param " << pi << " element " << i << ": analytic " << a << " vs numeric " << numeric;
        result.message = os.str();
      }
    }
  }
  return result;
}

}  // namespace egads::ad
