// Fitting EgoVehicle actions to recorded trajectories (demo/action_fit.h):
// the internal step against EgoVehicle, the replay, accuracy on the model's
// own trajectories (clean and noisy) and on SUMO-like paths, and input errors.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "egads/common/error.h"
#include "egads/demo/action_fit.h"
#include "egads/sim/ego_vehicle.h"

using egads::EgoOptions;
using egads::EgoVehicle;
using egads::VehicleState;
using egads::demo::ActionFit;
using egads::demo::FitActions;
using egads::demo::FitOptions;
using egads::demo::ReplayActions;

namespace {

// Smooth random actions: a few sinusoids per channel, clamped to [-1, 1].
std::vector<Eigen::Vector2d> SmoothActions(int n, double dt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  struct Wave {
    double freq_hz, phase;
  };
  std::vector<Wave> accel, steer;
  for (int k = 0; k < 3; ++k) {
    accel.push_back({0.05 + 0.3 * uniform(rng), 2 * M_PI * uniform(rng)});
    steer.push_back({0.05 + 0.4 * uniform(rng), 2 * M_PI * uniform(rng)});
  }
  std::vector<Eigen::Vector2d> u(n);
  for (int t = 0; t < n; ++t) {
    double a = 0, s = 0;
    for (const Wave& w : accel) a += 0.25 * std::sin(2 * M_PI * w.freq_hz * t * dt + w.phase);
    for (const Wave& w : steer) s += 0.35 * std::sin(2 * M_PI * w.freq_hz * t * dt + w.phase);
    u[t] = {std::clamp(a, -1.0, 1.0), std::clamp(s, -1.0, 1.0)};
  }
  return u;
}

// Up to 2 cm per axis on positions, up to 5 mrad on headings, 2 cm/s on speeds.
std::vector<VehicleState> AddNoise(std::vector<VehicleState> states, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (VehicleState& s : states) {
    s.center_m += Eigen::Vector2d(noise(rng), noise(rng));
    s.yaw_rad += 0.25 * noise(rng);
    s.speed_mps = std::max(0.0, s.speed_mps + noise(rng));
  }
  return states;
}

// A SUMO-like drive not produced by our model: the box centre runs along
// 40 m east, a 90-degree left arc of radius 10 m, then north, with the
// heading equal to the path tangent. speed(t, s) gives the speed at time t
// and arc length s; positions are integrated finely, then sampled every dt.
std::vector<VehicleState> SumoLikeTurn(int n, double dt,
                                       const std::function<double(double, double)>& speed) {
  const double straight = 40.0, radius = 10.0, arc = radius * M_PI / 2;
  const Eigen::Vector2d origin(812.5, -1430.0);  // network coordinates
  auto pose = [&](double s, VehicleState* st) {
    if (s <= straight) {
      st->center_m = origin + Eigen::Vector2d(s, 0);
      st->yaw_rad = 0;
    } else if (s <= straight + arc) {
      const double th = (s - straight) / radius;
      st->center_m = origin + Eigen::Vector2d(straight + radius * std::sin(th),
                                              radius - radius * std::cos(th));
      st->yaw_rad = th;
    } else {
      st->center_m = origin + Eigen::Vector2d(straight + radius, radius + s - straight - arc);
      st->yaw_rad = M_PI / 2;
    }
  };
  std::vector<VehicleState> out;
  double s = 0, t = 0;
  const int fine = 100;
  const double h = dt / fine;
  for (int i = 0; i <= n; ++i) {
    VehicleState st;
    pose(s, &st);
    st.speed_mps = speed(t, s);
    out.push_back(st);
    for (int k = 0; k < fine; ++k) {
      const double v0 = speed(t, s), v1 = speed(t + h, s + v0 * h);
      s += 0.5 * (v0 + v1) * h;
      t += h;
    }
  }
  return out;
}

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

double RmsDistance(const std::vector<VehicleState>& a, const std::vector<VehicleState>& b) {
  double sum = 0;
  for (size_t t = 0; t < a.size(); ++t) sum += (a[t].center_m - b[t].center_m).squaredNorm();
  return std::sqrt(sum / a.size());
}

ActionFit TimedFit(const char* name, const std::vector<VehicleState>& states, const EgoOptions& ego,
                   const FitOptions& options = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  ActionFit fit = FitActions(states, ego, options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int n = static_cast<int>(states.size()) - 1;
  std::printf(
      "action fit %-28s N=%3d  RMS %.4f m  max %.4f m  heading RMS %.4f rad  "
      "%4d iterations  %.0f ms (%.2f ms/step)\n",
      name, n, fit.rms_position_m, fit.max_position_m, fit.rms_heading_rad, fit.iterations, 1e3 * s,
      1e3 * s / n);
  return fit;
}

void CheckShape(const ActionFit& fit, size_t states) {
  REQUIRE(fit.actions.size() == states - 1);
  REQUIRE(fit.fitted.size() == states);
  REQUIRE(fit.position_error_m.size() == states);
  for (const Eigen::Vector2d& a : fit.actions) {
    CHECK(a.allFinite());
    CHECK(a.cwiseAbs().maxCoeff() <= 1.0);
  }
}

}  // namespace

TEST_CASE("StepBicycle is EgoVehicle::Step from any reachable state", "[action_fit]") {
  EgoOptions fast;
  fast.steer_rate_limit_radps = std::numeric_limits<double>::infinity();
  EgoOptions coarse;
  coarse.substeps = 1;
  coarse.steer_rate_limit_radps = 0.5;
  for (const EgoOptions& ego : {EgoOptions{}, fast, coarse}) {
    EgoVehicle car(ego);
    car.Reset({.center_m = {-250.0, 40.0}, .yaw_rad = 3.0, .speed_mps = 4.0});
    egads::demo::detail::BicycleState s{
        .rear_m = car.rear_axle_m(), .yaw_rad = 3.0, .speed_mps = 4.0};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> action(-1.3, 1.3);  // some beyond the clamp
    for (int t = 0; t < 600; ++t) {
      Eigen::Vector2d u(action(rng), action(rng));
      if (t % 97 == 0) u.y() = std::nan("");
      car.Step(u.x(), u.y());
      s = egads::demo::detail::StepBicycle(s, u, ego);
      REQUIRE((s.rear_m - car.rear_axle_m()).norm() < 1e-9);
      REQUIRE(std::abs(std::remainder(s.yaw_rad - car.State().yaw_rad, 2 * M_PI)) < 1e-12);
      REQUIRE(s.speed_mps == Approx(car.State().speed_mps).margin(1e-12));
      REQUIRE(s.steer_rad == Approx(car.actual_steer_rad()).margin(1e-12));
    }
  }
}

TEST_CASE("ReplayActions drives EgoVehicle from the start state", "[action_fit]") {
  EgoOptions ego;
  const VehicleState start{.center_m = {3, 4}, .yaw_rad = 0.5, .speed_mps = 6};
  const std::vector<Eigen::Vector2d> u = SmoothActions(30, ego.dt_s, 3);
  const std::vector<VehicleState> replay = ReplayActions(start, u, ego);
  REQUIRE(replay.size() == 31);
  CHECK((replay[0].center_m - start.center_m).norm() < 1e-12);
  EgoVehicle car(ego);
  car.Reset(start);
  for (size_t t = 0; t < u.size(); ++t) {
    car.Step(u[t].x(), u[t].y());
    CHECK((replay[t + 1].center_m - car.State().center_m).norm() == 0.0);
  }
  CHECK(ReplayActions(start, {}, ego).size() == 1);
}

TEST_CASE("FitActions reproduces the model's own trajectory", "[action_fit]") {
  EgoOptions ego;
  const std::vector<Eigen::Vector2d> u = SmoothActions(400, ego.dt_s, 11);
  const std::vector<VehicleState> rec =
      ReplayActions({.center_m = {-3100, 820}, .yaw_rad = -2.0, .speed_mps = 7.0}, u, ego);
  const ActionFit fit = TimedFit("own, clean", rec, ego);
  CheckShape(fit, rec.size());
  CHECK(fit.rms_position_m < 0.01);
  CHECK(fit.max_position_m < 0.03);
  CHECK(fit.rms_heading_rad < 0.005);
  CHECK(fit.rms_speed_mps < 0.01);
  // What is reported is the replay through EgoVehicle itself.
  const std::vector<VehicleState> replay = ReplayActions(rec[0], fit.actions, ego);
  CHECK(RmsDistance(replay, fit.fitted) == 0.0);
  CHECK(fit.position_error_m[0] < 1e-9);
}

TEST_CASE("FitActions copes with 2 cm position noise over 500 steps", "[action_fit]") {
  EgoOptions ego;
  const std::vector<Eigen::Vector2d> u = SmoothActions(500, ego.dt_s, 5);
  const std::vector<VehicleState> truth =
      ReplayActions({.center_m = {150, 2200}, .yaw_rad = 1.0, .speed_mps = 9.0}, u, ego);
  const std::vector<VehicleState> rec = AddNoise(truth, 17);
  const auto t0 = std::chrono::steady_clock::now();
  const ActionFit fit = TimedFit("own, 2 cm noise", rec, ego);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CheckShape(fit, rec.size());
  CHECK(fit.rms_position_m < 0.05);  // mostly the noise itself (~1.2 cm RMS per axis)
  CHECK(fit.max_position_m < 0.10);
  CHECK(RmsDistance(fit.fitted, truth) < 0.03);
  CHECK(seconds < 2.0);
}

TEST_CASE("FitActions follows a SUMO-like junction turn", "[action_fit]") {
  EgoOptions ego;
  // 10 m/s, slowing to 6 m/s for the arc, back to 10 m/s after it.
  const double arc_end = 40.0 + 10.0 * M_PI / 2;
  const std::vector<VehicleState> rec = SumoLikeTurn(200, ego.dt_s, [&](double, double s) {
    return 10.0 - 4.0 * SmoothStep((s - 5.0) / 30.0) + 4.0 * SmoothStep((s - arc_end) / 30.0);
  });
  const ActionFit fit = TimedFit("SUMO-like turn", rec, ego);
  CheckShape(fit, rec.size());
  CHECK(fit.rms_position_m < 0.05);
  CHECK(fit.max_position_m < 0.15);
  CHECK(fit.rms_speed_mps < 0.1);

  // The recorded heading is the path tangent, the body of a turning bicycle
  // is not: weighting headings less buys position accuracy.
  FitOptions position_first;
  position_first.heading_weight = 0.2;
  const ActionFit loose = TimedFit("SUMO-like turn, heading 0.2", rec, ego, position_first);
  CHECK(loose.rms_position_m < 0.01);
  CHECK(loose.max_position_m < 0.03);
}

TEST_CASE("FitActions follows a stop at a light before a turn", "[action_fit]") {
  EgoOptions ego;
  // 8 m/s, brakes to a stop within 7 s, waits 3 s, pulls away through the arc.
  const std::vector<VehicleState> rec = SumoLikeTurn(250, ego.dt_s, [](double t, double) {
    if (t < 8.0) return 8.0 * (1.0 - SmoothStep(t / 7.0));
    if (t < 11.0) return 0.0;
    return 6.0 * SmoothStep((t - 11.0) / 4.0);
  });
  const ActionFit fit = TimedFit("SUMO-like stop + turn", rec, ego);
  CheckShape(fit, rec.size());
  CHECK(fit.rms_position_m < 0.05);
  CHECK(fit.max_position_m < 0.15);
  for (int t = 80; t < 110; ++t) CHECK(fit.fitted[t].speed_mps < 0.05);  // waits at the light
}

TEST_CASE("FitActions fits a single step", "[action_fit]") {
  EgoOptions ego;
  const std::vector<VehicleState> rec =
      ReplayActions({.center_m = {1, 2}, .yaw_rad = 0.1, .speed_mps = 5.0}, {{0.4, 0.3}}, ego);
  const ActionFit fit = FitActions(rec, ego);
  CheckShape(fit, 2);
  CHECK(fit.max_position_m < 0.01);
}

TEST_CASE("FitActions rejects bad input", "[action_fit]") {
  EgoOptions ego;
  const VehicleState ok{.center_m = {0, 0}, .yaw_rad = 0, .speed_mps = 5};
  CHECK_THROWS_AS(FitActions({}, ego), std::invalid_argument);
  CHECK_THROWS_AS(FitActions({ok}, ego), std::invalid_argument);

  VehicleState bad = ok;
  bad.center_m.x() = std::nan("");
  CHECK_THROWS_AS(FitActions({ok, bad}, ego), std::invalid_argument);
  bad = ok;
  bad.yaw_rad = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(FitActions({ok, ok, bad}, ego), std::invalid_argument);
  bad = ok;
  bad.speed_mps = std::nan("");
  CHECK_THROWS_WITH(FitActions({bad, ok}, ego), Catch::Contains("state 0"));

  const VehicleState next{.center_m = {0.5, 0}, .yaw_rad = 0, .speed_mps = 5};
  FitOptions options;
  options.position_weight = 0.0;
  CHECK_THROWS_AS(FitActions({ok, next}, ego, options), egads::ConfigError);
  options = {};
  options.smoothness_weight = -1.0;
  CHECK_THROWS_WITH(FitActions({ok, next}, ego, options), Catch::Contains("fit.smoothness_weight"));
  options = {};
  options.max_iterations = 0;
  CHECK_THROWS_AS(FitActions({ok, next}, ego, options), egads::ConfigError);
  EgoOptions bad_ego;
  bad_ego.dt_s = 0.0;
  CHECK_THROWS_AS(FitActions({ok, next}, bad_ego), egads::ConfigError);
}
