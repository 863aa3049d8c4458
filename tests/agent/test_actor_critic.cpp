#include <catch2/catch.hpp>
#include <string>
#include <utility>

#include "egads/ad/gradcheck.h"
#include "egads/agent/actor_critic.h"
#include "test_helpers.h"

using namespace egads;

namespace {

// Sum of |grad| over a module's parameters whose names start with prefix.
double AbsGradSum(nn::Module& m, const std::string& prefix = "") {
  double sum = 0.0;
  for (auto& p : m.Parameters())
    if (p.name.rfind(prefix, 0) == 0)
      for (int64_t i = 0; i < p.param->grad.numel(); ++i) sum += std::abs(p.param->grad[i]);
  return sum;
}

// The actor loss's gradient into the actor and into the RSSM's transition (the GRU).
std::pair<double, double> ActorAndTransitionGrads(ad::Tape& tape, ad::Var loss, agent::Actor& actor,
                                                  agent::WorldModel& wm) {
  actor.ZeroGrad();
  wm.ZeroGrad();
  tape.Backward(loss);
  return {AbsGradSum(actor), AbsGradSum(wm, "rssm.gru.")};
}

// A tiny world model, actor and critic, and H steps imagined from n random start states.
struct TinyImagination {
  TinyImagination(uint64_t seed, int64_t n)
      : rng(seed), wm(c, rng), actor(c, rng), critic(c, rng),
        h0(tape.Constant(ad::Tensor::Randn({n, c.belief}, rng))),
        s0(tape.Constant(ad::Tensor::Randn({n, c.stoch}, rng))),
        im(agent::Imagine(wm, actor, critic, h0, s0, c, rng)) {}
  agent::AgentConfig c = agent::testing::TinyConfig();
  ad::Rng rng;
  agent::WorldModel wm;
  agent::Actor actor;
  agent::Critic critic;
  ad::Tape tape;
  ad::Var h0, s0;
  agent::Imagination im;
};

}  // namespace

TEST_CASE("Lambda-returns match a hand-computed case", "[agent][actor_critic]") {
  ad::Tape tape;
  // H = 2, N = 2.
  const float r[] = {1.0f, -1.0f, 2.0f, 0.0f};
  const float v[] = {0.5f, 0.0f, 1.0f, 2.0f, 3.0f, -4.0f};
  const float d[] = {0.9f, 0.5f, 0.9f, 0.5f};
  ad::Var rv = tape.Constant({2, 2}, r), vv = tape.Constant({3, 2}, v), dv = tape.Constant({2, 2}, d);
  ad::Var ret = agent::LambdaReturns(rv, vv, dv, 0.5f);
  REQUIRE(ret.shape() == ad::Shape({2, 2}));
  // Column 0: V_1 = 2 + 0.9 (0.5*3 + 0.5*3) = 4.7; V_0 = 1 + 0.9 (0.5*1 + 0.5*4.7) = 3.565.
  CHECK(ret.data()[2] == Approx(4.7f));
  CHECK(ret.data()[0] == Approx(3.565f));
  // Column 1: V_1 = 0 + 0.5 (-4) = -2; V_0 = -1 + 0.5 (0.5*2 + 0.5*(-2)) = -1.
  CHECK(ret.data()[3] == Approx(-2.0f));
  CHECK(ret.data()[1] == Approx(-1.0f));
  // lambda = 1: discounted return bootstrapped with v_H; lambda = 0: TD(0).
  ad::Var mc = agent::LambdaReturns(rv, vv, dv, 1.0f);
  CHECK(mc.data()[0] == Approx(1.0f + 0.9f * (2.0f + 0.9f * 3.0f)));
  ad::Var td = agent::LambdaReturns(rv, vv, dv, 0.0f);
  CHECK(td.data()[0] == Approx(1.0f + 0.9f * 1.0f));
  CHECK_THROWS(agent::LambdaReturns(rv, rv, dv, 0.5f));
}

TEST_CASE("Lambda-returns are differentiable in rewards and values", "[agent][actor_critic]") {
  ad::Rng rng(4);
  ad::Parameter r({3, 2}), v({4, 2});
  r.value = ad::Tensor::Randn({3, 2}, rng);
  v.value = ad::Tensor::Randn({4, 2}, rng);
  auto f = [&](ad::Tape& t) {
    return agent::LambdaReturns(t.Param(r), t.Param(v), t.Full({3, 2}, 0.9f), 0.7f);
  };
  ad::GradcheckResult res = ad::Gradcheck(f, {&r, &v});
  INFO(res.message);
  CHECK(res.ok);
}

