// The NFRL agent: world model + actor + critic, their three Adam optimisers,
// acting, training, open-loop imagination and checkpoints.
//
//   egads::agent::AgentConfig config;                  // defaults = EGADS sizes
//   egads::agent::Agent agent(config, /*seed=*/1);
//   egads::agent::ActState state = agent.InitialState();   // at every episode start
//   std::vector<float> a = agent.Act({m.data, m.rows, m.cols, m.channels()}, &state, /*explore=*/true);
//   nlohmann::json losses = agent.Train(replay.Sample(32, 32, rng));   // + &demo_batch with bc_weight or demo_value_scale > 0
//   agent.Save("run/agent");  agent.Load("run/agent");
//
// One Train call: (1) the world model's ELBO on the batch, one Adam step;
// (2) imagination of `horizon` steps from every posterior state of the batch
// (detached), the actor loss -mean(gamma^tau V^lambda_tau) - entropy_scale H
// (- bc_weight mean log pi(a_expert | s_expert) with demos), backpropagated
// through the dynamics, one Adam step of the actor only; (3) the critic
// regresses the detached lambda-returns, one Adam step of the critic only.
// Each part has its own tape, reused across calls.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "egads/ad/tape.h"
#include "egads/agent/actor_critic.h"
#include "egads/agent/config.h"
#include "egads/agent/replay.h"
#include "egads/agent/world_model.h"
#include "egads/optim/adam.h"

namespace egads::agent {

// The action is (accel, steer), both in [-1, 1]: the steer's index.
inline constexpr int kSteerAction = 1;

// One observation as the agent takes it: uint8 HWC, contiguous rows. Act
// checks its size and channels against the agent's (a lidar image given to a
// birdeye agent, or a 128 px frame to a 64 px one, is an error, not noise).
struct ImageView {
  const uint8_t* data = nullptr;
  int height = 0, width = 0, channels = 0;
};

struct ActState {
  std::vector<float> belief, stoch, prev_action;  // batch 1: (belief), (stoch), (action_dim)
  int repeat_left = 0;  // env steps prev_action is still held (agent.action_repeat)
};

// An open-loop plan played in the world model (Agent::ImaginePlan).
struct PlanRollout {
  std::vector<double> rewards;    // (H) r_hat(s_{tau+1})
  std::vector<double> discounts;  // (H) gamma p(continue | s_{tau+1})
  double ret = 0.0;               // sum_tau w_tau r_tau, w_0 = 1, w_{tau+1} = w_tau d_tau
  double bootstrap = 0.0;         // w_H v(s_H): the critic (the one the returns bootstrap from) where the plan ends
};

class Agent {
 public:
  Agent(const AgentConfig& config, uint64_t seed);

