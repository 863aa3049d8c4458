// Whole-model check: a small world-model step (conv encoder, GRU over three
// steps with flows on prior and posterior, deconv decoder, losses) with fixed
// weights must give PyTorch's loss and gradients. The reference comes from
// tests/nn/data/make_reference.py.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "egads/bench/train_step.h"

using namespace egads;
using nlohmann::json;

namespace {

ad::Tensor FromJson(const json& data, const ad::Shape& shape) {
  return ad::Tensor(shape, data.get<std::vector<float>>());
}

}  // namespace

TEST_CASE("world-model step matches PyTorch (loss and all gradients)", "[nn][reference]") {
  std::ifstream in(std::string(EGADS_SOURCE_DIR) + "/tests/nn/data/world_model_reference.json");
  REQUIRE(in.good());
  const json ref = json::parse(in);
  const json& c = ref["config"];
  bench::WorldModelConfig cfg;
  cfg.image_size = c["image_size"];
  cfg.channels = c["channels"];
  cfg.enc_channels = c["enc_channels"].get<std::vector<int64_t>>();
  cfg.dec_input = c["dec_input"];
  cfg.deconvs.clear();
  for (const auto& d : c["deconvs"]) cfg.deconvs.push_back({d[0], d[1], d[2], d[3]});
  cfg.action_dim = c["action_dim"];
  cfg.belief = c["belief"];
  cfg.stoch = c["stoch"];
  cfg.hidden = c["hidden"];
  cfg.reward_hidden = c["reward_hidden"].get<std::vector<int64_t>>();
  cfg.flow_steps = c["flow_steps"];
  cfg.flow_hidden = c["flow_hidden"];
  cfg.free_nats = c["free_nats"];
  const int64_t t_len = c["seq"], batch = c["batch"];

  ad::Rng rng(0);
  bench::BenchWorldModel model(cfg, rng);
  auto params = model.Parameters();
  REQUIRE(params.size() == ref["params"].size());
  for (auto& np : params) {
    INFO(np.name);
    REQUIRE(ref["params"].contains(np.name));
    const json& p = ref["params"][np.name];
    REQUIRE(ad::Shape(p["shape"].get<std::vector<int64_t>>()) == np.param->value.shape());
    np.param->value = FromJson(p["data"], np.param->value.shape());
  }
  for (auto* flow : {&model.prior_flow(), &model.post_flow()}) {
    const std::string name = flow == &model.prior_flow() ? "prior_flow" : "post_flow";
    for (int k = 0; k < cfg.flow_steps; ++k) {
      const std::string pre = name + ".steps." + std::to_string(k) + ".";
      dynamic_cast<nn::Permutation&>(flow->layer(3 * k)).set_perm(ref["buffers"][pre + "perm"].get<std::vector<int64_t>>());
      dynamic_cast<nn::LuLinear&>(flow->layer(3 * k + 1))
          .set_permutation(ref["buffers"][pre + "lu.P"].get<std::vector<int64_t>>());
    }
  }

  ad::Tape tape;
  const int64_t px = cfg.image_size;
  ad::Var images = tape.Constant(FromJson(ref["inputs"]["images"], {t_len * batch, cfg.channels, px, px}));
  ad::Var actions = tape.Constant(FromJson(ref["inputs"]["actions"], {t_len, batch, cfg.action_dim}));
  ad::Var rewards = tape.Constant(FromJson(ref["inputs"]["rewards"], {t_len, batch}));
  ad::Var noise = tape.Constant(FromJson(ref["inputs"]["noise"], {t_len, batch, cfg.stoch}));
  model.ZeroGrad();
  bench::WorldModelLosses out = model.Loss(images, actions, rewards, noise);
  tape.Backward(out.loss);

  const json& o = ref["outputs"];
  CHECK(out.recon.item() == Approx(o["recon"].get<double>()).epsilon(1e-5));
  CHECK(out.reward.item() == Approx(o["reward"].get<double>()).epsilon(1e-5));
  CHECK(out.kl.item() == Approx(o["kl"].get<double>()).epsilon(1e-4));
  REQUIRE(out.loss.item() == Approx(o["loss"].get<double>()).epsilon(1e-5));

  double worst = 0.0;
  std::string worst_name;
  for (auto& np : params) {
    const std::vector<float> g = ref["grads"][np.name].get<std::vector<float>>();
    double scale = 1e-6;
    for (float v : g) scale = std::max(scale, static_cast<double>(std::abs(v)));
    for (size_t i = 0; i < g.size(); ++i) {
      const double err = std::abs(np.param->grad[static_cast<int64_t>(i)] - g[i]) / scale;
      if (err > worst) {
        worst = err;
        worst_name = np.name + "[" + std::to_string(i) + "]";
      }
    }
  }
  INFO("worst gradient error (relative to the tensor's max |g|): " << worst << " at " << worst_name);
  REQUIRE(worst < 1e-3);
}
