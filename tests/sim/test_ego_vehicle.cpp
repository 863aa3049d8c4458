// EgoVehicle (sim/ego_vehicle.h). Kept in the sense test binary, which links
// egads_sim.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "egads/common/error.h"
#include "egads/sim/ego_vehicle.h"

using egads::EgoOptions;
using egads::EgoVehicle;
using egads::VehicleState;

TEST_CASE("EgoVehicle drives a straight line at constant speed", "[ego]") {
  EgoVehicle ego;
  VehicleState pose;
  pose.center_m = {10.0, -4.0};
  pose.yaw_rad = M_PI / 4.0;
  pose.speed_mps = 6.0;
  ego.Reset(pose);
  for (int i = 0; i < 50; ++i) ego.Step(0.0, 0.0);  // 5 s
  const VehicleState s = ego.State();
  const double d = 6.0 * 5.0;
  CHECK(s.center_m.x() == Approx(10.0 + d / std::sqrt(2.0)).margin(1e-9));
  CHECK(s.center_m.y() == Approx(-4.0 + d / std::sqrt(2.0)).margin(1e-9));
  CHECK(s.yaw_rad == Approx(M_PI / 4.0).margin(1e-12));
  CHECK(s.speed_mps == Approx(6.0));
  CHECK(s.length_m == 4.8);
  CHECK(s.width_m == 1.9);
  CHECK(s.id == "ego");
  CHECK(ego.last_step_distance_m() == Approx(0.6));
}

TEST_CASE("EgoVehicle at constant steer and speed drives a circle of radius L/tan(steer)",
          "[ego]") {
  EgoOptions opt;
  opt.steer_rate_limit_radps = std::numeric_limits<double>::infinity();  // steer settles at once
  EgoVehicle ego(opt);
  VehicleState pose;
  pose.speed_mps = 5.0;
  ego.Reset(pose);
  const double steer = 0.2;
  const double radius = opt.wheelbase_m / std::tan(steer);
  // The rear axle starts at (-L/2, 0) heading +x and turns left: circle
  // centre at (-L/2, R).
  const Eigen::Vector2d circle_center(-opt.wheelbase_m / 2.0, radius);
  double max_err = 0.0;
  for (int i = 0; i < 200; ++i) {
    ego.StepPhysical(0.0, steer);
    max_err = std::max(max_err, std::abs((ego.rear_axle_m() - circle_center).norm() - radius));
  }
  CHECK(max_err < 1e-9);
  CHECK(ego.actual_steer_rad() == Approx(steer));
  // Yaw advanced by arc length / R (wrapped to (-pi, pi]).
  const double arc = 5.0 * 20.0;
  CHECK(std::remainder(ego.State().yaw_rad - arc / radius, 2.0 * M_PI) == Approx(0.0).margin(1e-9));
  // The box centre sits wheelbase/2 ahead of the rear axle.
  const VehicleState s = ego.State();
  CHECK((s.center_m - ego.rear_axle_m()).norm() == Approx(opt.wheelbase_m / 2.0));
}

TEST_CASE("EgoVehicle steer lags the command at the rate limit", "[ego]") {
  EgoVehicle ego;  // 1 rad/s, dt 0.1 s: at most 0.1 rad per step
  VehicleState pose;
  pose.speed_mps = 3.0;
  ego.Reset(pose);
  ego.Step(0.0, 1.0);  // command 0.3 rad
  CHECK(ego.commanded_steer_rad() == Approx(0.3));
  CHECK(ego.actual_steer_rad() == Approx(0.1));
  ego.Step(0.0, 1.0);
  CHECK(ego.actual_steer_rad() == Approx(0.2));
  ego.Step(0.0, 1.0);
  CHECK(ego.actual_steer_rad() == Approx(0.3));
  ego.Step(0.0, 1.0);
  CHECK(ego.actual_steer_rad() == Approx(0.3));
  // Reversing the command: 0.6 rad to travel, 0.1 per step.
  ego.Step(0.0, -1.0);
  CHECK(ego.commanded_steer_rad() == Approx(-0.3));
  CHECK(ego.actual_steer_rad() == Approx(0.2));
  // A small change is reached within one step.
  EgoVehicle ego2;
  ego2.Reset(pose);
  ego2.StepPhysical(0.0, 0.04);
  CHECK(ego2.actual_steer_rad() == Approx(0.04));
}

