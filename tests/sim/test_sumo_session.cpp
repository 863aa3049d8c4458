#include <catch2/catch.hpp>
#include <fstream>
#include <optional>

#include "egads/common/error.h"
#include "egads/sim/net_file.h"
#include "egads/sim/route_planner.h"
#include "egads/sim/sumo_session.h"
#include "egads/sim/traffic.h"
#include "test_support.h"

namespace {

egads::VehicleState PoseOnRoute(const egads::Route& route, double s_m, double speed_mps) {
  Eigen::Vector2d a = route.polyline_m[0], b = route.polyline_m[1];
  Eigen::Vector2d dir = (b - a).normalized();
  egads::VehicleState pose;
  pose.center_m = a + s_m * dir;
  pose.yaw_rad = std::atan2(dir.y(), dir.x());
  pose.speed_mps = speed_mps;
  return pose;
}

// The first random route of `net` (seed 1, default lengths).
egads::Route FirstRandomRoute(const egads::NetFile& net) {
  egads::RoutePlanner planner(net);
  std::mt19937_64 rng(1);
  auto route = planner.RandomRoute(rng, {});
  REQUIRE(route);
  return *route;
}

// A 4.8 x 1.9 m "ego" on route "r", placed 6 m along it at rest under our
// control, after one step; returns the pose it was given.
egads::VehicleState PlaceEgo(egads::SumoSession& sumo, const egads::Route& route) {
  sumo.AddVehicleType("ego_type", 4.8, 1.9, 8.0);
  sumo.AddRoute("r", route.edges);
  sumo.AddVehicle("ego", "r", {.type = "ego_type"});
  egads::VehicleState pose = PoseOnRoute(route, 6.0, 0.0);
  sumo.PlaceVehicle("ego", pose);
  sumo.SetExternalControl("ego");
  sumo.Step();
  return pose;
}

}  // namespace

TEST_CASE("sumo session: a placed vehicle is where we put it, in our conventions") {
  const std::string net_path = egads::testing::TownNet("town03");
  egads::NetFile net = egads::ReadNetFile(net_path);
  const egads::Route route = FirstRandomRoute(net);
  egads::SumoSession sumo({.net_file = net_path, .seed = 3});
  egads::VehicleState pose = PlaceEgo(sumo, route);
  auto got = sumo.Vehicle("ego");
  REQUIRE(got);
  CHECK((got->center_m - pose.center_m).norm() < 0.05);
  CHECK(std::abs(std::remainder(got->yaw_rad - pose.yaw_rad, 2 * M_PI)) < 1e-3);
  CHECK(got->length_m == Approx(4.8));
  CHECK(got->width_m == Approx(1.9));
  CHECK_FALSE(sumo.Vehicle("nobody"));
  CHECK(sumo.time_s() == Approx(0.1));
}

TEST_CASE("sumo session: traffic reacts to a stationary ego placed with moveToXY") {
  const std::string net_path = egads::testing::TownNet("town05");
  egads::NetFile net = egads::ReadNetFile(net_path);
  egads::RoutePlanner planner(net);
  std::mt19937_64 rng(4);
  auto route = planner.RandomRoute(rng, {.min_length_m = 200, .max_length_m = 400});
  REQUIRE(route);
  egads::SumoSession sumo({.net_file = net_path, .seed = 1});
  sumo.AddRoute("r", route->edges);
  // A follower starts at the lane start; the ego stands 60 m ahead of it on the same lane.
  sumo.AddVehicle("follower", "r", {.depart_lane = "first", .depart_pos = "0", .depart_speed = "8"});
  sumo.AddVehicle("ego", "r", {});
  egads::VehicleState pose = PoseOnRoute(*route, 60.0, 0.0);
  for (int i = 0; i < 150; ++i) {
    sumo.PlaceVehicle("ego", pose);
    if (i == 0) sumo.SetExternalControl("ego");
    sumo.Step();
  }
  auto follower = sumo.Vehicle("follower");
  REQUIRE(follower);
  // It stopped behind the ego or changed lane to pass: it never drove through it.
  double along = (follower->center_m - pose.center_m).dot(Eigen::Vector2d(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad)));
  double lateral = std::abs((follower->center_m - pose.center_m).dot(Eigen::Vector2d(-std::sin(pose.yaw_rad), std::cos(pose.yaw_rad))));
  INFO("along " << along << " lateral " << lateral << " speed " << follower->speed_mps);
  CHECK((along < -4.0 || lateral > 2.0));
}

