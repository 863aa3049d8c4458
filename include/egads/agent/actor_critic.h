// Behaviour learning in imagination (Dreamer v1): tanh-Normal actor, value
// critic, lambda-returns, and the behaviour-cloning term for demonstrations.
//
//   egads::agent::Actor actor(config, rng);
//   egads::agent::Critic critic(config, rng);
//   egads::ad::Var h0 = tape.Constant(beliefs), s0 = tape.Constant(stochs);  // (N, D), (N, S), detached
//   egads::agent::Imagination im = egads::agent::Imagine(wm, actor, critic, h0, s0, config, rng);
//   egads::ad::Var actor_loss = egads::agent::ActorLoss(im, config.entropy_scale);
//   tape.Backward(actor_loss);   // reaches the actor through the dynamics; the caller
//                                // steps only the actor's optimiser
//   // critic: on another tape, ValueLoss(critic, features, returns, weights) with the
//   // imagined features and returns copied in as constants.
//
// Imagination: states tau = 0..H, tau = 0 the start (posterior) state;
// a_tau ~ pi(. | [h_tau, s_tau]); h_{tau+1} = GRU(...), s_{tau+1} ~ p_K(. | h_{tau+1})
// (prior base + prior flow); r_tau = r_hat(s_{tau+1}); v_tau = v(s_tau).
// Episodes end in imagination as they do in SUMO: the discount of step tau
// is d_tau = gamma * p(continue | s_{tau+1}) (the continuation head), so a
// collision's penalty counts and nothing after it does; the actor and value
// losses weight step tau by w_tau = w_0 prod_{k < tau} d_k (detached), the
// chance of still being in the episode, with w_0 = 0 for start states that
// are themselves terminal.
#pragma once

#include <memory>
#include <vector>

#include "egads/agent/config.h"
#include "egads/agent/world_model.h"
#include "egads/nn/distributions.h"
#include "egads/nn/layers.h"

namespace egads::agent {

// Lambda-returns, computed backwards from the bootstrap V_H = values[H]:
//   V_tau = r_tau + d_tau ((1 - lambda) v_{tau+1} + lambda V_{tau+1}),  tau = H-1 .. 0.
// rewards: (H, N), values: (H + 1, N), discounts: (H, N) (gamma, or gamma
// times a continuation probability) -> (H, N). Differentiable in all inputs.
// With lambda = 1 it is the discounted return bootstrapped with v_H; with
// lambda = 0 the one-step TD target r_tau + d_tau v_{tau+1}.
ad::Var LambdaReturns(ad::Var rewards, ad::Var values, ad::Var discounts, float lambda);

// features (N, F) -> tanh-Normal over (N, A). MLP actor_layers x actor_units
// (ELU) to 2A outputs [m, r]: mean = 5 tanh(m / 5), std = softplus(r + c) +
// min_std with c = log(exp(init_std - min_std) - 1), so std = init_std at
// r = 0 and never falls below min_std (exploration cannot collapse).
class Actor : public nn::Module {
 public:
  Actor(const AgentConfig& config, ad::Rng& rng);
  nn::TanhNormal Forward(ad::Var features);

 private:
  int64_t action_dim_;
  float raw_init_std_, min_std_;
  nn::Mlp mlp_;
};

// features (N, F) -> value (N). agent.critics MLPs value_layers x
// value_units (ELU) to 1, each initialised from its own draws; Forward is
// their elementwise minimum (the one MLP's value when critics = 1), Heads
// each one's value, for the loss that fits every one of them.
class Critic : public nn::Module {
 public:
  Critic(const AgentConfig& config, ad::Rng& rng);
  ad::Var Forward(ad::Var features);
  std::vector<ad::Var> Heads(ad::Var features);

 private:
  std::vector<std::unique_ptr<nn::Mlp>> mlps_;
};

struct Imagination {
  ad::Var features;  // (H + 1, N, F), tau = 0 the start state
  ad::Var rewards;   // (H, N)
  ad::Var values;    // (H + 1, N)
  ad::Var returns;   // (H, N) lambda-returns
  ad::Var discounts;  // (H, N) d_tau = gamma p(continue | s_{tau+1}) (gamma without a continuation head)
  ad::Var weights;   // (H, N) constant w_tau (the chance of reaching step tau)
  ad::Var entropy;   // () mean one-sample policy entropy -log pi(a_tau | s_tau)
  ad::Var pre_tanh;  // (H, N, A) the sampled actions before the tanh
  std::vector<double> actor_std;  // (A) mean policy std at the start states
};

// start_belief: (N, D), start_stoch: (N, S), both without gradient;
// start_weight: (N) constant w_0 (invalid = all ones).
Imagination Imagine(WorldModel& world_model, Actor& actor, Critic& critic, ad::Var start_belief,
                    ad::Var start_stoch, const AgentConfig& config, ad::Rng& rng,
                    ad::Var start_weight = ad::Var());

// max(1, P95 - P5) of the imagined lambda-returns: the spread ActorLoss
// divides the returns by when the config asks for return_norm.
float ReturnSpread(const Imagination& imagination);

// () = -[(1 - x) mean(weights * returns) + x mean(weights * log pi(a | s) * A)]
//        / return_scale - entropy_scale * entropy,   x = reinforce,
// the second term REINFORCE: log pi of the sampled pre-tanh actions (as
// constants) under the actor re-run on the imagined states (as constants),
// times the constant advantage A_tau = returns_tau - values_tau. Its gradient
// reaches only the actor; the first term's reaches it through the dynamics.
// actor may be null when reinforce = 0.
ad::Var ActorLoss(const Imagination& imagination, float entropy_scale, float return_scale = 1.0f,
                  float reinforce = 0.0f, Actor* actor = nullptr);

// Lambda-returns along replayed sequences (agent.replay_value_scale), from
// the stored rewards (r_t for the action taken at o_t, replay.h) and the
// critic's values v_t on the posterior states, all (T, B) time-major:
//   G_t = r_t + gamma (1 - terminal_{t+1}) ((1 - lambda) v_{t+1} + lambda G_{t+1}),
// with G = v where nothing follows inside the chunk. weights (out) is 1 where
// G_t is a target: not at the chunk's last step, and not at the step an
// episode ends in (the next row starts another episode: that step's action
// and reward are empty; a truncated end bootstraps from its value).
std::vector<float> ReplayLambdaReturns(const std::vector<float>& rewards, const std::vector<float>& values,
                                       const std::vector<uint8_t>& first, const std::vector<uint8_t>& terminal,
                                       int chunk, int batch, float gamma, float lambda, std::vector<float>* weights);

// features: (M, F), targets: (M), weights: (M), all constants -> () =
// 0.5 mean(weights * (v(features) - targets)^2), summed over the critic's
// heads (each fitted to the targets, not their minimum).
ad::Var ValueLoss(Critic& critic, ad::Var features, ad::Var targets, ad::Var weights);

// features: (N, F) (posterior states of demo steps, no gradient), actions:
// (N, A) the expert's actions in [-1, 1] -> () mean log pi(a | s), with
// gradient into the actor. Actions are clipped to |a| <= 1 - 1e-3 first.
// mode (optional): gets the policy's mode tanh(mean), (N, A) row-major.
ad::Var BcLogProb(Actor& actor, ad::Var features, ad::Var actions, std::vector<float>* mode = nullptr);

}  // namespace egads::agent
