#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <map>
#include <random>
#include <vector>

#include "egads/agent/world_model.h"
#include "egads/optim/adam.h"
#include "test_helpers.h"

using namespace egads;
using agent::KlMode;
using agent::WorldModel;

namespace {
// (rows, cols) constant whose row r repeats base row r % base_rows.
ad::Var Repeat(ad::Tape& tape, const ad::Tensor& base, int64_t copies) {
  const int64_t rows = base.shape()[0], cols = base.shape()[1];
  std::vector<float> data(static_cast<size_t>(rows * copies * cols));
  for (int64_t c = 0; c < copies; ++c)
    std::copy(base.data(), base.data() + rows * cols, data.begin() + c * rows * cols);
  return tape.Constant({rows * copies, cols}, data.data());
}

// Sum of |grad| over the parameters whose name starts with prefix.
double GradNorm(WorldModel& wm, const std::string& prefix) {
  double norm = 0;
  for (auto& p : wm.Parameters())
    if (p.name.rfind(prefix, 0) == 0)
      for (int64_t i = 0; i < p.param->grad.numel(); ++i) norm += std::abs(p.param->grad[i]);
  return norm;
}
}  // namespace

TEST_CASE("With K = 0 the one-sample KL estimate matches the closed-form Gaussian KL in expectation",
          "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.flow_steps = 0;
  ad::Rng rng(11);
  WorldModel wm(c, rng);
  ad::NoGradGuard no_grad;
  ad::Tape tape;
  const int64_t rows = 3, copies = 40000;
  ad::Tensor h = ad::Tensor::Randn({rows, c.belief}, rng);
  ad::Tensor e = ad::Tensor::Randn({rows, wm.embed_dim()}, rng, 2.0f);
  ad::Var hv = tape.Constant(h), ev = tape.Constant(e);
  ad::Var closed = wm.Posterior(hv, ev, tape.Randn({rows, c.stoch}, rng), true, KlMode::kClosedForm).kl;  // (3)
  ad::Var hr = Repeat(tape, h, copies), er = Repeat(tape, e, copies);
  ad::Var sampled = wm.Posterior(hr, er, tape.Randn({rows * copies, c.stoch}, rng), true, KlMode::kSample).kl;
  for (int64_t r = 0; r < rows; ++r) {
    double sum = 0, sq = 0;
    for (int64_t k = 0; k < copies; ++k) {
      const double v = sampled.data()[k * rows + r];
      sum += v;
      sq += v * v;
    }
    const double mean = sum / copies, sd = std::sqrt(sq / copies - mean * mean);
    const double se = sd / std::sqrt(static_cast<double>(copies));
    INFO("row " << r << ": closed " << closed.data()[r] << ", MC " << mean << " +- " << se);
    CHECK(closed.data()[r] > 0.0f);
    CHECK(std::abs(mean - closed.data()[r]) < 4.0 * se + 1e-4);
  }
}

TEST_CASE("With flows the KL estimate is non-negative in expectation and the sample is the flowed base sample",
          "[agent][world_model]") {
  // KL(q_K || p_K) >= 0: a sign error in either flow's log-determinant or a
  // wrong flow direction shows up as a negative Monte Carlo mean.
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.flow_steps = 3;
  ad::Rng rng(5);
  WorldModel wm(c, rng);
  for (auto& p : wm.Parameters()) {
    // Move the flows away from their near-identity initialisation.
    if (p.name.find("_flow.") != std::string::npos)
      for (int64_t i = 0; i < p.param->value.numel(); ++i) p.param->value[i] += 0.2f * rng.Normal();
  }
  ad::NoGradGuard no_grad;
  ad::Tape tape;
  const int64_t rows = 2, copies = 20000;
  ad::Tensor h = ad::Tensor::Randn({rows, c.belief}, rng);
  ad::Tensor e = ad::Tensor::Randn({rows, wm.embed_dim()}, rng);
  ad::Var hr = Repeat(tape, h, copies), er = Repeat(tape, e, copies);
  ad::Var eps = tape.Randn({rows * copies, c.stoch}, rng);
  agent::WorldModel::PosteriorStep step = wm.Posterior(hr, er, eps, true);
  for (int64_t r = 0; r < rows; ++r) {
    double sum = 0, sq = 0;
    for (int64_t k = 0; k < copies; ++k) {
      const double v = step.kl.data()[k * rows + r];
      REQUIRE(std::isfinite(v));
      sum += v;
      sq += v * v;
    }
    const double mean = sum / copies, se = std::sqrt((sq / copies - mean * mean) / copies);
    INFO("row " << r << ": MC KL " << mean << " +- " << se);
    CHECK(mean > -4.0 * se);
  }
  nn::Normal q0 = wm.PosteriorBase(hr, er);
  ad::Var s0 = q0.SampleWith(eps);
  double diff = 0;
  for (int i = 0; i < 100; ++i) diff += std::abs(s0.data()[i] - step.stoch.data()[i]);
  CHECK(diff > 1e-3);
}

