#include "egads/agent/actor_critic.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "egads/common/error.h"

namespace egads::agent {

using ad::Var;

namespace {

std::vector<int64_t> Hidden(int layers, int units) { return std::vector<int64_t>(static_cast<size_t>(layers), units); }

// A (rows, cols) constant with row r filled by value(r).
template <class F>
Var RowConstant(ad::Tape& tape, int64_t rows, int64_t cols, F value) {
  Var v = tape.AddNode({rows, cols}, {}, nullptr);
  float* p = tape.node(v.id()).value;
  for (int64_t r = 0; r < rows; ++r) {
    const float x = value(r);
    for (int64_t c = 0; c < cols; ++c) p[r * cols + c] = x;
  }
  return v;
}

Var Row(Var x, int64_t r) { return ad::Reshape(ad::Slice(x, 0, r, r + 1), {x.dim(1)}); }

}  // namespace

Var LambdaReturns(Var rewards, Var values, Var discounts, float lambda) {
  EGADS_CHECK(rewards.shape().ndim() == 2 && discounts.shape() == rewards.shape(),
              "rewards and discounts must be (H, N), got " << rewards.shape().ToString() << " and "
                                                           << discounts.shape().ToString());
  const int64_t h = rewards.dim(0), n = rewards.dim(1);
  EGADS_CHECK(values.shape() == ad::Shape({h + 1, n}),
              "values must be (H + 1, N) = (" << h + 1 << ", " << n << "), got " << values.shape().ToString());
  std::vector<Var> out(static_cast<size_t>(h));
  Var next = Row(values, h);  // V_H = v_H
  for (int64_t t = h - 1; t >= 0; --t) {
    Var v_next = Row(values, t + 1);
    Var mix = v_next * (1.0f - lambda) + next * lambda;
    next = Row(rewards, t) + Row(discounts, t) * mix;
    out[static_cast<size_t>(t)] = next;
  }
  return ad::Stack(out, 0);
}

Actor::Actor(const AgentConfig& c, ad::Rng& rng)
    : action_dim_(c.action_dim),
      raw_init_std_(static_cast<float>(std::log(std::expm1(c.actor_init_std - c.actor_min_std)))),
      min_std_(static_cast<float>(c.actor_min_std)),
      mlp_(c.belief + c.stoch, Hidden(c.actor_layers, c.actor_units), 2 * c.action_dim, nn::Activation::kElu, rng) {
  RegisterModule("mlp", mlp_);
}

nn::TanhNormal Actor::Forward(Var features) {
  Var out = mlp_.Forward(features);  // (N, 2A)
  Var mean = ad::Tanh(ad::Slice(out, 1, 0, action_dim_) * 0.2f) * 5.0f;
  Var std = ad::Softplus(ad::Slice(out, 1, action_dim_, 2 * action_dim_) + raw_init_std_) + std::max(min_std_, 1e-4f);
  return {mean, std};
}

Critic::Critic(const AgentConfig& c, ad::Rng& rng) {
  EGADS_CHECK(c.critics >= 1, "agent.critics must be >= 1, got " << c.critics);
  for (int k = 0; k < c.critics; ++k) {
    mlps_.push_back(
        std::make_unique<nn::Mlp>(c.belief + c.stoch, Hidden(c.value_layers, c.value_units), 1, nn::Activation::kElu, rng));
    // The first keeps the one critic's name, so checkpoints of one critic load.
    RegisterModule(k == 0 ? "mlp" : "mlp" + std::to_string(k + 1), *mlps_.back());
  }
}

std::vector<Var> Critic::Heads(Var features) {
  std::vector<Var> v;
  for (auto& mlp : mlps_) v.push_back(ad::Reshape(mlp->Forward(features), {features.dim(0)}));
  return v;
}

Var Critic::Forward(Var features) {
  std::vector<Var> v = Heads(features);
  Var lowest = v[0];
  for (size_t k = 1; k < v.size(); ++k) lowest = ad::Minimum(lowest, v[k]);
  return lowest;
}

Imagination Imagine(WorldModel& wm, Actor& actor, Critic& critic, Var start_belief, Var start_stoch,
                    const AgentConfig& c, ad::Rng& rng, Var start_weight) {
  ad::Tape& tape = *start_belief.tape();
  const int64_t n = start_belief.dim(0), h_len = c.horizon, f_dim = wm.feature_dim();
  EGADS_CHECK(start_stoch.shape() == ad::Shape({n, c.stoch}), "start stoch must be (N, S)");
  Var h = start_belief, s = start_stoch;
  std::vector<Var> feats;
  std::vector<Var> log_probs, pre_tanh;
  feats.reserve(static_cast<size_t>(h_len + 1));
  feats.push_back(ad::Concat({h, s}, 1));
  Imagination im;
  for (int64_t t = 0; t < h_len; ++t) {
    nn::TanhNormal pi = actor.Forward(feats.back());
    if (t == 0) {
      const int64_t a_dim = pi.std.dim(1);
      im.actor_std.assign(static_cast<size_t>(a_dim), 0.0);
      for (int64_t i = 0; i < n * a_dim; ++i) im.actor_std[static_cast<size_t>(i % a_dim)] += pi.std.data()[i] / n;
    }
    nn::TanhNormal::Draw draw = pi.Sample(rng);           // (N, A)
    log_probs.push_back(pi.LogProbPreTanh(draw.pre_tanh));  // (N)
    pre_tanh.push_back(draw.pre_tanh);
    h = wm.Transition(h, s, draw.action);
    s = wm.SamplePrior(h, tape.Randn({n, c.stoch}, rng));
    feats.push_back(ad::Concat({h, s}, 1));
  }
  im.features = ad::Stack(feats, 0);  // (H+1, N, F)
  im.values = ad::Reshape(critic.Forward(ad::Reshape(im.features, {(h_len + 1) * n, f_dim})), {h_len + 1, n});
  Var next_feats = ad::Reshape(ad::Slice(im.features, 0, 1, h_len + 1), {h_len * n, f_dim});
  const float gamma = static_cast<float>(c.gamma);
  Var cont_logit = c.continuation ? wm.ContinueLogit(next_feats) : Var();
  im.rewards = ad::Reshape(wm.Reward(next_feats, cont_logit), {h_len, n});
  if (c.continuation)
    im.discounts = ad::Sigmoid(ad::Reshape(cont_logit, {h_len, n})) * gamma;
  else
    im.discounts = RowConstant(tape, h_len, n, [&](int64_t) { return gamma; });
  im.returns = LambdaReturns(im.rewards, im.values, im.discounts, static_cast<float>(c.lambda));
  // w_0 = start_weight, w_tau = w_{tau-1} d_{tau-1}, as constants.
  im.weights = tape.AddNode({h_len, n}, {}, nullptr);
  float* w = tape.node(im.weights.id()).value;
  const float* d = im.discounts.data();
  for (int64_t j = 0; j < n; ++j) w[j] = start_weight.valid() ? start_weight.data()[j] : 1.0f;
  for (int64_t t = 1; t < h_len; ++t)
    for (int64_t j = 0; j < n; ++j) w[t * n + j] = w[(t - 1) * n + j] * d[(t - 1) * n + j];
  im.entropy = -ad::MeanAll(ad::Stack(log_probs, 0));
  im.pre_tanh = ad::Stack(pre_tanh, 0);
  return im;
}

float ReturnSpread(const Imagination& im) {
  std::vector<float> r(im.returns.data(), im.returns.data() + im.returns.numel());
  if (r.empty()) return 1.0f;
  auto at = [&](double q) {
    auto k = r.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(r.size() - 1));
    std::nth_element(r.begin(), k, r.end());
    return *k;
  };
  const float p5 = at(0.05), p95 = at(0.95);
  return std::max(1.0f, p95 - p5);
}

