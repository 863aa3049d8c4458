// The two road-layer strategies draw the same road, and the tile cache
// stays within its memory budget.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "egads/sense/rasterizer.h"
#include "egads/sense/road_layer.h"

namespace {

using egads::Lane;
using egads::RoadNetwork;
using Vec = Eigen::Vector2d;

// A ring road (radius 60 m, two lanes, 72-point shapes), a straight road
// through it, and a junction lane joining them: curves, bends and lanes of
// different widths.
RoadNetwork CurvyNetwork() {
  std::vector<Lane> lanes;
  for (int k = 0; k < 2; ++k) {
    Lane ring;
    ring.id = "ring_" + std::to_string(k);
    ring.edge_id = "ring";
    ring.width_m = 3.5;
    const double r = 60.0 - 3.5 * k;  // lane 0 (rightmost, driving CCW) is outside
    for (int i = 0; i <= 72; ++i) {
      const double a = 2.0 * M_PI * i / 72;
      ring.shape_m.push_back({r * std::cos(a), r * std::sin(a)});
    }
    lanes.push_back(ring);
  }
  Lane cross{.id = "x_0", .edge_id = "x", .shape_m = {{-150, 3}, {-20, 3}, {20, 10}, {150, 10}},
             .width_m = 3.0};
  lanes.push_back(cross);
  Lane link;
  link.id = ":j_0_0";
  link.edge_id = ":j_0";
  link.width_m = 3.2;
  link.internal = true;
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    link.shape_m.push_back({20 + 40 * t, 10 + 30 * t * t});
  }
  lanes.push_back(link);
  return RoadNetwork(lanes);
}

}  // namespace

TEST_CASE("raster: direct and tiled road layers agree", "[sense][raster]") {
  RoadNetwork net = CurvyNetwork();
  egads::LaneMarkings markings(net);
  for (int size : {64, 128}) {
    egads::ObservationOptions opts;
    opts.image_size_px = size;
    egads::DirectRoadLayer direct(net, markings);
    egads::TiledRoadLayer tiled(net, markings, opts.pixels_per_m(), 128, 64.0);
    cv::Mat a, b;
    long road_pixels = 0, differ = 0, surface_differ = 0;
    for (int k = 0; k < 24; ++k) {
      const double t = 2.0 * M_PI * k / 24;
      const Vec pos(58.0 * std::cos(t), 58.0 * std::sin(t));
      const egads::ViewFrame view(pos, t + M_PI / 2 + 0.1 * std::sin(3 * t), opts);
      direct.Render(view, a);
      tiled.Render(view, b);
      road_pixels += cv::countNonZero(a);
      differ += cv::countNonZero(a != b);
      surface_differ += cv::countNonZero((a != 0) != (b != 0));
    }
    INFO("size " << size << ": " << differ << " of " << road_pixels << " road pixels differ");
    REQUIRE(road_pixels > 0);
    // Nearest-neighbour resampling of the tiles moves edges by up to one
    // pixel; thin markings differ most.
    CHECK(double(surface_differ) / road_pixels < 0.05);
    CHECK(double(differ) / road_pixels < 0.10);
    CHECK(tiled.stats().resident_tiles > 0);
  }
}

TEST_CASE("raster: full rasterizer output is nearly the same for both strategies", "[sense][raster]") {
  RoadNetwork net = CurvyNetwork();
  egads::ObservationOptions opts;
  opts.types = {"birdeye"};
  opts.history = 1;
  egads::Rasterizer direct(net, opts);
  opts.road_layer = egads::RoadLayerStrategy::kTiles;
  egads::Rasterizer tiled(net, opts);
  egads::VehicleState ego;
  ego.center_m = {0, 3};
  ego.yaw_rad = 0.05;
  std::vector<egads::VehicleState> others(1);
  others[0].center_m = {10, 5};
  others[0].yaw_rad = 0.2;
  const std::vector<Vec> route = {{-20, 3}, {20, 10}, {60, 10}};
  const cv::Mat a = direct.Render(ego, others, route).Get("birdeye").clone();
  const cv::Mat& b = tiled.Render(ego, others, route).Get("birdeye");
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat gray;
  cv::transform(diff, gray, cv::Matx13f(1, 1, 1));
  CHECK(cv::countNonZero(gray) < 0.03 * a.rows * a.cols);
  // Vehicles, ego and route are drawn by the same code in both.
  CHECK(a.at<cv::Vec3b>(80, 64) == cv::Vec3b(255, 0, 0));
  CHECK(b.at<cv::Vec3b>(80, 64) == cv::Vec3b(255, 0, 0));
}