  const AgentConfig& config() const { return config_; }
  ActState InitialState() const;
  // Filters the observation (S x S x C, the agent's image size and channels)
  // into the posterior, then
  // picks an action in [-1, 1]^A and updates *state. explore: a policy sample
  // plus N(0, expl_noise^2) noise, clipped to [-1, 1] (Dreamer v1), with a
  // posterior sample; otherwise tanh of the policy mean at the posterior mode.
  // With agent.action_repeat = k, call it every env step: it filters and
  // decides on every k-th call and returns the held action on the others.
  std::vector<float> Act(ImageView image, ActState* state, bool explore);
  // One update (see the file comment). Returns {"loss_model", "loss_actor",
  // "loss_value", "kl", "recon", "reward_loss", "entropy", "grad_norm_model",
  // "grad_norm_actor", "grad_norm_value", "imag_return", "imag_reward",
  // "imag_value"} and, with demos, "loss_bc" (= -mean log pi(a_expert)).
  // "reward_rmse", "reward_rmse_terminal", "loss_cont", "cont_acc_terminal",
  // "cont_acc_nonterminal", "terminal_rows", "batch_reward", "imag_return0",
  // "imag_discount", "actor_std_<k>" (see WorldModelStats and Imagination);
  // with agent.open_loop_steps > 0 also "loss_open_loop", "open_loop_rmse";
  // with agent.terminal_reward "terminal_head_rmse"; with agent.reward_bound
  // "imag_reward_bounded" (the share of the heads' imagined rewards clamped).
  // behaviour = false: step (1) only.
  nlohmann::json Train(const SequenceBatch& batch, const SequenceBatch* demos = nullptr, bool behaviour = true);
  // The world model's update alone (e.g. on the prefill data before the
  // actor starts, so that it plans in a model that knows where episodes end).
  nlohmann::json TrainWorldModel(const SequenceBatch& batch);
  // The Adam step sizes of the world model, the actor and the critic from
  // the next update on (a schedule; the config's agent.model_lr, actor_lr
  // and value_lr are where they start).
  void SetLearningRates(double model_lr, double actor_lr, double value_lr);
  // Behaviour cloning step of the actor only: loss -mean log pi(a_t | s_t)
  // with s_t the world model's posterior of the demo sequence. {"loss_bc"}.
  nlohmann::json TrainBehaviourCloning(const SequenceBatch& demos);
  // Open-loop prediction (the paper's Figure 3). context_images: T0 frames
  // (T0 x S x S x C), context_actions: T0 x A, replay convention (a_t taken
  // after o_t). Returns F = actions_future.size() / A imagined frames for the
  // steps T0 .. T0 + F - 1: frame 0 follows context_actions[T0 - 1], frame k
  // follows actions_future[k - 1] (so callers pass the replay's actions of the
  // same steps they predict; actions_future[F - 1] is not needed). Uses the
  // posterior and prior means (deterministic).
  std::vector<std::vector<uint8_t>> PredictOpenLoop(const std::vector<uint8_t>& context_images,
                                            const std::vector<float>& context_actions, int context_steps,
                                            const std::vector<float>& actions_future);
  // From the posterior of `state` (as Act left it), `horizon` steps in the
  // model with the fixed action `action` (A values), or with the policy's
  // mode when `action` is empty; prior means, so the result is deterministic.
  PlanRollout ImaginePlan(const ActState& state, const std::vector<float>& action, int horizon);
  // The same with one action per step (actions.size() steps): an
  // open-loop replay of what a closed-loop driver did.
  PlanRollout ImagineActions(const ActState& state, const std::vector<std::vector<float>>& actions);
  // The critic the returns bootstrap from (target_critic()) at the posterior
  // of `state`, as Act left it: what the actor's objective says the state is worth.
  double StateValue(const ActState& state);
  // Decoded posterior (mode) states of the batch's first sequence: T frames.
  std::vector<std::vector<uint8_t>> Reconstruct(const SequenceBatch& batch);
  // dir/world_model.ckpt, actor.ckpt, value.ckpt (parameters + Adam state),
  // value_slow.bin (the slow critic, when agent.slow_critic > 0),
  // actor_ema.bin (the averaged actor, when agent.actor_ema > 0) and
  // dir/agent.json (config, RNG state, counters); each written atomically.
  void Save(const std::string& dir) const;
  // IoError naming the file and the first mismatching parameter. A
  // checkpoint without value_slow.bin starts the slow critic as a copy of
  // the critic, one without actor_ema.bin the averaged actor as a copy of
  // the actor.
  void Load(const std::string& dir);
  int64_t NumParameters() const;
  int64_t train_steps() const { return train_steps_; }

  WorldModel& world_model() { return *world_model_; }
  Actor& actor() { return *actor_; }
  Critic& critic() { return *critic_; }
  // The critic the lambda-returns bootstrap from: the slow copy when
  // agent.slow_critic > 0, else the critic itself.
  Critic& target_critic() { return slow_critic_ ? *slow_critic_ : *critic_; }
  // The actor that drives without exploring (evaluation, the probe's
  // policy plan): the average of the actor's recent weights when
  // agent.actor_ema > 0, else the actor itself. Exploring, the agent
  // always samples from the actor being trained.
  Actor& eval_actor() { return actor_ema_ ? *actor_ema_ : *actor_; }

 private:
  // The averaged actor moves agent.actor_ema of the way toward the actor
  // (after every actor step).
  void FollowActor();
  // horizon steps in the model from state's posterior; action_at(t) gives
  // step t's action, empty for the policy's mode (of eval_actor()).
  PlanRollout Rollout(const ActState& state, int horizon, const std::function<std::vector<float>(int)>& action_at);

  AgentConfig config_;
  std::mt19937_64 engine_;  // the agent's only RNG state; each call draws a seed from it
  std::unique_ptr<WorldModel> world_model_;
  std::unique_ptr<Actor> actor_;
  std::unique_ptr<Critic> critic_;
  std::unique_ptr<Critic> slow_critic_;  // null when agent.slow_critic = 0
  std::unique_ptr<Actor> actor_ema_;     // null when agent.actor_ema = 0
  std::unique_ptr<optim::Adam> model_adam_, actor_adam_, value_adam_;
  ad::Tape model_tape_, actor_tape_, value_tape_, eval_tape_;
  int64_t train_steps_ = 0;
};

}  // namespace egads::agent