TEST_CASE("sumo session: traffic keeps the target count and reload starts afresh") {
  const std::string net_path = egads::testing::TownNet("town03");
  egads::NetFile net = egads::ReadNetFile(net_path);
  egads::RoutePlanner planner(net);
  egads::SumoSession sumo({.net_file = net_path, .seed = 2});
  egads::TrafficManager traffic(sumo, planner, {.vehicles = 120}, {}, 7);
  std::mt19937_64 rng(7);
  sumo.AddRoute("ego_r", planner.RandomRoute(rng, {})->edges);
  sumo.AddVehicle("ego", "ego_r", {});
  traffic.Populate(rng);
  for (int i = 0; i < 300; ++i) {
    sumo.Step();
    if (i % 10 == 0) traffic.TopUp(rng, {0, 0});
  }
  int count = sumo.VehicleCount() + sumo.PendingCount();
  CHECK(count >= 110);
  CHECK(count <= 125);
  sumo.Reload(3);
  CHECK(sumo.VehicleCount() == 0);
  CHECK(sumo.time_s() == Approx(0.0));
}

TEST_CASE("sumo session: a missing network or routes file is named in the error") {
  CHECK_THROWS_WITH(egads::SumoSession({.net_file = "/no/such.net.xml"}), Catch::Contains("/no/such.net.xml"));
  CHECK_THROWS_WITH(egads::SumoSession({.net_file = egads::testing::TownNet("town03"), .route_files = {"/no/r.rou.xml"}}),
                    Catch::Contains("/no/r.rou.xml"));
}

TEST_CASE("routes file: round trip and a route through a missing edge is rejected with its id") {
  egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet("town03"));
  egads::RoutePlanner planner(net);
  std::mt19937_64 rng(1);
  egads::RoutesFile routes;
  routes.background = egads::GenerateBackgroundRoutes(planner, 5, 300, 2000, rng);
  routes.ego_random.push_back({"ego_random_0", planner.RandomRoute(rng, {})->edges});
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/roundtrip.rou.xml";
  egads::WriteRoutesFile(path, routes, "test");
  egads::RoutesFile back = egads::ReadRoutesFile(path, planner);
  CHECK(back.background.size() == 5);
  REQUIRE(back.ego_random.size() == 1);
  CHECK(back.ego_random[0].edges == routes.ego_random[0].edges);
  CHECK_FALSE(back.has_vehicles);
  const std::string bad = dir + "/bad.rou.xml";
  std::ofstream(bad) << "<routes>\n<route id=\"ego_random_7\" edges=\"" << routes.ego_random[0].edges[0]
                     << " ghost_edge\"/>\n</routes>\n";
  CHECK_THROWS_WITH(egads::ReadRoutesFile(bad, planner),
                    Catch::Contains("ego_random_7") && Catch::Contains("ghost_edge") && Catch::Contains("bad.rou.xml"));
}

TEST_CASE("sumo session: the moveToXY match radius reaches a lane, and a vehicle far off the road stays where we put it") {
  const std::string net_path = egads::testing::TownNet("town03");
  egads::NetFile net = egads::ReadNetFile(net_path);
  egads::RoadNetwork roads(net.DrivableLanes());
  // Near a lane: the default radius.
  const egads::Lane& lane = roads.lane(0);
  CHECK(egads::MoveToXYMatchRadius(roads, lane.shape_m[0]) == egads::kMoveToXYRadiusM);
  // A point of the network's box more than 40 m from every lane, and one far outside the box.
  std::optional<Eigen::Vector2d> far;
  for (double x = roads.min_corner().x(); x < roads.max_corner().x() && !far; x += 5.0)
    for (double y = roads.min_corner().y(); y < roads.max_corner().y() && !far; y += 5.0)
      if (!roads.NearestLane({x, y}, 40.0)) far = Eigen::Vector2d(x, y);
  REQUIRE(far);
  const Eigen::Vector2d outside = roads.max_corner() + Eigen::Vector2d(3000.0, 2000.0);
  for (const Eigen::Vector2d& p : {*far, outside}) {
    const double r = egads::MoveToXYMatchRadius(roads, p);
    INFO("point " << p.transpose() << ", radius " << r);
    CHECK(r > 40.0);
    CHECK(roads.NearestLane(p, r - 0.5));
  }
  CHECK(egads::MoveToXYMatchRadius(egads::RoadNetwork(), *far) == egads::kMoveToXYRadiusM);

  const egads::Route route = FirstRandomRoute(net);
  egads::SumoSession sumo({.net_file = net_path, .seed = 3});
  egads::VehicleState pose = PlaceEgo(sumo, route);
  pose.center_m = *far;
  for (int i = 0; i < 5; ++i) {
    sumo.PlaceVehicle("ego", pose, egads::MoveToXYTargetFor(roads, pose.Front()));
    sumo.Step();
  }
  auto got = sumo.Vehicle("ego");
  REQUIRE(got);
  CHECK((got->center_m - pose.center_m).norm() < 0.05);
}

