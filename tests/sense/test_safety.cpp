#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "egads/common/error.h"
#include "egads/sense/safety.h"

using egads::ComputeTtc;
using egads::SafetyResult;
using egads::TtcOptions;
using egads::VehicleState;

namespace {

VehicleState Car(const std::string& id, double x, double y, double vx, double vy) {
  VehicleState v;
  v.id = id;
  v.center_m = {x, y};
  v.speed_mps = std::hypot(vx, vy);
  v.yaw_rad = std::atan2(vy, vx);
  return v;  // 4.8 x 1.9
}

// Straight route along +x through the origin.
std::vector<Eigen::Vector2d> StraightRoute() {
  std::vector<Eigen::Vector2d> r;
  for (int i = -10; i <= 10; ++i) r.push_back({10.0 * i, 0.0});
  return r;
}

// Along +x to (20, 0), then a left turn up +y; a waypoint every 2 m.
std::vector<Eigen::Vector2d> LeftTurnRoute() {
  std::vector<Eigen::Vector2d> r;
  for (int x = -20; x < 20; x += 2) r.push_back({x, 0.0});
  for (int y = 0; y <= 40; y += 2) r.push_back({20.0, y});
  return r;
}

}  // namespace

TEST_CASE("BoxesOverlap uses the separating axis test on both boxes", "[safety]") {
  VehicleState a = Car("ego", 0, 0, 1, 0);
  CHECK(egads::BoxesOverlap(a, Car("b", 0, 0, 1, 0)));
  CHECK(egads::BoxesOverlap(a, Car("b", 4.79, 0, 1, 0)));
  CHECK_FALSE(egads::BoxesOverlap(a, Car("b", 4.81, 0, 1, 0)));
  CHECK_FALSE(egads::BoxesOverlap(a, Car("b", 4.8, 0, 1, 0)));  // touching
  CHECK(egads::BoxesOverlap(a, Car("b", 0, 1.89, 1, 0)));
  CHECK_FALSE(egads::BoxesOverlap(a, Car("b", 0, 1.91, 1, 0)));
  CHECK(egads::BoxesOverlap(a, Car("b", 4.81, 0, 1, 0), /*margin_m=*/0.05));

  // b turned 45°, 4 m from a along b's own normal: a's axes see overlap,
  // b's normal separates them.
  const double s = std::sqrt(0.5);
  VehicleState b = Car("b", -4.0 * s, 4.0 * s, 1, 1);
  CHECK_FALSE(egads::BoxesOverlap(a, b));
  CHECK_FALSE(egads::BoxesOverlap(b, a));
  CHECK(egads::BoxesOverlap(a, b, /*margin_m=*/0.5));
}

TEST_CASE("FindCollision returns the id of an overlapping vehicle, skipping the ego", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 5, 0);
  std::vector<VehicleState> others = {ego, Car("far", 30, 0, 5, 0), Car("car2", 3.0, 1.0, 0, 1)};
  auto hit = egads::FindCollision(ego, others);
  REQUIRE(hit);
  CHECK(*hit == "car2");
  others.pop_back();
  CHECK_FALSE(egads::FindCollision(ego, others));
}

TEST_CASE("Front TTC: head-on approach in the same lane", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  SafetyResult r = ComputeTtc(ego, {Car("oncoming", 30, 0, -7, 0)}, StraightRoute());
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx((30.0 - 4.8) / 15.0));  // 1.68 s
  CHECK(r.front_vehicle_id == "oncoming");
  CHECK(r.front_penalty == -0.8);
  CHECK_FALSE(r.lateral_ttc_s);
  CHECK(r.lateral_penalty == 0.0);
}

TEST_CASE("Front TTC: slower leader is gap / speed difference", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  SafetyResult r =
      ComputeTtc(ego, {Car("lead", 10, 0.4, 5, 0), Car("far", 40, 0, 7, 0)}, StraightRoute());
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx(5.2 / 3.0));  // the nearer threat wins over 35.2 / 1
  CHECK(r.front_vehicle_id == "lead");
  CHECK(r.front_penalty == -0.8);

  r = ComputeTtc(ego, {Car("lead", 20, 0, 5, 0)}, StraightRoute());
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx(15.2 / 3.0));
  CHECK(r.front_penalty == 0.0);

  r = ComputeTtc(ego, {Car("lead", 8, 0, 5, 0)}, StraightRoute());
  CHECK(*r.front_ttc_s == Approx(3.2 / 3.0));
  CHECK(r.front_penalty == -1.0);
}