TEST_CASE("EgoVehicle never reverses under braking", "[ego]") {
  EgoVehicle ego;
  VehicleState pose;
  pose.speed_mps = 1.0;
  ego.Reset(pose);
  ego.Step(-1.0, 0.0);  // -3 m/s² for 0.1 s: 1.0 -> 0.7 m/s
  CHECK(ego.State().speed_mps == Approx(0.7));
  CHECK(ego.State().center_m.x() == Approx(1.0 * 0.1 - 0.5 * 3.0 * 0.01));
  for (int i = 0; i < 20; ++i) ego.Step(-1.0, 0.0);
  CHECK(ego.State().speed_mps == 0.0);
  // Total distance is v0² / (2a) = 1/6 m, never less.
  CHECK(ego.State().center_m.x() == Approx(1.0 / 6.0));
  CHECK(ego.accel_mps2() == Approx(-3.0));
  ego.Step(-1.0, 0.5);
  CHECK(ego.State().center_m.x() == Approx(1.0 / 6.0));
  CHECK(ego.last_step_distance_m() == 0.0);
}

TEST_CASE("EgoVehicle clamps speed at max_speed_mps", "[ego]") {
  EgoOptions opt;
  opt.max_speed_mps = 10.0;
  EgoVehicle ego(opt);
  VehicleState pose;
  pose.speed_mps = 9.9;
  ego.Reset(pose);
  ego.Step(1.0, 0.0);  // 3 m/s²: reaches 10 after 1/30 s
  CHECK(ego.State().speed_mps == Approx(10.0));
  const double t1 = 0.1 / 3.0;
  CHECK(ego.last_step_distance_m() == Approx(9.9 * t1 + 1.5 * t1 * t1 + 10.0 * (0.1 - t1)));
  pose.speed_mps = 50.0;
  ego.Reset(pose);
  CHECK(ego.State().speed_mps == 10.0);
}

TEST_CASE("EgoVehicle maps and clamps actions", "[ego]") {
  EgoVehicle ego;
  auto a = ego.ToPhysical(0.5, -0.5);
  CHECK(a.accel_mps2 == Approx(1.5));
  CHECK(a.steer_rad == Approx(-0.15));
  a = ego.ToPhysical(7.0, -3.0);
  CHECK(a.accel_mps2 == Approx(3.0));
  CHECK(a.steer_rad == Approx(-0.3));
  a = ego.ToPhysical(std::nan(""), 0.0);
  CHECK(a.accel_mps2 == 0.0);
  const Eigen::Vector2d n = ego.ToNormalized({1.5, 0.3});
  CHECK(n.x() == Approx(0.5));
  CHECK(n.y() == Approx(1.0));

  VehicleState pose;
  ego.Reset(pose);
  ego.Step(2.0, -2.0);
  CHECK(ego.accel_mps2() == Approx(3.0));
  CHECK(ego.commanded_steer_rad() == Approx(-0.3));
  CHECK(ego.State().speed_mps == Approx(0.3));

  EgoOptions opt;
  opt.max_accel_mps2 = 2.0;
  opt.max_steer_rad = 0.2;
  EgoVehicle ego2(opt);
  a = ego2.ToPhysical(1.0, 1.0);
  CHECK(a.accel_mps2 == Approx(2.0));
  CHECK(a.steer_rad == Approx(0.2));
}

TEST_CASE("EgoOptions rejects bad values with ConfigError", "[ego]") {
  auto bad = [](auto mutate) {
    EgoOptions o;
    mutate(o);
    return o;
  };
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.max_accel_mps2 = 0; })), egads::ConfigError);
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.max_steer_rad = 2.0; })),
                  egads::ConfigError);
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.steer_rate_limit_radps = -1; })),
                  egads::ConfigError);
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.wheelbase_m = std::nan(""); })),
                  egads::ConfigError);
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.dt_s = 0; })), egads::ConfigError);
  CHECK_THROWS_AS(EgoVehicle(bad([](EgoOptions& o) { o.substeps = 0; })), egads::ConfigError);
  CHECK_THROWS_WITH(EgoVehicle(bad([](EgoOptions& o) { o.max_speed_mps = -2; })),
                    Catch::Contains("ego.max_speed_mps"));
  CHECK_NOTHROW(EgoVehicle(bad(
      [](EgoOptions& o) { o.steer_rate_limit_radps = std::numeric_limits<double>::infinity(); })));
}
