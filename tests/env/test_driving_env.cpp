// End-to-end environment tests on the bundled towns and on a network the
// project has never seen. Each TEST_CASE is its own process (libsumo).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "egads/common/error.h"
#include "egads/env/driving_env.h"

namespace {

std::string TownNet(const std::string& town) {
  return std::string(EGADS_SOURCE_DIR) + "/networks/" + town + "/" + town + ".net.xml";
}

std::vector<egads::EpisodeRecord> Drive(egads::DrivingEnv& env, int episodes, uint64_t policy_seed) {
  std::mt19937_64 rng(policy_seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<egads::EpisodeRecord> out;
  for (int e = 0; e < episodes; ++e) {
    env.Reset();
    while (!env.Step(u(rng), u(rng)).done) {
    }
    out.push_back(env.episode());
  }
  return out;
}

// A town without background traffic, seen as 64 px birdeye images.
egads::EnvOptions EmptyTownBirdeye(const std::string& town) {
  egads::EnvOptions opts;
  opts.net_file = TownNet(town);
  opts.traffic.vehicles = 0;
  opts.obs.types = {"birdeye"};
  opts.obs.image_size_px = 64;
  return opts;
}

void CheckExpert(const std::string& town) {
  egads::EnvOptions opts;
  opts.net_file = TownNet(town);
  opts.control = egads::EgoControl::kSumoExpert;
  opts.seed = 1;
  egads::DrivingEnv env(opts);
  std::vector<egads::EpisodeRecord> eps = Drive(env, 5, 0);
  egads::Summary s = egads::Summarize(eps);
  INFO(town << ": " << s.ToJson().dump());
  CHECK(s.collision_rate == 0.0);
  CHECK(s.off_road_rate == 0.0);
  CHECK(s.route_completion >= 0.9);
  for (const auto& e : eps) CHECK(e.return_f1 > 0.0);
}

}  // namespace

TEST_CASE("env: the SUMO expert drives town03 without incident and reaches its destinations") { CheckExpert("town03"); }
TEST_CASE("env: the SUMO expert drives town04 without incident and reaches its destinations") { CheckExpert("town04"); }
TEST_CASE("env: the SUMO expert drives town05 without incident and reaches its destinations") { CheckExpert("town05"); }
TEST_CASE("env: the SUMO expert drives town06 without incident and reaches its destinations") { CheckExpert("town06"); }

TEST_CASE("env: random actions end episodes by collision or leaving the lane") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town03");
  opts.seed = 2;
  egads::DrivingEnv env(opts);
  std::vector<egads::EpisodeRecord> eps = Drive(env, 5, 3);
  for (const auto& e : eps) {
    INFO(e.ToJson().dump());
    CHECK((e.termination == egads::TerminationReason::kCollision ||
           e.termination == egads::TerminationReason::kOutOfLane));
    CHECK(e.route_completion < 0.5);
  }
  CHECK(egads::Summarize(eps).off_road_rate > 0.0);
}

TEST_CASE("env: the agent's ego follows its bicycle model and SUMO sees it there") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town05");
  opts.traffic.vehicles = 20;
  egads::DrivingEnv env(opts);
  env.Reset(7);
  const egads::VehicleState start = env.ego();
  CHECK(start.speed_mps == 0.0);
  for (int i = 0; i < 20; ++i) REQUIRE_FALSE(env.Step(1.0, 0.0).done);  // full throttle, straight
  // 2 s at 3 m/s²: 6 m/s and 6 m along the start heading.
  CHECK(env.ego().speed_mps == Approx(6.0).margin(1e-6));
  CHECK((env.ego().center_m - start.center_m).norm() == Approx(6.0).margin(0.05));
  auto in_sumo = env.sumo().Vehicle("ego");
  REQUIRE(in_sumo);
  CHECK((in_sumo->center_m - env.ego().center_m).norm() < 0.05);
  const egads::StepResult& r = env.Step(0.0, 0.0);
  CHECK(r.reward.v_lon == Approx(6.0).margin(0.1));
  CHECK(r.reward.r_c == 0.0);
  CHECK(r.route_progress_m > 5.0);
  CHECK(std::abs(r.lateral_offset_m) < 0.5);
}

