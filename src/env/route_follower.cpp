#include "egads/env/route_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace egads {

Eigen::Vector2d RouteFollower::Action(const VehicleState& ego, const std::vector<Eigen::Vector2d>& route_m,
                                      const EgoOptions& ego_options, std::optional<double> front_ttc_s) const {
  if (route_m.empty()) return {0.0, 0.0};
  // Nearest waypoint, then the first one at least lookahead_m away beyond it.
  size_t nearest = 0;
  double best = std::numeric_limits<double>::max();
  for (size_t i = 0; i < route_m.size(); ++i) {
    double d = (route_m[i] - ego.center_m).squaredNorm();
    if (d < best) best = d, nearest = i;
  }
  size_t target = nearest;
  while (target + 1 < route_m.size() && (route_m[target] - ego.center_m).norm() < options_.lookahead_m) ++target;
  // Pure pursuit from the rear axle: curvature 2 sin(alpha) / distance.
  const Eigen::Vector2d rear = ego.center_m - 0.5 * ego_options.wheelbase_m * ego.Heading();
  const Eigen::Vector2d to = route_m[target] - rear;
  const double alpha = std::remainder(std::atan2(to.y(), to.x()) - ego.yaw_rad, 2.0 * M_PI);
  const double dist = std::max(to.norm(), 1e-3);
  const double steer_rad = std::atan(2.0 * ego_options.wheelbase_m * std::sin(alpha) / dist);
  double accel = options_.speed_gain * (options_.speed_mps - ego.speed_mps);
  if (options_.brake_ttc_s > 0.0 && front_ttc_s && *front_ttc_s <= options_.brake_ttc_s) accel = -1.0;
  return {std::clamp(accel, -1.0, 1.0), std::clamp(steer_rad / ego_options.max_steer_rad, -1.0, 1.0)};
}

}  // namespace egads
