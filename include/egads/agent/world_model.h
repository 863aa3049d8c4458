// The NFRL world model: conv encoder, RSSM (GRU belief h_t, stochastic s_t)
// whose posterior and prior are base Normals pushed through normalizing flows
// conditioned on h_t, image decoder and reward head.
//
//   egads::ad::Rng rng(1);
//   egads::agent::WorldModel wm(config, rng);
//   egads::ad::Tape tape;
//   egads::agent::WorldModelLoss out = wm.Loss(tape, batch, rng);   // batch: SequenceBatch (T, B)
//   tape.Backward(out.loss);                                        // grads into wm.Parameters()
//   // out.beliefs (T*B, belief), out.stochs (T*B, stoch): start states for imagination
//
// Time alignment (replay.h convention: step t = o_t, a_t after o_t, r_t for
// a_t, first_t): h_t = GRU(elu(fc([s_{t-1}, a_{t-1}])), h_{t-1}), with
// h_{t-1}, s_{t-1}, a_{t-1} zeroed when first_t (and at t = 0 of a chunk);
// s_t ~ q_K(. | h_t, embed(o_t)); the decoder reconstructs o_t from [h_t, s_t]
// and the reward head on [h_t, s_t] predicts r_{t-1} (masked when first_t or
// t = 0). In imagination the same head on s_{t+1} scores the action a_t.
// The continuation head on [h_t, s_t] predicts 1 - terminal_t for every row;
// since the replay stores the observation an episode ends in, the state after
// a collision is both the reward target of the -200 and a terminal example.
//
// Flow directions. Posterior: s0 ~ q0 = N(mu_q, sigma_q) (from [h, embed]),
// s = f_psi(s0 | h) = post_flow.Forward, so log q_K(s) = log q0(s0) - log|det df_psi/ds0|.
// Prior: z0 ~ p0 = N(mu_p, sigma_p) (from h), s = f_omega(z0 | h) = prior_flow.Forward
// (used to sample in imagination), so the density of s is evaluated through
// the inverse: log p_K(s) = log p0(f_omega^-1(s)) + log|det df_omega^-1/ds|.
// The KL term is the one-sample estimate at the posterior sample s:
//   KL_t ~= log q0(s0) - logdet_post - [log p0(f_omega^-1(s)) + logdet_prior_inv],
// unbiased for KL(q_K || p_K). With flow_steps = 0 (plain Dreamer) the loss
// uses the closed-form Gaussian KL(q0 || p0) instead (same expectation,
// no sampling variance).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "egads/agent/config.h"
#include "egads/agent/replay.h"
#include "egads/nn/distributions.h"
#include "egads/nn/flows.h"
#include "egads/nn/layers.h"