TEST_CASE("World model loss terms are finite and every parameter group gets a gradient", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.free_nats = 0.0;  // below the free nats the KL sends no gradient (by design)
  ad::Rng rng(2);
  WorldModel wm(c, rng);
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 2, 4, 7);
  batch.first[1 * 2 + 1] = 1;  // an episode start inside sequence 1
  ad::Tape tape;
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  CHECK(std::isfinite(out.loss.item()));
  CHECK(out.kl_per_step.shape() == ad::Shape({4, 2}));
  CHECK(out.features.shape() == ad::Shape({8, c.belief + c.stoch}));
  wm.ZeroGrad();
  tape.Backward(out.loss);
  for (const char* prefix : {"encoder.conv0.", "rssm.gru.", "rssm.fc_prior.", "rssm.fc_post.", "prior_flow.",
                             "post_flow.", "decoder.deconv3.", "reward."}) {
    INFO(prefix);
    CHECK(GradNorm(wm, prefix) > 0.0);
  }
}

TEST_CASE("128 px world model decodes 128 px images", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.image_size = 128;
  ad::Rng rng(3);
  WorldModel wm(c, rng);
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 1, 2, 1);
  ad::Tape tape;
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  CHECK(std::isfinite(out.loss.item()));
}

TEST_CASE("The RSSM resets its state at first_t", "[agent][world_model]") {
  // Sequence with an episode start at t = 2: what came before must not change
  // the posterior states from t = 2 on.
  agent::AgentConfig c = agent::testing::TinyConfig();
  ad::Rng init(8);
  WorldModel wm(c, init);
  agent::SequenceBatch a = agent::testing::SyntheticBatch(c, 1, 4, 12);
  a.first = {1, 0, 1, 0};
  agent::SequenceBatch b = a;
  const size_t frame = 64 * 64 * 3;
  for (size_t i = 0; i < 2 * frame; ++i) b.images[i] = static_cast<uint8_t>(255 - b.images[i]);
  b.actions[0] = -b.actions[0];
  b.actions[3] = 0.123f;
  ad::NoGradGuard no_grad;
  ad::Tape ta, tb;
  ad::Rng ra(1), rb(1);
  agent::FilterResult fa = wm.Filter(ta, a, ra, false), fb = wm.Filter(tb, b, rb, false);
  const int64_t f = c.belief + c.stoch;
  double before = 0, after = 0;
  for (int64_t i = 0; i < 2 * f; ++i) before += std::abs(fa.features.data()[i] - fb.features.data()[i]);
  for (int64_t i = 2 * f; i < 4 * f; ++i) after += std::abs(fa.features.data()[i] - fb.features.data()[i]);
  CHECK(before > 1e-3);
  CHECK(after == 0.0);
  // Without the reset the earlier steps do leak into t = 2.
  a.first = b.first = {1, 0, 0, 0};
  ad::Tape tc, td;
  ad::Rng rc(1), rd(1);
  fa = wm.Filter(tc, a, rc, false);
  fb = wm.Filter(td, b, rd, false);
  after = 0;
  for (int64_t i = 2 * f; i < 4 * f; ++i) after += std::abs(fa.features.data()[i] - fb.features.data()[i]);
  CHECK(after > 1e-4);
}