Var ActorLoss(const Imagination& im, float entropy_scale, float return_scale, float reinforce, Actor* actor) {
  // At reinforce = 1 the dynamics term weighs nothing: leaving it out spares
  // the backward pass through the imagined rewards, values and returns.
  Var objective;
  if (reinforce < 1.0f) objective = ad::MeanAll(im.weights * im.returns) * (1.0f - reinforce);
  if (reinforce > 0.0f) {
    EGADS_CHECK(actor != nullptr, "ActorLoss: REINFORCE needs the actor");
    ad::Tape& tape = *im.returns.tape();
    const int64_t h_len = im.returns.dim(0), n = im.returns.dim(1), f_dim = im.features.dim(2),
                  a_dim = im.pre_tanh.dim(2);
    // Everything but the actor's own output is a constant here.
    Var states = tape.Constant({h_len * n, f_dim}, im.features.data());  // tau = 0..H-1: the first H rows
    Var actions = tape.Constant({h_len * n, a_dim}, im.pre_tanh.data());
    std::vector<float> advantage(static_cast<size_t>(h_len * n));
    const float *ret = im.returns.data(), *val = im.values.data();
    for (size_t i = 0; i < advantage.size(); ++i) advantage[i] = ret[i] - val[i];
    Var adv = tape.Constant({h_len, n}, advantage.data());
    Var log_pi = ad::Reshape(actor->Forward(states).LogProbPreTanh(actions), {h_len, n});
    Var estimate = ad::MeanAll(im.weights * log_pi * adv) * reinforce;
    objective = objective.valid() ? objective + estimate : estimate;
  }
  return -objective * (1.0f / return_scale) - im.entropy * entropy_scale;
}