namespace egads::agent {

// The route head's targets: points kRouteSpacingM apart along the route,
// in units of kRouteUnitM (so a point 20 m ahead is 2).
inline constexpr double kRouteSpacingM = 5.0, kRouteUnitM = 10.0;

enum class KlMode { kAuto, kClosedForm, kSample };  // kAuto: closed form iff flow_steps == 0

// Host-side figures of one loss evaluation, in reward units (after symexp).
struct WorldModelStats {
  double reward_rmse = 0.0;           // over all reward targets
  double reward_rmse_terminal = 0.0;  // over targets whose state is terminal (the last reward of an episode)
  double terminal_head_rmse = 0.0;    // agent.terminal_reward: the terminal head alone on those targets (with 2: its E[terminal x r | s])
  double cont_acc_terminal = 0.0;     // share of terminal rows with p(continue) < 0.5
  double cont_acc_nonterminal = 0.0;  // share of other rows with p(continue) >= 0.5
  int terminal_rows = 0;
  // Open-loop loss (agent.open_loop_steps > 0): reward RMSE on the prior
  // states k = 1 .. open_loop_steps steps ahead, and how many (start, k)
  // targets there were (a rollout stops at the chunk's end and where an
  // episode starts).
  double open_loop_rmse = 0.0;
  int open_loop_targets = 0;
  // Route head (agent.route_points > 0): RMSE of the route points, in metres
  // per coordinate, over the rows with a route target.
  double route_rmse_m = 0.0;
  int route_rows = 0;
};

struct WorldModelLoss {
  ad::Var loss;             // () recon_scale*recon + reward_scale*reward + kl_scale*mean max(KL, free nats)
                            //    + cont_scale*cont
  ad::Var recon, reward;    // () negative log-likelihoods (0.5 squared error, unit variance)
  ad::Var cont;             // () weighted Bernoulli NLL of the continuation flags (invalid when off)
  ad::Var open_loop;        // () reward (+ continuation) NLL on open-loop prior states (invalid when off);
                            //    loss += open_loop_scale * open_loop
  ad::Var route;            // () 0.5 squared error of the route head per row with a target (invalid when
                            //    off); loss += route_scale * route
  WorldModelStats stats;
  ad::Var kl;               // () mean KL before the free-nats clip
  ad::Var kl_per_step;      // (T, B)
  ad::Var beliefs, stochs;  // (T*B, belief), (T*B, stoch), time-major
  ad::Var features;         // (T*B, belief + stoch) = [h, s]
};

// Posterior filtering of a sequence (no decoder).
struct FilterResult {
  ad::Var beliefs, stochs, features;  // (T*B, belief), (T*B, stoch), (T*B, belief + stoch)
  ad::Var kl;                         // (T, B) when computed, else invalid
  ad::Var kl_prior_side;              // (T, B) with agent.kl_balance > 0: the same values, gradients to the prior only
  ad::Var images;                     // (T*B, C, S, S) the observations as floats in [-0.5, 0.5]
};

// symlog(x) = sign(x) log(1 + |x|) and its inverse.
inline float Symlog(float x) { return std::copysign(std::log1p(std::abs(x)), x); }
inline float Symexp(float x) { return std::copysign(std::expm1(std::abs(x)), x); }
// symexp on the tape: exp(relu(x)) - exp(relu(-x)) (differentiable everywhere).
ad::Var Symexp(ad::Var x);

// The twohot reward head (agent.reward_bins): bins spaced evenly in symlog
// over [-kRewardBinRange, kRewardBinRange], i.e. +-2980 reward units.
inline constexpr double kRewardBinRange = 8.0;
// The n bins in reward units, ascending.
std::vector<float> RewardBinValues(int n);
// Twohot weights of y over ascending bins (one weight per bin, into
// weights[0 .. n)): the two bins around y share 1 so that their mean is y;
// beyond the ends, all on the end bin.
void Twohot(const std::vector<float>& bins, float y, float* weights);

class WorldModel : public nn::Module {
 public:
  WorldModel(const AgentConfig& config, ad::Rng& rng);

  const AgentConfig& config() const { return c_; }
  int64_t feature_dim() const { return c_.belief + c_.stoch; }
  int64_t embed_dim() const { return embed_dim_; }
  // The flows, for tests that set their permutations (buffers, not parameters).
  nn::FlowStack& prior_flow() { return prior_flow_; }
  nn::FlowStack& post_flow() { return post_flow_; }

