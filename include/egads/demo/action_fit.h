// Recovers the per-step actions that make the ego's kinematic bicycle
// (EgoVehicle) follow a recorded trajectory, e.g. a car that SUMO drove, so
// the recording can serve as a demonstration in the agent's own action space.
//
//   egads::EgoOptions ego;                            // dt_s = the recording's step
//   std::vector<egads::VehicleState> rec = ...;       // N+1 box-centre states
//   egads::demo::ActionFit fit = egads::demo::FitActions(rec, ego);
//   egads::EgoVehicle car(ego);
//   car.Reset(rec[0]);
//   for (const Eigen::Vector2d& a : fit.actions) car.Step(a.x(), a.y());
//   // car now ends at fit.fitted.back(), within fit.max_position_m of rec.back()
//
// Method: nonlinear least squares with Ceres, in two parts.
//  1. Multiple shooting over the whole recording. The unknowns are the N
//     actions (bounded to [-1, 1]) and the N+1 model states (rear axle, yaw,
//     speed, actual steer; the first held at what Reset gives). Each step adds
//     a dynamics defect (next state minus one model step from the current
//     one), a measurement residual (box centre, heading, speed), an action
//     smoothness residual and a term that keeps commands from drifting past
//     what the speed clamp and the steer rate limit let through. The Jacobian
//     is banded, so the cost grows linearly with N. Two solves, with soft then
//     firm defects, take the states from the recording to near-consistent
//     dynamics; the plan sees the whole recording (e.g. brakes early for a
//     turn that it must take slower than recorded).
//  2. Receding horizon: windows of 40 steps, single shooting from the state
//     the already kept actions really reach; the first 10 actions are kept.
//     This removes the drift the small leftover defects would cause in an
//     open-loop replay.
// The model in the residuals is detail::StepBicycle, which is EgoVehicle::Step
// (a test pins the two together) but can start from any steer.
//
// Everything reported (fitted, the errors) comes from replaying the actions
// through EgoVehicle from states[0], i.e. what a user of the actions gets.
//
// Cost: about 0.5-1 ms per step on one core (500 steps in 0.2-0.3 s).
//
// Limits. Like EgoVehicle::Reset, the fit starts with the actual steer at 0,
// so a recording that begins in a curve needs a few steps to catch up. The
// model cannot reverse, turn tighter than wheelbase / tan(max_steer) (8.7 m
// for the defaults), brake or accelerate beyond max_accel_mps2 or move its
// steer faster than steer_rate_limit_radps; where a recording asks for that,
// the replay lags and then catches up. SUMO reports the path tangent as the
// heading, while the bicycle's body points slightly inward in a curve (by
// atan(tan(steer) / 2) at the box centre, 0.13 rad on a 10 m radius);
// heading_weight trades that mismatch against position error (on a 10 m
// junction turn the defaults give ~2.5 cm RMS / 10 cm max, heading_weight 0.2
// gives ~0.3 cm / 1.2 cm).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "egads/sim/ego_vehicle.h"
#include "egads/sim/vehicle_state.h"

namespace egads::demo {

struct FitOptions {
  double position_weight = 1.0;     // per metre
  double heading_weight = 2.0;      // per radian
  double speed_weight = 0.5;        // per m/s
  double smoothness_weight = 0.05;  // on successive action differences (normalized units)
  int max_iterations = 200;         // cap per multiple-shooting solve (windows: min(20, this))
  bool verbose = false;             // print Ceres progress and summaries

  // Throws ConfigError naming "fit.<field>" when a value is out of range.
  void Validate() const;
};

struct ActionFit {
  std::vector<Eigen::Vector2d> actions;  // N normalized (accel, steer) in [-1,1], step t -> t+1
  std::vector<VehicleState> fitted;      // N+1 states of EgoVehicle driven by `actions`
  std::vector<double> position_error_m;  // N+1 box-centre distances |fitted - recorded|
  double rms_position_m = 0, max_position_m = 0, rms_heading_rad = 0, rms_speed_mps = 0;
  bool converged = false;  // both multiple-shooting solves stopped on a tolerance, not the cap
  int iterations = 0;      // Ceres iterations over all solves, windows included
};

// states: N+1 >= 2 recorded box-centre states (center_m, yaw_rad, speed_mps),
// ego.dt_s apart. Throws std::invalid_argument for fewer than 2 states or a
// non-finite field, ConfigError for bad ego or fit options.
ActionFit FitActions(const std::vector<VehicleState>& states, const EgoOptions& ego,
                     const FitOptions& options = {});

// Drives EgoVehicle from `start` (Reset: steer 0) with the normalized actions;
// returns N+1 states, `start` as EgoVehicle sees it first.
std::vector<VehicleState> ReplayActions(const VehicleState& start,
                                        const std::vector<Eigen::Vector2d>& actions,
                                        const EgoOptions& ego);

namespace detail {

// The full state of EgoVehicle, including the actual steer that it keeps
// private. The fit needs to step from arbitrary states, which EgoVehicle
// cannot be placed in (Reset zeroes the steer).
struct BicycleState {
  Eigen::Vector2d rear_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;  // not wrapped, so that it stays continuous along a fit
  double speed_mps = 0.0;
  double steer_rad = 0.0;
};

// One EgoVehicle::Step(action.x(), action.y()) from `state`: the same
// clamps, steer ramp and exact arcs. Tests pin it to EgoVehicle.
BicycleState StepBicycle(const BicycleState& state, const Eigen::Vector2d& action,
                         const EgoOptions& ego);

}  // namespace detail
}  // namespace egads::demo
