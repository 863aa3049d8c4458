// Episode records and the paper's evaluation metrics (appendix A.5): OR, ER,
// ASD, AR, DS, plus route completion, collision rate and how episodes ended.
//
//   egads::EpisodeRecorder rec(/*max_steps=*/500, /*route_length_m=*/route_len);
//   ...each step:
//   rec.AddStep({.reward = r, .distance_m = ego.last_step_distance_m(),
//                .collided = hit.has_value(), .out_of_lane = std::abs(offset) > 2.0,
//                .route_progress_m = progress});
//   ...at the end:
//   egads::EpisodeRecord ep = rec.Finish(tracker.reason());
//   episodes.push_back(ep);
//   egads::Summary s = egads::Summarize(episodes);
//   std::cout << egads::FormatSummaryTable({{"town04", s}});
//   out["town04"] = s.ToJson();
//
// Definitions (the paper's formulas leave the step counts and the "safe"
// distance open; this is what we compute):
//   OR  = episodes that ended off-road (termination kOutOfLane) / episodes
//   ER  = Σ completed steps / Σ max_steps, where an episode's completed steps
//         are the steps it survived, and an episode that reached its
//         destination counts as fully completed (max_steps): ending early
//         by arriving is success, not failure.
//   ASD = mean safe distance; an episode's safe distance is the distance
//         driven up to and including the step of its first incident
//         (collision or off-road), or all of it when there was none.
//   AR  = mean episode return of f1 (the paper reports f1 for every method)
//   DS  = ER × AR
//   route_completion = mean of progress along the route / route length,
//         clamped to [0, 1] (1 when the destination was reached)
//   collision_rate   = episodes with a collision / episodes
//   stuck_rate       = episodes ended by standstill or the step limit / episodes
//   destination_rate = episodes that reached their destination / episodes
// Over zero episodes every metric is 0.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "egads/env/reward.h"
#include "egads/env/termination.h"

namespace egads {

struct EpisodeRecord {
  int steps = 0;
  int max_steps = 500;
  double return_f1 = 0.0;
  double return_f2 = 0.0;
  double distance_m = 0.0;
  double safe_distance_m = 0.0;  // distance until the first incident
  double route_length_m = 0.0;
  double route_completion = 0.0;  // in [0, 1]
  bool collided = false;
  bool off_road = false;  // ended off-road
  TerminationReason termination = TerminationReason::kNone;
  bool reached_destination = false;
  RewardTerms reward_terms;  // every reward term summed over the episode

  // Keys are the field names; termination as ToString; "reward_terms" is
  // RewardTerms::ToJson of the per-term sums (why the return was what it was).
  nlohmann::json ToJson() const;
};

// One step as the recorder needs it.
struct StepRecord {
  RewardTerms reward;  // f1 and f2 are reward.f1 and reward.f2
  double distance_m = 0.0;  // driven in this step
  bool collided = false;
  bool out_of_lane = false;       // an out-of-lane incident this step (beyond the lane-departure offset)
  double route_progress_m = 0.0;  // distance covered along the route so far
};

// Accumulates the steps of one episode into an EpisodeRecord.
class EpisodeRecorder {
 public:
  EpisodeRecorder(int max_steps, double route_length_m);

  void AddStep(const StepRecord& step);
  // Closes the episode. off_road = (reason == kOutOfLane); collided when any
  // step collided or reason == kCollision; reached_destination when reason
  // == kDestination.
  EpisodeRecord Finish(TerminationReason reason) const;

  int steps() const { return record_.steps; }

 private:
  EpisodeRecord record_;
  bool incident_ = false;
  double progress_m_ = 0.0;
};

struct Summary {
  int episodes = 0;
  double off_road_rate = 0.0;        // OR
  double completion_rate = 0.0;      // ER
  double avg_safe_distance_m = 0.0;  // ASD
  double avg_return = 0.0;           // AR (f1)
  double driving_score = 0.0;        // DS = ER × AR
  double avg_return_f2 = 0.0;
  double route_completion = 0.0;
  double collision_rate = 0.0;
  // How the episodes ended, beside OR and collisions: a policy that keeps its
  // lane by standing still has a low OR and a high stuck rate.
  double stuck_rate = 0.0;        // ended by standstill or the step limit
  double destination_rate = 0.0;  // reached the destination

  // Keys "OR", "ER", "ASD", "AR", "DS", "route_completion",
  // "collision_rate", "episodes", "AR_f2", "stuck_rate" and
  // "destination_rate". FromJson reads a summary written before the last two
  // existed with them NaN (unknown).
  nlohmann::json ToJson() const;
  // The inverse of ToJson (a summary another process wrote).
  static Summary FromJson(const nlohmann::json& j);
};

Summary Summarize(const std::vector<EpisodeRecord>& episodes);

// What training keeps its best checkpoint by: ASD × (1 − OR) × (1 − collision
// rate), metres driven safely, discounted by how often the episodes ended
// in an incident. A policy that stands still scores 0 however safe it is,
// one that drives far and leaves the lane in half the episodes half its ASD.
double SafeDrivingScore(const Summary& s);

// summary[key] for the shares a summary may lack (stuck_rate,
// destination_rate: summaries written before them), NaN when absent or null.
double OptionalShare(const nlohmann::json& summary, const char* key);
// "0.25", or "—" for NaN (unknown).
std::string FormatShare(double share);

// A Markdown table, one row per (name, summary), in the given order:
// | name | episodes | OR | ER | ASD (m) | AR | DS | route completion | collision rate | stuck | destination |
std::string FormatSummaryTable(const std::vector<std::pair<std::string, Summary>>& rows);

// One line for progress output: "ASD 123.4 m, DS 567.8, AR 9.0, OR 0.10,
// collisions 0.05, stuck 0.00, destination 0.60, route 80%".
std::string FormatSummaryLine(const Summary& s);

}  // namespace egads