TEST_CASE("Front TTC penalty tiers", "[safety]") {
  CHECK(egads::FrontTtcPenalty(std::nullopt) == 0.0);
  CHECK(egads::FrontTtcPenalty(3.01) == 0.0);
  CHECK(egads::FrontTtcPenalty(3.0) == -0.4);
  CHECK(egads::FrontTtcPenalty(2.5) == -0.4);
  CHECK(egads::FrontTtcPenalty(2.0) == -0.8);
  CHECK(egads::FrontTtcPenalty(1.2) == -1.0);
  CHECK(egads::FrontTtcPenalty(0.0) == -1.0);
  CHECK(egads::LateralTtcPenalty(std::nullopt) == 0.0);
  CHECK(egads::LateralTtcPenalty(7.0) == 0.0);
  CHECK(egads::LateralTtcPenalty(6.9) == -0.4);
  CHECK(egads::LateralTtcPenalty(3.5) == -0.4);
  CHECK(egads::LateralTtcPenalty(3.4) == -0.8);
  CHECK(egads::LateralTtcPenalty(2.0) == -0.8);
  CHECK(egads::LateralTtcPenalty(1.9) == -1.5);
}

TEST_CASE("Front TTC: faster leader and vehicles behind give no penalty", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  SafetyResult r = ComputeTtc(ego, {Car("fast", 10, 0, 10, 0)}, StraightRoute());
  CHECK_FALSE(r.front_ttc_s);
  CHECK(r.front_vehicle_id.empty());
  CHECK(r.front_penalty == 0.0);

  r = ComputeTtc(ego, {Car("behind", -8, 0, 14, 0)}, StraightRoute());
  CHECK_FALSE(r.front_ttc_s);
  CHECK(r.front_penalty == 0.0);
  CHECK(r.lateral_penalty == 0.0);
}

TEST_CASE("Lateral TTC: cut-in from the side", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  // Side by side, 0.6 m edge gap (2.5 - 1.9), drifting in at 0.5 m/s:
  // nu_g = 0, mu_a = 1.2 s, z = 1.2 s.
  SafetyResult r = ComputeTtc(ego, {Car("cutter", 0, 2.5, 8, -0.5)}, StraightRoute());
  CHECK_FALSE(r.front_ttc_s);
  REQUIRE(r.lateral_ttc_s);
  CHECK(*r.lateral_ttc_s == Approx(1.2));
  CHECK(r.lateral_vehicle_id == "cutter");
  CHECK(r.lateral_penalty == -1.5);

  // The same from the right, slower drift: mu_a = 0.6 / 0.2 = 3 s.
  r = ComputeTtc(ego, {Car("cutter", 1.0, -2.5, 8, 0.2)}, StraightRoute());
  REQUIRE(r.lateral_ttc_s);
  CHECK(*r.lateral_ttc_s == Approx(3.0));
  CHECK(r.lateral_penalty == -0.8);
}

TEST_CASE("Lateral TTC: the interval rule flags a near miss", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  // Ahead-left, longitudinal gap 1.5 m closing at 0.5 m/s (nu_g = 3 s),
  // lateral gap 1.0 m closing at 2 m/s (mu_a = 0.5 s, overlap ends at 2.4 s):
  // the straight-line boxes never overlap (z = none), but nu_g <= c - 3.5 and
  // mu_a <= c - 3 give L = min(z, c - 3) = 4 s with c = 7.
  SafetyResult r = ComputeTtc(ego, {Car("swerve", 6.3, 2.9, 7.5, -2.0)}, StraightRoute());
  REQUIRE(r.lateral_ttc_s);
  CHECK(*r.lateral_ttc_s == Approx(4.0));
  CHECK(r.lateral_penalty == -0.4);

  // With c = 5 only the widest interval holds (nu_g <= 3.5, mu_a <= 4.5):
  // L = c + 1 = 6 s.
  TtcOptions opt;
  opt.lateral_c_s = 5.0;
  r = ComputeTtc(ego, {Car("swerve", 6.3, 2.9, 7.5, -2.0)}, StraightRoute(), opt);
  REQUIRE(r.lateral_ttc_s);
  CHECK(*r.lateral_ttc_s == Approx(6.0));
}

