// The per-step rewards f1 (gym-carla, Chen et al.) and f2 (f1 plus the
// EGADS safety constraints), every term kept separately for logging.
//
//   egads::RewardInputs in;
//   in.collided = false;
//   in.speed_mps = ego.State().speed_mps;
//   in.v_lon_mps = egads::LongitudinalSpeed(ego.State(), route_frame.tangent);
//   in.lateral_offset_m = lane_hit.lateral_m;
//   in.actual_steer_rad = ego.actual_steer_rad();
//   in.commanded_steer_rad = ego.commanded_steer_rad();
//   in.front_ttc_penalty = safety.front_penalty;      // from ComputeTtc
//   in.lateral_ttc_penalty = safety.lateral_penalty;
//   egads::RewardTerms r = egads::ComputeReward(in);  // RewardOptions{} defaults
//   double reward = use_safety ? r.f2 : r.f1;
//   info["reward"] = r.ToJson();
//
// The formulas (paper, appendix A.4):
//   f1 = 200·r_c + v_lon + 10·r_f + r_o - 5·α² + 0.2·r_lat - 0.1
//   r_lat = -|α|·v_lon²
//   f2 = f1 + 200·r_ft + 50·r_lt + 2·r_sc
// with
//   r_c  = -1 on collision, else 0
//   v_lon = ego velocity projected on the route/lane direction (m/s; negative
//          when driving against it)
//   r_f  = -1 when the ego speed exceeds desired_speed_mps (8 m/s), else 0.
//          (gym-carla tests v_lon; we test the speed itself, which is the
//          same when aligned and cannot be dodged by driving askew.)
//   r_o  = -1 when |lateral offset| from the lane centre > out_lane_threshold_m
//   α    = the actual (rate-limited) steering angle in radians
//   r_ft, r_lt = the graded TTC penalties of sense/safety.h (<= 0)
//   r_sc = -1 when |actual steer - commanded steer| > smooth_steer_tolerance_rad
//          (e_c). The default 0.05 rad: with the ego's 1 rad/s steer-rate
//          limit and dt 0.1 s, the steer closes 0.1 rad per step, so r_sc
//          fires when the policy asks for a steer more than 0.15 rad away
//          from the current one — a jerk, not ordinary steering.
//
// Not part of f1 or f2, reported for the training reward (train/run_config.h):
//   r_lane = -min(|lateral offset|, lane_centre_cap_m), the EGADS code's dense
//          lane-centre term (it trains on f + 2 r_lane + 2 r_o): without it
//          r_o is the only lane signal and fires only beyond 2 m.
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>
#include <nlohmann/json.hpp>

#include "egads/sim/vehicle_state.h"

namespace egads {

struct RewardOptions {
  double desired_speed_mps = 8.0;
  double out_lane_threshold_m = 2.0;
  double smooth_steer_tolerance_rad = 0.05;  // e_c
  double lane_centre_cap_m = 10.0;           // r_lane saturates here

  // Throws ConfigError naming "reward.<field>".
  void Validate() const;
};

struct RewardInputs {
  bool collided = false;
  double speed_mps = 0.0;         // ego speed
  double v_lon_mps = 0.0;         // ego velocity along the route direction
  double lateral_offset_m = 0.0;  // signed offset from the lane centre line
  double actual_steer_rad = 0.0;
  double commanded_steer_rad = 0.0;
  double front_ttc_penalty = 0.0;    // r_ft, SafetyResult::front_penalty
  double lateral_ttc_penalty = 0.0;  // r_lt, SafetyResult::lateral_penalty
};

struct RewardTerms {
  double r_c = 0.0;
  double v_lon = 0.0;
  double r_f = 0.0;
  double r_o = 0.0;
  double steer_sq = 0.0;  // α²
  double r_lat = 0.0;
  double r_ft = 0.0;
  double r_lt = 0.0;
  double r_sc = 0.0;
  double r_lane = 0.0;  // -min(|lateral offset|, cap), not in f1/f2
  double f1 = 0.0;
  double f2 = 0.0;

  // Every term with its name ("r_c", "v_lon", ..., "f1", "f2"), in this
  // order: what ToJson, the HUD and the Python binding show.
  std::array<std::pair<const char*, double>, 12> Named() const;
  // {"r_c": ..., "v_lon": ..., ..., "f1": ..., "f2": ...}
  nlohmann::json ToJson() const;
  // Adds every term of `other` (an episode's per-term sums).
  RewardTerms& operator+=(const RewardTerms& other);
};

// f1's steering terms, -5 α² + 0.2 r_lat: what a turn costs f1 (and f2)
// beyond its speed and lane terms. The training reward can weigh them
// differently (train.steer_cost_weight).
double SteeringCost(const RewardTerms& r);

// Ego velocity projected on a direction (normalized here; returns the speed
// along the heading when the direction is zero).
double LongitudinalSpeed(const VehicleState& ego, const Eigen::Vector2d& direction);

// Both rewards and every term. Options are validated.
RewardTerms ComputeReward(const RewardInputs& inputs, const RewardOptions& options = {});

}  // namespace egads
