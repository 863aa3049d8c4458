// Pixel-level tests of the rasterizer on hand-made lanes.
//
// Frame at 128 px (4 px/m): the ego centre is at continuous image point
// (u, v) = (64, 80); a point f metres ahead and l metres to the left lies at
// (64 - 4 l, 80 - 4 f); pixel (col, row) spans [col, col+1) x [row, row+1).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "egads/common/error.h"
#include "egads/sense/rasterizer.h"
#include "egads/sense/road_layer.h"

namespace {

using egads::Lane;
using egads::ObservationOptions;
using egads::Rasterizer;
using egads::RoadNetwork;
using egads::VehicleState;
using Vec = Eigen::Vector2d;

// A straight two-lane road along +x (lanes e_0 at y = -1.6, e_1 at y = +1.6,
// 3.2 m wide: surface y in [-3.2, 3.2]) and a crossing one-lane road along +y
// at x = 100.
RoadNetwork StraightRoad() {
  std::vector<Lane> lanes;
  Lane a{.id = "e_0", .edge_id = "e", .shape_m = {{-300, -1.6}, {300, -1.6}}, .width_m = 3.2};
  Lane b{.id = "e_1", .edge_id = "e", .shape_m = {{-300, 1.6}, {300, 1.6}}, .width_m = 3.2};
  Lane c{.id = "n_0", .edge_id = "n", .shape_m = {{100, -300}, {100, 300}}, .width_m = 3.2};
  lanes.push_back(a);
  lanes.push_back(b);
  lanes.push_back(c);
  return RoadNetwork(lanes);
}

VehicleState Car(Vec c, double yaw, double len = 4.8, double wid = 1.9) {
  VehicleState v;
  v.center_m = c;
  v.yaw_rad = yaw;
  v.length_m = len;
  v.width_m = wid;
  return v;
}

ObservationOptions Opts(std::vector<std::string> types, int size = 128, int history = 1) {
  ObservationOptions o;
  o.types = std::move(types);
  o.image_size_px = size;
  o.history = history;
  return o;
}

cv::Vec3b Px(const cv::Mat& img, int row, int col) { return img.at<cv::Vec3b>(row, col); }
bool IsRgb(const cv::Mat& img, int row, int col, int r, int g, int b) {
  const cv::Vec3b p = Px(img, row, col);
  return p[0] == r && p[1] == g && p[2] == b;
}
int CountRgb(const cv::Mat& img, int r, int g, int b) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += IsRgb(img, y, x, r, g, b);
  return n;
}
// Rows and columns spanned by pixels of one colour.
cv::Rect BoundsOf(const cv::Mat& img, int r, int g, int b) {
  int x0 = img.cols, y0 = img.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (IsRgb(img, y, x, r, g, b)) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  return x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

const std::vector<Vec> kNoRoute;

// The stop bar of a light at the end of lane e_0 (driving +x) at x.
egads::SignalMark StopBar(double x, egads::SignalColor color) {
  egads::SignalMark m;
  m.stop_m = {x, -1.6};
  m.direction = {1, 0};
  m.width_m = 3.2;
  m.color = color;
  return m;
}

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

TEST_CASE("raster: ego is red at the expected pixels, heading up", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  for (double yaw : {0.0, M_PI / 2, 2.4}) {
    Rasterizer r(net, Opts({"birdeye"}));
    const VehicleState ego = Car({0, -1.6}, yaw);
    const cv::Mat& bev = r.Render(ego, {}, kNoRoute).Get("birdeye");
    REQUIRE(bev.type() == CV_8UC3);
    REQUIRE(bev.rows == 128);
    REQUIRE(bev.cols == 128);
    // 4.8 m x 1.9 m heading up: rows 80 +- 9.6, cols 64 +- 3.8.
    const cv::Rect red = BoundsOf(bev, 255, 0, 0);
    CHECK(std::abs(red.x - 60) <= 1);
    CHECK(std::abs(red.x + red.width - 68) <= 1);
    CHECK(std::abs(red.y - 70) <= 1);
    CHECK(std::abs(red.y + red.height - 90) <= 1);
    CHECK(IsRgb(bev, 79, 63, 255, 0, 0));
    CHECK(IsRgb(bev, 80, 64, 255, 0, 0));
  }
}

TEST_CASE("raster: a long thin vehicle lies along or across the image by its heading",
          "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye"}));
  for (double ego_yaw : {0.0, M_PI / 2, -1.0}) {
    const VehicleState ego = Car({0, 0}, ego_yaw);
    const Vec ahead = 10.0 * ego.Heading();
    // Parallel to the ego: a vertical strip 40 px tall, 4 px wide around (64, 40).
    const VehicleState along = Car(ahead, ego_yaw, 10.0, 1.0);
    cv::Rect g = BoundsOf(r.Render(ego, {along}, kNoRoute).Get("birdeye"), 0, 255, 0);
    CHECK(std::abs(g.height - 40) <= 2);
    CHECK(std::abs(g.width - 4) <= 2);
    CHECK(std::abs(g.y + g.height / 2 - 40) <= 1);
    CHECK(std::abs(g.x + g.width / 2 - 64) <= 1);
    // Rotated by 90 degrees: a horizontal strip.
    const VehicleState across = Car(ahead, ego_yaw + M_PI / 2, 10.0, 1.0);
    g = BoundsOf(r.Render(ego, {across}, kNoRoute).Get("birdeye"), 0, 255, 0);
    CHECK(std::abs(g.width - 40) <= 2);
    CHECK(std::abs(g.height - 4) <= 2);
    CHECK(std::abs(g.y + g.height / 2 - 40) <= 1);
    CHECK(std::abs(g.x + g.width / 2 - 64) <= 1);
    // 8 m to the ego's right, 5 m ahead: column 64 + 32, row 80 - 20.
    const Vec right(ego.Heading().y(), -ego.Heading().x());
    const VehicleState side = Car(5.0 * ego.Heading() + 8.0 * right, ego_yaw);
    const cv::Mat& bev = r.Render(ego, {side}, kNoRoute).Get("birdeye");
    CHECK(IsRgb(bev, 60, 96, 0, 255, 0));
    CHECK(IsRgb(bev, 59, 95, 0, 255, 0));
    CHECK_FALSE(IsRgb(bev, 60, 32, 0, 255, 0));
  }
}

