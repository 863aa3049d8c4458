// Whole-model check: one loss of a small agent::WorldModel (conv encoder, RSSM
// over four steps with an episode boundary, flows on prior and posterior,
// decoder, symlog reward head, continuation head) with fixed weights and
// posterior noise must give PyTorch's losses and gradients. The reference
// comes from tests/agent/data/make_reference.py (tools/bench/train_step_torch.py).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "egads/agent/world_model.h"

using namespace egads;
using nlohmann::json;

TEST_CASE("world-model loss matches PyTorch (losses and all gradients)", "[agent][reference]") {
  std::ifstream in(std::string(EGADS_SOURCE_DIR) + "/tests/agent/data/world_model_reference.json");
  REQUIRE(in.good());
  const json ref = json::parse(in);
  const agent::AgentConfig cfg = agent::AgentConfig::FromJson(ref["config"]);
  const int t_len = ref["chunk"], batch = ref["batch"];

  ad::Rng rng(0);
  agent::WorldModel model(cfg, rng);
  auto params = model.Parameters();
  REQUIRE(params.size() == ref["params"].size());
  for (auto& np : params) {
    INFO(np.name);
    REQUIRE(ref["params"].contains(np.name));
    const json& p = ref["params"][np.name];
    REQUIRE(ad::Shape(p["shape"].get<std::vector<int64_t>>()) == np.param->value.shape());
    np.param->value = ad::Tensor(np.param->value.shape(), p["data"].get<std::vector<float>>());
  }
  // The flows' permutations are buffers: take PyTorch's.
  auto set_perms = [&](const std::string& name, nn::FlowStack& flow) {
    for (int k = 0; k < cfg.flow_steps; ++k) {
      const std::string pre = name + ".steps." + std::to_string(k) + ".";
      dynamic_cast<nn::Permutation&>(flow.layer(3 * k)).set_perm(ref["buffers"][pre + "perm"].get<std::vector<int64_t>>());
      dynamic_cast<nn::LuLinear&>(flow.layer(3 * k + 1))
          .set_permutation(ref["buffers"][pre + "lu.P"].get<std::vector<int64_t>>());
    }
  };
  set_perms("prior_flow", model.prior_flow());
  set_perms("post_flow", model.post_flow());

  const json& x = ref["inputs"];
  agent::SequenceBatch b;
  b.chunk = t_len;
  b.batch = batch;
  b.height = b.width = cfg.image_size;
  b.channels = cfg.channels;
  b.images = x["images"].get<std::vector<uint8_t>>();
  b.actions = x["actions"].get<std::vector<float>>();
  b.rewards = x["rewards"].get<std::vector<float>>();
  b.first = x["first"].get<std::vector<uint8_t>>();
  b.terminal = x["terminal"].get<std::vector<uint8_t>>();
  const ad::Tensor noise({t_len, batch, cfg.stoch}, x["noise"].get<std::vector<float>>());

  ad::Tape tape;
  model.ZeroGrad();
  agent::WorldModelLoss out = model.Loss(tape, b, rng, &noise);
  tape.Backward(out.loss);

  const json& o = ref["outputs"];
  CHECK(out.recon.item() == Approx(o["recon"].get<double>()).epsilon(1e-5));
  CHECK(out.reward.item() == Approx(o["reward"].get<double>()).epsilon(1e-5));
  CHECK(out.kl.item() == Approx(o["kl"].get<double>()).epsilon(1e-4));
  CHECK(out.cont.item() == Approx(o["cont"].get<double>()).epsilon(1e-5));
  REQUIRE(out.loss.item() == Approx(o["loss"].get<double>()).epsilon(1e-5));

  double worst = 0.0;
  std::string worst_name;
  for (auto& np : params) {
    const std::vector<float> g = ref["grads"][np.name].get<std::vector<float>>();
    REQUIRE(static_cast<int64_t>(g.size()) == np.param->grad.numel());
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
