#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "egads/common/error.h"
#include "egads/train/plot.h"
#include "egads/train/study.h"

namespace fs = std::filesystem;

namespace {

// A run directory whose eval rounds have the given ASDs, 10 episodes and
// 1000 steps (900 s) apart; `endings`: the summaries carry the stuck and
// destination shares (runs logged before those existed do not).
std::string FakeRun(const std::string& name, const std::vector<double>& asds, int64_t total_steps,
                    const std::string& tail = "", bool endings = true) {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/study/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/config.json") << nlohmann::json{{"train", {{"total_steps", total_steps}}}}.dump();
  std::ofstream m(dir + "/metrics.jsonl");
  for (size_t i = 0; i < asds.size(); ++i) {
    const int64_t steps = 1000 * static_cast<int64_t>(i + 1), episodes = 10 * static_cast<int64_t>(i + 1);
    m << nlohmann::json{{"kind", "episode"}, {"env_steps", steps - 1}, {"episodes", episodes}}.dump() << "\n";
    nlohmann::json summary = {{"ASD", asds[i]}, {"DS", asds[i] / 2}, {"OR", 0.1}, {"collision_rate", 0.2}};
    if (endings) summary.update({{"stuck_rate", 0.3}, {"destination_rate", 0.05 * static_cast<double>(i)}});
    m << nlohmann::json{{"kind", "eval"}, {"env_steps", steps}, {"episodes", episodes}, {"wall_s", 900.0 * (i + 1)},
                        {"summary", summary}}
                .dump()
      << "\n";
  }
  m << tail;
  return dir;
}

}  // namespace