TEST_CASE("raster: vehicles outside the view are absent", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye", "semantic"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  // The view spans 20 m ahead, 12 m behind, 16 m to each side.
  const std::vector<VehicleState> far = {Car({23.0, -1.6}, 0.0), Car({-15.0, -1.6}, 0.0),
                                         Car({0.0, 19.0}, 0.0), Car({300.0, 0.0}, 1.0)};
  const egads::Observation& obs = r.Render(ego, far, kNoRoute);
  CHECK(CountRgb(obs.Get("birdeye"), 0, 255, 0) == 0);
  CHECK(CountRgb(obs.Get("semantic"), 0, 0, 142) == 0);
  // One just inside, 18 m ahead: its rear half shows.
  const cv::Mat& bev = r.Render(ego, {Car({18.0, -1.6}, 0.0)}, kNoRoute).Get("birdeye");
  CHECK(CountRgb(bev, 0, 255, 0) > 20);
}

TEST_CASE("raster: road, markings and the blue route in birdeye", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  std::vector<Vec> route;
  for (double x = -20; x <= 40; x += 2.0) route.push_back({x, -1.6});
  const cv::Mat& bev = r.Render(ego, {}, route).Get("birdeye");
  // Route along the lane centre, ahead of the ego: column 64, rows < 70.
  CHECK(IsRgb(bev, 40, 64, 0, 0, 255));
  CHECK(IsRgb(bev, 5, 63, 0, 0, 255));
  // Road surface (other lane, 1.6 m left of the divider): row 40, col 64 - 4 * 4.8.
  CHECK(IsRgb(bev, 40, 45, 96, 96, 96));
  // Off-road: 10 m to the right.
  CHECK(IsRgb(bev, 40, 104, 0, 0, 0));
  // The dashed divider at y = 0 (6.4 px left of the ego: column 57) has
  // marking pixels, and gaps between dashes.
  int marks = 0;
  for (int row = 0; row < 128; ++row) marks += IsRgb(bev, row, 57, 224, 224, 224);
  CHECK(marks > 20);
  CHECK(marks < 100);
}

