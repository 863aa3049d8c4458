#include "egads/agent/agent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"

namespace egads::agent {

using ad::Var;

namespace {

optim::AdamOptions Options(double lr, const AgentConfig& c) {
  return {.lr = static_cast<float>(lr), .eps = static_cast<float>(c.adam_eps), .clip_norm = static_cast<float>(c.grad_clip)};
}

// slow <- slow + fraction * (fast - slow), parameter by parameter (1: a copy).
void MoveToward(nn::Module& slow, nn::Module& fast, float fraction) {
  std::vector<nn::NamedParameter> to = slow.Parameters(), from = fast.Parameters();
  for (size_t i = 0; i < to.size(); ++i) {
    float* s = to[i].param->value.data();
    const float* f = from[i].param->value.data();
    const int64_t n = to[i].param->value.numel();
    if (fraction >= 1.0f) {
      std::copy(f, f + n, s);  // exact, where s + (f - s) may round
      continue;
    }
    for (int64_t k = 0; k < n; ++k) s[k] += fraction * (f[k] - s[k]);
  }
}

// A follower copy's own file (value_slow.bin, actor_ema.bin) if the
// checkpoint has one, else a copy of what it follows.
void LoadOrCopy(nn::Module& copy, nn::Module& source, const std::string& path) {
  if (std::filesystem::exists(path))
    copy.Load(path);
  else
    MoveToward(copy, source, 1.0f);
}

// Posterior-sequence features of a demo batch with the actions aligned to
// them: (T*B, F) features and (T*B, A) actions a_t (taken after o_t).
struct DemoInputs {
  Var features, actions;
};

DemoInputs DemoFeatures(ad::Tape& tape, WorldModel& wm, const SequenceBatch& demos, ad::Rng& rng) {
  DemoInputs d;
  {
    ad::NoGradGuard no_grad;
    d.features = wm.Filter(tape, demos, rng, /*want_kl=*/false).features;
  }
  const int64_t n = static_cast<int64_t>(demos.chunk) * demos.batch;
  d.actions = tape.Constant({n, wm.config().action_dim}, demos.actions.data());
  return d;
}

// sum(weights * values) / sum(weights); 0 when the weights are all 0.
double WeightedMean(const std::vector<float>& values, const std::vector<float>& weights) {
  double sum = 0.0, count = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    sum += weights[i] * values[i];
    count += weights[i];
  }
  return count > 0 ? sum / count : 0.0;
}

// The critic's squared error toward a batch's Monte-Carlo returns to go on
// its posterior states `features` (T*B, F, on `tape`), on the rows where
// they are known; out[mean_key] = their mean there.
Var ReturnToGoLoss(Critic& critic, ad::Tape& tape, Var features, const SequenceBatch& batch, const char* mean_key,
                   nlohmann::json* out) {
  const int64_t m = static_cast<int64_t>(batch.chunk) * batch.batch;
  std::vector<float> weights(batch.return_valid.begin(), batch.return_valid.end());
  (*out)[mean_key] = WeightedMean(batch.returns_to_go, weights);
  return ValueLoss(critic, features, tape.Constant({m}, batch.returns_to_go.data()), tape.Constant({m}, weights.data()));
}

// How well the policy's mode fits the expert's steer (action 1) on a batch:
// the log-probability alone does not say, since the tanh's Jacobian rewards
// labels at the box edge. expert_steer_mae over all rows; over the rows
// where the expert steers hard (|steer| >= 0.5, the turns),
// expert_steer_toward = mean of the policy's steer times the expert's sign
// (1: as hard the same way, 0: straight, < 0: the other way).
void AddSteerFit(const std::vector<float>& mode, const std::vector<float>& labels, size_t action_dim,
                 nlohmann::json* out) {
  constexpr size_t kSteer = kSteerAction;
  if (action_dim <= kSteer || mode.size() != labels.size()) return;
  double abs_error = 0.0, toward = 0.0;
  size_t rows = 0, hard = 0;
  for (size_t i = kSteer; i < labels.size(); i += action_dim, ++rows) {
    abs_error += std::abs(mode[i] - labels[i]);
    if (std::abs(labels[i]) >= 0.5f) {
      toward += labels[i] > 0 ? mode[i] : -mode[i];
      ++hard;
    }
  }
  (*out)["expert_steer_mae"] = abs_error / static_cast<double>(std::max<size_t>(1, rows));
  (*out)["expert_hard_rows"] = hard;
  if (hard > 0) (*out)["expert_steer_toward"] = toward / static_cast<double>(hard);
}

}  // namespace

