// When an episode ends, and why. One tracker per episode, fed once per step.
//
//   egads::TerminationTracker done(egads::TerminationOptions{.max_steps = 500});
//   done.Reset();
//   ...each step:
//   egads::TerminationReason why = done.Update({
//       .collided = collision.has_value(),
//       .lateral_offset_m = lane_hit.lateral_m,    // from the route lane; inf if none
//       .distance_moved_m = ego.last_step_distance_m(),
//       .speed_mps = ego.State().speed_mps,
//       .reached_destination = route_done});
//   if (why != egads::TerminationReason::kNone) info["termination"] = egads::ToString(why);
//
// Rules (paper, "Measure Driving Performance Metrics", and gym-carla):
//   kCollision    the step collided.
//   kOutOfLane    the distance driven while |lateral offset| >
//                 lane_departure_offset_m (2 m, gym-carla's out_lane_thres)
//                 has added up to more than max_out_of_lane_distance_m (10 m:
//                 the paper's "cumulative lateral deviation", as the EGADS
//                 code implements it), or |lateral offset| >
//                 max_lateral_offset_m (off by default; gym-carla ends at
//                 the first 2 m, which leaves no room to learn recovering).
//                 Setting a limit to +inf turns that rule off.
//   kDestination  the caller says the destination is reached.
//   kStandstill   speed < standstill_speed_mps (0.1) for standstill_time_s
//                 (50 s) of consecutive simulated time (steps × dt_s).
//   kMaxSteps     max_steps (500) steps taken.
// When several hold on the same step the first in this list wins: incidents
// (collision, then out of lane) before success (destination), success before
// the timeouts (standstill, then max steps).
#pragma once

#include <limits>
#include <string>

namespace egads {

enum class TerminationReason {
  kNone,
  kCollision,
  kMaxSteps,
  kDestination,
  kOutOfLane,
  kStandstill
};

// "none", "collision", "max_steps", "destination", "out_of_lane", "standstill".
std::string ToString(TerminationReason reason);
// Inverse of ToString; throws ConfigError on an unknown name.
TerminationReason TerminationReasonFromString(const std::string& name);

// Whether an episode that ended for `reason` ended in a terminal state. The
// step limit truncates an episode: its last state is not terminal for value
// learning, and neither is a state where nothing ended.
constexpr bool IsTerminal(TerminationReason reason) {
  return reason != TerminationReason::kNone && reason != TerminationReason::kMaxSteps;
}

struct TerminationOptions {
  int max_steps = 500;
  double max_lateral_offset_m = std::numeric_limits<double>::infinity();  // end at once beyond this; +inf = off
  double lane_departure_offset_m = 2.0;  // beyond this, driven distance counts as out of lane
  double max_out_of_lane_distance_m =
      10.0;  // end once more than this was driven out of lane; +inf = off
  double standstill_speed_mps = 0.1;
  double standstill_time_s = 50.0;  // +inf = off
  double dt_s = 0.1;

  // Throws ConfigError naming "termination.<field>".
  void Validate() const;
};

// What happened in one step.
struct StepOutcome {
  bool collided = false;
  double lateral_offset_m = 0.0;  // signed or not; its magnitude is used
  double distance_moved_m = 0.0;  // path length driven in this step
  double speed_mps = 0.0;         // at the end of the step
  bool reached_destination = false;
};

class TerminationTracker {
 public:
  explicit TerminationTracker(const TerminationOptions& options = {});  // validates options

  void Reset();
  // Records one step; returns why the episode ends now, or kNone. Once it
  // has ended, further calls return the same reason without counting.
  TerminationReason Update(const StepOutcome& step);

  int steps() const { return steps_; }
  double out_of_lane_distance_m() const { return out_of_lane_distance_m_; }
  double standstill_time_s() const { return standstill_steps_ * options_.dt_s; }
  TerminationReason reason() const { return reason_; }
  bool done() const { return reason_ != TerminationReason::kNone; }
  const TerminationOptions& options() const { return options_; }

 private:
  TerminationOptions options_;
  int steps_ = 0;
  int standstill_steps_ = 0;
  double out_of_lane_distance_m_ = 0.0;
  TerminationReason reason_ = TerminationReason::kNone;
};

}  // namespace egads
