// Hyperparameters of the NFRL agent (world model, flows, actor-critic, demos).
//
//   nlohmann::json j = {{"image_size", 64}, {"flow_steps", 5}, {"bc_weight", 1.5}};
//   egads::agent::AgentConfig c = egads::agent::AgentConfig::FromJson(j);  // others keep defaults
//   c.Validate();                         // throws egads::ConfigError("agent.<key>", value, range)
//   nlohmann::json back = c.ToJson();     // every field, same key names
//
// Defaults are the EGADS code base's (Dreamer v1 sizes, 5 flow steps).
#pragma once

#include <nlohmann/json.hpp>

namespace egads::agent {

struct AgentConfig {
  int image_size = 64;  // S; images S x S x channels, uint8 HWC; 64 (4 conv layers) or 128 (5)
  int channels = 3;
  int action_dim = 2;
  int belief = 200, stoch = 30, hidden = 200, cnn_depth = 32;
  int flow_steps = 5;  // K for both posterior and prior flows; 0 = plain Dreamer (closed-form KL)
  int flow_hidden = 128;
  double free_nats = 3.0;
  // KL balancing (Dreamer v2): the KL term's gradient reaches the prior side
  // (prior statistics and flow) scaled by kl_balance and the posterior side
  // (encoder, posterior statistics and flow, the sample) by 1 - kl_balance,
  // so the prior learns to predict the posterior more than the posterior is
  // pulled toward the prior. Dreamer v2 uses 0.8. 0 = off (the plain KL,
  // full gradient to both sides, as the paper).
  double kl_balance = 0.0;
  double kl_scale = 1.0, recon_scale = 1.0, reward_scale = 1.0;  // coefficients of the joint loss
  // The reward head regresses symlog(r) = sign(r) log(1 + |r|) and imagination
  // uses symexp of its output: f2's -80 .. -200 spikes and the +6 of good
  // driving then share one scale (1 = on, 0 = raw rewards).
  int reward_symlog = 1;
  // > 0: the reward head is instead a softmax over this many bins spaced
  // evenly in symlog over [-kRewardBinRange, kRewardBinRange] (DreamerV3's
  // twohot head), trained by cross-entropy on the two bins around each
  // reward; imagination uses its mean in reward units. The mean of a
  // symlog regression, symexp(E[symlog r]), is not E[r]: under f2 a 5 % chance
  // of a -80 TTC penalty moves it little, and imagination is optimistic where
  // penalties are likely. The bins' mean is E[r]. reward_symlog then does
  // not apply. 0 = off.
  int reward_bins = 0;
  // Continuation head: a Bernoulli logit over [h, s] for "o_t is not terminal",
  // trained on the replay's terminal flags with terminal rows weighted by
  // terminal_weight; imagination discounts by gamma * p(continue).
  // continuation = 0 drops it (constant gamma, episodes never end in imagination).
  int continuation = 1;
  double cont_scale = 1.0, terminal_weight = 5.0;
  // Terminal reward head: a second reward head, trained only on the rewards
  // of the steps episodes end on (a collision's -200, the out-of-lane end
  // penalty, arriving), while the reward head learns the other steps';
  // imagination scores a state p(continue) r(s) + (1 - p(continue)) r_end(s).
  // One regression over both mixes the rare spikes into the dense rewards,
  // and under symlog its mean, symexp(E[symlog r]), all but drops them: a
  // state that ends the episode with probability 0.3 at -200 and otherwise
  // earns +1 is scored about -2 instead of -59. p(continue) here is the
  // head's with terminal_weight taken out of its odds (the discount keeps
  // the weighted one). Needs continuation. 0 = off.
  // 2: the terminal head learns over every row instead, the reward where the
  // state is terminal and 0 elsewhere, by a plain squared error (in units of
  // 200): its mean is E[terminal x r | s] itself, the state's expected end
  // reward, so imagination scores p(continue) r(s) + that. Trained on every
  // row it has nowhere to extrapolate to (1's head, trained on the ~1 % of
  // terminal rows, blew up elsewhere), and no symlog takes the spike's
  // mean away.
  int terminal_reward = 0;
  // Each reward head's imagined reward held, before the mix, to the range of
  // the rewards the heads have been trained on (the lowest and highest
  // reward target of every batch so far, kept in the checkpoint): a symlog
  // head's symexp grows without bound on states it was not trained on (the
  // terminal head's: all but the terminal rows), and one such state can give
  // the actor a reward of 10^5 a step to chase. 0 = off.
  int reward_bound = 0;
  // Open-loop reward loss: from every posterior state of a batch, the prior
  // steps open_loop_steps times under the replay's actions, and the reward
  // and continuation heads on those prior states regress the real rewards and
  // flags, scaled by open_loop_scale. Imagination scores plans with prior
  // states, so this trains them where the actor reads them; the one-step KL
  // alone does not keep several prior steps on what decides the reward
  // (PlaNet's overshooting, for reward and continuation). 0 = off.
  int open_loop_steps = 0;
  double open_loop_scale = 1.0;
  // Route head: an MLP on [h, s] regresses where the route goes next, the
  // points route_points x 5 m ahead along it in the ego's frame (forward,
  // left; in units of 10 m), scaled by route_scale in the joint loss. The
  // replay stores those points with every step; the head is never used to
  // act, but its gradient makes the latent state hold the route's course,
  // which the actor needs at turns. 0 = off (the paper).
  int route_points = 0;
  double route_scale = 1.0;
  // Each action is held for this many env steps (0.1 s each); the world model,
  // the replay and imagination step once per action, so the horizon covers
  // horizon x action_repeat env steps. 1 = act every step (the paper).
  int action_repeat = 1;
  int horizon = 15;
  double gamma = 0.99, lambda = 0.95;
  double entropy_scale = 1e-3;
  // return_norm = 1 divides the actor's return objective by max(1, P95 - P5)
  // of the batch's imagined lambda-returns, so entropy_scale is measured
  // against returns of order 1 whatever the reward's scale (f2's returns
  // span hundreds, where 1e-3 of entropy is nothing and the std collapses).
  int return_norm = 0;
  // How the actor's gradient is estimated, as a mix: 0 = through the world
  // model's dynamics (Dreamer v1, the paper: d(lambda-return)/d(action)
  // backpropagated through the RSSM, reward and value heads); 1 = REINFORCE
  // with the critic as baseline (Dreamer v2's "reinforce": grad log pi(a_tau
  // | s_tau) times the detached advantage V_tau - v(s_tau)), which needs only
  // the model's predictions, not its derivative with respect to the action;
  // between: (1 - x) dynamics + x REINFORCE (Dreamer v2's "both").
  double actor_reinforce = 0.0;
  int actor_layers = 4, actor_units = 400, value_layers = 3, value_units = 400, reward_layers = 2,
      reward_units = 400;
  // Actor std = softplus(raw + c) + actor_min_std, c such that std = actor_init_std
  // at raw = 0. Exploration adds N(0, expl_noise^2) to the pre-tanh sample, so
  // it never piles actions up at the box edge as noise clipped there would.
  double actor_init_std = 1.0, actor_min_std = 0.1, expl_noise = 0.0;
  double model_lr = 1e-3, actor_lr = 8e-5, value_lr = 8e-5, adam_eps = 1e-7, grad_clip = 100.0;
  // > 0: the lambda-returns (the actor's objective and the critic's targets)
  // bootstrap from a slow copy of the critic that moves this fraction of the
  // way toward the critic after every update (Dreamer v3: 0.02), so the
  // critic does not chase targets it has just moved. 0 = the critic itself.
  double slow_critic = 0.0;
  // Number of critics (clipped double critics, as TD3's twin Q-functions):
  // each is initialised apart and regresses the same lambda-returns, and
  // wherever a value is read (the returns' bootstrap, the actor's
  // objective, the probe) it is the lowest of them. The actor's gradient
  // climbs the critic; a state one critic overrates by chance is not
  // overrated by the minimum, so the actor cannot steer toward it. 1 = the
  // one critic of the paper.
  int critics = 1;
  // > 0: the agent drives without exploring (evaluation) with an average of
  // the actor's weights, moved this fraction of the way toward the actor
  // after every actor update (0.005: about the last 200 updates). The policy
  // the actor is at after its last update is one draw from a policy that
  // still moves between evaluation rounds; the average is steadier. Training
  // episodes sample from the actor itself. 0 = the actor (the paper).
  double actor_ema = 0.0;
  // > 0: the critic is also regressed, scaled by this, toward lambda-returns
  // along the replayed sequences themselves: real rewards and terminations,
  // bootstrapped from the critic on their posterior states (Dreamer v3's
  // replay value loss, 0.3 there). Imagined returns come from the reward and
  // continuation heads, so where those are wrong the critic learns their
  // error; the replay's returns tie it to what happened after the state.
  // 0 = off (the paper).
  double replay_value_scale = 0.0;
  // > 0: the critic is also regressed, scaled by this, toward the
  // demonstrations' own discounted returns to go (the expert's drive to its
  // destination, demo_replay.h) on their posterior states. Imagination under
  // a policy that fails a turn values the inside of that turn by the
  // failure; the expert's return says what finishing it is worth. Needs
  // demonstrations (--demos). 0 = off (the paper).
  double demo_value_scale = 0.0;
  // > 0: the critic is also regressed, scaled by this, toward the
  // Monte-Carlo return to go of every world-model batch row whose episode
  // ended in a terminal state (the agent's own and the demos'; replay.h):
  // what really followed the state, to the episode's end, with no bootstrap
  // from the critic or the model. 0 = off (the paper).
  double return_value_scale = 0.0;
  int batch = 32, chunk = 32;
  double bc_weight = 0.0;  // k in actor loss = -lambda-returns - k * log pi(a_expert | s_expert)
  // Expert labels on the agent's own states (DAgger-style, not the paper's
  // method): the replay stores with every step the route follower's action
  // there (pure pursuit at 7 m/s, blind to traffic), and the actor loss adds
  // -expert_bc_weight * mean log pi(a_follower | s_t) over the posterior
  // states of every world-model batch. 0 = off.
  double expert_bc_weight = 0.0;
  int threads = 2;

  // Reads keys from j (flat object, keys = the field names above); missing
  // keys keep their defaults. Unknown keys and wrong types are ConfigError
  // naming "agent.<key>"; the result is Validate()d.
  static AgentConfig FromJson(const nlohmann::json& j);
  nlohmann::json ToJson() const;
  // Range-checks every field; ConfigError names "agent.<key>", the value and
  // the allowed range.
  void Validate() const;
};

}  // namespace egads::agent