Agent::Agent(const AgentConfig& config, uint64_t seed) : config_(config), engine_(seed) {
  config_.Validate();
  ad::SetNumThreads(config_.threads);
  ad::Rng rng(engine_());
  world_model_ = std::make_unique<WorldModel>(config_, rng);
  actor_ = std::make_unique<Actor>(config_, rng);
  critic_ = std::make_unique<Critic>(config_, rng);
  if (config_.slow_critic > 0.0) {
    slow_critic_ = std::make_unique<Critic>(config_, rng);
    MoveToward(*slow_critic_, *critic_, 1.0f);
  }
  if (config_.actor_ema > 0.0) {
    actor_ema_ = std::make_unique<Actor>(config_, rng);
    MoveToward(*actor_ema_, *actor_, 1.0f);
  }
  model_adam_ = std::make_unique<optim::Adam>(world_model_->Parameters(), Options(config_.model_lr, config_));
  actor_adam_ = std::make_unique<optim::Adam>(actor_->Parameters(), Options(config_.actor_lr, config_));
  value_adam_ = std::make_unique<optim::Adam>(critic_->Parameters(), Options(config_.value_lr, config_));
}

void Agent::FollowActor() {
  if (actor_ema_) MoveToward(*actor_ema_, *actor_, static_cast<float>(config_.actor_ema));
}

ActState Agent::InitialState() const {
  ActState s;
  s.belief.assign(static_cast<size_t>(config_.belief), 0.0f);
  s.stoch.assign(static_cast<size_t>(config_.stoch), 0.0f);
  s.prev_action.assign(static_cast<size_t>(config_.action_dim), 0.0f);
  return s;
}

std::vector<float> Agent::Act(ImageView image, ActState* state, bool explore) {
  EGADS_CHECK(image.data != nullptr && image.height == config_.image_size && image.width == config_.image_size &&
                  image.channels == config_.channels,
              "observation " << image.height << "x" << image.width << "x" << image.channels << " vs the agent's "
                             << config_.image_size << "x" << config_.image_size << "x" << config_.channels);
  EGADS_CHECK(state != nullptr && state->belief.size() == static_cast<size_t>(config_.belief) &&
                  state->stoch.size() == static_cast<size_t>(config_.stoch) &&
                  state->prev_action.size() == static_cast<size_t>(config_.action_dim),
              "ActState does not match the agent (use InitialState())");
  if (state->repeat_left > 0) {
    --state->repeat_left;
    return state->prev_action;
  }
  ad::NoGradGuard no_grad;
  ad::Rng rng(engine_());
  ad::Tape& tape = eval_tape_;
  tape.Reset();
  const int64_t a_dim = config_.action_dim;
  Var h = tape.Constant({1, config_.belief}, state->belief.data());
  Var s = tape.Constant({1, config_.stoch}, state->stoch.data());
  Var a = tape.Constant({1, a_dim}, state->prev_action.data());
  Var embed = world_model_->Encode(world_model_->ImagesToVar(tape, image.data, 1));
  h = world_model_->Transition(h, s, a);
  Var eps = explore ? tape.Randn({1, config_.stoch}, rng) : Var();
  s = world_model_->Posterior(h, embed, eps, /*want_kl=*/false).stoch;
  nn::TanhNormal pi = (explore ? *actor_ : eval_actor()).Forward(ad::Concat({h, s}, 1));
  std::vector<float> action(static_cast<size_t>(a_dim));
  if (explore) {
    // A policy sample with N(0, expl_noise^2) added before the tanh: symmetric
    // around the sample and never clipped against the box edge.
    Var u = pi.Sample(rng).pre_tanh;
    for (int64_t k = 0; k < a_dim; ++k)
      action[static_cast<size_t>(k)] =
          std::tanh(u.data()[k] + static_cast<float>(config_.expl_noise) * rng.Normal());
  } else {
    Var mode = pi.Mode();
    std::copy(mode.data(), mode.data() + a_dim, action.begin());
  }
  std::copy(h.data(), h.data() + config_.belief, state->belief.begin());
  std::copy(s.data(), s.data() + config_.stoch, state->stoch.begin());
  state->prev_action = action;
  state->repeat_left = config_.action_repeat - 1;
  return action;
}