TEST_CASE("Actor starts at init_std and the BC term sends gradient to the actor", "[agent][actor_critic]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  ad::Rng rng(1);
  agent::Actor actor(c, rng);
  ad::Tape tape;
  ad::Var feats = tape.Constant(ad::Tensor::Randn({6, c.belief + c.stoch}, rng));
  nn::TanhNormal pi = actor.Forward(feats);
  // Output layer near zero at init -> std close to init_std (1).
  for (int i = 0; i < 12; ++i) CHECK(pi.std.data()[i] == Approx(c.actor_init_std).margin(0.2));
  // However negative the raw output, the std stays at least min_std.
  {
    agent::AgentConfig wide = c;
    wide.actor_init_std = 5.0;
    agent::Actor a5(wide, rng);
    nn::TanhNormal p5 = a5.Forward(feats);
    for (int i = 0; i < 12; ++i) CHECK(p5.std.data()[i] == Approx(5.0f).margin(1.0f));
    ad::Var huge = tape.Constant(ad::Tensor::Randn({6, c.belief + c.stoch}, rng)) * 1e4f;
    nn::TanhNormal extreme = actor.Forward(huge);
    for (int i = 0; i < 12; ++i) CHECK(extreme.std.data()[i] >= Approx(c.actor_min_std));
  }
  ad::Var actions = tape.Constant(ad::Tensor::Uniform({6, c.action_dim}, rng, -0.9f, 0.9f));
  ad::Var logp = agent::BcLogProb(actor, feats, actions);
  actor.ZeroGrad();
  tape.Backward(-logp);
  double norm = 0;
  for (auto& p : actor.Parameters())
    for (int64_t i = 0; i < p.param->grad.numel(); ++i) norm += std::abs(p.param->grad[i]);
  CHECK(norm > 0.0);
}

TEST_CASE("Imagination shapes, and the actor loss reaches the actor through the dynamics", "[agent][actor_critic]") {
  const int64_t n = 5;
  TinyImagination t(2, n);
  auto& [c, rng, wm, actor, critic, tape, h0, s0, im] = t;
  CHECK(im.features.shape() == ad::Shape({c.horizon + 1, n, c.belief + c.stoch}));
  CHECK(im.rewards.shape() == ad::Shape({c.horizon, n}));
  CHECK(im.values.shape() == ad::Shape({c.horizon + 1, n}));
  CHECK(im.returns.shape() == ad::Shape({c.horizon, n}));
  CHECK(im.discounts.shape() == ad::Shape({c.horizon, n}));
  // Continuation: d_tau = gamma p(continue) in (0, gamma), w_0 = 1, w_1 = d_0, w_2 = d_0 d_1.
  for (int64_t j = 0; j < n; ++j) {
    CHECK(im.weights.data()[j] == 1.0f);
    CHECK(im.discounts.data()[j] > 0.0f);
    CHECK(im.discounts.data()[j] < c.gamma);
    CHECK(im.weights.data()[n + j] == Approx(im.discounts.data()[j]));
    CHECK(im.weights.data()[2 * n + j] == Approx(im.discounts.data()[j] * im.discounts.data()[n + j]));
  }
  {
    // Without the head: constant gamma, w_tau = gamma^tau; a zero start weight zeroes its column.
    agent::AgentConfig flat = c;
    flat.continuation = 0;
    ad::Rng rng2(2);
    agent::WorldModel wm2(flat, rng2);
    std::vector<float> w0(static_cast<size_t>(n), 1.0f);
    w0[1] = 0.0f;
    agent::Imagination im2 = agent::Imagine(wm2, actor, critic, h0, s0, flat, rng, tape.Constant({n}, w0.data()));
    CHECK(im2.discounts.data()[0] == Approx(c.gamma));
    CHECK(im2.weights.data()[2 * n] == Approx(c.gamma * c.gamma));
    for (int64_t t = 0; t < c.horizon; ++t) CHECK(im2.weights.data()[t * n + 1] == 0.0f);
  }
  const auto [actor_norm, gru_norm] = ActorAndTransitionGrads(tape, agent::ActorLoss(im, 1e-3f), actor, wm);
  CHECK(actor_norm > 0.0);
  CHECK(gru_norm > 0.0);  // the gradient went through the transition
}

