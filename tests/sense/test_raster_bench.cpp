// Rasterizer timings on the Town03-06 networks; hidden from the normal run.
// Recorded figures: docs/benchmarks.md.
//
//   build/test_sense "[.bench]"            # prints one table per network
//   EGADS_RASTER_PNG_DIR=/tmp/png build/test_sense "[.bench]"   # also writes sample frames
//   EGADS_BENCH_TOWN=town03 build/test_sense "[.bench]"          # one network only
//
// The ego drives along the lanes (0.8 m per frame, i.e. 8 m/s at 0.1 s),
// hopping to a lane that starts where the current one ends; 30 vehicles
// are scattered within 25 m of it; the route is the 60 m ahead of it.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <random>

#include "egads/sense/rasterizer.h"
#include "egads/sim/net_file.h"

namespace {

using Vec = Eigen::Vector2d;

struct Step {
  egads::VehicleState ego;
  std::vector<egads::VehicleState> others;
  std::vector<Vec> route;
};

std::vector<Step> Drive(const egads::RoadNetwork& net, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& lanes = net.lanes();
  int lane = 0;
  std::size_t seg = 0;
  double along = 0.0;
  std::vector<Step> steps;
  std::vector<Vec> offsets(30);
  std::vector<double> yaws(30);
  for (int i = 0; i < 30; ++i) {
    offsets[i] = {25.0 * u(rng), 25.0 * u(rng)};
    yaws[i] = M_PI * u(rng);
  }
  auto next_lane = [&](const Vec& end) {
    std::vector<int> cands;
    for (int j : net.LanesInBox(end - Vec(2, 2), end + Vec(2, 2))) {
      if (j != lane && (lanes[j].shape_m.front() - end).norm() < 1.5) cands.push_back(j);
    }
    if (cands.empty()) return int(rng() % lanes.size());
    return cands[rng() % cands.size()];
  };
  while (int(steps.size()) < frames) {
    const auto& shape = lanes[lane].shape_m;
    if (seg + 1 >= shape.size()) {
      lane = next_lane(shape.back());
      seg = 0;
      along = 0.0;
      continue;
    }
    const Vec a = shape[seg], b = shape[seg + 1];
    const double len = (b - a).norm();
    if (along > len) {
      along -= len;
      ++seg;
      continue;
    }
    const Vec d = len > 1e-9 ? Vec((b - a) / len) : Vec(1, 0);
    Step s;
    s.ego.center_m = a + along * d;
    s.ego.yaw_rad = std::atan2(d.y(), d.x());
    for (int i = 0; i < 30; ++i) {
      egads::VehicleState v;
      v.center_m = s.ego.center_m + offsets[i];
      v.yaw_rad = yaws[i];
      s.others.push_back(v);
    }
    for (double t = 0; t <= 60.0; t += 2.0) s.route.push_back(s.ego.center_m + t * d);
    steps.push_back(std::move(s));
    along += 0.8;
  }
  return steps;
}

// Best of `rounds` drives (the machine is shared: the minimum is the least
// disturbed measurement).
double MicrosPerFrame(egads::Rasterizer& r, const std::vector<Step>& steps, int rounds = 5) {
  for (int i = 0; i < 100; ++i) r.Render(steps[i].ego, steps[i].others, steps[i].route);  // warm up
  double best = 1e30;
  for (int k = 0; k < rounds; ++k) {
    r.Reset();
    const auto t0 = std::chrono::steady_clock::now();
    for (const Step& s : steps) r.Render(s.ego, s.others, s.route);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count() / steps.size());
  }
  return best;
}

}  // namespace

TEST_CASE("raster bench: per-frame cost of each type", "[.bench][.raster_bench]") {
  const char* png_dir = std::getenv("EGADS_RASTER_PNG_DIR");
  const char* only = std::getenv("EGADS_BENCH_TOWN");  // e.g. town03: just that one
  for (const char* town : {"town03", "town04", "town05", "town06"}) {
    if (only && std::string(only) != town) continue;
    const std::string path = std::string(EGADS_SOURCE_DIR) + "/networks/" + town + "/" + town + ".net.xml";
    const egads::NetFile file = egads::ReadNetFile(path);
    const egads::RoadNetwork net(file.DrivableLanes());
    const Vec ext = net.max_corner() - net.min_corner();
    std::size_t points = 0;
    for (const auto& l : net.lanes()) points += l.shape_m.size();
    std::printf("\n%s: %zu lanes, %zu shape points, %.0f x %.0f m\n", town, net.lanes().size(), points,
                ext.x(), ext.y());
    const std::vector<Step> steps = Drive(net, 3000, 7);
    const std::vector<std::vector<std::string>> type_sets = {
        {"birdeye"}, {"lidar"}, {"lidar_noground"}, {"semantic"}, {"fusion:birdeye+lidar"},
        {"birdeye", "lidar", "lidar_noground", "semantic"}};
    std::printf("  %-44s %9s %9s\n", "types (us/frame)", "64 direct", "128 direct");
    for (const auto& types : type_sets) {
      std::string name;
      for (const auto& t : types) name += (name.empty() ? "" : ",") + t;
      std::printf("  %-44s", name.c_str());
      for (int size : {64, 128}) {
        egads::ObservationOptions o;
        o.types = types;
        o.image_size_px = size;
        egads::Rasterizer r(net, o);
        std::printf(" %9.1f", MicrosPerFrame(r, steps));
        if (png_dir && size == 128) r.WritePngs(std::string(png_dir) + "/" + town + "_");
      }
      std::printf("\n");
    }
    // The road layer alone.
    std::printf("  %-44s", "road layer only");
    for (int size : {64, 128}) {
      egads::ObservationOptions o;
      o.image_size_px = size;
      const egads::LaneMarkings marks(net);
      egads::DirectRoadLayer direct(net, marks);
      cv::Mat out;
      for (int i = 0; i < 100; ++i) direct.Render(egads::ViewFrame(steps[i].ego, o), out);
      double best = 1e30;
      for (int k = 0; k < 5; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        for (const Step& s : steps) direct.Render(egads::ViewFrame(s.ego, o), out);
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count() / steps.size());
      }
      std::printf(" %9.1f", best);
    }
    std::printf("\n");
    if (png_dir) egads::WriteNetworkOverview(net, std::string(png_dir) + "/" + town + "_overview.png", 2.0);
  }
}
