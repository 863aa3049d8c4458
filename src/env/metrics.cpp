#include "egads/env/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "egads/common/error.h"

namespace egads {

nlohmann::json EpisodeRecord::ToJson() const {
  return {{"steps", steps},
          {"max_steps", max_steps},
          {"return_f1", return_f1},
          {"return_f2", return_f2},
          {"distance_m", distance_m},
          {"safe_distance_m", safe_distance_m},
          {"route_length_m", route_length_m},
          {"route_completion", route_completion},
          {"collided", collided},
          {"off_road", off_road},
          {"termination", ToString(termination)},
          {"reached_destination", reached_destination},
          {"reward_terms", reward_terms.ToJson()}};
}

EpisodeRecorder::EpisodeRecorder(int max_steps, double route_length_m) {
  EGADS_CHECK(max_steps >= 1, "max_steps must be >= 1, got " << max_steps);
  EGADS_CHECK(route_length_m >= 0.0, "route_length_m must be >= 0, got " << route_length_m);
  record_.max_steps = max_steps;
  record_.route_length_m = route_length_m;
}

void EpisodeRecorder::AddStep(const StepRecord& step) {
  ++record_.steps;
  record_.return_f1 += step.reward.f1;
  record_.return_f2 += step.reward.f2;
  record_.reward_terms += step.reward;
  record_.distance_m += step.distance_m;
  if (!incident_) record_.safe_distance_m += step.distance_m;
  if (step.collided || step.out_of_lane) incident_ = true;
  if (step.collided) record_.collided = true;
  progress_m_ = step.route_progress_m;
}

EpisodeRecord EpisodeRecorder::Finish(TerminationReason reason) const {
  EpisodeRecord r = record_;
  r.termination = reason;
  r.off_road = reason == TerminationReason::kOutOfLane;
  r.collided = r.collided || reason == TerminationReason::kCollision;
  r.reached_destination = reason == TerminationReason::kDestination;
  if (r.reached_destination) {
    r.route_completion = 1.0;
  } else if (r.route_length_m > 0.0) {
    r.route_completion = std::clamp(progress_m_ / r.route_length_m, 0.0, 1.0);
  }
  return r;
}

nlohmann::json Summary::ToJson() const {
  return {{"OR", off_road_rate},
          {"ER", completion_rate},
          {"ASD", avg_safe_distance_m},
          {"AR", avg_return},
          {"DS", driving_score},
          {"AR_f2", avg_return_f2},
          {"route_completion", route_completion},
          {"collision_rate", collision_rate},
          {"stuck_rate", stuck_rate},
          {"destination_rate", destination_rate},
          {"episodes", episodes}};
}

Summary Summary::FromJson(const nlohmann::json& j) {
  Summary s;
  s.off_road_rate = j.at("OR").get<double>();
  s.completion_rate = j.at("ER").get<double>();
  s.avg_safe_distance_m = j.at("ASD").get<double>();
  s.avg_return = j.at("AR").get<double>();
  s.driving_score = j.at("DS").get<double>();
  s.avg_return_f2 = j.at("AR_f2").get<double>();
  s.route_completion = j.at("route_completion").get<double>();
  s.collision_rate = j.at("collision_rate").get<double>();
  s.episodes = j.at("episodes").get<int>();
  s.stuck_rate = OptionalShare(j, "stuck_rate");
  s.destination_rate = OptionalShare(j, "destination_rate");
  return s;
}

double OptionalShare(const nlohmann::json& summary, const char* key) {
  const bool unknown = !summary.contains(key) || summary.at(key).is_null();  // NaN is written as null
  return unknown ? std::numeric_limits<double>::quiet_NaN() : summary.at(key).get<double>();
}

double SafeDrivingScore(const Summary& s) {
  return s.avg_safe_distance_m * (1.0 - s.off_road_rate) * (1.0 - s.collision_rate);
}

std::string FormatShare(double share) { return std::isnan(share) ? std::string("—") : FormatFixed(share, 2); }

Summary Summarize(const std::vector<EpisodeRecord>& episodes) {
  Summary s;
  s.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) return s;
  double completed = 0.0, total = 0.0;
  int off_road = 0, collided = 0, stuck = 0, arrived = 0;
  for (const EpisodeRecord& e : episodes) {
    stuck += e.termination == TerminationReason::kStandstill || e.termination == TerminationReason::kMaxSteps ? 1 : 0;
    arrived += e.reached_destination ? 1 : 0;
    completed += e.reached_destination ? e.max_steps : std::min(e.steps, e.max_steps);
    total += e.max_steps;
    off_road += e.off_road ? 1 : 0;
    collided += e.collided ? 1 : 0;
    s.avg_safe_distance_m += e.safe_distance_m;
    s.avg_return += e.return_f1;
    s.avg_return_f2 += e.return_f2;
    s.route_completion += e.route_completion;
  }
  const double n = s.episodes;
  s.off_road_rate = off_road / n;
  s.collision_rate = collided / n;
  s.stuck_rate = stuck / n;
  s.destination_rate = arrived / n;
  s.completion_rate = total > 0.0 ? completed / total : 0.0;
  s.avg_safe_distance_m /= n;
  s.avg_return /= n;
  s.avg_return_f2 /= n;
  s.route_completion /= n;
  s.driving_score = s.completion_rate * s.avg_return;
  return s;
}

std::string FormatSummaryLine(const Summary& s) {
  char line[200];
  std::snprintf(line, sizeof line,
                "ASD %.1f m, DS %.1f, AR %.1f, OR %.2f, collisions %.2f, stuck %.2f, destination %.2f, route %.0f%%",
                s.avg_safe_distance_m, s.driving_score, s.avg_return, s.off_road_rate, s.collision_rate, s.stuck_rate,
                s.destination_rate, 100 * s.route_completion);
  return line;
}

std::string FormatSummaryTable(const std::vector<std::pair<std::string, Summary>>& rows) {
  std::ostringstream os;
  os << "| name | episodes | OR | ER | ASD (m) | AR | DS | route completion | collision rate | stuck | destination |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[256];
  for (const auto& [name, s] : rows) {
    std::snprintf(buf, sizeof(buf), " | %d | %.3f | %.3f | %.1f | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f |\n",
                  s.episodes, s.off_road_rate, s.completion_rate, s.avg_safe_distance_m, s.avg_return,
                  s.driving_score, s.route_completion, s.collision_rate, s.stuck_rate, s.destination_rate);
    std::string cell;
    for (char ch : name) {
      if (ch == '|') cell += '\\';  // keep the table's columns intact
      cell += ch;
    }
    os << "| " << cell << buf;
  }
  return os.str();
}

}  // namespace egads
