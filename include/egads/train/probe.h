// Does the world model know what driving does? From states the car reaches
// in SUMO, the return the model imagines for fixed plans (and for the
// policy) next to the return SUMO gives when the same plan is driven.
//
//   egads::DrivingEnv env(config.env);
//   egads::ProbeReport r = egads::ProbePlans(env, agent, config.train, {.states = 8});
//   std::cout << r.Table();                 // one row per plan
//   nlohmann::json j = r.ToJson();
//
// How: probe state i is reached by resetting the env with seed_i and driving
// k_i steps (the policy's mode, or the route follower), filtering every
// observation into the agent's posterior. Each plan is imagined from that
// posterior for H steps (Agent::ImaginePlan: sum of w_tau r_hat_tau, the
// continuation head's discounts included). Its true return is measured by
// resetting with seed_i, replaying the same k_i actions (SUMO and the env are
// deterministic for a seed and an action sequence), then driving the plan:
// sum_{tau < H} gamma^tau r_tau of the training reward, up to the end of the
// episode. Neither side bootstraps a value, so the two are comparable.
// With at_corners the probe states sit just before the route turns, where
// the follower's plan (turning with the route) is what a good policy does.
//
//   egads::OpenLoopReport o = egads::ProbeOpenLoop(env, agent, config.train, {.follower = true});
//   std::cout << o.Table();                 // reward error by steps ahead, corners vs elsewhere
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egads/agent/agent.h"
#include "egads/env/driving_env.h"
#include "egads/sim/route_planner.h"
#include "egads/train/run_config.h"

namespace egads {

struct ProbeOptions {
  int states = 8;                      // probe states (episodes)
  int prefix_min = 20, prefix_max = 60;  // steps driven before the probe point
  int horizon = 15;                    // H
  uint64_t seed = 1;
  bool follower_prefix = false;        // reach the states with the route follower, not the policy
  // Probe only where the route turns: the prefix goes on (up to 400 steps)
  // until the route ahead turns by >= corner_turn_deg within corner_ahead_m.
  bool at_corners = false;
  double corner_turn_deg = 45.0, corner_ahead_m = kCornerLookAheadM;
};

struct PlanProbe {
  std::string name;                    // "straight", "left", "right", "brake", "follower", "policy"
  std::vector<float> action;           // the fixed action; empty = a closed-loop driver (follower, policy)
  std::vector<double> imagined, real;  // per probe state
  // Per probe state: whether the SUMO drive ended in a terminal state
  // (collision, out of lane, ...; not the step limit) within H steps, and
  // the chance imagination gives the car to be still driving after H steps
  // (the product of the continuation head's p(continue); 1 without the head).
  std::vector<int> real_ended;
  std::vector<double> imagined_driving;
};

struct ProbeReport {
  std::vector<PlanProbe> plans;
  int horizon = 0;
  // Over probe states and plans: sign(imagined) == sign(real).
  double sign_agreement = 0.0;
  // Mean over probe states of the Spearman rank correlation between the
  // plans' imagined and real returns.
  double rank_correlation = 0.0;