nlohmann::json Agent::TrainWorldModel(const SequenceBatch& batch) { return Train(batch, nullptr, false); }

void Agent::SetLearningRates(double model_lr, double actor_lr, double value_lr) {
  model_adam_->set_lr(static_cast<float>(model_lr));
  actor_adam_->set_lr(static_cast<float>(actor_lr));
  value_adam_->set_lr(static_cast<float>(value_lr));
}

nlohmann::json Agent::Train(const SequenceBatch& batch, const SequenceBatch* demos, bool behaviour) {
  ad::Rng rng(engine_());
  nlohmann::json out;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const auto t0 = Clock::now();
  // (1) World model.
  model_tape_.Reset();
  WorldModelLoss wm = world_model_->Loss(model_tape_, batch, rng);
  model_adam_->ZeroGrad();
  model_tape_.Backward(wm.loss);
  out["grad_norm_model"] = model_adam_->Step();
  out["loss_model"] = wm.loss.item();
  out["kl"] = wm.kl.item();
  out["recon"] = wm.recon.item();
  out["reward_loss"] = wm.reward.item();
  out["reward_rmse"] = wm.stats.reward_rmse;
  if (wm.stats.terminal_rows > 0 || !wm.cont.valid()) out["reward_rmse_terminal"] = wm.stats.reward_rmse_terminal;
  if (config_.terminal_reward && wm.stats.terminal_rows > 0) out["terminal_head_rmse"] = wm.stats.terminal_head_rmse;
  if (wm.cont.valid()) {
    out["loss_cont"] = wm.cont.item();
    out["cont_acc_nonterminal"] = wm.stats.cont_acc_nonterminal;
    if (wm.stats.terminal_rows > 0) out["cont_acc_terminal"] = wm.stats.cont_acc_terminal;
  }
  out["terminal_rows"] = wm.stats.terminal_rows;
  if (wm.open_loop.valid()) {
    out["loss_open_loop"] = wm.open_loop.item();
    out["open_loop_rmse"] = wm.stats.open_loop_rmse;
  }
  if (wm.route.valid() && wm.stats.route_rows > 0) {
    out["loss_route"] = wm.route.item();
    out["route_rmse_m"] = wm.stats.route_rmse_m;
  }
  {
    double sum = 0.0;
    for (float r : batch.rewards) sum += r;
    out["batch_reward"] = sum / std::max<size_t>(1, batch.rewards.size());
  }

  const auto t1 = Clock::now();
  if (!behaviour) {
    out["ms_model"] = ms(t0, t1);
    ++train_steps_;
    return out;
  }
  // (2) Actor in imagination from the (pre-update, detached) posterior states.
  const int64_t n = static_cast<int64_t>(batch.chunk) * batch.batch, h_len = config_.horizon;
  const int64_t f_dim = world_model_->feature_dim();
  actor_tape_.Reset();
  Var h0 = actor_tape_.Constant({n, config_.belief}, wm.beliefs.data());
  Var s0 = actor_tape_.Constant({n, config_.stoch}, wm.stochs.data());
  // Terminal start states imagine nothing; a batch drawn around episode
  // ends (train.end_fraction) weighs each start by its sequence's sample
  // weight, so the actor and the critic learn on the replay's states.
  std::vector<float> start_weight(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) start_weight[static_cast<size_t>(i)] =
        !batch.terminal.empty() && batch.terminal[static_cast<size_t>(i)] ? 0.0f
                                                                          : WorldModel::SampleWeight(batch, i % batch.batch);
  Var w0 = actor_tape_.Constant({n}, start_weight.data());
  Imagination im = agent::Imagine(*world_model_, *actor_, target_critic(), h0, s0, config_, rng, w0);
  const float return_scale = config_.return_norm ? ReturnSpread(im) : 1.0f;
  Var actor_loss = ActorLoss(im, static_cast<float>(config_.entropy_scale), return_scale,
                             static_cast<float>(config_.actor_reinforce), actor_.get());
  out["return_scale"] = return_scale;
  // The demos' posterior states: for the BC term here and the critic's demo
  // returns below (their values stay on the actor tape until its next Reset).
  DemoInputs d;
  if (demos != nullptr && (config_.bc_weight > 0.0 || config_.demo_value_scale > 0.0))
    d = DemoFeatures(actor_tape_, *world_model_, *demos, rng);
  if (demos != nullptr && config_.bc_weight > 0.0) {
    Var log_pi = BcLogProb(*actor_, d.features, d.actions);
    out["loss_bc"] = -log_pi.item();
    actor_loss = actor_loss - log_pi * static_cast<float>(config_.bc_weight);
  }
  if (config_.expert_bc_weight > 0.0 && !batch.expert_actions.empty()) {
    // The batch's own posterior states, labelled with the expert's actions.
    Var feats = ad::Concat({h0, s0}, 1);
    Var labels = actor_tape_.Constant({n, config_.action_dim}, batch.expert_actions.data());
    std::vector<float> mode;
    Var log_pi = BcLogProb(*actor_, feats, labels, &mode);
    out["loss_expert_bc"] = -log_pi.item();
    AddSteerFit(mode, batch.expert_actions, static_cast<size_t>(config_.action_dim), &out);
    actor_loss = actor_loss - log_pi * static_cast<float>(config_.expert_bc_weight);
  }
  actor_adam_->ZeroGrad();
  actor_tape_.Backward(actor_loss);  // also reaches world-model and critic grads: not stepped, zeroed before use
  out["grad_norm_actor"] = actor_adam_->Step();
  FollowActor();
  out["loss_actor"] = actor_loss.item();
  out["entropy"] = im.entropy.item();
  out["imag_return"] = ad::MeanAll(im.returns).item();
  out["imag_return0"] = ad::MeanAll(ad::Slice(im.returns, 0, 0, 1)).item();
  out["imag_discount"] = ad::MeanAll(im.discounts).item();
  for (size_t k = 0; k < im.actor_std.size(); ++k) out["actor_std_" + std::to_string(k)] = im.actor_std[k];
  out["imag_reward"] = ad::MeanAll(im.rewards).item();
  if (config_.reward_bound) out["imag_reward_bounded"] = world_model_->TakeBoundedShare();
  out["imag_value"] = ad::MeanAll(im.values).item();

  const auto t2 = Clock::now();
  // (3) Critic on the imagined states tau = 0..H-1 and their detached returns.
  value_tape_.Reset();
  Var feats = value_tape_.Constant({h_len * n, f_dim}, im.features.data());  // first H*N rows of (H+1, N, F)
  Var targets = value_tape_.Constant({h_len * n}, im.returns.data());
  Var weights = value_tape_.Constant({h_len * n}, im.weights.data());
  Var value_loss = ValueLoss(*critic_, feats, targets, weights);
  Var post;  // the batch's posterior states, for the replay terms below
  if (config_.replay_value_scale > 0.0 || config_.return_value_scale > 0.0)
    post = ad::Concat({value_tape_.Constant({n, config_.belief}, wm.beliefs.data()),
                       value_tape_.Constant({n, config_.stoch}, wm.stochs.data())}, 1);
  if (config_.replay_value_scale > 0.0) {
    // The same critic on the batch's posterior states, toward the replay's own returns.
    std::vector<float> v(static_cast<size_t>(n)), replay_weights;
    {
      ad::NoGradGuard no_grad;
      Var tv = target_critic().Forward(post);
      std::copy(tv.data(), tv.data() + n, v.begin());
    }
    const std::vector<float> g = ReplayLambdaReturns(batch.rewards, v, batch.first, batch.terminal, batch.chunk, batch.batch,
                                                     static_cast<float>(config_.gamma), static_cast<float>(config_.lambda),
                                                     &replay_weights);
    Var replay_loss = ValueLoss(*critic_, post, value_tape_.Constant({n}, g.data()),
                                value_tape_.Constant({n}, replay_weights.data()));
    out["loss_value_replay"] = replay_loss.item();
    out["replay_return"] = WeightedMean(g, replay_weights);
    value_loss = value_loss + replay_loss * static_cast<float>(config_.replay_value_scale);
  }
  if (config_.return_value_scale > 0.0 && !batch.returns_to_go.empty()) {
    // The same critic on the batch's posterior states, toward what really followed them.
    Var loss = ReturnToGoLoss(*critic_, value_tape_, post, batch, "batch_return", &out);
    out["loss_value_return"] = loss.item();
    value_loss = value_loss + loss * static_cast<float>(config_.return_value_scale);
  }
  if (d.features.valid() && config_.demo_value_scale > 0.0 && !demos->returns_to_go.empty()) {
    // The same critic on the demos' posterior states, toward the expert's returns to go.
    Var feats = value_tape_.Constant({d.features.shape()[0], f_dim}, d.features.data());
    Var loss = ReturnToGoLoss(*critic_, value_tape_, feats, *demos, "demo_return", &out);
    out["loss_value_demo"] = loss.item();
    value_loss = value_loss + loss * static_cast<float>(config_.demo_value_scale);
  }
  value_adam_->ZeroGrad();
  value_tape_.Backward(value_loss);
  out["grad_norm_value"] = value_adam_->Step();
  out["loss_value"] = value_loss.item();
  if (slow_critic_) {
    slow_critic_->ZeroGrad();  // the actor's backward pass reached it
    MoveToward(*slow_critic_, *critic_, static_cast<float>(config_.slow_critic));
  }
  const auto t3 = Clock::now();
  out["ms_model"] = ms(t0, t1);
  out["ms_actor"] = ms(t1, t2);
  out["ms_value"] = ms(t2, t3);
  ++train_steps_;
  return out;
}

