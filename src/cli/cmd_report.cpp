// egads report: a training run at a glance: evaluation rounds (ASD, DS, ...)
// against environment steps and wall time, training losses, and a PNG plot.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "egads/cli/commands.h"
#include "egads/common/error.h"

namespace egads::cli {
namespace {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (env steps, value)
  cv::Scalar color;
};

// One panel: value against env steps, with its range printed.
cv::Mat Plot(const std::vector<Series>& series, const std::string& title, int w = 480, int h = 300) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int l = 60, r = 15, t = 30, b = 35;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series)
    for (auto [x, y] : s.points) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  cv::putText(img, title, {l, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::rectangle(img, {l, t}, {w - r, h - b}, cv::Scalar(0, 0, 0));
  if (x0 > x1) return img;
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  auto px = [&](double x, double y) {
    return cv::Point(l + static_cast<int>((x - x0) / (x1 - x0) * (w - l - r)),
                     h - b - static_cast<int>((y - y0) / (y1 - y0) * (h - t - b)));
  };
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", y1);
  cv::putText(img, buf, {2, t + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof(buf), "%.4g", y0);
  cv::putText(img, buf, {2, h - b}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof(buf), "env steps %.0f .. %.0f", x0, x1);
  cv::putText(img, buf, {l, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  int legend_y = t + 15;
  for (const auto& s : series) {
    for (size_t i = 1; i < s.points.size(); ++i)
      cv::line(img, px(s.points[i - 1].first, s.points[i - 1].second), px(s.points[i].first, s.points[i].second),
               s.color, 2, cv::LINE_AA);
    for (auto [x, y] : s.points) cv::circle(img, px(x, y), 2, s.color, cv::FILLED);
    cv::putText(img, s.name, {w - r - 120, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, s.color, 1, cv::LINE_AA);
    legend_y += 16;
  }
  return img;
}

void RunReport(const std::string& run, const std::string& png) {
  const std::string path = run + "/metrics.jsonl";
  std::ifstream in(path);
  if (!in) throw egads::IoError(path, "the metrics.jsonl of a training run");
  Series asd{"ASD (m)", {}, cv::Scalar(200, 80, 0)}, ds{"DS", {}, cv::Scalar(0, 120, 0)},
      ret{"episode return", {}, cv::Scalar(0, 0, 200)}, loss{"loss_model", {}, cv::Scalar(120, 0, 120)},
      kl{"kl", {}, cv::Scalar(0, 140, 200)};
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
    if (kind == "episode") ret.points.push_back({steps, j.value("return", 0.0)});
    if (kind == "train") {
      loss.points.push_back({steps, j.value("loss_model", 0.0)});
      kl.points.push_back({steps, j.value("kl", 0.0)});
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
  cv::hconcat(Plot({asd}, "evaluation: average safe distance"), Plot({ds}, "evaluation: driving score"), top);
  cv::hconcat(Plot({ret}, "training episodes: return"), Plot({loss}, "world model loss"), bottom);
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