TEST_CASE("raster: obs.route_width_m sets the route line's width", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  std::vector<Vec> route;
  for (double x = -20; x <= 40; x += 2.0) route.push_back({x, -1.6});
  auto route_pixels = [&](double width_m) {
    ObservationOptions o = Opts({"birdeye"});
    o.route_width_m = width_m;
    Rasterizer r(net, o);
    return CountRgb(r.Render(Car({0, -1.6}, 0.0), {}, route).Get("birdeye"), 0, 0, 255);
  };
  const int thin = route_pixels(0.75), wide = route_pixels(2.5);  // 3 and 10 px at 4 px/m
  INFO(thin << " -> " << wide);
  CHECK(wide > 2 * thin);  // less than 10/3: the ego box covers part of it
  ObservationOptions bad = Opts({"birdeye"});
  bad.route_width_m = 0.0;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("obs.route_width_m"));
}

TEST_CASE("raster: past frames fade", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye"}, 128, 4));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  for (int k = 0; k < 4; ++k) r.Render(ego, {Car({5.0 + 3.0 * k, -1.6}, M_PI / 2, 1.0, 1.0)}, kNoRoute);
  const cv::Mat& bev = r.last().Get("birdeye");
  // Current frame at f = 14 (row 24), oldest at f = 5 (row 60), both at column 64.
  CHECK(IsRgb(bev, 24, 64, 0, 255, 0));
  const cv::Vec3b old = Px(bev, 60, 64);
  CHECK(old[1] > 96);
  CHECK(old[1] < 255);
  CHECK(old[0] > 0);
  // After Reset, no trail.
  r.Reset();
  const cv::Mat& fresh = r.Render(ego, {Car({14.0, -1.6}, M_PI / 2, 1.0, 1.0)}, kNoRoute).Get("birdeye");
  CHECK(IsRgb(fresh, 60, 64, 96, 96, 96));
}

TEST_CASE("raster: lidar rays stop at the first box", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"lidar", "lidar_noground"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  const VehicleState near = Car({8.0, -1.6}, 0.0), far = Car({16.0, -1.6}, 0.0);
  auto obstacle_rows = [](const cv::Mat& img, int row0, int row1) {
    int n = 0;
    for (int y = row0; y < row1; ++y)
      for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x)[1] == 255;
    return n;
  };
  // Far box alone: its rear face (f = 13.6, row 25.6) gets returns.
  {
    const cv::Mat& lidar = r.Render(ego, {far}, kNoRoute).Get("lidar");
    CHECK(obstacle_rows(lidar, 4, 28) >= 3);
  }
  // Both: the near box's rear face (f = 5.6, row 57.6) gets returns, the far
  // box, in its shadow, none.
  const egads::Observation& obs = r.Render(ego, {far, near}, kNoRoute);
  const cv::Mat& lidar = obs.Get("lidar");
  CHECK(obstacle_rows(lidar, 56, 60) >= 5);
  CHECK(obstacle_rows(lidar, 0, 50) == 0);
  // Ground: the road behind the near box is shadowed; beside it, it is seen.
  CHECK(lidar.at<cv::Vec3b>(32, 64)[0] == 0);    // f = 12, l = 0
  CHECK(lidar.at<cv::Vec3b>(32, 52)[0] == 255);  // f = 12, l = 3 (other lane)
  CHECK(lidar.at<cv::Vec3b>(70, 64)[0] == 255);  // behind the ego, on the road
  CHECK(lidar.at<cv::Vec3b>(40, 110)[0] == 0);   // off-road
  // lidar_noground: same obstacles, no ground at all.
  const cv::Mat& ng = obs.Get("lidar_noground");
  std::vector<cv::Mat> ch;
  cv::split(ng, ch);
  CHECK(cv::countNonZero(ch[0]) == 0);
  std::vector<cv::Mat> ch_full;
  cv::split(lidar, ch_full);
  CHECK(cv::countNonZero(ch_full[0]) > 1000);
  CHECK(cv::countNonZero(ch[1] != ch_full[1]) == 0);
}