TEST_CASE("The open-loop loss has a target per step ahead until the chunk ends or an episode starts",
          "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.open_loop_steps = 2;
  ad::Rng rng(4);
  WorldModel wm(c, rng);
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 2, 4, 9);  // T = 4, B = 2
  {
    ad::Tape tape;
    agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
    // Starts t0 = 0, 1, 2 per sequence; k = 1 reaches t0 + 1 < 4 (3), k = 2 t0 + 2 < 4 (2).
    CHECK(out.stats.open_loop_targets == 2 * (3 + 2));
    CHECK(out.open_loop.valid());
    CHECK(std::isfinite(out.open_loop.item()));
    CHECK(out.stats.open_loop_rmse > 0.0);
  }
  // An episode starts at t = 2 in sequence 0: rollouts from t0 = 0 stop after
  // k = 1, those from t0 = 1 at once; t0 = 2 still reaches t = 3.
  batch.first[2 * 2 + 0] = 1;
  {
    ad::Tape tape;
    agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
    CHECK(out.stats.open_loop_targets == (1 + 0 + 1) + (3 + 2));
  }
  c.open_loop_steps = 0;
  WorldModel off(c, rng);
  ad::Tape tape;
  agent::WorldModelLoss out = off.Loss(tape, batch, rng);
  CHECK_FALSE(out.open_loop.valid());
  CHECK(out.stats.open_loop_targets == 0);
}

TEST_CASE("The open-loop loss sends gradients into the transition, the prior and the heads", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.open_loop_steps = 3;
  ad::Rng rng(5);
  WorldModel wm(c, rng);
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 2, 4, 11);
  ad::Tape tape;
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  wm.ZeroGrad();
  tape.Backward(out.open_loop);
  for (const char* prefix : {"rssm.gru.", "rssm.fc_input.", "rssm.fc_prior.", "prior_flow.", "reward.", "continuation.",
                             "encoder.conv0."}) {
    INFO(prefix);
    CHECK(GradNorm(wm, prefix) > 0.0);
  }
  CHECK(GradNorm(wm, "decoder.") == 0.0);  // the decoder is not in the open-loop term
}

namespace {
// The synthetic batch with route targets: every row's points are the
// square's position in metres (x, y) x 10, repeated per point.
agent::SequenceBatch WithRoute(agent::SequenceBatch b, int points) {
  const size_t n = b.first.size();
  b.route.resize(n * 2 * points);
  b.route_valid.assign(n, 1);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < points; ++k) {
      b.route[(i * points + k) * 2] = 3.0f * (k + 1) + b.actions[i * 2];
      b.route[(i * points + k) * 2 + 1] = -2.0f * b.actions[i * 2 + 1];
    }
  return b;
}
}  // namespace

TEST_CASE("The route head's loss shapes the encoder and the RSSM, not the decoder or the reward head",
          "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.route_points = 3;
  ad::Rng rng(5);
  WorldModel wm(c, rng);
  const agent::SequenceBatch batch = WithRoute(agent::testing::SyntheticBatch(c, 2, 4, 11), 3);
  ad::Tape tape;
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  REQUIRE(out.route.valid());
  CHECK(out.route.item() > 0.0f);
  CHECK(out.stats.route_rows == 8);
  CHECK(out.stats.route_rmse_m > 0.0);
  wm.ZeroGrad();
  tape.Backward(out.route);
  for (const char* prefix : {"route.", "encoder.conv0.", "rssm.fc_post.", "rssm.gru."}) {
    INFO(prefix);
    CHECK(GradNorm(wm, prefix) > 0.0);
  }
  CHECK(GradNorm(wm, "decoder.") == 0.0);
  CHECK(GradNorm(wm, "reward.") == 0.0);
}

TEST_CASE("Rows without a route target (demonstrations) add nothing to the route loss", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.route_points = 2;
  ad::Rng init(5);
  WorldModel wm(c, init);
  agent::SequenceBatch batch = WithRoute(agent::testing::SyntheticBatch(c, 2, 4, 11), 2);
  auto route_loss = [&](const agent::SequenceBatch& b) {
    ad::Rng rng(8);  // the same posterior samples each time
    ad::Tape tape;
    agent::WorldModelLoss out = wm.Loss(tape, b, rng);
    return std::pair<double, int>(out.route.item(), out.stats.route_rows);
  };
  // Sequence 1 (odd columns of the (T, B) rows) marked invalid: its targets no longer matter.
  for (size_t i = 1; i < batch.route_valid.size(); i += 2) batch.route_valid[i] = 0;
  const auto [masked, rows] = route_loss(batch);
  CHECK(rows == 4);
  for (size_t i = 1; i < batch.route_valid.size(); i += 2)
    for (int k = 0; k < 4; ++k) batch.route[i * 4 + k] += 100.0f;
  CHECK(route_loss(batch).first == Approx(masked));
  // A batch without route targets at all: zero loss, no rows.
  agent::SequenceBatch none = agent::testing::SyntheticBatch(c, 2, 4, 11);
  CHECK(route_loss(none).first == 0.0);
  CHECK(route_loss(none).second == 0);
  // A batch with targets of another size is an error naming the key.
  agent::SequenceBatch wrong = WithRoute(agent::testing::SyntheticBatch(c, 2, 4, 11), 3);
  CHECK_THROWS_WITH(route_loss(wrong), Catch::Contains("agent.route_points"));
}

