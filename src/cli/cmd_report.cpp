// egads report: one or more training runs side by side: a table of every
// evaluation round, and a PNG of eval ASD, DS and OR and the training
// episodes' return against environment steps and wall hours, one colour per
// run on shared axes; --csv writes the same series as rows.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "egads/cli/commands.h"
#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/env/metrics.h"
#include "egads/train/plot.h"
#include "egads/train/run_config.h"
#include "egads/train/trainer.h"

namespace egads::cli {
namespace {

namespace fs = std::filesystem;

// One evaluation round or one training episode, as it is plotted and written.
struct Row {
  std::string kind;  // "eval" or "episode"
  double env_steps = 0, wall_h = 0;
  int64_t episodes = 0;
  double asd = 0, ds = 0, ar = 0, off_road = 0, collisions = 0, route = 0;  // eval rounds
  double stuck = 0, destination = 0;  // NaN in runs logged before the summaries had them
  double return_train = 0;                                                 // training episodes
};

struct RunSeries {
  std::string dir, name;  // name: the directory's name and the config's comment
  std::string reward;     // what return_train sums, e.g. "f2 + 2 r_lane + 1 r_o"
  std::vector<Row> rows;
};

std::string Describe(const RunConfig& c) {
  std::string reward = c.train.reward == RewardKind::kF1 ? "f1" : "f2";
  if (c.train.lane_centre_weight > 0) reward += " + " + FormatValue(c.train.lane_centre_weight) + " r_lane";
  if (c.train.out_lane_weight > 0) reward += " + " + FormatValue(c.train.out_lane_weight) + " r_o";
  if (const double extra = c.train.steer_cost_weight - 1.0; extra != 0.0)  // f1's steering terms, reweighed
    reward += (extra > 0 ? " + " : " - ") + FormatValue(std::abs(extra)) + " (-5 steer_sq + 0.2 r_lat)";
  return reward;
}

RunSeries ReadRun(const std::string& dir) {
  RunSeries run;
  run.dir = dir;
  const RunConfig config = LoadRunDirConfig(dir);
  std::string base = fs::path(dir).lexically_normal().filename().string();
  if (base.empty()) base = fs::path(dir).lexically_normal().parent_path().filename().string();
  run.name = base + (config.train.comment.empty() ? "" : " (" + config.train.comment + ")");
  run.reward = Describe(config);
  const std::string path = dir + "/metrics.jsonl";
  std::ifstream in(path);
  if (!in) throw IoError(path, "the metrics.jsonl of a training run");
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error&) {
      throw IoError(path, "one JSON object per line", "line " + std::to_string(line_no));
    }
    const std::string kind = j.value("kind", "");
    Row r;
    r.kind = kind;
    r.env_steps = j.value("env_steps", 0.0);
    r.wall_h = j.value("wall_s", 0.0) / 3600.0;
    r.episodes = j.value("episodes", int64_t{0});
    if (kind == "episode") {
      // Runs written before return_train existed named it "return".
      r.return_train = j.value("return_train", j.value("return", 0.0));
      run.rows.push_back(r);
    } else if (kind == "eval" && j.contains("summary")) {
      const nlohmann::json& s = j["summary"];
      r.asd = s.value("ASD", 0.0), r.ds = s.value("DS", 0.0), r.ar = s.value("AR", 0.0);
      r.off_road = s.value("OR", 0.0), r.collisions = s.value("collision_rate", 0.0);
      r.route = s.value("route_completion", 0.0);
      r.stuck = OptionalShare(s, "stuck_rate");
      r.destination = OptionalShare(s, "destination_rate");
      run.rows.push_back(r);
    }
  }
  return run;
}

