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