TEST_CASE("Lateral TTC: diverging and parallel vehicles give no penalty", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  SafetyResult r = ComputeTtc(ego, {Car("away", 0, 2.5, 8, 0.5)}, StraightRoute());
  CHECK_FALSE(r.lateral_ttc_s);
  CHECK(r.lateral_penalty == 0.0);
  CHECK(r.front_penalty == 0.0);

  // Next to the ego (1.1 m edge gap, inside the 1.2 m band), same speed,
  // beside and slightly ahead/behind: nothing closes, so no TTC.
  r = ComputeTtc(ego, {Car("n1", 0, 3.0, 8, 0), Car("n2", 3, -3.0, 8, 0), Car("n3", -3, 3.0, 8, 0)},
                 StraightRoute());
  CHECK_FALSE(r.front_ttc_s);
  CHECK_FALSE(r.lateral_ttc_s);
  CHECK(r.front_penalty == 0.0);
  CHECK(r.lateral_penalty == 0.0);

  // Too far to the side (gap 2 m > 1.2 m) even when drifting in.
  r = ComputeTtc(ego, {Car("wide", 0, 3.9, 8, -0.5)}, StraightRoute());
  CHECK_FALSE(r.lateral_ttc_s);
}

TEST_CASE("TTC on a curved route uses the direction of the nearest waypoints", "[safety]") {
  // Quarter circle of radius 50 m, counter-clockwise, a waypoint every 5°.
  std::vector<Eigen::Vector2d> route;
  for (int deg = 0; deg <= 90; deg += 5) {
    const double a = deg * M_PI / 180.0;
    route.push_back({50.0 * std::cos(a), 50.0 * std::sin(a)});
  }
  const double a = 47.5 * M_PI / 180.0;  // halfway between the 45° and 50° waypoints
  const Eigen::Vector2d p(50.0 * std::cos(a), 50.0 * std::sin(a));
  auto frame = egads::RouteFrameAt(route, p);
  REQUIRE(frame);
  CHECK(frame->segment == 9);
  CHECK(frame->tangent.x() == Approx(-std::sin(a)));
  CHECK(frame->tangent.y() == Approx(std::cos(a)));
  CHECK(frame->normal.x() == Approx(-std::cos(a)));
  CHECK(frame->normal.y() == Approx(-std::sin(a)));

  const Eigen::Vector2d t = frame->tangent;
  VehicleState ego = Car("ego", p.x(), p.y(), 8 * t.x(), 8 * t.y());
  const Eigen::Vector2d q = p + 10.0 * t;
  SafetyResult r = ComputeTtc(ego, {Car("lead", q.x(), q.y(), 4 * t.x(), 4 * t.y())}, route);
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx(5.2 / 4.0));
  CHECK(r.front_penalty == -0.8);

  // 10 m along world +x is off to the side of this route, not ahead.
  r = ComputeTtc(ego, {Car("x", p.x() + 10.0, p.y(), 0, 0)}, route);
  CHECK_FALSE(r.front_ttc_s);
  CHECK_FALSE(r.lateral_ttc_s);
}