  // uint8 HWC images (n of them, contiguous) -> a tape constant (n, C, S, S)
  // in [-0.5, 0.5], written straight into the arena.
  ad::Var ImagesToVar(ad::Tape& tape, const uint8_t* images_hwc, int64_t n) const;
  // images: (N, C, S, S) -> embed (N, E).
  ad::Var Encode(ad::Var images);
  // features: (N, F) -> images (N, C, S, S) (mean of a unit-variance Gaussian).
  ad::Var Decode(ad::Var features);
  // features: (N, F) -> reward (N) in reward units (the bins' mean with
  // reward_bins, else symexp of the head when reward_symlog). With
  // agent.terminal_reward, the expected reward p r(s) + (1 - p) r_end(s),
  // where p = sigmoid(cont_logit + log terminal_weight) is p(continue) with
  // the terminal rows' weight taken out of the odds the head learnt
  // (cont_logit is computed from features when not given); with
  // agent.terminal_reward = 2, p r(s) + e(s), e(s) = E[terminal x r | s].
  // With agent.reward_bound, each head's reward is clamped to
  // TrainedRewardRange() once known, before the two are mixed: the terminal
  // head is trained on terminal rows only and may extrapolate anywhere else.
  ad::Var Reward(ad::Var features, ad::Var cont_logit = ad::Var());
  // The lowest and highest reward target Loss() has regressed so far
  // (lo > hi before the first batch); the agent saves and restores it.
  std::pair<float, float> TrainedRewardRange() const { return {reward_lo_, reward_hi_}; }
  void SetTrainedRewardRange(float lo, float hi) { reward_lo_ = lo, reward_hi_ = hi; }
  // The share of head outputs Reward() has clamped since the last call
  // (each head's counted apart, before the mix; 0 when none were bounded).
  double TakeBoundedShare();
  // features: (N, F) -> logit of p(continue) (N). Needs config().continuation.
  ad::Var ContinueLogit(ad::Var features);
  // belief (B, D), stoch (B, S), action (B, A) -> next belief (B, D).
  ad::Var Transition(ad::Var belief, ad::Var stoch, ad::Var action);
  // belief (B, D) -> base prior p0 = N(mu, softplus(.) + 0.1), each (B, S).
  nn::Normal PriorBase(ad::Var belief);
  // belief (B, D), embed (B, E) -> base posterior q0, each (B, S).
  nn::Normal PosteriorBase(ad::Var belief, ad::Var embed);
  // features: (N, F) -> the route points ahead (N, 2 route_points), in
  // units of kRouteUnitM. Needs config().route_points > 0.
  ad::Var RouteAhead(ad::Var features);
  // Prior sample s = f_omega(mu + sigma eps | h); eps: (B, S) -> (B, S).
  ad::Var SamplePrior(ad::Var belief, ad::Var eps);

  struct PosteriorStep {
    ad::Var stoch;  // (B, S)
    ad::Var kl;     // (B), invalid when not requested
    // With agent.kl_balance > 0: the KL again with the posterior side (its
    // sample, density and statistics) detached, so its gradient reaches only
    // the prior (its flow, its statistics and, through them, h).
    ad::Var kl_prior_side;
  };
  // Posterior sample s = f_psi(mu_q + sigma_q eps | h) (eps invalid: the mode,
  // f_psi(mu_q)); with want_kl, the KL term per `mode` (see the file comment).
  PosteriorStep Posterior(ad::Var belief, ad::Var embed, ad::Var eps, bool want_kl, KlMode mode = KlMode::kAuto);

  // Filters a whole batch with posterior samples drawn from rng, or, when
  // posterior_noise (T, B, stoch) is given, with that fixed noise (the
  // benchmark and the PyTorch parity test feed both models the same draws).
  FilterResult Filter(ad::Tape& tape, const SequenceBatch& batch, ad::Rng& rng, bool want_kl,
                      KlMode mode = KlMode::kAuto, const ad::Tensor* posterior_noise = nullptr);
  // The ELBO loss of a batch (filter + decoder + reward + KL + continuation,
  // + the open-loop term when agent.open_loop_steps > 0, + the route head's
  // when agent.route_points > 0).
  WorldModelLoss Loss(ad::Tape& tape, const SequenceBatch& batch, ad::Rng& rng,
                      const ad::Tensor* posterior_noise = nullptr);

  // Sequence j's batch.sample_weight (1 when the batch has none): the
  // continuation loss weighs its rows by it, so that batches drawn around
  // episode ends (train.end_fraction) teach the replay's p(continue); the
  // agent weighs its imagination starts by it.
  static float SampleWeight(const SequenceBatch& batch, int64_t j);
  // NCHW float images in [-0.5, 0.5] (n, C, S, S) -> n uint8 HWC frames.
  std::vector<std::vector<uint8_t>> ToFrames(const float* nchw, int64_t n) const;