TEST_CASE("sumo session: a front no lane is beside goes onto the nearest lane, where moveToXY maps it") {
  // One straight lane from (0, 0) to (20, 0) and one from (0, 10) to (40, 10).
  const egads::RoadNetwork roads({{.id = "a_0", .edge_id = "a", .shape_m = {{0.0, 0.0}, {20.0, 0.0}}},
                                  {.id = "b_0", .edge_id = "b", .shape_m = {{0.0, 10.0}, {40.0, 10.0}}}});
  // Beside lane a, or beside b though beyond a's end: the front itself.
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(5.0, 3.0), Eigen::Vector2d(23.0, 1.0), Eigen::Vector2d(15.0, 12.0)}) {
    const egads::MoveToXYTarget t = egads::MoveToXYTargetFor(roads, p);
    CHECK((t.front_m - p).norm() == 0.0);
  }
  // Beyond the ends of both (a dead end): 0.5 m inside the nearest lane's end.
  CHECK((egads::MoveToXYTargetFor(roads, {24.0, -6.0}).front_m - Eigen::Vector2d(19.5, 0.0)).norm() < 1e-9);
  CHECK((egads::MoveToXYTargetFor(roads, {-3.0, 11.0}).front_m - Eigen::Vector2d(0.5, 10.0)).norm() < 1e-9);
  // A repeated first shape point does not hide the lane's start.
  const egads::RoadNetwork repeated({{.id = "c_0", .edge_id = "c", .shape_m = {{0.0, 0.0}, {0.0, 0.0}, {10.0, 0.0}}}});
  CHECK((egads::MoveToXYTargetFor(repeated, {-2.0, 1.0}).front_m - Eigen::Vector2d(0.5, 0.0)).norm() < 1e-9);
  CHECK((egads::MoveToXYTargetFor(repeated, {2.0, 1.0}).front_m - Eigen::Vector2d(2.0, 1.0)).norm() == 0.0);

  // A real dead end: SUMO's A10KW game network, where an evaluated policy
  // stood 4 m past the U-turn at the end of edge 279915141#1 and moveToXY
  // aborted the process on its unset lane position.
  const char* home = std::getenv("SUMO_HOME");
  const std::string net_path = std::string(home != nullptr ? home : "/usr/share/sumo") + "/tools/game/A10KW/osm.net.xml";
  egads::NetFile net = egads::ReadNetFile(net_path);
  const egads::RoadNetwork city(net.DrivableLanes());
  const Eigen::Vector2d past_end(1644.0, 1978.5);
  const egads::MoveToXYTarget target = egads::MoveToXYTargetFor(city, past_end);
  REQUIRE(city.NearestLane(target.front_m, 0.01));
  CHECK((target.front_m - past_end).norm() > 2.0);
  egads::SumoSession sumo({.net_file = net_path, .seed = 3});
  egads::VehicleState pose = PlaceEgo(sumo, FirstRandomRoute(net));
  pose.center_m = past_end - 0.5 * pose.length_m * pose.Heading();
  for (int i = 0; i < 50; ++i) {
    sumo.PlaceVehicle("ego", pose, egads::MoveToXYTargetFor(city, pose.Front()));
    sumo.Step();
  }
  auto got = sumo.Vehicle("ego");
  REQUIRE(got);
  CHECK((got->Front() - target.front_m).norm() < 0.1);
}
