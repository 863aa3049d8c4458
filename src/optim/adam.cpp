#include "egads/optim/adam.h"

#include <cmath>

#include "egads/common/error.h"

namespace egads::optim {

Adam::Adam(std::vector<nn::NamedParameter> params, const AdamOptions& options)
    : params_(std::move(params)), options_(options) {
  EGADS_CHECK(options.lr > 0.0f, "Adam lr must be > 0, got " << options.lr);
  EGADS_CHECK(options.eps > 0.0f, "Adam eps must be > 0, got " << options.eps);
  for (auto& np : params_) {
    m_.emplace_back(np.param->value.shape());
    v_.emplace_back(np.param->value.shape());
  }
}

void Adam::ZeroGrad() {
  for (auto& np : params_) np.param->grad.Fill(0.0f);
}

float Adam::Step() {
  double sq = 0.0;
  for (auto& np : params_) {
    const float* g = np.param->grad.data();
    double s = 0.0;
    for (int64_t i = 0; i < np.param->grad.numel(); ++i) s += static_cast<double>(g[i]) * g[i];
    sq += s;
  }
  const float norm = static_cast<float>(std::sqrt(sq));
  float scale = 1.0f;
  if (options_.clip_norm > 0.0f && norm > options_.clip_norm) scale = options_.clip_norm / (norm + 1e-6f);
  ++step_;
  const float b1 = options_.beta1, b2 = options_.beta2;
  const float bc1 = 1.0f - static_cast<float>(std::pow(b1, static_cast<double>(step_)));
  const float bc2 = 1.0f - static_cast<float>(std::pow(b2, static_cast<double>(step_)));
  const float step_size = options_.lr / bc1;
  const float inv_sqrt_bc2 = 1.0f / std::sqrt(bc2);
  const float eps = options_.eps;
  for (size_t k = 0; k < params_.size(); ++k) {
    float* p = params_[k].param->value.data();
    const float* g = params_[k].param->grad.data();
    float* m = m_[k].data();
    float* v = v_[k].data();
    const int64_t n = params_[k].param->value.numel();
#pragma omp parallel for schedule(static) if (n > (1 << 20))
    for (int64_t i = 0; i < n; ++i) {
      const float gi = g[i] * scale;
      m[i] = b1 * m[i] + (1.0f - b1) * gi;
      v[i] = b2 * v[i] + (1.0f - b2) * gi * gi;
      p[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + eps);
    }
  }
  return norm;
}

std::vector<nn::NamedTensor> Adam::StateTensors() {
  std::vector<nn::NamedTensor> out;
  for (size_t k = 0; k < params_.size(); ++k) out.push_back({"adam.m." + params_[k].name, &m_[k]});
  for (size_t k = 0; k < params_.size(); ++k) out.push_back({"adam.v." + params_[k].name, &v_[k]});
  return out;
}

namespace {
std::vector<nn::NamedTensor> CheckpointTensors(nn::Module& module, Adam* adam) {
  std::vector<nn::NamedTensor> ts;
  for (auto& np : module.Parameters()) ts.push_back({np.name, &np.param->value});
  if (adam != nullptr)
    for (auto& t : adam->StateTensors()) ts.push_back(t);
  return ts;
}
}  // namespace

void SaveCheckpoint(const std::string& path, nn::Module& module, Adam& adam) {
  nn::SaveTensors(path, CheckpointTensors(module, &adam),
                  {{"adam_step", adam.step()}, {"adam_lr", adam.options().lr}, {"has_optimizer", true}});
}

void LoadCheckpoint(const std::string& path, nn::Module& module, Adam* adam) {
  if (adam == nullptr) {
    // Parameters only: read the leading tensors, ignore the optimiser part.
    Adam scratch(module.Parameters(), {});
    nn::LoadTensors(path, CheckpointTensors(module, &scratch));
    return;
  }
  const nlohmann::json meta = nn::LoadTensors(path, CheckpointTensors(module, adam));
  adam->set_step(meta.value("adam_step", int64_t{0}));
}

}  // namespace egads::optim
