#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "egads/env/metrics.h"

using egads::EpisodeRecord;
using egads::EpisodeRecorder;
using egads::StepRecord;
using egads::Summary;
using egads::TerminationReason;

namespace {

egads::RewardTerms Terms(double f1, double f2) {
  egads::RewardTerms t;
  t.f1 = f1;
  t.f2 = f2;
  return t;
}

EpisodeRecord Episode(int steps, int max_steps, double f1, double safe_m, double completion,
                      TerminationReason why) {
  EpisodeRecord e;
  e.steps = steps;
  e.max_steps = max_steps;
  e.return_f1 = f1;
  e.return_f2 = f1 - 10.0;
  e.safe_distance_m = safe_m;
  e.distance_m = safe_m + 1.0;
  e.route_completion = completion;
  e.termination = why;
  e.collided = why == TerminationReason::kCollision;
  e.off_road = why == TerminationReason::kOutOfLane;
  e.reached_destination = why == TerminationReason::kDestination;
  return e;
}

}  // namespace

TEST_CASE("EpisodeRecorder sums returns and distance until the first incident", "[metrics]") {
  EpisodeRecorder rec(/*max_steps=*/100, /*route_length_m=*/200.0);
  rec.AddStep({.reward = Terms(1.0, 0.5), .distance_m = 10.0, .route_progress_m = 10.0});
  rec.AddStep(
      {.reward = Terms(2.0, 1.5), .distance_m = 10.0, .out_of_lane = true, .route_progress_m = 18.0});
  rec.AddStep({.reward = Terms(-1.0, -2.0), .distance_m = 5.0, .route_progress_m = 20.0});
  rec.AddStep({.reward = Terms(3.0, 3.0), .distance_m = 5.0, .route_progress_m = 50.0});
  EpisodeRecord e = rec.Finish(TerminationReason::kOutOfLane);
  CHECK(e.steps == 4);
  CHECK(e.max_steps == 100);
  CHECK(e.return_f1 == Approx(5.0));
  CHECK(e.return_f2 == Approx(3.0));
  CHECK(e.distance_m == Approx(30.0));
  CHECK(e.safe_distance_m == Approx(20.0));  // up to and including the off-road step
  CHECK(e.route_completion == Approx(0.25));
  CHECK(e.off_road);
  CHECK_FALSE(e.collided);
  CHECK_FALSE(e.reached_destination);
  CHECK(e.termination == TerminationReason::kOutOfLane);

  EpisodeRecorder ok(100, 50.0);
  ok.AddStep({.reward = Terms(1.0, 0.0), .distance_m = 49.0, .route_progress_m = 48.0});
  e = ok.Finish(TerminationReason::kDestination);
  CHECK(e.reached_destination);
  CHECK(e.route_completion == 1.0);
  CHECK(e.safe_distance_m == Approx(49.0));

  EpisodeRecorder crash(100, 50.0);
  crash.AddStep({.distance_m = 3.0, .collided = true, .route_progress_m = 80.0});
  e = crash.Finish(TerminationReason::kCollision);
  CHECK(e.collided);
  CHECK(e.route_completion == 1.0);  // clamped
  CHECK(e.safe_distance_m == Approx(3.0));
}

TEST_CASE("EpisodeRecorder sums every reward term, and the record carries the sums", "[metrics]") {
  EpisodeRecorder rec(100, 200.0);
  egads::RewardTerms a = Terms(1.0, -4.0), b = Terms(2.0, 1.0);
  a.v_lon = 5.0, a.r_o = -1.0, a.r_ft = -0.5, a.r_lane = -2.5, a.r_sc = -1.0;
  b.v_lon = 6.0, b.r_c = -1.0, b.r_lt = -0.25, b.r_lane = -0.5, b.steer_sq = 0.04;
  rec.AddStep({.reward = a, .distance_m = 1.0});
  rec.AddStep({.reward = b, .distance_m = 1.0});
  const nlohmann::json j = rec.Finish(TerminationReason::kCollision).ToJson()["reward_terms"];
  CHECK(j["v_lon"].get<double>() == Approx(11.0));
  CHECK(j["r_c"].get<double>() == Approx(-1.0));
  CHECK(j["r_o"].get<double>() == Approx(-1.0));
  CHECK(j["r_ft"].get<double>() == Approx(-0.5));
  CHECK(j["r_lt"].get<double>() == Approx(-0.25));
  CHECK(j["r_lane"].get<double>() == Approx(-3.0));
  CHECK(j["r_sc"].get<double>() == Approx(-1.0));
  CHECK(j["steer_sq"].get<double>() == Approx(0.04));
  CHECK(j["f1"].get<double>() == Approx(3.0));
  CHECK(j["f2"].get<double>() == Approx(-3.0));
}

TEST_CASE("EpisodeRecord::ToJson names every field", "[metrics]") {
  EpisodeRecord e = Episode(10, 500, 12.5, 30.0, 0.2, TerminationReason::kStandstill);
  nlohmann::json j = e.ToJson();
  CHECK(j["steps"] == 10);
  CHECK(j["max_steps"] == 500);
  CHECK(j["return_f1"].get<double>() == 12.5);
  CHECK(j["termination"] == "standstill");
  for (const char* k : {"return_f2", "distance_m", "safe_distance_m", "route_length_m",
                        "route_completion", "collided", "off_road", "reached_destination"}) {
    CHECK(j.contains(k));
  }
}

