#include <catch2/catch.hpp>

#include "egads/common/error.h"
#include "egads/sim/net_file.h"
#include "egads/sim/road_network.h"
#include "egads/sim/route_planner.h"
#include "test_support.h"

namespace {

// Every consecutive pair of route edges must be joined by a connection.
bool Connected(const egads::NetFile& net, const std::vector<std::string>& edges) {
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    bool found = false;
    for (const auto& c : net.connections) found |= c.from_edge == edges[i] && c.to_edge == edges[i + 1];
    if (!found) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("route planner: random ego routes on every town are connected and within the length range") {
  for (const std::string town : {"town03", "town04", "town05", "town06"}) {
    INFO(town);
    egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet(town));
    egads::RoutePlanner planner(net);
    egads::RoadNetwork roads(net.DrivableLanes());
    std::mt19937_64 rng(1);
    for (int i = 0; i < 10; ++i) {
      auto route = planner.RandomRoute(rng, {.min_length_m = 200, .max_length_m = 350});
      REQUIRE(route);
      CHECK(route->edges.size() >= 2);
      CHECK(route->length_m >= 200.0);
      CHECK(route->length_m <= 350.0);
      CHECK(Connected(net, route->edges));
      // The centre line is dense and stays on the road: no jumps across blocks.
      for (size_t k = 1; k < route->polyline_m.size(); ++k) {
        CHECK((route->polyline_m[k] - route->polyline_m[k - 1]).norm() <= egads::kWaypointSpacingM + 1e-9);
        CHECK(roads.OnRoad(0.5 * (route->polyline_m[k] + route->polyline_m[k - 1]), 0.5));
      }
    }
  }
}

TEST_CASE("route planner: roundabout routes on town03 pass through the roundabout") {
  egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet("town03"));
  egads::RoutePlanner planner(net);
  REQUIRE(planner.HasRoundabout());
  std::unordered_set<std::string> ring(net.roundabouts[0].begin(), net.roundabouts[0].end());
  std::mt19937_64 rng(2);
  for (int i = 0; i < 10; ++i) {
    auto route = planner.RandomRoute(rng, {.min_length_m = 200, .max_length_m = 350, .through_roundabout = true});
    REQUIRE(route);
    CHECK(route->through_roundabout);
    bool uses_ring = false;
    for (const auto& e : route->edges) uses_ring |= ring.count(e) > 0;
    CHECK(uses_ring);
    CHECK_FALSE(ring.count(route->edges.back()));  // it leaves the roundabout again
  }
}

TEST_CASE("route planner: same seed, same routes") {
  egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet("town05"));
  egads::RoutePlanner planner(net);
  std::mt19937_64 a(9), b(9);
  for (int i = 0; i < 5; ++i) CHECK(planner.RandomRoute(a, {})->edges == planner.RandomRoute(b, {})->edges);
}

TEST_CASE("route planner: works on a foreign network generated with netgenerate") {
  const std::string path = egads::testing::ForeignNet();
  REQUIRE_FALSE(path.empty());
  egads::NetFile net = egads::ReadNetFile(path);
  egads::RoutePlanner planner(net);
  CHECK_FALSE(planner.HasRoundabout());
  std::mt19937_64 rng(5);
  auto route = planner.RandomRoute(rng, {.min_length_m = 150, .max_length_m = 400});
  REQUIRE(route);
  CHECK(Connected(net, route->edges));
  CHECK_FALSE(planner.RandomRoute(rng, {.through_roundabout = true}));
}

TEST_CASE("route planner: a route through a missing or unconnected edge is named in the error") {
  egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet("town03"));
  egads::RoutePlanner planner(net);
  CHECK_THROWS_WITH(planner.MakeRoute({"no_such_edge"}), Catch::Contains("no_such_edge"));
  // Two edges far apart are not consecutive.
  std::mt19937_64 rng(3);
  auto a = planner.RandomRoute(rng, {});
  REQUIRE(a);
  std::vector<std::string> broken{a->edges.front(), a->edges.front()};
  CHECK_THROWS_AS(planner.MakeRoute(broken), egads::ConfigError);
}

