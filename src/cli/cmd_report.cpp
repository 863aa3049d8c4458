// egads report: a training run at a glance: evaluation rounds (ASD, DS, ...)
// against environment steps and wall time, training losses, and a PNG plot.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/core.hpp>

#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/train/plot.h"

namespace egads::cli {
namespace {

void RunReport(const std::string& run, const std::string& png) {
  const std::string path = run + "/metrics.jsonl";
  std::ifstream in(path);
  if (!in) throw egads::IoError(path, "the metrics.jsonl of a training run");
  LineSeries asd{"ASD", {}}, ds{"DS", {}}, ret{"return", {}}, loss{"loss_model", {}};
  std::printf("| env steps | wall (min) | episodes | ASD (m) | DS | AR | OR | collision rate | route completion |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error&) {
      throw egads::IoError(path, "one JSON object per line", "line " + std::to_string(line_no));
    }
    const double steps = j.value("env_steps", 0.0);
    const std::string kind = j.value("kind", "");
    // Runs written before return_train existed named it "return".
    if (kind == "episode") ret.points.push_back({steps, j.value("return_train", j.value("return", 0.0))});
    if (kind == "train") {
      loss.points.push_back({steps, j.value("loss_model", 0.0)});
    }
    if (kind == "eval" && j.contains("summary")) {
      const auto& s = j["summary"];
      asd.points.push_back({steps, s["ASD"]});
      ds.points.push_back({steps, s["DS"]});
      std::printf("| %.0f | %.1f | %lld | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f |\n", steps,
                  j.value("wall_s", 0.0) / 60.0, j.value("episodes", 0LL), s["ASD"].get<double>(),
                  s["DS"].get<double>(), s["AR"].get<double>(), s["OR"].get<double>(),
                  s["collision_rate"].get<double>(), s["route_completion"].get<double>());
    }
  }
  cv::Mat top, bottom, all;
  auto chart = [](const LineSeries& s, const std::string& title, const std::string& y) {
    return DrawLineChart({.title = title, .x_label = "environment steps", .y_label = y, .series = {s},
                          .width_px = 520, .height_px = 320});
  };
  cv::hconcat(chart(asd, "evaluation: average safe distance", "ASD (m)"),
              chart(ds, "evaluation: driving score", "DS (ER x AR)"), top);
  cv::hconcat(chart(ret, "training episodes: return", "return (training reward)"),
              chart(loss, "world model loss", "loss"), bottom);
  cv::vconcat(top, bottom, all);
  const std::string out = png.empty() ? run + "/report.png" : png;
  if (!cv::imwrite(out, all)) throw egads::IoError(out, "a writable PNG file");
  std::cerr << "wrote " << out << "\n";
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto run = std::make_shared<std::string>();
  auto png = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("report", "Table of evaluation rounds and a PNG plot of a training run");
  cmd->add_option("--run", *run, "Run directory written by egads train")->required();
  cmd->add_option("--png", *png, "Plot to write (default: RUN/report.png)");
  cmd->callback([run, png] { RunReport(*run, *png); });
}

}  // namespace egads::cli