TEST_CASE("KL balancing scales the KL gradient by a on the prior side and 1 - a on the posterior side",
          "[agent][world_model]") {
  for (int flows : {0, 2}) {
    agent::AgentConfig c = agent::testing::TinyConfig();
    c.flow_steps = flows;
    c.recon_scale = 0.0;  // the loss is the KL term alone
    c.reward_scale = 0.0;
    c.continuation = 0;
    c.free_nats = 0.0;
    // One step: from t = 1 on, the posterior sample also reaches the next
    // prior through h (as in Dreamer v2), so the split is exact only at t = 0.
    const agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 2, 1, 11);
    ad::Tensor noise({1, 2, c.stoch});
    ad::Rng draw(3);
    for (int64_t i = 0; i < noise.numel(); ++i) noise[i] = static_cast<float>(draw.Normal());
    // Gradients of the KL term with balance a, per parameter name.
    auto grads = [&](double a) {
      agent::AgentConfig ca = c;
      ca.kl_balance = a;
      ad::Rng init(5);
      WorldModel wm(ca, init);
      ad::Tape tape;
      ad::Rng rng(8);
      agent::WorldModelLoss out = wm.Loss(tape, batch, rng, &noise);
      wm.ZeroGrad();
      tape.Backward(out.loss);
      std::map<std::string, std::vector<float>> g;
      for (auto& p : wm.Parameters()) g[p.name].assign(p.param->grad.data(), p.param->grad.data() + p.param->grad.numel());
      return g;
    };
    const auto plain = grads(0.0), balanced = grads(0.8);
    auto ratio_ok = [&](const std::string& prefix, double want) {
      int checked = 0;
      for (const auto& [name, g] : plain) {
        if (name.rfind(prefix, 0) != 0) continue;
        for (size_t i = 0; i < g.size(); ++i) {
          if (std::abs(g[i]) < 1e-6f) continue;
          INFO(name << "[" << i << "] plain " << g[i] << " balanced " << balanced.at(name)[i]);
          CHECK(balanced.at(name)[i] == Approx(want * g[i]).epsilon(1e-3).margin(1e-7));
          ++checked;
        }
      }
      return checked;
    };
    INFO("flow steps " << flows);
    CHECK(ratio_ok("rssm.fc_prior", 0.8) > 0);  // prior statistics
    CHECK(ratio_ok("rssm.fc_post", 0.2) > 0);   // posterior statistics
    CHECK(ratio_ok("encoder.", 0.2) > 0);
    if (flows > 0) {
      CHECK(ratio_ok("prior_flow.", 0.8) > 0);
      CHECK(ratio_ok("post_flow.", 0.2) > 0);
    }
  }
}

TEST_CASE("Twohot weights put their mean on the reward and the bins span +-symexp(8)", "[agent][world_model]") {
  const std::vector<float> bins = agent::RewardBinValues(41);
  REQUIRE(bins.size() == 41);
  CHECK(bins[20] == 0.0f);
  CHECK(bins.back() == Approx(std::expm1(8.0)));
  CHECK(bins.front() == -bins.back());
  for (size_t i = 1; i < bins.size(); ++i) CHECK(bins[i] > bins[i - 1]);
  std::vector<float> w(bins.size());
  for (float y : {-402.0f, -80.0f, -0.1f, 0.0f, 0.3f, 6.5f, 2000.0f}) {
    agent::Twohot(bins, y, w.data());
    double sum = 0.0, mean = 0.0;
    int nonzero = 0;
    for (size_t i = 0; i < bins.size(); ++i) sum += w[i], mean += w[i] * bins[i], nonzero += w[i] != 0.0f;
    INFO("y = " << y);
    CHECK(sum == Approx(1.0));
    CHECK(mean == Approx(y).margin(1e-3));
    CHECK(nonzero <= 2);
  }
  agent::Twohot(bins, 1e5f, w.data());  // beyond the range: all on the end bin
  CHECK(w.back() == 1.0f);
  agent::Twohot(bins, -1e5f, w.data());
  CHECK(w.front() == 1.0f);
}

