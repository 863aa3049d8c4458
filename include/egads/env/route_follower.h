// A simple controller that follows a route's centre line at a set speed
// (pure pursuit for steering, proportional speed control), in the
// normalized actions DrivingEnv::Step takes. Used by benchmarks and tests to
// drive the agent path (own bicycle model + moveToXY) without crashing.
//
//   egads::RouteFollower follow({.speed_mps = 7.0});
//   Eigen::Vector2d a = follow.Action(env.ego(), env.route().polyline_m, env.options().ego);
//   env.Step(a.x(), a.y());
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "egads/sim/ego_vehicle.h"
#include "egads/sim/vehicle_state.h"

namespace egads {

struct RouteFollowerOptions {
  double speed_mps = 7.0;
  double lookahead_m = 6.0;
  double speed_gain = 0.5;  // accel action per m/s of speed error
  // > 0: brake fully while the front TTC is at most this (f2's first
  // threshold is 3 s), so the follower yields to the car ahead on its route.
  double brake_ttc_s = 0.0;
};

class RouteFollower {
 public:
  explicit RouteFollower(RouteFollowerOptions options = {}) : options_(options) {}
  // (accel, steer) in [-1, 1]. front_ttc_s: the last step's front TTC (none:
  // nobody closing in ahead); only brake_ttc_s reads it.
  Eigen::Vector2d Action(const VehicleState& ego, const std::vector<Eigen::Vector2d>& route_m,
                         const EgoOptions& ego_options, std::optional<double> front_ttc_s = std::nullopt) const;

 private:
  RouteFollowerOptions options_;
};

}  // namespace egads