TEST_CASE("Front TTC along the route's path: a turn leaves the street ahead and enters the next", "[safety]") {
  const std::vector<Eigen::Vector2d> route = LeftTurnRoute();
  const VehicleState ego = Car("ego", 0, 0, 7, 0);
  TtcOptions along_route;
  along_route.front_corridor = egads::FrontCorridor::kRoute;

  // Parked on the street straight on, which the route leaves: in front of
  // the straight corridor only.
  const VehicleState straight_on = Car("straight_on", 25, 0, 0, 0);
  SafetyResult r = ComputeTtc(ego, {straight_on}, route);
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx((25.0 - 4.8) / 7.0));
  CHECK(r.front_penalty == -0.4);
  r = ComputeTtc(ego, {straight_on}, route, along_route);
  CHECK_FALSE(r.front_ttc_s);
  CHECK_FALSE(r.lateral_ttc_s);

  // Stopped 3 m into the street the route turns into: 23 m along the route.
  const VehicleState round_the_corner = Car("round_the_corner", 20, 3, 0, 0);
  r = ComputeTtc(ego, {round_the_corner}, route);
  CHECK_FALSE(r.front_ttc_s);
  r = ComputeTtc(ego, {round_the_corner}, route, along_route);
  REQUIRE(r.front_ttc_s);
  CHECK(r.front_vehicle_id == "round_the_corner");
  CHECK(*r.front_ttc_s == Approx((23.0 - 4.8) / 7.0));
  CHECK(r.front_penalty == -0.4);

  // Driving away up that street as fast as the ego drives: not closing in.
  r = ComputeTtc(ego, {Car("leaving", 20, 3, 0, 7)}, route, along_route);
  CHECK_FALSE(r.front_ttc_s);
  // Behind the ego on the route: not in front.
  r = ComputeTtc(ego, {Car("behind", -8, 0, 9, 0)}, route, along_route);
  CHECK_FALSE(r.front_ttc_s);
  // On a straight stretch both corridors agree.
  const VehicleState lead = Car("lead", 10, 0.4, 5, 0);
  CHECK(*ComputeTtc(ego, {lead}, route, along_route).front_ttc_s ==
        Approx(*ComputeTtc(ego, {lead}, route).front_ttc_s));
}

TEST_CASE("Front TTC along the route, yielding: traffic moving against the route counts as standing", "[safety]") {
  const std::vector<Eigen::Vector2d> route = LeftTurnRoute();
  TtcOptions along_route, yielding;
  along_route.front_corridor = egads::FrontCorridor::kRoute;
  yielding.front_corridor = egads::FrontCorridor::kRouteYield;

  // An oncoming car coming down the street the route turns into, 8 m up it
  // (28 m along the route), at 8 m/s against the route's direction there.
  const VehicleState oncoming = Car("oncoming", 20, 8, 0, -8);

  // The ego waits before the turn: under kRoute the oncoming car closes in
  // at its own speed (23.2 / 8 = 2.9 s, a penalty); yielding, it counts as
  // standing and nobody closes in.
  const VehicleState waiting = Car("ego", 0, 0, 0, 0);
  SafetyResult r = ComputeTtc(waiting, {oncoming}, route, along_route);
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx((28.0 - 4.8) / 8.0));
  CHECK(r.front_penalty == -0.4);
  r = ComputeTtc(waiting, {oncoming}, route, yielding);
  CHECK_FALSE(r.front_ttc_s);
  CHECK(r.front_penalty == 0.0);

  // Driving toward it at 10 m/s it still counts, as a car standing 28 m on.
  const VehicleState driving = Car("ego", 0, 0, 10, 0);
  r = ComputeTtc(driving, {oncoming}, route, yielding);
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx((28.0 - 4.8) / 10.0));
  CHECK(r.front_penalty == -0.4);
  CHECK(*ComputeTtc(driving, {oncoming}, route, along_route).front_ttc_s == Approx((28.0 - 4.8) / 18.0));

  // A car moving with the route is the same under both.
  const VehicleState lead = Car("lead", 10, 0.4, 5, 0);
  CHECK(*ComputeTtc(driving, {lead}, route, yielding).front_ttc_s ==
        Approx(*ComputeTtc(driving, {lead}, route, along_route).front_ttc_s));
}