nlohmann::json Agent::TrainBehaviourCloning(const SequenceBatch& demos) {
  ad::Rng rng(engine_());
  actor_tape_.Reset();
  DemoInputs d = DemoFeatures(actor_tape_, *world_model_, demos, rng);
  Var loss = -BcLogProb(*actor_, d.features, d.actions);
  actor_adam_->ZeroGrad();
  actor_tape_.Backward(loss);
  const float norm = actor_adam_->Step();
  FollowActor();
  return {{"loss_bc", loss.item()}, {"grad_norm_actor", norm}};
}

std::vector<std::vector<uint8_t>> Agent::PredictOpenLoop(const std::vector<uint8_t>& context_images,
                                                 const std::vector<float>& context_actions, int context_steps,
                                                 const std::vector<float>& actions_future) {
  const int64_t a_dim = config_.action_dim, px = static_cast<int64_t>(config_.image_size) * config_.image_size;
  const int64_t frame = px * config_.channels;
  EGADS_CHECK(context_steps >= 1, "Imagine needs at least one context frame");
  EGADS_CHECK(static_cast<int64_t>(context_images.size()) == context_steps * frame,
              "context_images must hold " << context_steps << " frames of " << frame << " bytes");
  EGADS_CHECK(static_cast<int64_t>(context_actions.size()) == context_steps * a_dim,
              "context_actions must hold " << context_steps << " x " << a_dim);
  EGADS_CHECK(actions_future.size() % static_cast<size_t>(a_dim) == 0, "actions_future must be F x " << a_dim);
  const int64_t future = static_cast<int64_t>(actions_future.size()) / a_dim;
  ad::NoGradGuard no_grad;
  ad::Tape& tape = eval_tape_;
  tape.Reset();
  Var embed = world_model_->Encode(world_model_->ImagesToVar(tape, context_images.data(), context_steps));
  Var h = tape.Zeros({1, config_.belief}), s = tape.Zeros({1, config_.stoch}), a = tape.Zeros({1, a_dim});
  for (int64_t t = 0; t < context_steps; ++t) {
    h = world_model_->Transition(h, s, a);
    s = world_model_->Posterior(h, ad::Slice(embed, 0, t, t + 1), Var(), false).stoch;
    a = tape.Constant({1, a_dim}, context_actions.data() + t * a_dim);
  }
  std::vector<Var> feats;
  for (int64_t k = 0; k < future; ++k) {
    if (k > 0) a = tape.Constant({1, a_dim}, actions_future.data() + (k - 1) * a_dim);
    h = world_model_->Transition(h, s, a);
    s = world_model_->SamplePrior(h, tape.Zeros({1, config_.stoch}));  // prior mode pushed through the flow
    feats.push_back(ad::Concat({h, s}, 1));
  }
  if (future == 0) return {};
  Var images = world_model_->Decode(ad::Concat(feats, 0));
  return world_model_->ToFrames(images.data(), future);
}