 private:
  void FixFlowPermutations(nn::FlowStack& flow, uint64_t seed);
  // The open-loop term of Loss() from the filtered states f (see config.h).
  ad::Var OpenLoopLoss(ad::Tape& tape, const SequenceBatch& batch, const FilterResult& f, ad::Rng& rng,
                       WorldModelStats* stats);
  // The route-head term of Loss() (agent.route_points > 0).
  ad::Var RouteLoss(ad::Tape& tape, const SequenceBatch& batch, ad::Var features, WorldModelStats* stats);
  struct Deconv {
    int64_t out;
    int kernel, pad;
  };
  AgentConfig c_;
  int64_t embed_dim_ = 0, dec_input_ = 0;
  float reward_lo_ = std::numeric_limits<float>::infinity(), reward_hi_ = -std::numeric_limits<float>::infinity();
  int64_t bound_hits_ = 0, bound_checked_ = 0;  // for TakeBoundedShare
  std::vector<std::unique_ptr<nn::Conv2d>> encoder_;
  nn::Linear fc_input_;
  nn::GRUCell gru_;
  nn::Linear fc_prior_, fc_prior_out_, fc_post_, fc_post_out_;
  nn::FlowStack prior_flow_, post_flow_;
  nn::Linear dec_fc_;
  std::vector<std::unique_ptr<nn::ConvTranspose2d>> decoder_;
  nn::Mlp reward_;
  std::vector<float> reward_bins_;  // agent.reward_bins > 0: the bins in reward units
  // The reward head's output (N, 1 or bins) -> reward in reward units (N).
  ad::Var RewardFromHead(ad::Var head);
  // r clamped to the trained range (and the clamps counted) with
  // agent.reward_bound, else r; the scalar one, for statistics, counts none.
  ad::Var BoundReward(ad::Var r);
  float BoundReward(float r) const;
  // agent.terminal_reward = 2: the terminal head regresses, over every row,
  // the row's reward where its state is terminal and 0 elsewhere, in units
  // of kEndRewardUnit (a collision's cost in f1) by a plain squared error.
  bool EndOverAllRows() const { return c_.terminal_reward == 2; }
  static constexpr float kEndRewardUnit = 200.0f;
  // The terminal head's output -> its reward in reward units (N): as
  // RewardFromHead, or over all rows kEndRewardUnit x the output.
  ad::Var EndRewardFromHead(ad::Var end_head);
  // The terminal head's per-row loss: RewardRowLoss on the terminal rows,
  // or over all rows the squared error of the target above.
  ad::Var EndRowLoss(ad::Tape& tape, ad::Var end_head, const std::vector<float>& rewards,
                     const std::vector<float>& mask, const std::vector<uint8_t>& terminal_row);
  float PredictedEndReward(const ad::Var& end_head, int64_t i) const;
  // agent.reward_bound is on and a range is known.
  bool RewardBounded() const;
  // Per-row loss (N) of the head's output against rewards in reward units,
  // 0 where mask is 0: squared error (of symlog r with reward_symlog) or the
  // twohot cross-entropy. The joint loss takes 0.5 x the squared error.
  ad::Var RewardRowLoss(ad::Tape& tape, ad::Var head, const std::vector<float>& rewards, const std::vector<float>& mask);
  // The reward the head predicts for row i, in reward units (no tape),
  // bounded as RewardFromHead bounds it.
  float PredictedReward(const ad::Var& head, int64_t i) const;
  float RewardLossScale() const { return reward_bins_.empty() ? 0.5f : 1.0f; }
  std::unique_ptr<nn::Mlp> cont_;  // present iff config().continuation
  std::unique_ptr<nn::Mlp> end_reward_;  // present iff config().terminal_reward
  // The continuation head learns the odds of continuing over terminal_weight
  // x those of ending; adding log terminal_weight to its logit gives the
  // plain odds, as the expected reward needs them (0 at weight 0).
  float TerminalLogitShift() const;
  // Per-row masks of the reward head and of the terminal reward head from
  // one of the rows with a reward target: with the terminal head, terminal
  // rows train it (every row with terminal_reward = 2) and the other rows
  // the reward head; without, every row trains the reward head.
  void SplitRewardMask(const std::vector<float>& mask, const std::vector<uint8_t>& terminal_row,
                       std::vector<float>* reward_mask, std::vector<float>* end_mask) const;
  // The reward of row i as Reward() gives it (no tape): the reward head's, or
  // with the terminal head the mix by sigmoid(logit[i]).
  float PredictedMixedReward(const ad::Var& head, const ad::Var& end_head, const ad::Var& logit, int64_t i) const;
  std::unique_ptr<nn::Mlp> route_;  // present iff config().route_points > 0
  std::vector<float> reward_target_, reward_mask_, dense_mask_, end_mask_, cont_target_, cont_weight_, route_target_, route_mask_;  // scratch, reused
};

}  // namespace egads::agent
