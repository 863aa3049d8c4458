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
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egads/agent/agent.h"
#include "egads/env/driving_env.h"
#include "egads/train/run_config.h"

namespace egads {

struct ProbeOptions {
  int states = 8;                      // probe states (episodes)
  int prefix_min = 20, prefix_max = 60;  // steps driven before the probe point
  int horizon = 15;                    // H
  uint64_t seed = 1;
  bool follower_prefix = false;        // reach the states with the route follower, not the policy
};

struct PlanProbe {
  std::string name;                    // "straight", "left", "right", "brake", "policy"
  std::vector<float> action;           // the fixed action; empty = the policy
  std::vector<double> imagined, real;  // per probe state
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
// (0.3, -1), brake (-1, 0) and the policy.
std::vector<PlanProbe> StandardPlans();

ProbeReport ProbePlans(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                       const ProbeOptions& options);

}  // namespace egads
