#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "egads/common/error.h"
#include "egads/env/termination.h"

using egads::StepOutcome;
using egads::TerminationOptions;
using egads::TerminationReason;
using egads::TerminationTracker;

namespace {

// A normal step: on the lane centre, moving at 5 m/s.
StepOutcome Driving() {
  StepOutcome s;
  s.speed_mps = 5.0;
  s.distance_moved_m = 0.5;
  return s;
}

}  // namespace

TEST_CASE("Termination reasons have names and round-trip", "[termination]") {
  CHECK(egads::ToString(TerminationReason::kNone) == "none");
  CHECK(egads::ToString(TerminationReason::kCollision) == "collision");
  CHECK(egads::ToString(TerminationReason::kMaxSteps) == "max_steps");
  CHECK(egads::ToString(TerminationReason::kDestination) == "destination");
  CHECK(egads::ToString(TerminationReason::kOutOfLane) == "out_of_lane");
  CHECK(egads::ToString(TerminationReason::kStandstill) == "standstill");
  CHECK(egads::TerminationReasonFromString("out_of_lane") == TerminationReason::kOutOfLane);
  CHECK_THROWS_AS(egads::TerminationReasonFromString("bored"), egads::ConfigError);
}

TEST_CASE("Termination on collision", "[termination]") {
  TerminationTracker t;
  CHECK(t.Update(Driving()) == TerminationReason::kNone);
  StepOutcome s = Driving();
  s.collided = true;
  CHECK(t.Update(s) == TerminationReason::kCollision);
  CHECK(t.done());
  CHECK(t.steps() == 2);
  // Sticky once ended.
  CHECK(t.Update(Driving()) == TerminationReason::kCollision);
  CHECK(t.steps() == 2);
  t.Reset();
  CHECK_FALSE(t.done());
  CHECK(t.steps() == 0);
}

TEST_CASE("Termination at max steps", "[termination]") {
  TerminationOptions opt;
  opt.max_steps = 5;
  TerminationTracker t(opt);
  for (int i = 0; i < 4; ++i) CHECK(t.Update(Driving()) == TerminationReason::kNone);
  CHECK(t.Update(Driving()) == TerminationReason::kMaxSteps);
  CHECK(TerminationTracker().options().max_steps == 500);
}

TEST_CASE("The step limit truncates an episode and every other end is terminal", "[termination]") {
  CHECK_FALSE(egads::IsTerminal(TerminationReason::kNone));
  CHECK_FALSE(egads::IsTerminal(TerminationReason::kMaxSteps));
  for (TerminationReason r : {TerminationReason::kCollision, TerminationReason::kDestination,
                              TerminationReason::kOutOfLane, TerminationReason::kStandstill})
    CHECK(egads::IsTerminal(r));
}

TEST_CASE("Termination at the destination", "[termination]") {
  TerminationTracker t;
  StepOutcome s = Driving();
  s.reached_destination = true;
  CHECK(t.Update(s) == TerminationReason::kDestination);
}

TEST_CASE("Termination out of lane beyond the offset threshold", "[termination]") {
  TerminationTracker by_default;  // the paper's cumulative rule only: 5 m off for one short step goes on
  StepOutcome far = Driving();
  far.lateral_offset_m = 5.0;
  far.distance_moved_m = 0.5;
  CHECK(by_default.Update(far) == TerminationReason::kNone);

  TerminationOptions gym_carla;  // gym-carla: end at the first 2 m
  gym_carla.max_lateral_offset_m = 2.0;
  TerminationTracker t(gym_carla);
  StepOutcome s = Driving();
  s.lateral_offset_m = -2.0;  // not beyond
  CHECK(t.Update(s) == TerminationReason::kNone);
  s.lateral_offset_m = -2.01;
  CHECK(t.Update(s) == TerminationReason::kOutOfLane);

  TerminationTracker lost(gym_carla);
  s.lateral_offset_m = std::nan("");  // no lane found
  CHECK(lost.Update(s) == TerminationReason::kOutOfLane);
}

