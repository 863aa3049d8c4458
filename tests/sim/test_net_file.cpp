#include <catch2/catch.hpp>
#include <fstream>
#include <set>

#include "egads/common/error.h"
#include "egads/sim/net_file.h"
#include "egads/sim/road_network.h"
#include "test_support.h"

using egads::IoError;
using egads::ReadNetFile;

TEST_CASE("net file: town03 has lanes, edges, connections and a roundabout") {
  egads::NetFile net = ReadNetFile(egads::testing::TownNet("town03"));
  CHECK(net.lanes.size() > 100);
  CHECK(net.connections.size() > 100);
  CHECK(net.roundabouts.size() >= 1);
  for (const auto& e : net.edges)
    for (int lane : e.lanes) CHECK(net.lanes[lane].edge_id == e.id);
  // Its 12 traffic lights, each link with its index in the light's state.
  std::set<std::string> lights;
  for (const auto& c : net.connections)
    if (!c.tl.empty()) {
      lights.insert(c.tl);
      CHECK(c.link_index >= 0);
    }
  CHECK(lights.size() == 12);
}

TEST_CASE("net file: missing, non-network and malformed files get an error naming the path") {
  CHECK_THROWS_WITH(ReadNetFile("/nonexistent/x.net.xml"), Catch::Contains("/nonexistent/x.net.xml"));
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  std::filesystem::create_directories(dir);
  const std::string not_net = dir + "/not_a_net.xml";
  std::ofstream(not_net) << "<routes><route id=\"a\" edges=\"x\"/></routes>";
  CHECK_THROWS_WITH(ReadNetFile(not_net), Catch::Contains("not_a_net.xml") && Catch::Contains("<net>"));
  const std::string broken = dir + "/broken.net.xml";
  std::ofstream(broken) << "<net><edge id=\"e\"><lane id=\"e_0\" shape=\"0,0 10,zz\"/></edge></net>";
  CHECK_THROWS_WITH(ReadNetFile(broken), Catch::Contains("broken.net.xml") && Catch::Contains("zz"));
  const std::string truncated = dir + "/truncated.net.xml";
  std::ofstream(truncated) << "<net><edge id=\"e\"><lane id=\"e_0\" shape=\"0,0 10,0";
  CHECK_THROWS_AS(ReadNetFile(truncated), IoError);
  const std::string no_index = dir + "/no_link_index.net.xml";
  std::ofstream(no_index) << "<net><edge id=\"e\"><lane id=\"e_0\" shape=\"0,0 10,0\"/></edge>"
                             "<connection from=\"e\" to=\"e\" fromLane=\"0\" toLane=\"0\" tl=\"J1\"/></net>";
  CHECK_THROWS_WITH(ReadNetFile(no_index), Catch::Contains("no_link_index.net.xml") && Catch::Contains("linkIndex"));
}

TEST_CASE("road network: nearest lane, signed lateral offset and on-road test") {
  egads::Lane east{.id = "a_0", .edge_id = "a", .shape_m = {{0, 0}, {100, 0}}, .width_m = 3.2};
  egads::Lane north{.id = "b_0", .edge_id = "b", .shape_m = {{200, 0}, {200, 100}}, .width_m = 3.2};
  egads::RoadNetwork net({east, north}, 10.0);
  auto hit = net.NearestLane({50, 1.0});
  REQUIRE(hit);
  CHECK(hit->lane == 0);
  CHECK(hit->lateral_m == Approx(1.0));   // left of an eastbound lane is +y
  CHECK(hit->s_m == Approx(50.0));
  auto right = net.NearestLane({199, 50});
  REQUIRE(right);
  CHECK(right->lane == 1);
  CHECK(right->lateral_m == Approx(1.0));  // west of a northbound lane is its left
  CHECK(net.OnRoad({50, 1.5}));
  CHECK_FALSE(net.OnRoad({50, 1.7}));
  CHECK(net.OnRoad({50, 1.7}, 0.2));
  CHECK_FALSE(net.NearestLane({150, 50}, 10.0));
  CHECK(net.LanesInBox({90, -5}, {110, 5}) == std::vector<int>{0});
  CHECK(net.LanesInBox({0, -5}, {300, 5}) == std::vector<int>{0, 1});
  CHECK(net.LaneIndex("b_0") == 1);
  CHECK_FALSE(net.LaneIndex("zz"));
  // Arc length along a lane, clamped to its ends; a repeated point is skipped.
  egads::Lane bent{.id = "c_0", .edge_id = "c", .shape_m = {{0, 10}, {0, 10}, {10, 10}, {10, 20}}};
  egads::RoadNetwork with_bend({bent});
  CHECK(with_bend.LaneLength(0) == Approx(20.0));
  CHECK((with_bend.PointOnLane(0, 4.0) - Eigen::Vector2d(4, 10)).norm() < 1e-12);
  CHECK((with_bend.PointOnLane(0, 13.0) - Eigen::Vector2d(10, 13)).norm() < 1e-12);
  CHECK((with_bend.PointOnLane(0, -1.0) - Eigen::Vector2d(0, 10)).norm() < 1e-12);
  CHECK((with_bend.PointOnLane(0, 25.0) - Eigen::Vector2d(10, 20)).norm() < 1e-12);
}

TEST_CASE("road network: spatial index agrees with brute force on town05") {
  egads::NetFile file = ReadNetFile(egads::testing::TownNet("town05"));
  egads::RoadNetwork net(file.DrivableLanes());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(net.min_corner().x(), net.max_corner().x());
  std::uniform_real_distribution<double> uy(net.min_corner().y(), net.max_corner().y());
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector2d p(ux(rng), uy(rng));
    double best = 1e9;
    for (int l = 0; l < static_cast<int>(net.lanes().size()); ++l)
      best = std::min(best, std::abs(net.ProjectOnLane(l, p).lateral_m));
    auto hit = net.NearestLane(p, 15.0);
    if (best < 14.9) {
      REQUIRE(hit);
      CHECK(std::abs(hit->lateral_m) == Approx(best).margin(1e-2));
    } else if (best > 15.1) {
      CHECK_FALSE(hit);
    }
  }
}
