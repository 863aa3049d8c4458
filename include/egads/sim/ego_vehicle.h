// The ego car's own dynamics: a kinematic bicycle model with a steering-rate
// limit, driven by the agent's normalized actions. SUMO only receives the
// resulting pose (moveToXY), so the ego moves the same on every network.
//
//   egads::EgoVehicle ego;                       // EgoOptions{} defaults
//   ego.Reset({.center_m = {0, 0}, .yaw_rad = 0.0, .speed_mps = 5.0});
//   ego.Step(/*accel_action=*/0.5, /*steer_action=*/-1.0);   // +1.5 m/s², steer toward -0.3 rad
//   egads::VehicleState s = ego.State();         // centre of the box, after dt_s
//   double lag_rad = ego.commanded_steer_rad() - ego.actual_steer_rad();
//
// Actions are in [-1, 1] (clamped), mapped linearly: accel = a·max_accel_mps2,
// steer = s·max_steer_rad. Positive steer turns left (counter-clockwise).
//
// Model. State: rear-axle position, yaw, speed and actual steer angle δ. The
// front and rear axles sit wheelbase_m/2 ahead of and behind the box centre,
// so centre = rear axle + (wheelbase_m / 2)·heading. The rear axle follows a
// path of curvature κ = tan(δ) / wheelbase_m; yaw advances by κ·(arc length).
// The actual steer moves toward the commanded one at most
// steer_rate_limit_radps; speed follows the commanded acceleration, clamped
// to [0, max_speed_mps] (no reverse: braking stops the car and holds it).
//
// Integration. Each Step covers dt_s in `substeps` equal sub-steps. Within a
// sub-step the steer is held at the mean of its (rate-limited, linear) ramp
// over that sub-step, and the rear axle moves along the exact circular arc
// (or straight segment) of that curvature for the exact distance travelled
// under the clamped acceleration. The path of a bicycle at constant steer is
// a circle whatever its speed profile, so with a settled steer the result is
// exact (a circle of radius wheelbase_m / tan(δ)); only the steer ramp itself
// is discretized (error O(1/substeps²) in the heading while steer moves).
#pragma once

#include <Eigen/Core>
#include <string>

#include "egads/sim/vehicle_state.h"

namespace egads {

struct EgoOptions {
  std::string id = "ego";
  double max_accel_mps2 = 3.0;          // |accel| at action ±1
  double max_steer_rad = 0.3;           // |steer| at action ±1
  double steer_rate_limit_radps = 1.0;  // how fast the actual steer may move; +inf = no lag
  double wheelbase_m = 2.7;
  double length_m = 4.8;
  double width_m = 1.9;
  double dt_s = 0.1;
  double max_speed_mps = 20.0;
  int substeps = 10;  // integration sub-steps per Step

  // Throws ConfigError naming "ego.<field>" when a value is out of range.
  void Validate() const;
};

// An action in physical units, after clamping and mapping.
struct PhysicalAction {
  double accel_mps2 = 0.0;
  double steer_rad = 0.0;
};

class EgoVehicle {
 public:
  explicit EgoVehicle(const EgoOptions& options = {});  // validates options

  // Places the box centre at pose.center_m with pose.yaw_rad and
  // pose.speed_mps (clamped to [0, max_speed_mps]); steer (actual and
  // commanded) and acceleration are zeroed. The box size comes from the
  // options, not from pose.
  void Reset(const VehicleState& pose);

  // Advances dt_s with normalized actions in [-1, 1] (values outside are
  // clamped; NaN counts as 0).
  void Step(double accel_action, double steer_action);

  // Advances dt_s with physical commands, clamped to ±max_accel_mps2 and
  // ±max_steer_rad.
  void StepPhysical(double accel_mps2, double steer_rad);

  // Normalized action -> physical command (clamped), and back.
  PhysicalAction ToPhysical(double accel_action, double steer_action) const;
  Eigen::Vector2d ToNormalized(const PhysicalAction& action) const;

  // Box centre, yaw, speed, size and id of the ego.
  VehicleState State() const;
  Eigen::Vector2d rear_axle_m() const { return rear_m_; }

  double actual_steer_rad() const { return steer_rad_; }
  double commanded_steer_rad() const { return commanded_steer_rad_; }
  // The commanded acceleration of the last Step (after clamping). At
  // standstill a negative command leaves the speed at 0.
  double accel_mps2() const { return accel_mps2_; }
  // Path length the rear axle covered in the last Step.
  double last_step_distance_m() const { return last_distance_m_; }

  const EgoOptions& options() const { return options_; }

 private:
  EgoOptions options_;
  Eigen::Vector2d rear_m_ = Eigen::Vector2d::Zero();
  double yaw_rad_ = 0.0;
  double speed_mps_ = 0.0;
  double steer_rad_ = 0.0;
  double commanded_steer_rad_ = 0.0;
  double accel_mps2_ = 0.0;
  double last_distance_m_ = 0.0;
};

}  // namespace egads