TEST_CASE("Termination out of lane after 10 m driven off the lane centre", "[termination]") {
  TerminationTracker t;  // departure beyond 2 m, 10 m allowed
  StepOutcome s = Driving();
  s.lateral_offset_m = 1.9;  // not out of lane: nothing counts
  s.distance_moved_m = 1.0;
  CHECK(t.Update(s) == TerminationReason::kNone);
  CHECK(t.out_of_lane_distance_m() == 0.0);
  s.lateral_offset_m = 2.5;
  s.distance_moved_m = 1.0;
  for (int i = 0; i < 10; ++i) CHECK(t.Update(s) == TerminationReason::kNone);  // exactly 10 m
  CHECK(t.out_of_lane_distance_m() == Approx(10.0));
  // Back in lane: distance no longer counts, but the total is kept.
  CHECK(t.Update(Driving()) == TerminationReason::kNone);
  CHECK(t.out_of_lane_distance_m() == Approx(10.0));
  s.distance_moved_m = 0.1;
  CHECK(t.Update(s) == TerminationReason::kOutOfLane);

  // The rule can be turned off.
  TerminationOptions opt;
  opt.max_out_of_lane_distance_m = std::numeric_limits<double>::infinity();
  TerminationTracker off(opt);
  s.distance_moved_m = 5.0;
  for (int i = 0; i < 20; ++i) CHECK(off.Update(s) == TerminationReason::kNone);
}

TEST_CASE("Termination after standing still for 50 s of sim time", "[termination]") {
  StepOutcome still;  // dt 0.1 s: 50 s is 500 steps
  still.speed_mps = 0.05;
  TerminationOptions opt;
  opt.max_steps = 10000;
  TerminationTracker u(opt);
  for (int i = 0; i < 499; ++i) REQUIRE(u.Update(still) == TerminationReason::kNone);
  CHECK(u.standstill_time_s() == Approx(49.9));
  CHECK(u.Update(still) == TerminationReason::kStandstill);

  // Moving resets the count.
  TerminationTracker v(opt);
  for (int i = 0; i < 400; ++i) v.Update(still);
  v.Update(Driving());
  CHECK(v.standstill_time_s() == 0.0);
  for (int i = 0; i < 499; ++i) REQUIRE(v.Update(still) == TerminationReason::kNone);
  CHECK(v.Update(still) == TerminationReason::kStandstill);

  // Counted in sim time: with dt 0.5 s, 100 steps.
  opt.dt_s = 0.5;
  TerminationTracker w(opt);
  for (int i = 0; i < 99; ++i) REQUIRE(w.Update(still) == TerminationReason::kNone);
  CHECK(w.Update(still) == TerminationReason::kStandstill);
}

TEST_CASE("Termination priority when several rules fire at once", "[termination]") {
  TerminationOptions opt;
  opt.max_steps = 1;
  opt.standstill_time_s = 0.1;
  StepOutcome all;
  all.collided = true;
  all.lateral_offset_m = 5.0;
  all.reached_destination = true;
  all.speed_mps = 0.0;
  CHECK(TerminationTracker(opt).Update(all) == TerminationReason::kCollision);
  all.collided = false;
  opt.max_lateral_offset_m = 2.0;
  CHECK(TerminationTracker(opt).Update(all) == TerminationReason::kOutOfLane);
  all.lateral_offset_m = 0.0;
  CHECK(TerminationTracker(opt).Update(all) == TerminationReason::kDestination);
  all.reached_destination = false;
  CHECK(TerminationTracker(opt).Update(all) == TerminationReason::kStandstill);
  all.speed_mps = 3.0;
  CHECK(TerminationTracker(opt).Update(all) == TerminationReason::kMaxSteps);
}

TEST_CASE("TerminationOptions are validated", "[termination]") {
  TerminationOptions opt;
  opt.max_steps = 0;
  CHECK_THROWS_WITH(TerminationTracker(opt), Catch::Contains("termination.max_steps"));
  opt = {};
  opt.dt_s = -0.1;
  CHECK_THROWS_AS(TerminationTracker(opt), egads::ConfigError);
  opt = {};
  opt.max_lateral_offset_m = 0.0;
  CHECK_THROWS_AS(TerminationTracker(opt), egads::ConfigError);
  opt = {};
  opt.standstill_speed_mps = std::nan("");
  CHECK_THROWS_AS(TerminationTracker(opt), egads::ConfigError);
  opt = {};
  opt.standstill_time_s = std::numeric_limits<double>::infinity();
  CHECK_NOTHROW(TerminationTracker(opt));
}
