#include "egads/env/reward.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "egads/common/error.h"

namespace egads {
namespace {

void RequirePositiveFinite(const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << v;
    throw ConfigError(key, os.str(), "a finite number > 0");
  }
}

}  // namespace

void RewardOptions::Validate() const {
  RequirePositiveFinite("reward.desired_speed_mps", desired_speed_mps);
  RequirePositiveFinite("reward.out_lane_threshold_m", out_lane_threshold_m);
  RequirePositiveFinite("reward.smooth_steer_tolerance_rad", smooth_steer_tolerance_rad);
  RequirePositiveFinite("reward.lane_centre_cap_m", lane_centre_cap_m);
}

std::array<std::pair<const char*, double>, 12> RewardTerms::Named() const {
  return {{{"r_c", r_c},
           {"v_lon", v_lon},
           {"r_f", r_f},
           {"r_o", r_o},
           {"steer_sq", steer_sq},
           {"r_lat", r_lat},
           {"r_ft", r_ft},
           {"r_lt", r_lt},
           {"r_sc", r_sc},
           {"r_lane", r_lane},
           {"f1", f1},
           {"f2", f2}}};
}

nlohmann::json RewardTerms::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : Named()) j[name] = value;
  return j;
}

RewardTerms& RewardTerms::operator+=(const RewardTerms& o) {
  r_c += o.r_c, v_lon += o.v_lon, r_f += o.r_f, r_o += o.r_o, steer_sq += o.steer_sq, r_lat += o.r_lat;
  r_ft += o.r_ft, r_lt += o.r_lt, r_sc += o.r_sc, r_lane += o.r_lane, f1 += o.f1, f2 += o.f2;
  return *this;
}

double SteeringCost(const RewardTerms& r) { return -5.0 * r.steer_sq + 0.2 * r.r_lat; }

double LongitudinalSpeed(const VehicleState& ego, const Eigen::Vector2d& direction) {
  const double norm = direction.norm();
  if (!(norm > 0.0)) return ego.speed_mps;
  return ego.Velocity().dot(direction / norm);
}

RewardTerms ComputeReward(const RewardInputs& in, const RewardOptions& options) {
  options.Validate();
  RewardTerms r;
  r.r_c = in.collided ? -1.0 : 0.0;
  r.v_lon = in.v_lon_mps;
  r.r_f = in.speed_mps > options.desired_speed_mps ? -1.0 : 0.0;
  r.r_o = std::abs(in.lateral_offset_m) > options.out_lane_threshold_m ? -1.0 : 0.0;
  const double alpha = in.actual_steer_rad;
  r.steer_sq = alpha * alpha;
  r.r_lat = -std::abs(alpha) * r.v_lon * r.v_lon;
  r.r_ft = in.front_ttc_penalty;
  r.r_lt = in.lateral_ttc_penalty;
  r.r_sc =
      std::abs(in.actual_steer_rad - in.commanded_steer_rad) > options.smooth_steer_tolerance_rad
          ? -1.0
          : 0.0;
  r.r_lane = -std::min(std::abs(in.lateral_offset_m), options.lane_centre_cap_m);
  r.f1 = 200.0 * r.r_c + r.v_lon + 10.0 * r.r_f + r.r_o + SteeringCost(r) - 0.1;
  r.f2 = r.f1 + 200.0 * r.r_ft + 50.0 * r.r_lt + 2.0 * r.r_sc;
  return r;
}

}  // namespace egads
