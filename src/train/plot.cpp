#include "egads/train/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace egads {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);

// Distinct BGR colours (a colour-blind friendly palette first).
cv::Scalar SeriesColour(size_t i) {
  static const cv::Scalar palette[] = {{178, 114, 0},  {0, 94, 213},   {115, 158, 0},  {167, 121, 204},
                                       {233, 180, 86}, {66, 228, 240}, {0, 0, 0},      {90, 90, 200}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

std::string TickLabel(double v, double step) {
  char buf[32];
  if (std::abs(v) >= 1e4 && std::fmod(v, 1000.0) == 0.0) std::snprintf(buf, sizeof(buf), "%gk", v / 1000.0);
  else if (step >= 1.0) std::snprintf(buf, sizeof(buf), "%.0f", v);
  else std::snprintf(buf, sizeof(buf), "%.*f", static_cast<int>(std::ceil(-std::log10(step))), v);
  return buf;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.42, cv::Scalar colour = kBlack) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = 0.42) {
  int base = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return ticks;
}

cv::Mat DrawLineChart(const LineChart& chart) {
  const int w = chart.width_px, h = chart.height_px;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 34, bottom = 52;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : chart.series)
    for (auto [x, y] : s.points) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  for (double m : chart.y_marks) y0 = std::min(y0, m), y1 = std::max(y1, m);
  if (x0 > x1) x0 = 0, x1 = 1;
  if (y0 > y1) y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const std::vector<double> xt = NiceTicks(x0, x1), yt = NiceTicks(y0, y1);
  // Extend the ranges to whole ticks so that the grid frames the data.
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  x0 = std::min(x0, std::floor(x0 / xs) * xs), x1 = std::max(x1, std::ceil(x1 / xs) * xs);
  y0 = std::min(y0, std::floor(y0 / ys) * ys), y1 = std::max(y1, std::ceil(y1 / ys) * ys);
  auto px = [&](double x, double y) {
    return cv::Point(left + static_cast<int>(std::lround((x - x0) / (x1 - x0) * (w - left - right))),
                     h - bottom - static_cast<int>(std::lround((y - y0) / (y1 - y0) * (h - top - bottom))));
  };
  Text(img, chart.title, {left, 22}, 0.55);
  for (double v : NiceTicks(x0, x1)) {
    cv::Point p = px(v, y0);
    cv::line(img, {p.x, top}, {p.x, h - bottom}, kGrid);
    cv::line(img, p, {p.x, p.y + 5}, kBlack);
    const std::string s = TickLabel(v, xs);
    Text(img, s, {p.x - TextWidth(s) / 2, h - bottom + 18});
  }
  for (double v : NiceTicks(y0, y1)) {
    cv::Point p = px(x0, v);
    cv::line(img, p, {w - right, p.y}, kGrid);
    cv::line(img, {p.x - 5, p.y}, p, kBlack);
    const std::string s = TickLabel(v, ys);
    Text(img, s, {p.x - 8 - TextWidth(s), p.y + 4});
  }
  for (double m : chart.y_marks) {
    cv::Point a = px(x0, m), b = px(x1, m);
    for (int x = a.x; x < b.x; x += 12) cv::line(img, {x, a.y}, {std::min(x + 6, b.x), a.y}, cv::Scalar(80, 80, 80));
  }
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, kBlack);
  Text(img, chart.x_label, {left + (w - left - right) / 2 - TextWidth(chart.x_label) / 2, h - 10}, 0.45);
  {
    // The y label, rotated: drawn on its own strip and turned.
    const int tw = TextWidth(chart.y_label, 0.45) + 4;
    cv::Mat strip(20, tw, CV_8UC3, cv::Scalar(255, 255, 255));
    Text(strip, chart.y_label, {2, 14}, 0.45);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y = std::max(0, top + (h - top - bottom) / 2 - turned.rows / 2);
    if (y + turned.rows <= h) turned.copyTo(img(cv::Rect(2, y, turned.cols, turned.rows)));
  }
  int legend_y = top + 16;
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const auto& s = chart.series[i];
    const cv::Scalar c = SeriesColour(i);
    for (size_t k = 1; k < s.points.size(); ++k)
      cv::line(img, px(s.points[k - 1].first, s.points[k - 1].second), px(s.points[k].first, s.points[k].second), c, 2,
               cv::LINE_AA);
    for (auto [x, y] : s.points) cv::circle(img, px(x, y), 3, c, cv::FILLED, cv::LINE_AA);
    const int lx = w - right - 12 - TextWidth(s.name) - 24;
    cv::line(img, {lx, legend_y - 4}, {lx + 18, legend_y - 4}, c, 2, cv::LINE_AA);
    Text(img, s.name, {lx + 24, legend_y});
    legend_y += 16;
  }
  return img;
}

}  // namespace egads