PlanRollout Agent::ImaginePlan(const ActState& state, const std::vector<float>& action, int horizon) {
  EGADS_CHECK(action.empty() || static_cast<int64_t>(action.size()) == config_.action_dim,
              "a plan's action needs " << config_.action_dim << " values, got " << action.size());
  return Rollout(state, horizon, [&](int) { return action; });
}

PlanRollout Agent::ImagineActions(const ActState& state, const std::vector<std::vector<float>>& actions) {
  for (const auto& a : actions)
    EGADS_CHECK(static_cast<int64_t>(a.size()) == config_.action_dim,
                "a plan's action needs " << config_.action_dim << " values, got " << a.size());
  return Rollout(state, static_cast<int>(actions.size()), [&](int t) { return actions[static_cast<size_t>(t)]; });
}

double Agent::StateValue(const ActState& state) {
  EGADS_CHECK(state.belief.size() == static_cast<size_t>(config_.belief) &&
                  state.stoch.size() == static_cast<size_t>(config_.stoch),
              "ActState does not match the agent (use InitialState() and Act())");
  ad::NoGradGuard no_grad;
  eval_tape_.Reset();
  Var f = ad::Concat({eval_tape_.Constant({1, config_.belief}, state.belief.data()),
                      eval_tape_.Constant({1, config_.stoch}, state.stoch.data())}, 1);
  return target_critic().Forward(f).item();
}