TEST_CASE("study: first reach of each ASD threshold, tables, JSON and chart") {
  egads::StudyRun a{"nfrl_sc", 1, FakeRun("a", {10, 60, 40, 120}, 4000)};
  egads::StudyRun b{"nfrl_sc", 2, FakeRun("b", {5, 20}, 4000, "{\"kind\": \"ev", false)};  // killed mid-line
  std::vector<egads::RunCurve> curves = {egads::ReadRunCurve(a), egads::ReadRunCurve(b)};
  REQUIRE(curves[0].evals.size() == 4);
  CHECK(curves[0].finished());
  CHECK_FALSE(curves[1].finished());
  CHECK(curves[1].evals.size() == 2);  // the partial last line is ignored

  std::optional<egads::Milestone> m50 = egads::FirstReach(curves[0].evals, 50.0);
  REQUIRE(m50);
  CHECK(m50->episodes == 20);
  CHECK(m50->env_steps == 2000);
  CHECK(m50->wall_h == Approx(0.5));
  CHECK(egads::FirstReach(curves[0].evals, 100.0)->env_steps == 4000);  // not fooled by the dip to 40
  CHECK_FALSE(egads::FirstReach(curves[0].evals, 200.0));
  CHECK_FALSE(egads::FirstReach(curves[1].evals, 50.0));

  const std::string md = egads::StudyMarkdown(curves, {50, 100, 200});
  CHECK_THAT(md, Catch::Contains("| nfrl_sc_s1 | 4000 | 20 / 2000 / 0.50 | 40 / 4000 / 1.00 | — |"));
  CHECK_THAT(md, Catch::Contains("nfrl_sc_s2 | 2000 (unfinished) | — | — | — |"));
  CHECK_THAT(md, Catch::Contains("| nfrl_sc | 20 (1/2) | 40 (1/2) | — (0/2) | — |"));  // no final evaluation yet
  CHECK_THAT(md, !Catch::Contains("seed by seed"));
  // Every round, with how its episodes ended ("—": logged before the shares existed).
  CHECK_THAT(md, Catch::Contains("| stuck | destination |") &&
                     Catch::Contains("| nfrl_sc_s1 | 3000 | 30 | 40.0 | 0.10 | 0.20 | 0.30 | 0.10 |") &&
                     Catch::Contains("| nfrl_sc_s2 | 2000 | 20 | 20.0 | 0.10 | 0.20 | — | — |"));

  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/study";
  egads::WriteStudyReport(out, curves, {50, 100, 200});
  nlohmann::json j = nlohmann::json::parse(std::ifstream(out + "/study.json"));
  CHECK(j["runs"][0]["first_reach_asd_m"]["50"]["episodes"] == 20);
  CHECK(j["runs"][1]["first_reach_asd_m"]["50"].is_null());
  CHECK(j["runs"][0]["evals"][1]["destination_rate"] == Approx(0.05));
  CHECK(j["runs"][1]["evals"][0]["stuck_rate"].is_null());
  cv::Mat png = cv::imread(out + "/study.png");
  CHECK(png.cols == 640);
  CHECK(png.rows == 800);
  CHECK_FALSE(fs::exists(out + "/study.tmp.png"));

  // The final evaluation (egads eval --json of the run) joins the tables.
  egads::Summary final_summary;
  final_summary.episodes = 50;
  final_summary.avg_safe_distance_m = 151.3;
  final_summary.off_road_rate = 0.44;
  final_summary.collision_rate = 0.12;
  final_summary.stuck_rate = 0.04;
  final_summary.destination_rate = 0.38;
  std::ofstream(a.dir + "/final_eval.json") << nlohmann::json{{"town03.net.xml", {{"summary", final_summary.ToJson()}}}}.dump();
  curves[0] = egads::ReadRunCurve(a);
  REQUIRE(curves[0].final_eval);
  CHECK(curves[0].final_eval->off_road_rate == Approx(0.44));
  const std::string with_final = egads::StudyMarkdown(curves, {50, 100, 200});
  CHECK_THAT(with_final, Catch::Contains("| 0.10 | 0.20 | 151.3 / 0.44 / 0.12 (50) |"));  // run 1: last round, final
  CHECK_THAT(with_final, Catch::Contains("| 0.10 | 0.20 | — |"));                         // run 2: none
  CHECK_THAT(with_final, Catch::Contains("| nfrl_sc_s1 | final | 50 eval | 151.3 | 0.44 | 0.12 | 0.04 | 0.38 |"));
  CHECK(egads::StudyToJson(curves, {50})["runs"][0]["final_eval"]["OR"] == Approx(0.44));
  // Per config, the mean of the final evaluations there are.
  CHECK_THAT(with_final, Catch::Contains("| nfrl_sc | 20 (1/2) | 40 (1/2) | — (0/2) | 151.3 / 0.44 / 0.12 / 0.04 (1) |"));
  CHECK_THAT(with_final, Catch::Contains("| nfrl_sc | 1 | 0.44 ± 0.07 | 0.12 ± 0.05 | 0.44 ± — | 0.12 ± — |"));
  egads::Summary other = final_summary;
  other.avg_safe_distance_m = 101.3;
  other.off_road_rate = 0.10;
  other.collision_rate = 0.20;
  other.stuck_rate = 0.0;
  std::ofstream(b.dir + "/final_eval.json") << nlohmann::json{{"town03.net.xml", {{"summary", other.ToJson()}}}}.dump();
  curves[1] = egads::ReadRunCurve(b);
  const std::string two_finals = egads::StudyMarkdown(curves, {50, 100, 200});
  CHECK_THAT(two_finals, Catch::Contains("| nfrl_sc | 20 (1/2) | 40 (1/2) | — (0/2) | 126.3 / 0.27 / 0.16 / 0.02 (2) |"));
  // Seed by seed: sqrt(0.44 0.56 / 50) = 0.070, sqrt(0.1 0.9 / 50) = 0.042,
  // sqrt(0.12 0.88 / 50) = 0.046, sqrt(0.2 0.8 / 50) = 0.057; over the seeds
  // OR 0.27 with sd 0.24 (|0.44 - 0.10| / sqrt 2), collisions 0.16 with 0.06.
  CHECK_THAT(two_finals, Catch::Contains("| nfrl_sc | 1, 2 | 0.44 ± 0.07, 0.10 ± 0.04 | 0.12 ± 0.05, 0.20 ± 0.06 | "
                                         "0.27 ± 0.24 | 0.16 ± 0.06 |"));
  fs::remove(b.dir + "/final_eval.json");
  curves[1] = egads::ReadRunCurve(b);
  // The best checkpoint's final evaluation (egads eval --best) gets a column and a row of its own.
  egads::Summary best_summary = final_summary;
  best_summary.avg_safe_distance_m = 170.5;
  best_summary.off_road_rate = 0.06;
  fs::create_directories(a.dir + "/best");
  std::ofstream(a.dir + "/best/state.json")
      << nlohmann::json{{"env_steps", 3000}, {"eval_round", 2}, {"summary", best_summary.ToJson()}}.dump();
  std::ofstream(a.dir + "/final_eval_best.json") << nlohmann::json{{"town03.net.xml", {{"summary", best_summary.ToJson()}}}}.dump();
  curves[0] = egads::ReadRunCurve(a);
  REQUIRE(curves[0].final_eval_best);
  CHECK(curves[0].best_env_steps == 3000);
  const std::string with_best = egads::StudyMarkdown(curves, {50, 100, 200});
  CHECK_THAT(with_best, Catch::Contains("best checkpoint (env steps)") &&
                            Catch::Contains("| 151.3 / 0.44 / 0.12 (50) | (3000) 170.5 / 0.06 / 0.12 (50) |") &&
                            Catch::Contains("| nfrl_sc_s1 | final, best (3000) | 50 eval | 170.5 | 0.06 |"));
  CHECK(egads::StudyToJson(curves, {50})["runs"][0]["final_eval_best"]["OR"] == Approx(0.06));
  CHECK(egads::StudyToJson(curves, {50})["runs"][1]["final_eval_best"].is_null());
  std::ofstream(a.dir + "/best/state.json") << "{}";
  CHECK_THROWS_WITH(egads::ReadRunCurve(a), Catch::Contains("best/state.json") && Catch::Contains("env_steps"));
  fs::remove_all(a.dir + "/best");
  fs::remove(a.dir + "/final_eval_best.json");
  nlohmann::json no_episodes = final_summary.ToJson();
  no_episodes.erase("episodes");
  std::ofstream(a.dir + "/final_eval.json") << nlohmann::json{{"town03.net.xml", {{"summary", no_episodes}}}}.dump();
  CHECK_THROWS_WITH(egads::ReadRunCurve(a), Catch::Contains("final_eval.json") && Catch::Contains("episodes"));

  // A malformed line that is not the last names the file and the line.
  egads::StudyRun bad{"x", 1, FakeRun("bad", {10}, 100, "not json\n{}\n")};
  CHECK_THROWS_WITH(egads::ReadRunCurve(bad), Catch::Contains("metrics.jsonl") && Catch::Contains("line 3"));
}

TEST_CASE("plot: round tick steps that cover the range") {
  CHECK(egads::NiceTicks(0, 100) == std::vector<double>{0, 20, 40, 60, 80, 100});
  CHECK(egads::NiceTicks(0, 60000) == std::vector<double>{0, 20000, 40000, 60000});  // 12000 rounds up to 20000
  std::vector<double> t = egads::NiceTicks(-3.2, 7.9);
  CHECK(t.front() >= -3.2);
  CHECK(t.back() <= 7.9);
  CHECK(t[1] - t[0] == Approx(5.0));  // 2.2 rounds up to 5
  CHECK(t == std::vector<double>{0, 5});
  cv::Mat empty = egads::DrawLineChart({.title = "nothing"});
  CHECK(empty.cols == 640);
}