TEST_CASE("raster: the tile cache stays within its budget", "[sense][raster]") {
  RoadNetwork net = CurvyNetwork();
  egads::LaneMarkings markings(net);
  egads::ObservationOptions opts;  // 128 px: 4 px/m
  // 64 px tiles (16 m, 4 KiB each); a budget of 40 KiB (10 tiles).
  egads::TiledRoadLayer tiled(net, markings, opts.pixels_per_m(), 64, 40.0 / 1024.0);
  cv::Mat out;
  for (int k = 0; k < 48; ++k) {
    const double t = 2.0 * M_PI * k / 48;
    tiled.Render(egads::ViewFrame(Vec(58.0 * std::cos(t), 58.0 * std::sin(t)), t + M_PI / 2, opts), out);
    const egads::TileStats st = tiled.stats();
    REQUIRE(st.resident_bytes <= st.budget_bytes);
    REQUIRE(st.resident_bytes == st.resident_tiles * 64 * 64);
  }
  const egads::TileStats st = tiled.stats();
  CHECK(st.evicted > 0);
  CHECK(st.created == st.resident_tiles + st.evicted);
  CHECK(st.empty_tiles > 0);  // the ring's inside holds tiles without road
  // Still the right picture after evictions: same as drawing directly.
  egads::DirectRoadLayer direct(net, markings);
  const egads::ViewFrame view(Vec(58, 0), M_PI / 2, opts);
  cv::Mat a;
  direct.Render(view, a);
  tiled.Render(view, out);
  CHECK(cv::countNonZero((a != 0) != (out != 0)) < 0.04 * cv::countNonZero(a));
}

TEST_CASE("raster: network overview PNG", "[sense][raster]") {
  RoadNetwork net = CurvyNetwork();
  const std::string path = "/tmp/egads_test_overview.png";
  egads::WriteNetworkOverview(net, path, 2.0);
  cv::Mat img = cv::imread(path);
  REQUIRE(!img.empty());
  CHECK(img.cols > 500);  // 300 m + margins at 2 px/m
  CHECK(cv::countNonZero(img.reshape(1)) > 0);
  std::remove(path.c_str());
}

TEST_CASE("raster: convex fill covers pixel centres inside, clipped", "[sense][raster]") {
  cv::Mat img = cv::Mat::zeros(8, 8, CV_8UC1);
  // Centres (2..4, 2..3) lie inside [1.5, 4.2] x [1.5, 3.0]; 3.0 is on the edge.
  const cv::Point2d rect[4] = {{1.5, 1.5}, {4.2, 1.5}, {4.2, 3.0}, {1.5, 3.0}};
  egads::FillConvex(img, rect, 4, 7);
  CHECK(cv::countNonZero(img) == 6);
  CHECK(img.at<unsigned char>(2, 2) == 7);
  CHECK(img.at<unsigned char>(3, 4) == 7);
  CHECK(img.at<unsigned char>(1, 2) == 0);
  CHECK(img.at<unsigned char>(2, 5) == 0);
  // Far outside, and partly outside: no writes out of bounds.
  const cv::Point2d far[4] = {{-1e6, -1e6}, {-1e6 + 5, -1e6}, {-1e6 + 5, -1e6 + 5}, {-1e6, -1e6 + 5}};
  egads::FillConvex(img, far, 4, 9);
  const cv::Point2d big[3] = {{-100, -100}, {100, -100}, {-100, 100}};
  egads::FillConvex(img, big, 3, 1);
  CHECK(img.at<unsigned char>(0, 0) == 1);
  CHECK(img.at<unsigned char>(7, 7) == 0);  // beyond the diagonal x + y = 0
  CHECK(cv::countNonZero(img == 9) == 0);
}