TEST_CASE("raster: lidar route channel and rays through a rotated box", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"lidar"}, 64));
  const VehicleState ego = Car({0, -1.6}, M_PI);  // heading west
  std::vector<Vec> route = {{0, -1.6}, {-30, -1.6}};
  // A box 6 m to the ego's left (south of it, since it heads west), crossing.
  const cv::Mat& img = r.Render(ego, {Car({0, -7.6}, M_PI / 2)}, route).Get("lidar");
  // 64 px: 2 px/m, ego at (32, 40). Route straight up: column 32 (or 31).
  CHECK((img.at<cv::Vec3b>(20, 32)[2] == 255 || img.at<cv::Vec3b>(20, 31)[2] == 255));
  // The box's near face at l = +3.6 -> column 32 - 7.2 = 24.8: returns in columns 23..25.
  int near = 0, beyond = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (img.at<cv::Vec3b>(y, x)[1] != 255) continue;
      if (x >= 23 && x <= 25) ++near;
      else ++beyond;
    }
  }
  CHECK(near >= 4);
  CHECK(beyond == 0);
}

TEST_CASE("raster: semantic classes have their colours", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"semantic"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  std::vector<Vec> route = {{-20, -1.6}, {40, -1.6}};
  const cv::Mat& sem = r.Render(ego, {Car({0, 1.6}, 0.0)}, route).Get("semantic");
  CHECK(IsRgb(sem, 80, 64, 220, 20, 60));   // ego
  CHECK(IsRgb(sem, 80, 51, 0, 0, 142));     // vehicle, 3.2 m left
  CHECK(IsRgb(sem, 40, 64, 0, 160, 255));   // route
  CHECK(IsRgb(sem, 40, 45, 128, 64, 128));  // road
  CHECK(IsRgb(sem, 40, 110, 0, 0, 0));      // off-road
  CHECK(CountRgb(sem, 157, 234, 50) > 20);  // markings
}

TEST_CASE("raster: fusion stacks channels of its parts", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"fusion:birdeye+lidar", "fusion:lidar.obstacle+lidar.route", "birdeye"}, 64));
  const VehicleState ego = Car({0, -1.6}, 0.3);
  const egads::Observation& obs = r.Render(ego, {Car({8, 1.6}, 0.0)}, {{0, -1.6}, {30, -1.6}});
  const cv::Mat& f6 = obs.Get("fusion:birdeye+lidar");
  const cv::Mat& f2 = obs.Get("fusion:lidar.obstacle+lidar.route");
  REQUIRE(f6.channels() == 6);
  REQUIRE(f2.channels() == 2);
  REQUIRE(f6.isContinuous());
  CHECK(egads::ObservationChannels("fusion:birdeye+lidar") == 6);
  std::vector<cv::Mat> ch6, ch2, bev;
  cv::split(f6, ch6);
  cv::split(f2, ch2);
  cv::split(obs.Get("birdeye"), bev);
  for (int c = 0; c < 3; ++c) CHECK(cv::countNonZero(ch6[c] != bev[c]) == 0);
  CHECK(cv::countNonZero(ch6[4] != ch2[0]) == 0);
  CHECK(cv::countNonZero(ch6[5] != ch2[1]) == 0);
  CHECK(cv::countNonZero(ch2[0]) > 0);
  CHECK(cv::countNonZero(ch2[1]) > 0);
}

