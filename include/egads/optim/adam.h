// Adam with epsilon and global-norm gradient clipping; checkpoints that hold
// parameters and optimiser state together (for resume).
//
//   egads::optim::Adam adam(model.Parameters(), {.lr = 1e-3f, .eps = 1e-7f, .clip_norm = 100.0f});
//   adam.ZeroGrad();
//   tape.Backward(loss);
//   float grad_norm = adam.Step();                    // clips, then updates
//   egads::optim::SaveCheckpoint("run/model.ckpt", model, adam);
//   egads::optim::LoadCheckpoint("run/model.ckpt", model, &adam);  // resume
#pragma once

#include <string>
#include <vector>

#include "egads/nn/module.h"
#include "egads/nn/serialize.h"

namespace egads::optim {

struct AdamOptions {
  float lr = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-7f;
  float clip_norm = 0.0f;  // global L2 norm limit; <= 0 disables clipping
};

class Adam {
 public:
  Adam(std::vector<nn::NamedParameter> params, const AdamOptions& options);

  void ZeroGrad();
  // Scales all gradients by min(1, clip_norm / global_norm), then applies
  // m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2;
  // p -= lr * m_hat / (sqrt(v_hat) + eps). Returns the norm before clipping.
  float Step();

  int64_t step() const { return step_; }
  const AdamOptions& options() const { return options_; }
  void set_lr(float lr) { options_.lr = lr; }
  const std::vector<nn::NamedParameter>& params() const { return params_; }
  // Optimiser state as named tensors: "adam.m.<name>", "adam.v.<name>".
  std::vector<nn::NamedTensor> StateTensors();
  void set_step(int64_t s) { step_ = s; }

 private:
  std::vector<nn::NamedParameter> params_;
  std::vector<ad::Tensor> m_, v_;
  AdamOptions options_;
  int64_t step_ = 0;
};

// One file with the module's parameters, then the optimiser's moments; the
// step count is in the header's meta. Written atomically.
void SaveCheckpoint(const std::string& path, nn::Module& module, Adam& adam);
// Restores parameters and (if adam is non-null) the optimiser state; throws
// egads::IoError naming the first name/shape mismatch.
void LoadCheckpoint(const std::string& path, nn::Module& module, Adam* adam);

}  // namespace egads::optim