TEST_CASE("Return normalization divides the returns by their P5-P95 spread, never by less than 1",
          "[agent][actor_critic]") {
  ad::Tape tape;
  agent::Imagination im;
  // 101 returns 0, 2, ..., 200: P5 = 10, P95 = 190, spread 180.
  std::vector<float> r(101), w(101, 1.0f);
  for (int i = 0; i <= 100; ++i) r[static_cast<size_t>(i)] = 2.0f * i;
  im.returns = tape.Constant({1, 101}, r.data());
  im.weights = tape.Constant({1, 101}, w.data());
  im.entropy = ad::MeanAll(tape.Full({1}, 0.5f));
  CHECK(agent::ReturnSpread(im) == Approx(180.0f));
  CHECK(agent::ActorLoss(im, 0.0f).item() == Approx(-100.0f));
  CHECK(agent::ActorLoss(im, 0.0f, agent::ReturnSpread(im)).item() == Approx(-100.0f / 180.0f));
  // The entropy term is not scaled: it now weighs against returns of order 1.
  CHECK(agent::ActorLoss(im, 0.1f, 180.0f).item() == Approx(-100.0f / 180.0f - 0.05f));
  // A flat batch is not blown up.
  std::vector<float> flat(101, 3.0f);
  im.returns = tape.Constant({1, 101}, flat.data());
  CHECK(agent::ReturnSpread(im) == 1.0f);
}

TEST_CASE("REINFORCE: the actor loss is log pi of the sampled action times its advantage, and reaches only the actor",
          "[agent][actor_critic]") {
  const int64_t n = 4;
  TinyImagination t(3, n);
  auto& [c, rng, wm, actor, critic, tape, h0, s0, im] = t;
  CHECK(im.pre_tanh.shape() == ad::Shape({c.horizon, n, c.action_dim}));
  // Only the estimator's gradient: none through the transition.
  ad::Var loss = agent::ActorLoss(im, 0.0f, 1.0f, 1.0f, &actor);
  const auto [actor_norm, gru_norm] = ActorAndTransitionGrads(tape, loss, actor, wm);
  CHECK(actor_norm > 0.0);
  CHECK(gru_norm == 0.0);
  // The mix is the weighted sum of the two objectives.
  const float dyn = agent::ActorLoss(im, 0.0f).item(), rf = loss.item();
  CHECK(agent::ActorLoss(im, 0.0f, 1.0f, 0.25f, &actor).item() == Approx(0.75f * dyn + 0.25f * rf));

  // One start, one step, by hand: loss = -(return - value) log pi(u | s).
  // Each case on a fresh tape (a tape's node gradients accumulate).
  const int64_t f_dim = c.belief + c.stoch;
  const std::vector<float> start(im.features.data(), im.features.data() + f_dim),
      next(im.features.data() + n * f_dim, im.features.data() + (n + 1) * f_dim),
      u(im.pre_tanh.data(), im.pre_tanh.data() + c.action_dim);
  for (float ret : {5.0f, -1.0f}) {
    auto log_pi = [&]() {
      ad::Tape t;
      return actor.Forward(t.Constant({1, f_dim}, start.data())).LogProbPreTanh(t.Constant({1, c.action_dim}, u.data())).item();
    };
    const float before = log_pi();
    ad::Tape t;
    agent::Imagination one;
    std::vector<float> feats = start;
    feats.insert(feats.end(), next.begin(), next.end());
    one.features = t.Constant({2, 1, f_dim}, feats.data());
    one.pre_tanh = t.Constant({1, 1, c.action_dim}, u.data());
    one.returns = t.Full({1, 1}, ret);
    const std::vector<float> v = {2.0f, 0.0f};
    one.values = t.Constant({2, 1}, v.data());
    one.weights = t.Full({1, 1}, 1.0f);
    one.entropy = ad::MeanAll(t.Full({1}, 0.0f));
    ad::Var l = agent::ActorLoss(one, 0.0f, 1.0f, 1.0f, &actor);
    CHECK(l.item() == Approx(-(ret - 2.0f) * before).epsilon(1e-4));
    // A small step down the loss makes the action more likely when its
    // advantage is positive, less likely when it is negative.
    actor.ZeroGrad();
    t.Backward(l);
    for (auto& p : actor.Parameters())
      for (int64_t i = 0; i < p.param->value.numel(); ++i) p.param->value[i] -= 1e-4f * p.param->grad[i];
    const float after = log_pi();
    if (ret > 2.0f)
      CHECK(after > before);
    else
      CHECK(after < before);
  }
}