TEST_CASE("RouteTurnAheadDeg: how far the route turns within a distance ahead") {
  // 30 m east, then a quarter circle of radius 10 m to the north, then 30 m north.
  std::vector<Eigen::Vector2d> route;
  for (int i = 0; i <= 30; ++i) route.emplace_back(i, 0.0);
  for (int k = 1; k <= 16; ++k) {
    const double a = k * (M_PI / 2) / 16;
    route.emplace_back(30.0 + 10.0 * std::sin(a), 10.0 - 10.0 * std::cos(a));
  }
  for (int i = 1; i <= 30; ++i) route.emplace_back(40.0, 10.0 + i);
  CHECK(egads::RouteTurnAheadDeg(route, {0.0, 0.3}, 20.0) == Approx(0.0).margin(1e-9));  // straight for 30 m
  CHECK(egads::RouteTurnAheadDeg(route, {25.0, -0.5}, 20.0) == Approx(90.0).margin(1.0));  // the whole turn ahead
  CHECK(egads::RouteTurnAheadSignedDeg(route, {25.0, -0.5}, 20.0) == Approx(90.0).margin(1.0));  // east to north: left
  std::vector<Eigen::Vector2d> mirrored = route;
  for (auto& q : mirrored) q.y() = -q.y();
  CHECK(egads::RouteTurnAheadSignedDeg(mirrored, {25.0, 0.5}, 20.0) == Approx(-90.0).margin(1.0));
  // The first ~5 m of the 15.7 m arc (29 deg), counted per waypoint segment.
  const double part = egads::RouteTurnAheadDeg(route, {15.0, 0.0}, 20.0);
  CHECK(part > 25.0);
  CHECK(part < 40.0);
  CHECK(egads::RouteTurnAheadDeg(route, {40.0, 20.0}, 20.0) == Approx(0.0).margin(1e-9));  // past it
  CHECK(egads::RouteTurnAheadDeg({{0, 0}, {1, 0}}, {0, 0}, 20.0) == 0.0);
}

TEST_CASE("RouteAheadInEgoFrame: the route's next points as the ego sees them") {
  // 20 m east, then 20 m north.
  std::vector<Eigen::Vector2d> route;
  for (int i = 0; i <= 20; ++i) route.emplace_back(i, 0.0);
  for (int i = 1; i <= 20; ++i) route.emplace_back(20.0, i);
  // At (10, 1) heading east: 5 m ahead along the route is (15, 0): forward 5, left -1.
  std::vector<float> p = egads::RouteAheadInEgoFrame(route, {10.0, 1.0}, 0.0, 4, 5.0);
  REQUIRE(p.size() == 8u);
  CHECK(p[0] == Approx(5.0f));
  CHECK(p[1] == Approx(-1.0f));
  CHECK(p[2] == Approx(10.0f));  // (20, 0), the corner
  CHECK(p[3] == Approx(-1.0f));
  CHECK(p[4] == Approx(10.0f));  // (20, 5): the route has turned left
  CHECK(p[5] == Approx(4.0f));
  CHECK(p[6] == Approx(10.0f));  // (20, 10)
  CHECK(p[7] == Approx(9.0f));
  // Heading north at the same spot, the east-going route lies to the right.
  p = egads::RouteAheadInEgoFrame(route, {10.0, 1.0}, M_PI / 2, 1, 5.0);
  CHECK(p[0] == Approx(-1.0f));
  CHECK(p[1] == Approx(-5.0f));
  // Past the route's end every point is its last one.
  p = egads::RouteAheadInEgoFrame(route, {20.0, 18.0}, M_PI / 2, 3, 5.0);
  for (int k = 0; k < 3; ++k) {
    CHECK(p[2 * k] == Approx(2.0f));
    CHECK(p[2 * k + 1] == Approx(0.0f).margin(1e-5));
  }
  CHECK_THROWS_WITH(egads::RouteAheadInEgoFrame({{0, 0}}, {0, 0}, 0.0, 2, 5.0), Catch::Contains("2+ points"));
}
