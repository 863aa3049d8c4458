#include <catch2/catch.hpp>
#include <vector>

#include "egads/env/route_follower.h"

using egads::EgoOptions;
using egads::RouteFollower;
using egads::VehicleState;

namespace {

// A straight route along +x and an ego on it at 5 m/s, heading along it.
std::vector<Eigen::Vector2d> StraightRoute() {
  std::vector<Eigen::Vector2d> route;
  for (int i = 0; i <= 20; ++i) route.emplace_back(2.0 * i, 0.0);
  return route;
}

VehicleState EgoAt(double x, double y, double yaw_rad, double speed_mps) {
  VehicleState s;
  s.center_m = {x, y};
  s.yaw_rad = yaw_rad;
  s.speed_mps = speed_mps;
  return s;
}

}  // namespace

TEST_CASE("route follower: speeds up to its set speed and steers back toward the route", "[env]") {
  const RouteFollower follower;
  const EgoOptions ego;
  const Eigen::Vector2d on_line = follower.Action(EgoAt(4.0, 0.0, 0.0, 5.0), StraightRoute(), ego);
  CHECK(on_line.x() > 0.0);
  CHECK(on_line.y() == Approx(0.0).margin(1e-9));
  // 1 m left of the line: steer right (negative).
  const Eigen::Vector2d left_of_line = follower.Action(EgoAt(4.0, 1.0, 0.0, 5.0), StraightRoute(), ego);
  CHECK(left_of_line.y() < 0.0);
}

TEST_CASE("route follower: brake_ttc_s brakes fully only while the front TTC is that short", "[env]") {
  const EgoOptions ego;
  const VehicleState state = EgoAt(4.0, 0.0, 0.0, 5.0);
  const RouteFollower yielding({.brake_ttc_s = 3.0});
  CHECK(yielding.Action(state, StraightRoute(), ego, 2.5).x() == -1.0);
  CHECK(yielding.Action(state, StraightRoute(), ego, 3.5).x() > 0.0);
  CHECK(yielding.Action(state, StraightRoute(), ego, std::nullopt).x() > 0.0);
  // Off by default: the follower is blind to traffic.
  CHECK(RouteFollower().Action(state, StraightRoute(), ego, 0.5).x() > 0.0);
}