TEST_CASE("Replay lambda-returns: real rewards, cut at terminations, bootstrapped where an episode is truncated",
          "[agent][actor_critic]") {
  // (T, B) = (4, 3), time-major. Column 0 runs through; column 1 ends in a
  // terminal state at t = 1 and a new episode starts at t = 2; column 2 is
  // the same, truncated (not terminal) at t = 1.
  const float gamma = 0.5f, lambda = 0.5f;
  const std::vector<float> rewards = {1, 5, 5, 2, 0, 0, 3, 7, 7, 4, 8, 8};
  const std::vector<float> values = {10, 1, 1, 20, 2, 2, 30, 3, 3, 40, 4, 4};
  const std::vector<uint8_t> first = {1, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0};
  const std::vector<uint8_t> terminal = {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  std::vector<float> w;
  const std::vector<float> g = agent::ReplayLambdaReturns(rewards, values, first, terminal, 4, 3, gamma, lambda, &w);
  auto at = [&](const std::vector<float>& v, int t, int b) { return v[static_cast<size_t>(t * 3 + b)]; };
  // Column 0: G3 = v3 = 40; G2 = 3 + 0.5 (0.5 40 + 0.5 40) = 23; G1 = 2 + 0.5 (0.5 30 + 0.5 23) = 15.25;
  // G0 = 1 + 0.5 (0.5 20 + 0.5 15.25) = 9.8125.
  CHECK(at(g, 3, 0) == Approx(40.0f));
  CHECK(at(g, 2, 0) == Approx(23.0f));
  CHECK(at(g, 1, 0) == Approx(15.25f));
  CHECK(at(g, 0, 0) == Approx(9.8125f));
  // Column 1: the step into the terminal state earns its reward and nothing after it.
  CHECK(at(g, 0, 1) == Approx(5.0f));
  CHECK(at(g, 2, 1) == Approx(7.0f + 0.5f * 4.0f));
  // Column 2: the truncated end bootstraps from its value: 5 + 0.5 (0.5 2 + 0.5 2) = 6.
  CHECK(at(g, 0, 2) == Approx(6.0f));
  // Targets everywhere but the chunk's last step and the steps episodes end in.
  const std::vector<float> expected_w = {1, 1, 1, 1, 0, 0, 1, 1, 1, 0, 0, 0};
  CHECK(w == expected_w);
  CHECK_THROWS(agent::ReplayLambdaReturns(rewards, values, first, terminal, 3, 3, gamma, lambda, &w));
}

TEST_CASE("Two critics: values read as their minimum, each head fitted to the returns", "[agent][actor_critic]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.critics = 2;
  ad::Rng rng(7);
  agent::Critic critic(c, rng);
  ad::Tape tape;
  const int64_t n = 16;
  ad::Var feats = tape.Constant(ad::Tensor::Randn({n, c.belief + c.stoch}, rng));
  std::vector<ad::Var> heads = critic.Heads(feats);
  REQUIRE(heads.size() == 2);
  ad::Var v = critic.Forward(feats);
  for (int64_t i = 0; i < n; ++i) REQUIRE(v.data()[i] == std::min(heads[0].data()[i], heads[1].data()[i]));
  CHECK(heads[0].data()[0] != heads[1].data()[0]);  // initialised from their own draws
  // The loss is the sum of each head's own error toward the targets.
  std::vector<float> target(n, 3.0f), weight(n, 1.0f);
  ad::Var t = tape.Constant({n}, target.data()), w = tape.Constant({n}, weight.data());
  double expected = 0.0;
  for (const ad::Var& h : heads)
    for (int64_t i = 0; i < n; ++i) expected += 0.5 * std::pow(h.data()[i] - 3.0, 2) / n;
  ad::Var loss = agent::ValueLoss(critic, feats, t, w);
  CHECK(loss.item() == Approx(expected).epsilon(1e-5));
  critic.ZeroGrad();
  tape.Backward(loss);
  CHECK(AbsGradSum(critic, "mlp.") > 0.0);
  CHECK(AbsGradSum(critic, "mlp2.") > 0.0);
  // One critic keeps the one critic's parameter names (older checkpoints load).
  agent::AgentConfig one = agent::testing::TinyConfig();
  ad::Rng rng1(7);
  agent::Critic single(one, rng1);
  for (auto& p : single.Parameters()) CHECK(p.name.rfind("mlp.", 0) == 0);
}