  std::string Table() const;  // Markdown
  nlohmann::json ToJson() const;
};

// The plans probed: straight (accel 0.3, steer 0), left (0.3, +1), right
// (0.3, -1), brake (-1, 0), the route follower (pure pursuit at 7 m/s: in
// SUMO closed loop, in the model the actions it took, open loop) and the
// policy.
std::vector<PlanProbe> StandardPlans();

ProbeReport ProbePlans(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                       const ProbeOptions& options);

// Where does imagination go wrong? Whole episodes are driven (the policy's
// mode, or the route follower) and filtered into the posterior; from every
// third state the model imagines the next H steps open loop under the
// actions that were actually taken, and each imagined reward r_hat is set
// beside the real one, step k = 1..H after the start. Starts are grouped by
// whether the route turns >= corner_turn_deg within corner_ahead_m. The same
// rollouts give the continuation at the real ends (EndGroup).
struct OpenLoopOptions {
  int episodes = 8;
  int horizon = 15;
  uint64_t seed = 1;
  bool follower = false;  // the route follower drives, else the policy
  double corner_turn_deg = 45.0, corner_ahead_m = kCornerLookAheadM;
};

struct OpenLoopGroup {
  int starts = 0;
  std::vector<double> abs_error, real, imagined;  // (H) means over starts, per step k
  double sum_abs_error = 0, sum_real = 0, sum_imagined = 0;  // means of the H-step sums
};

// The continuation imagination gives the state a real episode ended in
// (collision, out of lane, destination, standstill; not the step limit),
// imagined from k steps before under the actions taken: p(continue) =
// discount / gamma of the last imagined state. Imagination ends an episode
// where p < 0.5 dominates; a head that has learnt the end puts it there.
struct EndGroup {
  std::string reason;  // out_of_lane, collision or other
  int ends = 0;
  std::vector<double> mean_p, below_half;  // per lead k of OpenLoopReport::end_leads: mean p, share p < 0.5
};

struct OpenLoopReport {
  int horizon = 0;
  std::string driver;
  OpenLoopGroup corners, elsewhere;
  std::vector<int> end_leads;   // k: 1, 3, 5, 10, ... up to the horizon
  std::vector<EndGroup> ends;   // out_of_lane, collision, other
  // Every other imagined state (its real counterpart not an episode's end):
  // mean p(continue) and the share below 0.5.
  int other_states = 0;
  double other_mean_p = 0.0, other_below_half = 0.0;
  std::string Table() const;  // Markdown
  nlohmann::json ToJson() const;
};

OpenLoopReport ProbeOpenLoop(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                             const OpenLoopOptions& options);

// Does the latent state know where the road goes? The route follower drives
// whole episodes filtered into the posterior; a ridge regression from the
// features [h, s] to quantities of the true state (the signed turn of the
// route within turn_ahead_m, the signed lateral offset, the speed, the
// follower's steer action) is fitted on the first two thirds of the episodes
// and scored on the rest. At turns the policy's mode on the same states is
// set against the follower's steer: whether the actor uses what the latent holds.
struct FeatureProbeOptions {
  int episodes = 30;  // at least 3; with fewer than ~30 the held-out R² of the turn swings by +-0.5
  uint64_t seed = 1;
  double turn_ahead_m = kCornerLookAheadM;
  double corner_turn_deg = 45.0;  // the turn steps where the policy's steer is set against the follower's
};

struct FeatureProbeRow {
  std::string target;
  double r2 = 0.0, rmse = 0.0;  // held out
  int train_steps = 0, test_steps = 0;
};

struct FeatureProbeReport {
  std::vector<FeatureProbeRow> rows;
  // On the follower's states where the route turns >= corner_turn_deg: mean
  // |steer action| of the follower and of the policy's mode, mean |difference|,
  // the policy's mean steer toward the side the follower steers to, and the
  // Pearson correlation of the two steers (0 when either is constant).
  double corner_turn_deg = 0.0;
  int turn_steps = 0;
  double turn_follower_abs_steer = 0.0, turn_policy_abs_steer = 0.0, turn_abs_steer_error = 0.0, turn_policy_toward = 0.0;
  double turn_steer_correlation = 0.0;
  std::string Table() const;  // Markdown
  nlohmann::json ToJson() const;
};

FeatureProbeReport ProbeFeatures(DrivingEnv& env, agent::Agent& agent, const FeatureProbeOptions& options);

// Does what the actor climbs tell a left turn from a right one? The route
// follower drives to the first state where the route turns >= corner_turn_deg
// within corner_ahead_m and the follower steers toward the turn by at least
// min_steer (where its way and the others part within the imagination
// horizon), and on from there for `horizon` steps: its actions
// are the "follower" plan. "mirror" is the same actions with the steer
// negated (the same wheel work, the other way), "straight" the same with
// the steer 0. Each plan is imagined from the state's posterior for the
// agent's horizon H, and scored as the actor's objective scores it: the
// imagined return plus the critic's value where it ends (PlanRollout ret +
// bootstrap); and driven in SUMO open loop for `horizon` steps (the
// discounted training reward, up to the episode's end). States are grouped
// by the turn's direction; per group the probe reports how often each side
// ranks the follower above its mirror, and how far the follower and the
// policy's mode on the follower's states steer toward the turn over the
// first 2 s from the state.
struct TurnProbeOptions {
  int states = 16;    // probe states per turn direction
  int horizon = 40;   // steps each plan is driven in SUMO (4 s: long enough to leave the lane)
  double min_steer = 0.2;  // the follower's steer action toward the turn at the state (0: at first sight of the turn)
  uint64_t seed = 1;
  double corner_turn_deg = 45.0, corner_ahead_m = kCornerLookAheadM;
};

struct TurnGroup {
  int states = 0;
  // Means over the group's states, by plan: follower, mirror, straight;
  // objective = imagined (the H-step return) + the critic's value at H.
  std::array<double, 3> objective{}, imagined{}, real{};
  // gamma^H times the critic's value at the posterior of the state SUMO
  // reaches H = imagined steps into the plan (0 where the episode ended).
  std::array<double, 3> real_value{};
  double objective_prefers_follower = 0.0, real_prefers_follower = 0.0;  // share of states: follower > mirror
  double policy_toward = 0.0, follower_toward = 0.0;  // mean steer action toward the turn, first 20 steps
};

struct TurnProbeReport {
  int horizon = 0, imagined_horizon = 0;
  double corner_turn_deg = 0.0, min_steer = 0.0;
  TurnGroup left, right;
  std::string Table() const;  // Markdown
  nlohmann::json ToJson() const;
};

TurnProbeReport ProbeTurns(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                           const TurnProbeOptions& options);

}  // namespace egads