PlanRollout Agent::Rollout(const ActState& state, int horizon,
                           const std::function<std::vector<float>(int)>& action_at) {
  const int64_t a_dim = config_.action_dim;
  EGADS_CHECK(state.belief.size() == static_cast<size_t>(config_.belief) &&
                  state.stoch.size() == static_cast<size_t>(config_.stoch),
              "ActState does not match the agent (use InitialState() and Act())");
  ad::NoGradGuard no_grad;
  ad::Tape& tape = eval_tape_;
  tape.Reset();
  Var h = tape.Constant({1, config_.belief}, state.belief.data());
  Var s = tape.Constant({1, config_.stoch}, state.stoch.data());
  PlanRollout out;
  double w = 1.0;
  for (int t = 0; t < horizon; ++t) {
    const std::vector<float> fixed = action_at(t);  // empty: the policy's mode
    Var a = fixed.empty() ? eval_actor().Forward(ad::Concat({h, s}, 1)).Mode() : tape.Constant({1, a_dim}, fixed.data());
    h = world_model_->Transition(h, s, a);
    s = world_model_->SamplePrior(h, tape.Zeros({1, config_.stoch}));
    Var f = ad::Concat({h, s}, 1);
    Var cont_logit = config_.continuation ? world_model_->ContinueLogit(f) : Var();
    const double r = world_model_->Reward(f, cont_logit).item();
    const double d = config_.gamma * (config_.continuation ? ad::Sigmoid(cont_logit).item() : 1.0);
    out.rewards.push_back(r);
    out.discounts.push_back(d);
    out.ret += w * r;
    w *= d;
    if (t + 1 == horizon) out.bootstrap = w * target_critic().Forward(f).item();
  }
  return out;
}

std::vector<std::vector<uint8_t>> Agent::Reconstruct(const SequenceBatch& batch) {
  SequenceBatch one;
  one.chunk = batch.chunk;
  one.batch = 1;
  one.height = batch.height;
  one.width = batch.width;
  one.channels = batch.channels;
  const size_t frame = static_cast<size_t>(batch.height) * batch.width * batch.channels;
  const size_t a_dim = static_cast<size_t>(config_.action_dim);
  for (int t = 0; t < batch.chunk; ++t) {
    const size_t i = static_cast<size_t>(t) * batch.batch;
    one.images.insert(one.images.end(), batch.images.begin() + i * frame, batch.images.begin() + (i + 1) * frame);
    one.actions.insert(one.actions.end(), batch.actions.begin() + i * a_dim, batch.actions.begin() + (i + 1) * a_dim);
    one.rewards.push_back(batch.rewards[i]);
    one.first.push_back(batch.first[i]);
    one.terminal.push_back(batch.terminal.empty() ? 0 : batch.terminal[i]);
  }
  ad::NoGradGuard no_grad;
  ad::Tape& tape = eval_tape_;
  tape.Reset();
  ad::Rng rng(engine_());
  FilterResult f = world_model_->Filter(tape, one, rng, false);
  Var images = world_model_->Decode(f.features);
  return world_model_->ToFrames(images.data(), one.chunk);
}

