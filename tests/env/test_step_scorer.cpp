// StepScorer's lateral offset: signed (+ = left) near the route's lanes and
// far from them alike.
#include <catch2/catch.hpp>

#include "egads/env/driving_env.h"
#include "egads/env/step_scorer.h"

TEST_CASE("StepScorer::LateralOffset is signed near the corridor lanes and far from them") {
  // Route: one 200 m lane along +x; a second, unrelated lane 30 m north of it.
  egads::Lane route_lane{.id = "a_0", .edge_id = "a", .shape_m = {{0, 0}, {200, 0}}};
  egads::Lane other{.id = "b_0", .edge_id = "b", .shape_m = {{0, 30}, {200, 30}}};
  const egads::RoadNetwork roads({route_lane, other});
  egads::EnvOptions options;
  options.net_file = "unused.net.xml";
  egads::StepScorer scorer(roads, options);
  egads::Route route;
  route.edges = {"a"};
  for (int x = 0; x <= 200; x += 2) route.polyline_m.emplace_back(x, 0.0);
  route.corridor_lane_ids = {"a_0"};
  route.length_m = 200.0;
  egads::VehicleState ego;
  ego.center_m = {100.0, 0.0};
  scorer.Reset(route, ego);
  auto offset_at = [&](double x, double y) {
    egads::VehicleState v = ego;
    v.center_m = {x, y};
    return scorer.LateralOffset(v);
  };
  CHECK(offset_at(100, 1.5) == Approx(1.5));
  CHECK(offset_at(100, -1.5) == Approx(-1.5));
  // Beyond the 6 m search box of the corridor lanes: the distance to the
  // route's centre line, with the same sign convention.
  CHECK(offset_at(101, 12.0) == Approx(std::hypot(1.0, 12.0)));
  CHECK(offset_at(101, -12.0) == Approx(-std::hypot(1.0, 12.0)));
  CHECK(offset_at(100, 25.0) > 20.0);
}
