#include <catch2/catch.hpp>
#include <cmath>

#include "egads/common/error.h"
#include "egads/env/reward.h"

using egads::ComputeReward;
using egads::RewardInputs;
using egads::RewardOptions;
using egads::RewardTerms;

TEST_CASE("Reward of calm driving: only v_lon, steering and the constant", "[reward]") {
  RewardInputs in;
  in.speed_mps = 6.0;
  in.v_lon_mps = 6.0;
  in.lateral_offset_m = 0.5;
  in.actual_steer_rad = 0.1;
  in.commanded_steer_rad = 0.12;
  RewardTerms r = ComputeReward(in);
  CHECK(r.r_c == 0.0);
  CHECK(r.v_lon == 6.0);
  CHECK(r.r_f == 0.0);
  CHECK(r.r_o == 0.0);
  CHECK(r.steer_sq == Approx(0.01));
  CHECK(r.r_lat == Approx(-0.1 * 36.0));
  CHECK(r.r_sc == 0.0);
  // f1 = 6 - 5·0.01 + 0.2·(-3.6) - 0.1 = 5.13
  CHECK(r.f1 == Approx(5.13));
  CHECK(r.f2 == Approx(5.13));
}

TEST_CASE("Reward terms each fire on their condition", "[reward]") {
  RewardInputs in;
  in.collided = true;
  in.speed_mps = 9.0;  // > 8: r_f
  in.v_lon_mps = 8.5;
  in.lateral_offset_m = -2.5;  // |.| > 2: r_o
  in.actual_steer_rad = -0.2;
  in.commanded_steer_rad = 0.0;  // |diff| 0.2 > 0.05: r_sc
  in.front_ttc_penalty = -0.8;
  in.lateral_ttc_penalty = -0.4;
  RewardTerms r = ComputeReward(in);
  CHECK(r.r_c == -1.0);
  CHECK(r.r_f == -1.0);
  CHECK(r.r_o == -1.0);
  CHECK(r.steer_sq == Approx(0.04));
  CHECK(r.r_lat == Approx(-0.2 * 72.25));
  CHECK(r.r_ft == -0.8);
  CHECK(r.r_lt == -0.4);
  CHECK(r.r_sc == -1.0);
  // f1 = -200 + 8.5 - 10 - 1 - 0.2 + 0.2·(-14.45) - 0.1 = -205.69
  CHECK(r.f1 == Approx(-205.69));
  // f2 = f1 - 160 - 20 - 2
  CHECK(r.f2 == Approx(-205.69 - 182.0));
}

TEST_CASE("Reward thresholds are strict and configurable", "[reward]") {
  RewardInputs in;
  in.speed_mps = 8.0;
  in.lateral_offset_m = 2.0;
  in.actual_steer_rad = 0.05;
  in.commanded_steer_rad = 0.0;
  RewardTerms r = ComputeReward(in);
  CHECK(r.r_f == 0.0);
  CHECK(r.r_o == 0.0);
  CHECK(r.r_sc == 0.0);
  // At standstill, no steer: only the constant.
  CHECK(ComputeReward(RewardInputs{}).f1 == Approx(-0.1));

  RewardOptions opt;
  opt.desired_speed_mps = 5.0;
  opt.out_lane_threshold_m = 1.0;
  opt.smooth_steer_tolerance_rad = 0.01;
  r = ComputeReward(in, opt);
  CHECK(r.r_f == -1.0);
  CHECK(r.r_o == -1.0);
  CHECK(r.r_sc == -1.0);

  opt.desired_speed_mps = 0.0;
  CHECK_THROWS_AS(ComputeReward(in, opt), egads::ConfigError);
}

TEST_CASE("Reward v_lon is negative when driving against the route", "[reward]") {
  egads::VehicleState ego;
  ego.yaw_rad = M_PI;
  ego.speed_mps = 4.0;
  CHECK(egads::LongitudinalSpeed(ego, {2.0, 0.0}) == Approx(-4.0));
  ego.yaw_rad = M_PI / 3.0;
  CHECK(egads::LongitudinalSpeed(ego, {1.0, 0.0}) == Approx(2.0));
  CHECK(egads::LongitudinalSpeed(ego, {0.0, 0.0}) == Approx(4.0));

  RewardInputs in;
  in.speed_mps = 4.0;
  in.v_lon_mps = -4.0;
  in.actual_steer_rad = 0.1;
  RewardTerms r = ComputeReward(in);
  CHECK(r.r_lat == Approx(-1.6));  // v_lon² keeps its sign away
  CHECK(r.f1 == Approx(-4.0 - 0.05 - 0.32 - 0.1));
}

TEST_CASE("RewardTerms::ToJson has every term", "[reward]") {
  RewardInputs in;
  in.v_lon_mps = 3.0;
  in.speed_mps = 3.0;
  const RewardTerms r = ComputeReward(in);
  const nlohmann::json j = r.ToJson();
  for (const char* key :
       {"r_c", "v_lon", "r_f", "r_o", "steer_sq", "r_lat", "r_ft", "r_lt", "r_sc", "f1", "f2"}) {
    CHECK(j.contains(key));
  }
  CHECK(j["v_lon"].get<double>() == 3.0);
  CHECK(j["f1"].get<double>() == Approx(2.9));
}
