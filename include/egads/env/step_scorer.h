// What one step of driving earned: collision, TTCs, lateral offset, route
// progress, every reward term of f1/f2 and whether the episode ends. The
// environment scores its own steps with it, and the demo converter scores
// recorded (FCD) steps with the same code, so a dataset's rewards and flags
// are the ones the agent would have seen.
//
//   egads::StepScorer scorer(roads, env_options);
//   scorer.Reset(route);                      // the episode's route
//   scorer.Start(ego_state);                  // where the ego starts
//   egads::StepResult r;
//   scorer.Score(before, after, neighbours, egads::Actuation{...}, /*arrived=*/false, &r);
//   if (r.done) ... scorer.episode() ...
#pragma once

#include <optional>
#include <vector>

#include "egads/env/metrics.h"
#include "egads/env/reward.h"
#include "egads/env/termination.h"
#include "egads/sense/rasterizer.h"
#include "egads/sense/safety.h"
#include "egads/sim/ego_vehicle.h"
#include "egads/sim/road_network.h"
#include "egads/sim/route_planner.h"

namespace egads {

struct EnvOptions;

struct StepResult {
  const Observation* obs = nullptr;  // images of this step (empty when no types were asked)
  RewardTerms reward;                // every term of f1 and f2
  SafetyResult safety;
  bool done = false;
  TerminationReason reason = TerminationReason::kNone;
  std::optional<std::string> collided_with;
  double lateral_offset_m = 0.0;     // from the nearest route lane, signed (+ = left)
  bool off_road = false;             // the ego's centre is off every drivable lane (not the lane rule)
  double route_progress_m = 0.0;
  double accel_mps2 = 0.0;           // applied this step
  double steer_rad = 0.0;            // actual steer
  double commanded_steer_rad = 0.0;
  Eigen::Vector2d action = Eigen::Vector2d::Zero();  // normalized action taken, in [-1, 1]^2
};

// Whether this step ended the episode in a terminal state (not by the step limit).
inline bool IsTerminal(const StepResult& r) { return r.done && IsTerminal(r.reason); }

// How the ego was actuated in a step.
struct Actuation {
  double accel_mps2 = 0.0;
  double steer_rad = 0.0;            // actual steer
  double commanded_steer_rad = 0.0;
  Eigen::Vector2d action = Eigen::Vector2d::Zero();  // normalized, in [-1, 1]^2
};

// The actuation that explains a move from `before` to `after` in dt_s under
// the bicycle model (accel from the speed change, steer from the yaw rate):
// how the environment reports what SUMO's expert did.
Actuation ActuationFromMotion(const VehicleState& before, const VehicleState& after, const EgoOptions& ego);

// Vehicles of `all` within `range_m` of `ego` and on its level (a car on a
// bridge above or in a tunnel below crosses the ego's path in plan view
// only), into *out (cleared first).
void SelectNearby(const std::vector<VehicleState>& all, const VehicleState& ego, double range_m,
                  double level_separation_m, std::vector<VehicleState>* out);

class StepScorer {
 public:
  // Keeps references to `roads`; copies the options it needs.
  StepScorer(const RoadNetwork& roads, const EnvOptions& options);

  // A new episode on `route`, starting at `start`.
  void Reset(const Route& route, const VehicleState& start);
  // The termination rule of the episodes from the next Reset on (validated).
  void SetTermination(const TerminationOptions& options);
  // Scores the step from `before` to `after`; `arrived` = SUMO took the
  // ego out at the end of its route. Fills every field of *r but obs.
  void Score(const VehicleState& before, const VehicleState& after, const std::vector<VehicleState>& neighbours,
             const Actuation& actuation, bool arrived, StepResult* r);

  bool done() const { return termination_.done(); }
  TerminationReason reason() const { return termination_.reason(); }
  int steps() const { return termination_.steps(); }
  // Distance driven out of lane so far this episode (what the out-of-lane
  // termination counts).
  double out_of_lane_distance_m() const { return termination_.out_of_lane_distance_m(); }
  bool started() const { return recorder_.has_value(); }
  EpisodeRecord episode() const;
  const Route& route() const { return route_; }
  // Signed distance to the nearest lane of the route corridor (+ = left of
  // that lane); far from all of them (none within 6 m), the distance to the
  // route's centre line, signed by the side of the route the ego is on.
  double LateralOffset(const VehicleState& ego) const;

 private:
  double AdvanceProgress(const Eigen::Vector2d& p);

  const RoadNetwork& roads_;
  RewardOptions reward_options_;
  TtcOptions ttc_options_;
  double destination_tolerance_m_;
  double lane_departure_m_;
  TerminationTracker termination_;
  Route route_;
  std::optional<EpisodeRecorder> recorder_;
  int progress_segment_ = 0;
  double progress_m_ = 0.0;
};

}  // namespace egads
