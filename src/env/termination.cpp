#include "egads/env/termination.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "egads/common/error.h"

namespace egads {
namespace {

// > 0; +inf allowed when allow_inf.
void RequirePositive(const std::string& key, double v, bool allow_inf) {
  if (!(v > 0.0) || (!allow_inf && !std::isfinite(v))) {
    throw ConfigError(key, FormatValue(v),
                      allow_inf ? "a number > 0 (inf to disable)" : "a finite number > 0");
  }
}

}  // namespace

std::string ToString(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kNone:
      return "none";
    case TerminationReason::kCollision:
      return "collision";
    case TerminationReason::kMaxSteps:
      return "max_steps";
    case TerminationReason::kDestination:
      return "destination";
    case TerminationReason::kOutOfLane:
      return "out_of_lane";
    case TerminationReason::kStandstill:
      return "standstill";
  }
  return "unknown";
}

TerminationReason TerminationReasonFromString(const std::string& name) {
  for (TerminationReason r : {TerminationReason::kNone, TerminationReason::kCollision,
                              TerminationReason::kMaxSteps, TerminationReason::kDestination,
                              TerminationReason::kOutOfLane, TerminationReason::kStandstill}) {
    if (ToString(r) == name) return r;
  }
  throw ConfigError("termination reason", name,
                    "one of none, collision, max_steps, destination, out_of_lane, standstill");
}

void TerminationOptions::Validate() const {
  if (max_steps < 1) {
    throw ConfigError("termination.max_steps", std::to_string(max_steps), "an integer >= 1");
  }
  RequirePositive("termination.max_lateral_offset_m", max_lateral_offset_m, true);
  RequirePositive("termination.lane_departure_offset_m", lane_departure_offset_m, true);
  RequirePositive("termination.max_out_of_lane_distance_m", max_out_of_lane_distance_m, true);
  RequirePositive("termination.standstill_speed_mps", standstill_speed_mps, false);
  RequirePositive("termination.standstill_time_s", standstill_time_s, true);
  RequirePositive("termination.dt_s", dt_s, false);
}

TerminationTracker::TerminationTracker(const TerminationOptions& options) : options_(options) {
  options_.Validate();
}

void TerminationTracker::Reset() {
  steps_ = 0;
  standstill_steps_ = 0;
  out_of_lane_distance_m_ = 0.0;
  reason_ = TerminationReason::kNone;
}

TerminationReason TerminationTracker::Update(const StepOutcome& step) {
  if (done()) return reason_;
  ++steps_;
  // NaN offsets count as out of lane (the lane could not be found).
  const double offset = std::isnan(step.lateral_offset_m) ? std::numeric_limits<double>::infinity()
                                                          : std::abs(step.lateral_offset_m);
  if (offset > options_.lane_departure_offset_m) out_of_lane_distance_m_ += step.distance_moved_m;
  standstill_steps_ = step.speed_mps < options_.standstill_speed_mps ? standstill_steps_ + 1 : 0;
  // Compare in steps with a small tolerance, so that 50 s at dt 0.1 is
  // exactly 500 steps despite rounding.
  const bool standstill =
      standstill_steps_ * options_.dt_s >= options_.standstill_time_s - 1e-9 * options_.dt_s;

  if (step.collided) {
    reason_ = TerminationReason::kCollision;
  } else if (offset > options_.max_lateral_offset_m ||
             out_of_lane_distance_m_ > options_.max_out_of_lane_distance_m) {
    reason_ = TerminationReason::kOutOfLane;
  } else if (step.reached_destination) {
    reason_ = TerminationReason::kDestination;
  } else if (standstill) {
    reason_ = TerminationReason::kStandstill;
  } else if (steps_ >= options_.max_steps) {
    reason_ = TerminationReason::kMaxSteps;
  }
  return reason_;
}

}  // namespace egads
