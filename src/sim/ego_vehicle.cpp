#include "egads/sim/ego_vehicle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "egads/common/error.h"

namespace egads {
namespace {

void RequirePositiveFinite(const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(key, FormatValue(v), "a finite number > 0");
}

// NaN -> 0, then clamp to [-1, 1].
double ClampAction(double a) {
  if (std::isnan(a)) return 0.0;
  return std::clamp(a, -1.0, 1.0);
}

// Distance covered in h seconds from speed v0 under acceleration a, with the
// speed held inside [0, v_max]; *v_end receives the final speed.
double ClampedDistance(double v0, double a, double v_max, double h, double* v_end) {
  if (a > 0.0 && v0 + a * h > v_max) {
    const double t1 = std::max(0.0, (v_max - v0) / a);  // time to reach v_max
    *v_end = v_max;
    return v0 * t1 + 0.5 * a * t1 * t1 + v_max * (h - t1);
  }
  if (a < 0.0 && v0 + a * h < 0.0) {
    *v_end = 0.0;
    return v0 * v0 / (-2.0 * a);  // stops after v0 / |a| seconds
  }
  *v_end = v0 + a * h;
  return v0 * h + 0.5 * a * h * h;
}

}  // namespace

void EgoOptions::Validate() const {
  RequirePositiveFinite("ego.max_accel_mps2", max_accel_mps2);
  if (!(max_steer_rad > 0.0) || !(max_steer_rad < M_PI / 2.0)) {
    throw ConfigError("ego.max_steer_rad", FormatValue(max_steer_rad), "a number in (0, pi/2)");
  }
  if (!(steer_rate_limit_radps > 0.0)) {
    throw ConfigError("ego.steer_rate_limit_radps", FormatValue(steer_rate_limit_radps),
                      "a number > 0 (inf for no limit)");
  }
  RequirePositiveFinite("ego.wheelbase_m", wheelbase_m);
  RequirePositiveFinite("ego.length_m", length_m);
  RequirePositiveFinite("ego.width_m", width_m);
  RequirePositiveFinite("ego.dt_s", dt_s);
  RequirePositiveFinite("ego.max_speed_mps", max_speed_mps);
  if (substeps < 1 || substeps > 10000) {
    throw ConfigError("ego.substeps", std::to_string(substeps), "an integer in [1, 10000]");
  }
}

EgoVehicle::EgoVehicle(const EgoOptions& options) : options_(options) { options_.Validate(); }

void EgoVehicle::Reset(const VehicleState& pose) {
  yaw_rad_ = pose.yaw_rad;
  const Eigen::Vector2d heading(std::cos(yaw_rad_), std::sin(yaw_rad_));
  rear_m_ = pose.center_m - 0.5 * options_.wheelbase_m * heading;
  speed_mps_ =
      std::isnan(pose.speed_mps) ? 0.0 : std::clamp(pose.speed_mps, 0.0, options_.max_speed_mps);
  steer_rad_ = 0.0;
  commanded_steer_rad_ = 0.0;
  accel_mps2_ = 0.0;
  last_distance_m_ = 0.0;
}

PhysicalAction EgoVehicle::ToPhysical(double accel_action, double steer_action) const {
  return {ClampAction(accel_action) * options_.max_accel_mps2,
          ClampAction(steer_action) * options_.max_steer_rad};
}

Eigen::Vector2d EgoVehicle::ToNormalized(const PhysicalAction& action) const {
  return {ClampAction(action.accel_mps2 / options_.max_accel_mps2),
          ClampAction(action.steer_rad / options_.max_steer_rad)};
}

void EgoVehicle::Step(double accel_action, double steer_action) {
  const PhysicalAction a = ToPhysical(accel_action, steer_action);
  StepPhysical(a.accel_mps2, a.steer_rad);
}

void EgoVehicle::StepPhysical(double accel_mps2, double steer_rad) {
  if (std::isnan(accel_mps2)) accel_mps2 = 0.0;
  if (std::isnan(steer_rad)) steer_rad = 0.0;
  accel_mps2_ = std::clamp(accel_mps2, -options_.max_accel_mps2, options_.max_accel_mps2);
  commanded_steer_rad_ = std::clamp(steer_rad, -options_.max_steer_rad, options_.max_steer_rad);

  const double h = options_.dt_s / options_.substeps;
  const double rate = options_.steer_rate_limit_radps;
  last_distance_m_ = 0.0;
  for (int i = 0; i < options_.substeps; ++i) {
    // Steer ramp: linear at `rate` toward the command, flat once there.
    const double diff = commanded_steer_rad_ - steer_rad_;
    const double t_reach = std::abs(diff) / rate;  // 0 when rate is inf
    double steer_mean;
    if (t_reach <= h) {
      steer_mean = ((steer_rad_ + commanded_steer_rad_) / 2.0 * t_reach +
                    commanded_steer_rad_ * (h - t_reach)) /
                   h;
      steer_rad_ = commanded_steer_rad_;
    } else {
      const double next = steer_rad_ + std::copysign(rate * h, diff);
      steer_mean = 0.5 * (steer_rad_ + next);
      steer_rad_ = next;
    }

    double v_end = 0.0;
    const double s = ClampedDistance(speed_mps_, accel_mps2_, options_.max_speed_mps, h, &v_end);
    speed_mps_ = v_end;
    last_distance_m_ += s;

    // Exact arc of curvature kappa and length s for the rear axle.
    const double kappa = std::tan(steer_mean) / options_.wheelbase_m;
    const double dyaw = kappa * s;
    if (std::abs(dyaw) < 1e-12) {
      rear_m_ += s * Eigen::Vector2d(std::cos(yaw_rad_), std::sin(yaw_rad_));
    } else {
      rear_m_.x() += (std::sin(yaw_rad_ + dyaw) - std::sin(yaw_rad_)) / kappa;
      rear_m_.y() += (std::cos(yaw_rad_) - std::cos(yaw_rad_ + dyaw)) / kappa;
    }
    yaw_rad_ = std::remainder(yaw_rad_ + dyaw, 2.0 * M_PI);
  }
}

VehicleState EgoVehicle::State() const {
  VehicleState s;
  s.id = options_.id;
  s.yaw_rad = yaw_rad_;
  s.center_m = rear_m_ +
               0.5 * options_.wheelbase_m * Eigen::Vector2d(std::cos(yaw_rad_), std::sin(yaw_rad_));
  s.speed_mps = speed_mps_;
  s.length_m = options_.length_m;
  s.width_m = options_.width_m;
  return s;
}

}  // namespace egads