std::vector<float> ReplayLambdaReturns(const std::vector<float>& rewards, const std::vector<float>& values,
                                       const std::vector<uint8_t>& first, const std::vector<uint8_t>& terminal,
                                       int chunk, int batch, float gamma, float lambda, std::vector<float>* weights) {
  const size_t n = static_cast<size_t>(chunk) * batch;
  EGADS_CHECK(rewards.size() == n && values.size() == n && first.size() == n && (terminal.empty() || terminal.size() == n),
              "ReplayLambdaReturns: rewards, values, first (and terminal) must all be (T, B) = (" << chunk << ", " << batch << ")");
  std::vector<float> g(values);  // G = v where nothing follows
  weights->assign(n, 0.0f);
  for (int t = chunk - 2; t >= 0; --t)
    for (int b = 0; b < batch; ++b) {
      const size_t i = static_cast<size_t>(t) * batch + b, next = i + batch;
      if (first[next]) continue;  // o_t ends an episode: G_t = v_t, no target
      const float cont = !terminal.empty() && terminal[next] ? 0.0f : 1.0f;
      g[i] = rewards[i] + gamma * cont * ((1.0f - lambda) * values[next] + lambda * g[next]);
      (*weights)[i] = 1.0f;
    }
  return g;
}

Var ValueLoss(Critic& critic, Var features, Var targets, Var weights) {
  Var loss;
  for (Var v : critic.Heads(features)) {
    Var head = ad::MeanAll(weights * ad::Square(v - targets)) * 0.5f;
    loss = loss.valid() ? loss + head : head;
  }
  return loss;
}

Var BcLogProb(Actor& actor, Var features, Var actions, std::vector<float>* mode) {
  nn::TanhNormal pi = actor.Forward(features);
  if (mode != nullptr) {
    const float* m = pi.mean.data();
    mode->resize(static_cast<size_t>(pi.mean.numel()));
    for (size_t i = 0; i < mode->size(); ++i) (*mode)[i] = std::tanh(m[i]);
  }
  return ad::MeanAll(pi.LogProb(actions, 1e-3f));
}

}  // namespace egads::agent