void Agent::Save(const std::string& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir, "a writable checkpoint directory", ec.message());
  optim::SaveCheckpoint(dir + "/world_model.ckpt", *world_model_, *model_adam_);
  optim::SaveCheckpoint(dir + "/actor.ckpt", *actor_, *actor_adam_);
  optim::SaveCheckpoint(dir + "/value.ckpt", *critic_, *value_adam_);
  if (slow_critic_) slow_critic_->Save(dir + "/value_slow.bin");
  if (actor_ema_) actor_ema_->Save(dir + "/actor_ema.bin");
  std::ostringstream rng_state;
  rng_state << engine_;
  nlohmann::json meta = {{"config", config_.ToJson()}, {"rng", rng_state.str()}, {"train_steps", train_steps_}};
  const auto [reward_lo, reward_hi] = world_model_->TrainedRewardRange();
  if (reward_lo <= reward_hi) meta["reward_range"] = {reward_lo, reward_hi};
  WriteFileAtomically(dir + "/agent.json", meta.dump(2));
}

void Agent::Load(const std::string& dir) {
  const std::string meta_path = dir + "/agent.json";
  std::ifstream in(meta_path);
  if (!in) throw IoError(meta_path, "an agent checkpoint (agent.json)");
  nlohmann::json meta;
  try {
    in >> meta;
  } catch (const nlohmann::json::exception& e) {
    throw IoError(meta_path, "an agent checkpoint (agent.json)", e.what());
  }
  if (!meta.contains("rng") || !meta["rng"].is_string() || !meta.contains("train_steps") ||
      !meta["train_steps"].is_number_integer())
    throw IoError(meta_path, "an agent checkpoint (agent.json)", "missing rng or train_steps");
  // The checkpoint's model must be this model: same observation and sizes
  // (learning rates, threads and the like may differ).
  if (meta.contains("config") && meta["config"].is_object()) {
    const nlohmann::json mine = config_.ToJson();
    for (const char* key : {"image_size", "channels", "action_dim", "belief", "stoch", "hidden", "cnn_depth",
                            "flow_steps", "flow_hidden", "actor_layers", "actor_units", "value_layers", "value_units",
                            "reward_layers", "reward_units", "continuation", "reward_symlog", "reward_bins"}) {
      nlohmann::json theirs = meta["config"].value(key, nlohmann::json());
      if (theirs.is_null() && std::string(key) == "reward_bins") theirs = 0;  // written before the twohot head: a scalar head
      if (theirs.is_null() && (std::string(key) == "continuation" || std::string(key) == "reward_symlog"))
        throw IoError(meta_path, "a checkpoint with agent." + std::string(key) + " = " + mine[key].dump(),
                      "written before that setting existed: train anew");
      if (theirs != mine[key])
        throw IoError(meta_path, "a checkpoint of this model (agent." + std::string(key) + " = " + mine[key].dump() + ")",
                      "it has " + theirs.dump());
    }
  }
  optim::LoadCheckpoint(dir + "/world_model.ckpt", *world_model_, model_adam_.get());
  optim::LoadCheckpoint(dir + "/actor.ckpt", *actor_, actor_adam_.get());
  optim::LoadCheckpoint(dir + "/value.ckpt", *critic_, value_adam_.get());
  if (slow_critic_) LoadOrCopy(*slow_critic_, *critic_, dir + "/value_slow.bin");
  if (actor_ema_) LoadOrCopy(*actor_ema_, *actor_, dir + "/actor_ema.bin");
  std::istringstream rng_state(meta["rng"].get<std::string>());
  rng_state >> engine_;
  if (!rng_state) throw IoError(meta_path, "an agent checkpoint (agent.json)", "bad rng state");
  train_steps_ = meta["train_steps"].get<int64_t>();
  // Checkpoints written before the range was kept have none: the first
  // training batch sets it again.
  const nlohmann::json range = meta.value("reward_range", nlohmann::json());
  if (!range.is_null()) {
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
      throw IoError(meta_path, "an agent checkpoint (agent.json)", "reward_range must be [lowest, highest]");
    world_model_->SetTrainedRewardRange(range[0].get<float>(), range[1].get<float>());
  }
}

int64_t Agent::NumParameters() const {
  return world_model_->NumParameters() + actor_->NumParameters() + critic_->NumParameters();
}

}  // namespace egads::agent