TEST_CASE("raster: identical states give identical frames", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  const std::vector<std::string> types = {"birdeye", "lidar", "semantic", "fusion:birdeye+lidar_noground"};
  Rasterizer a(net, Opts(types, 64, 4)), b(net, Opts(types, 64, 4));
  std::vector<cv::Mat> first;
  for (int pass = 0; pass < 2; ++pass) {
    a.Reset();
    for (int k = 0; k < 6; ++k) {
      const VehicleState ego = Car({2.0 * k, -1.6}, 0.05 * k);
      const std::vector<VehicleState> others = {Car({8.0 + k, 1.6}, 0.0), Car({-6.0, -1.6 + 0.3 * k}, 0.2)};
      const std::vector<Vec> route = {{0, -1.6}, {50, -1.6}};
      const egads::Observation& oa = a.Render(ego, others, route);
      const egads::Observation& ob = b.Render(ego, others, route);
      for (std::size_t i = 0; i < oa.images.size(); ++i) {
        const cv::Mat& x = oa.images[i].image;
        const cv::Mat& y = ob.images[i].image;
        REQUIRE(x.total() * x.elemSize() == y.total() * y.elemSize());
        CHECK(std::memcmp(x.data, y.data, x.total() * x.elemSize()) == 0);
        if (pass == 0) first.push_back(x.clone());
        else CHECK(std::memcmp(x.data, first[k * oa.images.size() + i].data, x.total() * x.elemSize()) == 0);
      }
    }
    b.Reset();
  }
}

TEST_CASE("raster: no types, no images", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({}));
  CHECK(r.Render(Car({0, 0}, 0), {Car({5, 0}, 0)}, kNoRoute).empty());
}