// Fits a world model of config c to batches make_batch(seed) for `updates`
// Adam steps on its reward and continuation losses; returns the mean reward
// Reward() gives on a fresh batch's rows from `from_row` on.
template <class MakeBatch>
static double FittedMeanReward(const agent::AgentConfig& c, MakeBatch make_batch, int updates, int64_t from_row) {
  ad::Rng rng(5);
  WorldModel wm(c, rng);
  optim::Adam adam(wm.Parameters(), {.lr = 1e-2f, .clip_norm = 100.0f});
  for (int update = 0; update < updates; ++update) {
    agent::SequenceBatch batch = make_batch(100 + update);
    ad::Tape tape;
    agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
    adam.ZeroGrad();
    tape.Backward(out.cont.valid() ? out.reward + out.cont : out.reward);
    adam.Step();
  }
  ad::NoGradGuard no_grad;
  ad::Tape tape;
  agent::SequenceBatch batch = make_batch(7);
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  return ad::MeanAll(ad::Slice(wm.Reward(out.features), 0, from_row, out.features.dim(0))).item();
}

// The reward head's mean prediction after fitting rewards that do not depend
// on the state: +7, or -80 one time in ten (mean -1.3).
static double FittedMeanOfSpikyReward(int reward_bins) {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.reward_bins = reward_bins;
  std::mt19937_64 spikes(9);
  std::bernoulli_distribution spike(0.1);
  auto batch_with_spikes = [&](uint64_t seed) {
    agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 8, 4, seed);
    for (float& r : batch.rewards) r = spike(spikes) ? -80.0f : 7.0f;
    return batch;
  };
  return FittedMeanReward(c, batch_with_spikes, 300, 0);
}

TEST_CASE("A twohot reward head predicts the mean of f2-like spikes where a symlog head overrates it",
          "[agent][world_model]") {
  const double twohot = FittedMeanOfSpikyReward(41), symlog = FittedMeanOfSpikyReward(0);
  INFO("twohot " << twohot << ", symlog " << symlog << ", true mean -1.3");
  CHECK(std::abs(twohot - (-1.3)) < 1.5);
  CHECK(symlog > 2.0);  // symexp(0.9 symlog(7) + 0.1 symlog(-80)) = 3.2
}

// Sets the output of the head named `head` ("reward", "terminal_reward") to
// `value` at every state: its last layer's weights 0, its bias `value`.
static void SetHeadOutput(WorldModel& wm, const std::string& head, float value) {
  ad::Parameter *out_weight = nullptr, *out_bias = nullptr;  // the last of the head's layers found
  for (auto& [name, p] : wm.Parameters())
    if (name.rfind(head + ".", 0) == 0) (name.find("bias") != std::string::npos ? out_bias : out_weight) = p;
  REQUIRE(out_weight != nullptr);
  REQUIRE(out_bias != nullptr);
  out_weight->value.Fill(0.0f);
  out_bias->value.Fill(value);
}

// The mean reward the world model expects after fitting episodes whose end
// does not depend on the state: a step is terminal one time in ten and
// costs -80 there, +7 elsewhere (mean -1.3). The continuation head weighs
// terminal rows x5, so its own odds are skewed five-fold.
static double FittedMeanOfTerminalSpikes(int terminal_reward) {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.terminal_reward = terminal_reward;
  c.terminal_weight = 5.0;
  std::mt19937_64 ends(9);
  std::bernoulli_distribution ends_here(0.1);
  auto batch_with_ends = [&](uint64_t seed) {
    agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 8, 4, seed);
    batch.terminal.assign(batch.first.size(), 0);
    // Row t's reward target is r_{t-1}: the step into a terminal state costs -80.
    for (int t = 1; t < batch.chunk; ++t)
      for (int j = 0; j < batch.batch; ++j) {
        const size_t i = static_cast<size_t>(t * batch.batch + j);
        batch.terminal[i] = ends_here(ends) ? 1 : 0;
        batch.rewards[i - static_cast<size_t>(batch.batch)] = batch.terminal[i] ? -80.0f : 7.0f;
      }
    return batch;
  };
  // Rows t >= 1 only: at t = 0 the reset belief tells the heads that no
  // episode ends there.
  return FittedMeanReward(c, batch_with_ends, 400, /*from_row=*/8);
}