TEST_CASE("env: identical seeds give identical episodes") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town03");
  opts.control = egads::EgoControl::kSumoExpert;
  std::vector<double> a, b;
  {
    egads::DrivingEnv env(opts);
    env.Reset(42);
    for (int i = 0; i < 100 && !env.Step(0, 0).done; ++i) a.push_back(env.ego().center_m.x());
  }
  {
    egads::DrivingEnv env(opts);
    env.Reset(42);
    for (int i = 0; i < 100 && !env.Step(0, 0).done; ++i) b.push_back(env.ego().center_m.x());
  }
  CHECK(a == b);
}

TEST_CASE("env: drives on a foreign network with no routes file") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  std::filesystem::create_directories(dir);
  // A spider web of 7 arms and 5 rings: a topology none of the towns has.
  const std::string net = dir + "/env_foreign_spider.net.xml";
  if (!std::filesystem::exists(net)) {
    const std::string cmd = "netgenerate --spider --spider.arm-number 7 --spider.circle-number 5 "
                            "--spider.space-radius 70 --default.lanenumber 2 --output-file " + net + " > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
  }
  egads::EnvOptions opts;
  opts.net_file = net;
  opts.control = egads::EgoControl::kSumoExpert;
  opts.traffic.vehicles = 60;
  egads::DrivingEnv env(opts);
  std::vector<egads::EpisodeRecord> eps = Drive(env, 3, 0);
  egads::Summary s = egads::Summarize(eps);
  INFO(s.ToJson().dump());
  CHECK(s.collision_rate == 0.0);
  CHECK(s.route_completion >= 0.9);
  CHECK(env.sumo().VehicleCount() > 30);
}

TEST_CASE("env: bad options name the key and the value") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town05");
  CHECK_THROWS_WITH(egads::ParseRouteMode("loop", "--mode"), Catch::Contains("--mode") && Catch::Contains("loop"));
  opts.mode = egads::RouteMode::kRoundabout;  // town05 has no roundabout
  CHECK_THROWS_WITH(egads::DrivingEnv(opts), Catch::Contains("roundabout") && Catch::Contains("town05"));
  opts.mode = egads::RouteMode::kRandom;
  opts.min_route_m = 500;
  opts.max_route_m = 300;
  CHECK_THROWS_WITH(egads::DrivingEnv(opts), Catch::Contains("env.min_route_m"));
  opts.min_route_m = 150;
  opts.net_file = "/no/such/net.net.xml";
  CHECK_THROWS_AS(egads::DrivingEnv(opts), egads::IoError);
}

TEST_CASE("env: SetTermination changes the out-of-lane leash from the next episode on") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town03");
  opts.traffic.vehicles = 0;
  opts.seed = 4;
  egads::DrivingEnv env(opts);
  // Full left at a walking pace leaves the lane and keeps going; the episode
  // ends once the out-of-lane distance passes the leash.
  auto steps_to_end = [&](uint64_t seed) {
    env.Reset(seed);
    const egads::StepResult* r = nullptr;
    do r = &env.Step(0.1, 1.0);
    while (!r->done);
    INFO(env.episode().ToJson().dump());
    CHECK(r->reason == egads::TerminationReason::kOutOfLane);
    return env.episode().steps;
  };
  const int standard = steps_to_end(7);
  egads::TerminationOptions leash = opts.termination;
  leash.max_out_of_lane_distance_m = 30.0;
  env.SetTermination(leash);
  const int longer = steps_to_end(7);
  CHECK(longer > standard);
  env.SetTermination(opts.termination);
  CHECK(steps_to_end(7) == standard);
  leash.max_out_of_lane_distance_m = -1.0;
  CHECK_THROWS_AS(env.SetTermination(leash), egads::ConfigError);
}