TEST_CASE("Front TTC along the route, leaders only: crossing and oncoming traffic go to the lateral test", "[safety]") {
  const std::vector<Eigen::Vector2d> route = LeftTurnRoute();
  TtcOptions along_route, leaders;
  along_route.front_corridor = egads::FrontCorridor::kRoute;
  leaders.front_corridor = egads::FrontCorridor::kRouteLeader;
  const VehicleState driving = Car("ego", 0, 0, 10, 0);

  // Oncoming down the street the route turns into (heading against the
  // route there): in front along the route, no leader, and too far ahead
  // to be beside the ego.
  const VehicleState oncoming = Car("oncoming", 20, 8, 0, -8);
  REQUIRE(ComputeTtc(driving, {oncoming}, route, along_route).front_ttc_s);
  SafetyResult r = ComputeTtc(driving, {oncoming}, route, leaders);
  CHECK_FALSE(r.front_ttc_s);
  CHECK_FALSE(r.lateral_ttc_s);
  CHECK(r.front_penalty == 0.0);

  // Crossing the route's path 5 m up that street, heading east.
  const VehicleState crossing = Car("crossing", 20, 5, 6, 0);
  REQUIRE(ComputeTtc(driving, {crossing}, route, along_route).front_ttc_s);
  CHECK_FALSE(ComputeTtc(driving, {crossing}, route, leaders).front_ttc_s);

  // Stopped 3 m up that street, facing along it: a leader, as under kRoute.
  VehicleState queued = Car("queued", 20, 3, 0, 0);
  queued.yaw_rad = M_PI / 2;
  r = ComputeTtc(driving, {queued}, route, leaders);
  REQUIRE(r.front_ttc_s);
  CHECK(r.front_vehicle_id == "queued");
  CHECK(*r.front_ttc_s == Approx((23.0 - 4.8) / 10.0));
  CHECK(*r.front_ttc_s == Approx(*ComputeTtc(driving, {queued}, route, along_route).front_ttc_s));

  // A car moving with the route on the straight stretch: the same TTC.
  const VehicleState lead = Car("lead", 10, 0.4, 5, 0);
  CHECK(*ComputeTtc(driving, {lead}, route, leaders).front_ttc_s ==
        Approx(*ComputeTtc(driving, {lead}, route, along_route).front_ttc_s));

  // Head-on in the ego's lane just ahead: no leader, but the lateral test
  // prices it at its most severe tier (boxes meet in 1.2 / 15 s).
  const VehicleState head_on = Car("head_on", 6, 0, -5, 0);
  r = ComputeTtc(driving, {head_on}, route, leaders);
  CHECK_FALSE(r.front_ttc_s);
  REQUIRE(r.lateral_ttc_s);
  CHECK(r.lateral_vehicle_id == "head_on");
  CHECK(r.lateral_penalty == -1.5);

  // The angle that makes a leader is checked.
  leaders.leader_max_angle_deg = 200;
  CHECK_THROWS_WITH(ComputeTtc(driving, {lead}, route, leaders), Catch::Contains("safety.leader_max_angle_deg"));
}

TEST_CASE("TTC falls back to the ego heading without a route", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 0, 8);  // heading north
  SafetyResult r = ComputeTtc(ego, {Car("lead", 0, 10, 0, 5)}, {});
  REQUIRE(r.front_ttc_s);
  CHECK(*r.front_ttc_s == Approx(5.2 / 3.0));
  CHECK_FALSE(egads::RouteFrameAt({{1.0, 1.0}}, {0.0, 0.0}));
  CHECK_FALSE(egads::RouteFrameAt({{1.0, 1.0}, {1.0, 1.0}}, {0.0, 0.0}));
}

TEST_CASE("TtcOptions are validated", "[safety]") {
  VehicleState ego = Car("ego", 0, 0, 8, 0);
  TtcOptions opt;
  opt.lateral_c_s = 8.0;
  CHECK_THROWS_AS(ComputeTtc(ego, {}, {}, opt), egads::ConfigError);
  opt = {};
  opt.front_thresholds_s = {3.0, 3.0, 1.0};
  CHECK_THROWS_WITH(opt.Validate(), Catch::Contains("safety.front_thresholds_s[1]"));
  opt = {};
  opt.lateral_penalties = {-0.4, 0.8, -1.5};
  CHECK_THROWS_AS(opt.Validate(), egads::ConfigError);
  opt = {};
  opt.range_m = -1;
  CHECK_THROWS_AS(opt.Validate(), egads::ConfigError);
  CHECK_NOTHROW(TtcOptions{}.Validate());
}