TEST_CASE("A terminal reward head prices the steps episodes end on where one symlog head overrates them",
          "[agent][world_model]") {
  const double split = FittedMeanOfTerminalSpikes(1), one_head = FittedMeanOfTerminalSpikes(0);
  INFO("terminal head " << split << ", one head " << one_head << ", true mean -1.3");
  CHECK(std::abs(split - (-1.3)) < 1.5);  // with the weighted odds it would be about -24
  CHECK(one_head > 2.0);  // symexp(0.9 symlog(7) + 0.1 symlog(-80)) = 3.2
}

TEST_CASE("A terminal head over all rows prices the steps episodes end on as their expected reward",
          "[agent][world_model]") {
  const double over_all_rows = FittedMeanOfTerminalSpikes(2);
  INFO("terminal head over all rows " << over_all_rows << ", true mean -1.3");
  CHECK(std::abs(over_all_rows - (-1.3)) < 1.5);  // one symlog head: > 2 (the test above)
}

// A tiny world model with the terminal head `mode` (terminal_weight 4) and
// the features and continuation logits of one synthetic batch: how Reward()
// mixes the heads.
struct TerminalHeadModel {
  static agent::AgentConfig Config(int mode) {
    agent::AgentConfig c = agent::testing::TinyConfig();
    c.terminal_reward = mode;
    c.terminal_weight = 4.0;
    return c;
  }
  explicit TerminalHeadModel(int mode) : c(Config(mode)), rng(3), wm(c, rng) {
    features = wm.Loss(tape, agent::testing::SyntheticBatch(c, 2, 4, 1), rng).features;
    logit = wm.ContinueLogit(features);
  }
  agent::AgentConfig c;
  ad::Rng rng;
  WorldModel wm;
  ad::NoGradGuard no_grad;
  ad::Tape tape;
  ad::Var features, logit;
};

TEST_CASE("With the terminal head over all rows, Reward() adds its output to the reward head's times p(continue)",
          "[agent][world_model]") {
  TerminalHeadModel m(2);
  WorldModel& wm = m.wm;
  ad::Var &features = m.features, &logit = m.logit;
  SetHeadOutput(wm, "terminal_reward", -0.25f);  // it starts at 0; now -50 in reward units everywhere
  ad::Var mixed = wm.Reward(features, logit);
  ad::Var dense = wm.Reward(features, m.tape.Full({logit.dim(0)}, 50.0f));  // p = 1: r(s) - 50
  ad::Var end = wm.Reward(features, m.tape.Full({logit.dim(0)}, -50.0f));   // p = 0: the end term alone
  for (int64_t i = 0; i < logit.dim(0); ++i) {
    const double p = 1.0 / (1.0 + std::exp(-(logit.data()[i] + std::log(4.0))));
    CHECK(end.data()[i] == Approx(-50.0).margin(1e-3));
    CHECK(mixed.data()[i] == Approx(p * (dense.data()[i] + 50.0) - 50.0).margin(1e-3));
  }
}

TEST_CASE("With the terminal reward head, Reward() mixes the two heads by the unweighted p(continue)",
          "[agent][world_model]") {
  TerminalHeadModel m(1);
  WorldModel& wm = m.wm;
  ad::Var &features = m.features, &logit = m.logit;
  ad::Var mixed = wm.Reward(features), given = wm.Reward(features, logit);
  // The same two heads with the continuation forced to 1 and to 0.
  ad::Var dense = wm.Reward(features, m.tape.Full({logit.dim(0)}, 50.0f));
  ad::Var end = wm.Reward(features, m.tape.Full({logit.dim(0)}, -50.0f));
  for (int64_t i = 0; i < logit.dim(0); ++i) {
    const double p = 1.0 / (1.0 + std::exp(-(logit.data()[i] + std::log(4.0))));
    CHECK(mixed.data()[i] == Approx(p * dense.data()[i] + (1.0 - p) * end.data()[i]).margin(1e-4));
    CHECK(given.data()[i] == Approx(mixed.data()[i]).margin(1e-6));
  }
  CHECK(dense.data()[0] != Approx(end.data()[0]).margin(1e-4));  // two heads, not one
}