TEST_CASE("raster: options validate and name the bad key", "[sense][raster]") {
  auto message = [](const ObservationOptions& o) -> std::string {
    try {
      o.Validate();
    } catch (const egads::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  ObservationOptions o = Opts({"birdeye"});
  CHECK(message(o).empty());
  o.image_size_px = 100;
  std::string m = message(o);
  CHECK_THAT(m, Catch::Contains("obs.image_size") && Catch::Contains("100") && Catch::Contains("multiple of 8"));
  o.image_size_px = 0;
  CHECK_THAT(message(o), Catch::Contains("obs.image_size"));
  o = Opts({"birdeye", "camera"});
  m = message(o);
  CHECK_THAT(m, Catch::Contains("obs.types") && Catch::Contains("camera") &&
                    Catch::Contains("birdeye") && Catch::Contains("lidar_noground") &&
                    Catch::Contains("semantic"));
  o = Opts({"fusion:birdeye+lidar.height"});
  CHECK_THAT(message(o), Catch::Contains("height") && Catch::Contains("obstacle"));
  o = Opts({"fusion:"});
  CHECK_THAT(message(o), Catch::Contains("obs.types"));
  o = Opts({"lidar"});
  o.d_behind_m = 40;
  CHECK_THAT(message(o), Catch::Contains("obs.d_behind_m") && Catch::Contains("40"));
  o = Opts({"lidar"});
  o.history = 0;
  CHECK_THAT(message(o), Catch::Contains("obs.history"));
  CHECK_THROWS_AS(Rasterizer(StraightRoad(), Opts({"bird"})), egads::ConfigError);
}

TEST_CASE("raster: PNGs are written", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye", "fusion:birdeye+lidar"}, 64));
  r.Render(Car({0, -1.6}, 0.0), {Car({6, 1.6}, 0.0)}, {{0, -1.6}, {30, -1.6}});
  const auto dir = std::filesystem::temp_directory_path() / "egads_test_raster_png";
  std::filesystem::create_directories(dir);
  r.WritePngs((dir / "f_").string());
  CHECK(std::filesystem::exists(dir / "f_birdeye.png"));
  CHECK(std::filesystem::exists(dir / "f_fusion_birdeye_lidar.png"));
  const cv::Mat back = cv::imread((dir / "f_fusion_birdeye_lidar.png").string());
  CHECK(back.cols == 128);
  CHECK(back.rows == 64);
  CHECK_THROWS_AS(r.WritePngs("/nonexistent_dir_egads/x_"), egads::IoError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("raster: the ego listed among the others is not an obstacle", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"lidar", "birdeye"}));
  VehicleState ego = Car({0, -1.6}, 0.0);
  ego.id = "ego";
  VehicleState other = Car({10, -1.6}, 0.0);
  other.id = "car1";
  const egads::Observation& obs = r.Render(ego, {ego, other}, kNoRoute);
  std::vector<cv::Mat> ch;
  cv::split(obs.Get("lidar"), ch);
  CHECK(cv::countNonZero(ch[1]) >= 5);       // returns from car1
  CHECK(ch[1].at<unsigned char>(80, 64) == 0);  // none at the ego centre
  CHECK(IsRgb(obs.Get("birdeye"), 80, 64, 255, 0, 0));
}

TEST_CASE("raster: other image sizes keep the frame", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  for (int size : {8, 96, 256}) {
    Rasterizer r(net, Opts({"birdeye"}, size));
    const cv::Mat& bev = r.Render(Car({0, -1.6}, 0.7), {}, kNoRoute).Get("birdeye");
    REQUIRE(bev.rows == size);
    REQUIRE(bev.cols == size);
    // Ego centre at (S / 2, S - 12 m * S / 32 m).
    const int u = size / 2, v = size - 12 * size / 32;
    CHECK(IsRgb(bev, v, u, 255, 0, 0));
    CHECK(IsRgb(bev, v - 1, u - 1, 255, 0, 0));
  }
}

TEST_CASE("raster: the speed gauge is a white bar up the left edge, its height the speed", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  for (const char* type : {"birdeye", "lidar", "semantic"}) {
    INFO(type);
    ObservationOptions o = Opts({type}, 64);
    o.speed_gauge_mps = 20.0;
    Rasterizer r(net, o);
    VehicleState ego = Car({0, -1.6}, 0.0);
    ego.speed_mps = 5.0;  // a quarter: 16 of 64 rows, 2 px wide
    cv::Mat quarter = r.Render(ego, {}, kNoRoute).Get(type).clone();
    CHECK(BoundsOf(quarter, 255, 255, 255) == cv::Rect(0, 48, 2, 16));
    ego.speed_mps = 30.0;  // beyond the full scale: the whole edge
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute).Get(type), 255, 255, 255) == cv::Rect(0, 0, 2, 64));
    ego.speed_mps = 0.0;
    CHECK(CountRgb(r.Render(ego, {}, kNoRoute).Get(type), 255, 255, 255) == 0);
  }
  ObservationOptions off = Opts({"birdeye"}, 64);
  VehicleState fast = Car({0, -1.6}, 0.0);
  fast.speed_mps = 10.0;
  Rasterizer plain(net, off);
  CHECK(CountRgb(plain.Render(fast, {}, kNoRoute).Get("birdeye"), 255, 255, 255) == 0);
  off.speed_gauge_mps = -1.0;
  CHECK_THROWS_WITH(off.Validate(), Catch::Contains("obs.speed_gauge_mps"));
}