void PrintTable(const RunSeries& run) {
  std::printf("\n%s: evaluation rounds\n\n", run.name.c_str());
  std::printf(
      "| env steps | wall (h) | episodes | ASD (m) | DS | AR | OR | collision rate | route completion | stuck | "
      "destination |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : run.rows)
    if (r.kind == "eval")
      std::printf("| %.0f | %.2f | %lld | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f | %s | %s |\n", r.env_steps, r.wall_h,
                  static_cast<long long>(r.episodes), r.asd, r.ds, r.ar, r.off_road, r.collisions, r.route,
                  FormatShare(r.stuck).c_str(), FormatShare(r.destination).c_str());
}

// One chart: for every run, `y` of its rows of `kind` against steps or hours.
cv::Mat Chart(const std::vector<RunSeries>& runs, const std::string& kind, double Row::*y, bool hours,
              const std::string& title, const std::string& y_label, std::vector<double> marks = {}) {
  LineChart chart{.title = title,
                  .x_label = hours ? "wall clock (hours)" : "environment steps",
                  .y_label = y_label,
                  .series = {},
                  .y_marks = std::move(marks),
                  .width_px = 560,
                  .height_px = 340};
  for (const RunSeries& run : runs) {
    LineSeries s{run.name, {}};
    for (const Row& r : run.rows)
      if (r.kind == kind) s.points.push_back({hours ? r.wall_h : r.env_steps, r.*y});
    chart.series.push_back(std::move(s));
  }
  return DrawLineChart(chart);
}

void WriteCsv(const std::vector<RunSeries>& runs, const std::string& path) {
  std::string out =
      "run,kind,env_steps,wall_h,episodes,ASD,DS,AR,OR,collision_rate,route_completion,return_train,stuck_rate,"
      "destination_rate\n";
  char buf[512];
  auto rate = [](const Row& r, double v) {  // empty where unknown or not an eval row
    char cell[32] = "";
    if (r.kind == "eval" && !std::isnan(v)) std::snprintf(cell, sizeof cell, "%.6g", v);
    return std::string(cell);
  };
  for (const RunSeries& run : runs)
    for (const Row& r : run.rows) {
      std::snprintf(buf, sizeof(buf), ",%s,%.0f,%.6f,%lld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%s\n", r.kind.c_str(),
                    r.env_steps, r.wall_h, static_cast<long long>(r.episodes), r.asd, r.ds, r.ar, r.off_road,
                    r.collisions, r.route, r.return_train, rate(r, r.stuck).c_str(), rate(r, r.destination).c_str());
      std::string name = run.dir;  // the directory as given: unique per run, no commas expected
      if (name.find_first_of(",\"") != std::string::npos) name = "\"" + name + "\"";
      out += name + buf;
    }
  WriteFileAtomically(path, out);
  std::cerr << "wrote " << path << "\n";
}

void RunReport(const std::vector<std::string>& dirs, std::string png, const std::string& csv) {
  std::vector<RunSeries> runs;
  for (const std::string& d : dirs) runs.push_back(ReadRun(d));
  for (const RunSeries& run : runs) PrintTable(run);
  std::string reward = runs.front().reward;
  for (const RunSeries& run : runs)
    if (run.reward != reward) reward = "each run's training reward";
  cv::Mat rows[3], all;
  cv::hconcat(Chart(runs, "eval", &Row::asd, false, "evaluation: average safe distance", "ASD (m)", {50, 100, 200}),
              Chart(runs, "eval", &Row::asd, true, "evaluation: ASD against wall time", "ASD (m)", {50, 100, 200}),
              rows[0]);
  cv::hconcat(Chart(runs, "eval", &Row::ds, false, "evaluation: driving score", "DS (ER x AR, f1)"),
              Chart(runs, "eval", &Row::off_road, false, "evaluation: episodes ending out of lane", "OR (share)"),
              rows[1]);
  cv::hconcat(Chart(runs, "episode", &Row::return_train, false, "training episodes: return of " + reward,
                    "return (reward units)"),
              Chart(runs, "eval", &Row::collisions, false, "evaluation: collision rate", "collisions (share)"),
              rows[2]);
  cv::vconcat(rows, 3, all);
  if (png.empty()) png = runs.size() == 1 ? dirs.front() + "/report.png" : "report.png";
  if (!cv::imwrite(png, all)) throw IoError(png, "a writable PNG file");
  std::cerr << "wrote " << png << "\n";
  if (!csv.empty()) WriteCsv(runs, csv);
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto runs = std::make_shared<std::vector<std::string>>();
  auto png = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Compare training runs: a table of evaluation rounds per run, and one PNG of eval ASD, DS, OR, "
                "collisions and training return against env steps and wall hours");
  cmd->add_option("--run", *runs, "Run directory written by egads train (repeatable, or a comma list)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--png", *png, "Plot to write (default: RUN/report.png for one run, ./report.png for several)");
  cmd->add_option("--csv", *csv, "Also write every series as CSV rows (run, kind, env_steps, wall_h, ...)");
  cmd->callback([runs, png, csv] { RunReport(*runs, *png, *csv); });
}

}  // namespace egads::cli