// Reward() on a batch whose targets lie in [-3, 2], from a model whose head
// `head` ("reward" or, with the terminal head on, "terminal_reward") has its
// output set to +20 (symexp: ~5e8), as a symlog head may extrapolate on
// states it was not trained on.
static std::vector<float> RewardsOfOverrunHead(int reward_bound, std::pair<float, float>* range,
                                               const std::string& head = "reward", double* bounded_share = nullptr) {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.reward_bound = reward_bound;
  c.terminal_reward = head == "terminal_reward" ? 1 : 0;
  ad::Rng rng(3);
  WorldModel wm(c, rng);
  SetHeadOutput(wm, head, 20.0f);
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 4, 4, 1);
  for (size_t i = 0; i < batch.rewards.size(); ++i) batch.rewards[i] = -3.0f + 5.0f * static_cast<float>(i % 6) / 5.0f;
  ad::NoGradGuard no_grad;
  ad::Tape tape;
  agent::WorldModelLoss out = wm.Loss(tape, batch, rng);
  *range = wm.TrainedRewardRange();
  wm.TakeBoundedShare();  // the share below is Reward()'s alone
  ad::Var r = wm.Reward(out.features);
  if (bounded_share) *bounded_share = wm.TakeBoundedShare();
  return std::vector<float>(r.data(), r.data() + r.numel());
}

TEST_CASE("With agent.reward_bound, imagined rewards stay inside the range of the rewards trained on",
          "[agent][world_model]") {
  std::pair<float, float> range;
  double share = -1.0;
  for (float r : RewardsOfOverrunHead(1, &range, "reward", &share)) {
    CHECK(r >= -3.0f);
    CHECK(r <= 2.0f);
  }
  CHECK(range.first == Approx(-3.0f));
  CHECK(range.second == Approx(2.0f));
  CHECK(share == Approx(1.0));  // every output of the one head was clamped
  for (float r : RewardsOfOverrunHead(0, &range)) CHECK(r > 1e6f);  // unbounded, the head's own value
  // The terminal head is bounded before the mix, so where it overruns the
  // state keeps the dense head's reward for its p(continue) share instead
  // of being scored at the highest reward there is.
  for (float r : RewardsOfOverrunHead(1, &range, "terminal_reward", &share)) {
    CHECK(r >= -3.0f);
    CHECK(r < 1.9f);
  }
  CHECK(share >= 0.5);  // the terminal head's outputs, half of those of the two heads
  CHECK(share < 1.0);
  for (float r : RewardsOfOverrunHead(0, &range, "terminal_reward")) CHECK(r > 1e6f);
}

TEST_CASE("The terminal reward head needs the continuation head", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.terminal_reward = 1;
  c.continuation = 0;
  CHECK_THROWS_WITH(c.Validate(), Catch::Contains("agent.terminal_reward") && Catch::Contains("agent.continuation"));
}

TEST_CASE("The continuation loss weighs each sequence by its sample weight", "[agent][world_model]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  ad::Rng rng(3);
  WorldModel wm(c, rng);
  ad::NoGradGuard no_grad;
  agent::SequenceBatch batch = agent::testing::SyntheticBatch(c, 2, 4, 1);
  batch.terminal.assign(batch.first.size(), 0);
  batch.terminal[3 * 2 + 1] = 1;  // sequence 1 ends at its last step
  auto cont_loss = [&](std::vector<float> weights) {
    batch.sample_weight = std::move(weights);
    ad::Tape tape;
    ad::Rng same(7);  // the same posterior draws every time
    return wm.Loss(tape, batch, same).cont.item();
  };
  const double plain = cont_loss({}), first_only = cont_loss({1.0f, 0.0f}), second_only = cont_loss({0.0f, 1.0f});
  CHECK(cont_loss({1.0f, 1.0f}) == Approx(plain));
  CHECK(first_only + second_only == Approx(plain));
  CHECK(cont_loss({3.0f, 0.5f}) == Approx(3.0 * first_only + 0.5 * second_only));
}
