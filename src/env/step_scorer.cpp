#include "egads/env/step_scorer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "egads/common/error.h"
#include "egads/env/driving_env.h"

namespace egads {

Actuation ActuationFromMotion(const VehicleState& before, const VehicleState& after, const EgoOptions& ego) {
  const double dt = ego.dt_s;
  const double yaw_rate = std::remainder(after.yaw_rad - before.yaw_rad, 2 * M_PI) / dt;
  const double v = std::max(0.5 * (after.speed_mps + before.speed_mps), 0.1);
  Actuation a;
  a.accel_mps2 = (after.speed_mps - before.speed_mps) / dt;
  a.steer_rad = std::atan(ego.wheelbase_m * yaw_rate / v);
  a.commanded_steer_rad = a.steer_rad;
  a.action = {std::clamp(a.accel_mps2 / ego.max_accel_mps2, -1.0, 1.0),
              std::clamp(a.steer_rad / ego.max_steer_rad, -1.0, 1.0)};
  return a;
}

void SelectNearby(const std::vector<VehicleState>& all, const VehicleState& ego, double range_m,
                  double level_separation_m, std::vector<VehicleState>* out) {
  out->clear();
  for (const VehicleState& v : all)
    if ((v.center_m - ego.center_m).norm() <= range_m && std::abs(v.z_m - ego.z_m) < level_separation_m)
      out->push_back(v);
}

StepScorer::StepScorer(const RoadNetwork& roads, const EnvOptions& options)
    : roads_(roads),
      reward_options_(options.reward),
      ttc_options_(options.ttc),
      destination_tolerance_m_(options.destination_tolerance_m),
      lane_departure_m_(options.termination.lane_departure_offset_m),
      termination_(options.termination) {}

void StepScorer::SetTermination(const TerminationOptions& options) {
  termination_ = TerminationTracker(options);
  lane_departure_m_ = options.lane_departure_offset_m;
}

void StepScorer::Reset(const Route& route, const VehicleState& start) {
  EGADS_CHECK(route.polyline_m.size() >= 2, "a route needs a centre line of 2+ points");
  route_ = route;
  termination_.Reset();
  recorder_.emplace(termination_.options().max_steps, route_.length_m);
  progress_segment_ = 0;
  progress_m_ = 0.0;
  AdvanceProgress(start.center_m);
}

EpisodeRecord StepScorer::episode() const {
  EGADS_CHECK(recorder_, "no episode yet: call Reset()");
  return recorder_->Finish(termination_.reason());
}

double StepScorer::AdvanceProgress(const Eigen::Vector2d& p) {
  // Search a window ahead of the last matched segment: progress never jumps
  // to a far part of a route that passes close to itself.
  const auto& pts = route_.polyline_m;
  const int last = static_cast<int>(pts.size()) - 2;
  int best = progress_segment_;
  double best_d = std::numeric_limits<double>::max(), best_t = 0.0;
  for (int k = std::max(0, progress_segment_ - 5); k <= std::min(last, progress_segment_ + 40); ++k) {
    Eigen::Vector2d ab = pts[k + 1] - pts[k];
    double len2 = std::max(ab.squaredNorm(), 1e-12);
    double t = std::clamp((p - pts[k]).dot(ab) / len2, 0.0, 1.0);
    double d = (pts[k] + t * ab - p).squaredNorm();
    if (d < best_d) best_d = d, best = k, best_t = t;
  }
  progress_segment_ = best;
  double s = 0.0;
  for (int k = 0; k < best; ++k) s += (pts[k + 1] - pts[k]).norm();
  s += best_t * (pts[best + 1] - pts[best]).norm();
  progress_m_ = std::max(progress_m_, s);
  return progress_m_;
}

double StepScorer::LateralOffset(const VehicleState& ego) const {
  const Eigen::Vector2d r = Eigen::Vector2d::Constant(6.0);
  double best = std::numeric_limits<double>::max(), signed_best = best;
  for (int lane : roads_.LanesInBox(ego.center_m - r, ego.center_m + r)) {
    if (!route_.corridor_lane_ids.count(roads_.lane(lane).id)) continue;
    double off = roads_.ProjectOnLane(lane, ego.center_m).lateral_m;
    if (std::abs(off) < best) best = std::abs(off), signed_best = off;
  }
  if (best < std::numeric_limits<double>::max()) return signed_best;
  // Far from every corridor lane: the distance to the route's centre line,
  // signed by the side of it the ego is on (+ = left of the route direction).
  double d = std::numeric_limits<double>::max();
  for (const Eigen::Vector2d& w : route_.polyline_m) d = std::min(d, (w - ego.center_m).norm());
  const std::optional<RouteFrame> frame = RouteFrameAt(route_.polyline_m, ego.center_m);
  if (frame && (ego.center_m - route_.polyline_m[static_cast<size_t>(frame->segment)]).dot(frame->normal) < 0.0) return -d;
  return d;
}

void StepScorer::Score(const VehicleState& before, const VehicleState& after,
                       const std::vector<VehicleState>& neighbours, const Actuation& actuation, bool arrived,
                       StepResult* out) {
  EGADS_CHECK(recorder_, "call Reset() before Score()");
  StepResult& r = *out;
  r.accel_mps2 = actuation.accel_mps2;
  r.steer_rad = actuation.steer_rad;
  r.commanded_steer_rad = actuation.commanded_steer_rad;
  r.action = actuation.action;
  r.collided_with = FindCollision(after, neighbours);
  r.safety = ComputeTtc(after, neighbours, route_.polyline_m, ttc_options_);
  r.lateral_offset_m = LateralOffset(after);
  r.off_road = !roads_.OnRoad(after.center_m);
  r.route_progress_m = AdvanceProgress(after.center_m);
  const bool reached = arrived || r.route_progress_m >= route_.length_m - destination_tolerance_m_;
  std::optional<RouteFrame> frame = RouteFrameAt(route_.polyline_m, after.center_m);

  RewardInputs in;
  in.collided = r.collided_with.has_value();
  in.speed_mps = after.speed_mps;
  in.v_lon_mps = frame ? LongitudinalSpeed(after, frame->tangent) : after.speed_mps;
  in.lateral_offset_m = r.lateral_offset_m;
  in.actual_steer_rad = r.steer_rad;
  in.commanded_steer_rad = r.commanded_steer_rad;
  in.front_ttc_penalty = r.safety.front_penalty;
  in.lateral_ttc_penalty = r.safety.lateral_penalty;
  r.reward = ComputeReward(in, reward_options_);

  const double moved = (after.center_m - before.center_m).norm();
  r.reason = termination_.Update({.collided = in.collided,
                                  .lateral_offset_m = r.lateral_offset_m,
                                  .distance_moved_m = moved,
                                  .speed_mps = after.speed_mps,
                                  .reached_destination = reached});
  r.done = r.reason != TerminationReason::kNone;
  recorder_->AddStep({.reward = r.reward,
                      .distance_m = moved,
                      .collided = in.collided,
                      // The incident is leaving the lane; the episode may go on (cumulative rule).
                      .out_of_lane = std::abs(r.lateral_offset_m) > lane_departure_m_,
                      .route_progress_m = r.route_progress_m});
}

}  // namespace egads