TEST_CASE("env: with obs.traffic_lights the SUMO expert sees red and yellow stop bars at town03's lights") {
  egads::EnvOptions opts;
  opts.net_file = TownNet("town03");
  opts.control = egads::EgoControl::kSumoExpert;
  opts.obs.types = {"birdeye"};
  opts.obs.image_size_px = 64;
  auto signal_frames = [&](int lights) {
    opts.obs.traffic_lights = lights;
    egads::DrivingEnv env(opts);
    int frames = 0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const cv::Mat* bev = &env.Reset(seed).Get("birdeye");
      for (int i = 0; i < 400; ++i) {
        const egads::StepResult& r = env.Step(0, 0);
        bev = &r.obs->Get("birdeye");
        int n = 0;
        for (int y = 0; y < bev->rows; ++y)
          for (int x = 0; x < bev->cols; ++x) {
            const cv::Vec3b p = bev->at<cv::Vec3b>(y, x);
            n += (p[0] == 255 && p[1] == 0 && p[2] == 255) || (p[0] == 255 && p[1] == 255 && p[2] == 0);
          }
        frames += n > 0;
        if (r.done) break;
      }
    }
    return frames;
  };
  CHECK(signal_frames(1) > 20);  // the expert waits at red lights: many frames
  CHECK(signal_frames(0) == 0);
}

TEST_CASE("env: with obs.steer_gauge_rad the images show the ego's actual wheel angle, lagging the command") {
  egads::EnvOptions opts = EmptyTownBirdeye("town05");
  opts.obs.steer_gauge_rad = 0.3;  // = ego.max_steer_rad: full steer fills half the bottom edge
  egads::DrivingEnv env(opts);
  // White pixels of the bottom row left and right of the centre column.
  auto bar = [](const cv::Mat& m) {
    int left = 0, right = 0;
    for (int x = 0; x < m.cols; ++x) {
      const cv::Vec3b p = m.at<cv::Vec3b>(m.rows - 1, x);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) (x < m.cols / 2 ? left : right)++;
    }
    return std::pair{left, right};
  };
  CHECK(bar(env.Reset(7).Get("birdeye")) == std::pair{0, 0});
  // Full left: the wheel moves 0.1 rad a step (1 rad/s), a third of the scale.
  const egads::StepResult& first = env.Step(0.5, 1.0);
  CHECK(first.steer_rad == Approx(0.1));
  CHECK(bar(first.obs->Get("birdeye")) == std::pair{11, 0});
  env.Step(0.5, 1.0);
  CHECK(bar(env.Step(0.5, 1.0).obs->Get("birdeye")) == std::pair{32, 0});
  // Back through the centre to the right.
  for (int i = 0; i < 5; ++i) env.Step(0.0, -1.0);
  CHECK(bar(env.Step(0.0, -1.0).obs->Get("birdeye")).second == 32);
}

TEST_CASE("env: with obs.out_of_lane_gauge_m the images show the distance driven out of lane, full where the episode ends") {
  egads::EnvOptions opts = EmptyTownBirdeye("town03");
  opts.obs.out_of_lane_gauge_m = opts.termination.max_out_of_lane_distance_m;
  egads::DrivingEnv env(opts);
  // White pixels of the rightmost column.
  auto height = [](const cv::Mat& m) {
    int n = 0;
    for (int y = 0; y < m.rows; ++y) {
      const cv::Vec3b p = m.at<cv::Vec3b>(y, m.cols - 1);
      n += p[0] == 255 && p[1] == 255 && p[2] == 255;
    }
    return n;
  };
  CHECK(height(env.Reset(7).Get("birdeye")) == 0);
  // Full left at a walking pace: in the lane at first, then the bar grows
  // step by step and fills the edge on the step that ends the episode.
  std::vector<int> heights;
  const egads::StepResult* r = nullptr;
  do {
    r = &env.Step(0.1, 1.0);
    heights.push_back(height(r->obs->Get("birdeye")));
  } while (!r->done);
  INFO(env.episode().ToJson().dump());
  REQUIRE(r->reason == egads::TerminationReason::kOutOfLane);
  CHECK(heights.front() == 0);
  CHECK(heights.back() == 64);
  CHECK(std::is_sorted(heights.begin(), heights.end()));
  CHECK(std::count_if(heights.begin(), heights.end(), [](int h) { return h > 0 && h < 64; }) >= 10);
}