TEST_CASE("raster: the out-of-lane gauge is a white bar up the right edge, its height the distance out of lane",
          "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  const VehicleState ego = Car({0, -1.6}, 0.0);
  for (const char* type : {"birdeye", "lidar", "semantic"}) {
    INFO(type);
    ObservationOptions o = Opts({type}, 64);
    o.out_of_lane_gauge_m = 4.0;
    Rasterizer r(net, o);
    // 1 m of 4: a quarter, 16 of 64 rows, in the 2 rightmost columns.
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute, {}, {.out_of_lane_m = 1.0}).Get(type), 255, 255, 255) ==
          cv::Rect(62, 48, 2, 16));
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute, {}, {.out_of_lane_m = 9.0}).Get(type), 255, 255, 255) ==
          cv::Rect(62, 0, 2, 64));
    CHECK(CountRgb(r.Render(ego, {}, kNoRoute).Get(type), 255, 255, 255) == 0);
  }
  // Beside the speed gauge: each on its own edge.
  ObservationOptions both = Opts({"birdeye"}, 64);
  both.out_of_lane_gauge_m = 4.0;
  both.speed_gauge_mps = 20.0;
  Rasterizer r(net, both);
  VehicleState moving = ego;
  moving.speed_mps = 10.0;
  const cv::Mat& bev = r.Render(moving, {}, kNoRoute, {}, {.out_of_lane_m = 2.0}).Get("birdeye");
  CHECK(BoundsOf(bev(cv::Rect(0, 0, 32, 64)), 255, 255, 255) == cv::Rect(0, 32, 2, 32));
  CHECK(BoundsOf(bev(cv::Rect(32, 0, 32, 64)), 255, 255, 255) == cv::Rect(30, 32, 2, 32));
  // Mirroring (train.mirror_fraction) leaves both gauges' columns in place.
  CHECK(both.UprightGaugeEdgePx() == 2);
  both.speed_gauge_mps = 0.0;
  CHECK(both.UprightGaugeEdgePx() == 2);
  Rasterizer plain(net, Opts({"birdeye"}, 64));
  CHECK(plain.options().UprightGaugeEdgePx() == 0);
  CHECK(CountRgb(plain.Render(ego, {}, kNoRoute, {}, {.out_of_lane_m = 5.0}).Get("birdeye"), 255, 255, 255) == 0);
  ObservationOptions bad = Opts({"birdeye"}, 64);
  bad.out_of_lane_gauge_m = -2.0;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("obs.out_of_lane_gauge_m"));
}

TEST_CASE("raster: the steer gauge is a white bar along the bottom edge, left of centre for a left wheel", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  for (const char* type : {"birdeye", "lidar", "semantic"}) {
    INFO(type);
    ObservationOptions o = Opts({type}, 64);
    o.steer_gauge_rad = 0.4;
    Rasterizer r(net, o);
    const VehicleState ego = Car({0, -1.6}, 0.0);
    // 0.1 rad left: a quarter of the half width, 8 px left of column 32, 2 rows high.
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute, {}, {.steer_rad = 0.1}).Get(type), 255, 255, 255) == cv::Rect(24, 62, 8, 2));
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute, {}, {.steer_rad = -0.2}).Get(type), 255, 255, 255) == cv::Rect(32, 62, 16, 2));
    CHECK(BoundsOf(r.Render(ego, {}, kNoRoute, {}, {.steer_rad = -3.0}).Get(type), 255, 255, 255) == cv::Rect(32, 62, 32, 2));
    CHECK(CountRgb(r.Render(ego, {}, kNoRoute, {}, {.steer_rad = 0.0}).Get(type), 255, 255, 255) == 0);
  }
  Rasterizer plain(net, Opts({"birdeye"}, 64));
  CHECK(CountRgb(plain.Render(Car({0, -1.6}, 0.0), {}, kNoRoute, {}, {.steer_rad = 0.3}).Get("birdeye"), 255, 255, 255) == 0);
  ObservationOptions bad = Opts({"birdeye"}, 64);
  bad.steer_gauge_rad = -0.1;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("obs.steer_gauge_rad"));
}

