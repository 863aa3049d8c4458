// Line charts for run reports and studies: axes with ticks and labels, units,
// a legend, one colour per series (PNG through OpenCV).
//
//   egads::LineChart chart{.title = "eval ASD", .x_label = "env steps", .y_label = "ASD (m)"};
//   chart.series.push_back({"nfrl_sc s1", {{0, 5.0}, {5000, 48.0}}});
//   cv::Mat img = egads::DrawLineChart(chart);          // 640 x 400 BGR by default
//   cv::imwrite("study.png", img);
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace egads {

struct LineSeries {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in this order
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
  std::vector<double> y_marks;  // horizontal dashed reference lines (e.g. ASD 50 m)
  int width_px = 640, height_px = 400;
};

// Tick positions: about `target` round numbers (1, 2 or 5 times a power of
// ten apart) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

// BGR image of the chart; series get distinct colours in order, markers at
// every point, a legend at the top right. An empty chart still draws its axes.
cv::Mat DrawLineChart(const LineChart& chart);

}  // namespace egads