TEST_CASE("Summarize computes OR, ER, ASD, AR, DS as defined", "[metrics]") {
  std::vector<EpisodeRecord> eps = {
      Episode(500, 500, 100.0, 400.0, 0.6, TerminationReason::kMaxSteps),
      Episode(100, 500, -150.0, 50.0, 0.1, TerminationReason::kCollision),
      Episode(200, 500, 20.0, 80.0, 0.2, TerminationReason::kOutOfLane),
      Episode(250, 500, 150.0, 300.0, 1.0, TerminationReason::kDestination),  // counts 500
  };
  Summary s = egads::Summarize(eps);
  CHECK(s.episodes == 4);
  CHECK(s.off_road_rate == Approx(0.25));
  CHECK(s.collision_rate == Approx(0.25));
  CHECK(s.completion_rate == Approx((500.0 + 100 + 200 + 500) / 2000.0));  // 0.65
  CHECK(s.avg_safe_distance_m == Approx((400.0 + 50 + 80 + 300) / 4.0));   // 207.5
  CHECK(s.avg_return == Approx(30.0));
  CHECK(s.avg_return_f2 == Approx(20.0));
  CHECK(s.driving_score == Approx(0.65 * 30.0));
  CHECK(s.route_completion == Approx(0.475));
  CHECK(s.stuck_rate == Approx(0.25));        // the step limit; kStandstill counts too (below)
  CHECK(s.destination_rate == Approx(0.25));

  nlohmann::json j = s.ToJson();
  CHECK(j["OR"].get<double>() == Approx(0.25));
  CHECK(j["ER"].get<double>() == Approx(0.65));
  CHECK(j["ASD"].get<double>() == Approx(207.5));
  CHECK(j["AR"].get<double>() == Approx(30.0));
  CHECK(j["DS"].get<double>() == Approx(19.5));
  CHECK(j["route_completion"].get<double>() == Approx(0.475));
  CHECK(j["collision_rate"].get<double>() == Approx(0.25));
  CHECK(j["episodes"] == 4);
  CHECK(j["stuck_rate"].get<double>() == Approx(0.25));
  CHECK(j["destination_rate"].get<double>() == Approx(0.25));

  // Mixed episode lengths weigh by max_steps.
  s = egads::Summarize({Episode(50, 100, 1.0, 0, 0, TerminationReason::kCollision),
                        Episode(300, 300, 1.0, 0, 0, TerminationReason::kMaxSteps)});
  CHECK(s.completion_rate == Approx(350.0 / 400.0));
  s = egads::Summarize({Episode(50, 100, 1.0, 0, 0, TerminationReason::kStandstill),
                        Episode(50, 100, 1.0, 0, 0, TerminationReason::kCollision)});
  CHECK(s.stuck_rate == Approx(0.5));
  CHECK(s.destination_rate == 0.0);
}

TEST_CASE("Summarize over no episodes is all zeros", "[metrics]") {
  Summary s = egads::Summarize({});
  CHECK(s.episodes == 0);
  CHECK(s.completion_rate == 0.0);
  CHECK(s.driving_score == 0.0);
  CHECK(s.ToJson()["episodes"] == 0);
}

TEST_CASE("FormatSummaryTable prints one Markdown row per summary", "[metrics]") {
  Summary a =
      egads::Summarize({Episode(500, 500, 100.0, 400.0, 0.6, TerminationReason::kMaxSteps)});
  Summary b =
      egads::Summarize({Episode(100, 500, -150.0, 50.0, 0.1, TerminationReason::kCollision)});
  const std::string t = egads::FormatSummaryTable({{"town03", a}, {"my|net", b}});
  CHECK(t.find("| name | episodes | OR | ER | ASD (m) | AR | DS |") == 0);
  CHECK(t.find("| town03 | 1 | 0.000 | 1.000 | 400.0 | 100.00 | 100.00 | 0.600 | 0.000 | 1.000 | 0.000 |") !=
        std::string::npos);
  CHECK(t.find("| my\\|net | 1 | 0.000 | 0.200 | 50.0 | -150.00 | -30.00 | 0.100 | 1.000 | 0.000 | 0.000 |") !=
        std::string::npos);
  CHECK(std::count(t.begin(), t.end(), '\n') == 4);
}

TEST_CASE("FormatSummaryLine prints every headline figure on one line", "[metrics]") {
  const Summary b =
      egads::Summarize({Episode(100, 500, -150.0, 50.0, 0.1, TerminationReason::kCollision)});
  CHECK(egads::FormatSummaryLine(b) == "ASD 50.0 m, DS -30.0, AR -150.0, OR 0.00, collisions 1.00, stuck 0.00, destination 0.00, route 10%");
}

TEST_CASE("Summary::FromJson reads back what ToJson wrote", "[metrics]") {
  const Summary s = egads::Summarize({Episode(100, 500, -150.0, 50.0, 0.1, TerminationReason::kCollision),
                                      Episode(500, 500, 100.0, 400.0, 0.6, TerminationReason::kMaxSteps)});
  const Summary back = Summary::FromJson(nlohmann::json::parse(s.ToJson().dump()));
  CHECK(back.ToJson() == s.ToJson());
  CHECK(back.episodes == 2);
  CHECK(back.collision_rate == 0.5);
  CHECK(back.stuck_rate == 0.5);
  // A summary written before stuck_rate and destination_rate existed: unknown, not 0.
  nlohmann::json old = s.ToJson();
  old.erase("stuck_rate");
  old.erase("destination_rate");
  const Summary older = Summary::FromJson(old);
  CHECK(std::isnan(older.stuck_rate));
  CHECK(std::isnan(older.destination_rate));
  CHECK(older.off_road_rate == s.off_road_rate);
}