TEST_CASE("raster: the route gauge is a white bar along the top edge, toward where the route goes", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  const VehicleState ego = Car({0, -1.6}, 0.0);
  const Eigen::Vector2d at = ego.center_m;
  const double c = std::cos(M_PI / 8), s = std::sin(M_PI / 8);
  for (const char* type : {"birdeye", "lidar", "semantic"}) {
    INFO(type);
    ObservationOptions o = Opts({type}, 64);
    o.route_gauge_m = 10.0;
    Rasterizer r(net, o);
    // Straight ahead: no bar. A turn 5 m ahead puts the point 10 m along the
    // route at 45 degrees: the full half width, left or right of column 32.
    CHECK(CountRgb(r.Render(ego, {}, {at, at + Eigen::Vector2d(100, 0)}).Get(type), 255, 255, 255) == 0);
    CHECK(BoundsOf(r.Render(ego, {}, {at, at + Eigen::Vector2d(5, 0), at + Eigen::Vector2d(5, 50)}).Get(type), 255, 255,
                   255) == cv::Rect(0, 0, 32, 2));
    CHECK(BoundsOf(r.Render(ego, {}, {at, at + Eigen::Vector2d(5, 0), at + Eigen::Vector2d(5, -50)}).Get(type), 255,
                   255, 255) == cv::Rect(32, 0, 32, 2));
    // A route bearing 22.5 degrees left: a quarter of the width.
    CHECK(BoundsOf(r.Render(ego, {}, {at, at + Eigen::Vector2d(50 * c, 50 * s)}).Get(type), 255, 255, 255) ==
          cv::Rect(16, 0, 16, 2));
  }
  Rasterizer plain(net, Opts({"birdeye"}, 64));
  CHECK(CountRgb(plain.Render(ego, {}, {at, at + Eigen::Vector2d(5, 0), at + Eigen::Vector2d(5, 50)}).Get("birdeye"),
                 255, 255, 255) == 0);
  ObservationOptions bad = Opts({"birdeye"}, 64);
  bad.route_gauge_m = -1.0;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("obs.route_gauge_m"));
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

TEST_CASE("raster: red and yellow lights are bars across the end of their lane, in birdeye and semantic",
          "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"birdeye", "semantic"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  // Lane e_0 ends (for the light) 10 m ahead: the bar spans 8.5 .. 10 m ahead
  // and the lane's 3.2 m width: rows 80 - 40 .. 80 - 34, cols 64 -+ 6.4.
  const egads::Observation& obs = r.Render(ego, {}, kNoRoute, {StopBar(10, egads::SignalColor::kRed)});
  for (const char* type : {"birdeye", "semantic"}) {
    INFO(type);
    const cv::Rect bar = BoundsOf(obs.Get(type), 255, 0, 255);
    CHECK(std::abs(bar.y - 40) <= 1);
    CHECK(std::abs(bar.y + bar.height - 46) <= 1);
    CHECK(std::abs(bar.x - 58) <= 1);
    CHECK(std::abs(bar.x + bar.width - 70) <= 1);
  }
  const cv::Mat& bev = r.Render(ego, {}, kNoRoute, {StopBar(10, egads::SignalColor::kYellow)}).Get("birdeye");
  CHECK(CountRgb(bev, 255, 0, 255) == 0);
  CHECK(CountRgb(bev, 255, 255, 0) > 30);
  CHECK(CountRgb(r.Render(ego, {}, kNoRoute).Get("birdeye"), 255, 255, 0) == 0);
}

TEST_CASE("raster: lidar_noground carries the stop bars in its first channel", "[sense][raster]") {
  RoadNetwork net = StraightRoad();
  Rasterizer r(net, Opts({"lidar_noground"}));
  const VehicleState ego = Car({0, -1.6}, 0.0);
  const cv::Mat& img = r.Render(ego, {}, kNoRoute,
                                {StopBar(10, egads::SignalColor::kRed), StopBar(20, egads::SignalColor::kYellow)})
                           .Get("lidar_noground");
  CHECK(img.at<cv::Vec3b>(43, 64)[0] == 255);  // 9.25 m ahead: the red bar
  CHECK(img.at<cv::Vec3b>(3, 64)[0] == 128);   // 19.25 m ahead: the yellow one
  CHECK(img.at<cv::Vec3b>(60, 64)[0] == 0);
  const cv::Mat& none = r.Render(ego, {}, kNoRoute).Get("lidar_noground");
  int lit = 0;
  for (int y = 0; y < none.rows; ++y)
    for (int x = 0; x < none.cols; ++x) lit += none.at<cv::Vec3b>(y, x)[0] != 0;
  CHECK(lit == 0);
}
