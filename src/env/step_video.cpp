#include "egads/env/step_video.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <system_error>
#include <vector>

#include "egads/common/error.h"
#include "egads/env/termination.h"
#include "egads/sense/rasterizer.h"

namespace egads {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string Ttc(const std::optional<double>& ttc_s) { return ttc_s ? Fmt("%.1f s", *ttc_s) : "none"; }

}  // namespace

cv::Mat HudFrame(const cv::Mat& observation, const StepResult& r, const HudContext& c, int view_px, int hud_width_px) {
  cv::Mat view = Rasterizer::ToBgr(observation);
  const double scale = static_cast<double>(view_px) / view.rows;
  cv::resize(view, view, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::Mat frame(view.rows, view.cols + hud_width_px, CV_8UC3, cv::Scalar(24, 24, 24));
  view.copyTo(frame(cv::Rect(0, 0, view.cols, view.rows)));

  struct Line {
    std::string text;
    cv::Scalar colour = cv::Scalar(230, 230, 230);
  };
  const cv::Scalar dim(150, 150, 150), bad(90, 90, 255);
  auto term = [&](const char* name, double v) {
    char label[16];
    std::snprintf(label, sizeof(label), "%-8s", name);
    return Line{label + Fmt("%+8.2f", v), v < 0 ? bad : cv::Scalar(230, 230, 230)};
  };
  std::vector<Line> lines = {
      {"episode " + std::to_string(c.episode + 1) + "  step " + std::to_string(c.step + 1)},
      {"speed   " + Fmt("%5.2f m/s", c.speed_mps)},
      {"action  accel " + Fmt("%+.2f", r.action.x()) + " steer " + Fmt("%+.2f", r.action.y())},
      {"steer   " + Fmt("%+.3f rad", r.steer_rad) + " (asked " + Fmt("%+.3f)", r.commanded_steer_rad)},
      {"lane offset " + Fmt("%+.2f m", r.lateral_offset_m)},
      {"route   " + Fmt("%.1f m", r.route_progress_m)},
      {"front TTC   " + Ttc(r.safety.front_ttc_s)},
      {"lateral TTC " + Ttc(r.safety.lateral_ttc_s)},
      {"reward terms of this step", dim},
  };
  for (const auto& [name, value] : r.reward.Named()) lines.push_back(term(name, value));
  lines.push_back({"return (" + c.return_name + ") " + Fmt("%.1f", c.return_so_far)});
  if (r.done) lines.push_back({"ended: " + ToString(r.reason), bad});
  const double font = 0.45 * view_px / 512.0 + 0.05;
  const int line_px = static_cast<int>(std::max(10.0, view_px / 24.0));
  int y = line_px;
  for (const Line& l : lines) {
    cv::putText(frame, l.text, cv::Point(view.cols + 10, y), cv::FONT_HERSHEY_SIMPLEX, font, l.colour, 1,
                cv::LINE_AA);
    y += line_px;
  }
  return frame;
}

StepVideo::StepVideo(std::string path, int view_px) : path_(std::move(path)), view_px_(view_px) {
  if (view_px_ < 64 || view_px_ > 4096) throw ConfigError("video size", std::to_string(view_px_), "64 .. 4096 pixels");
  const std::string ext = ".mp4";
  if (path_.size() <= ext.size() || path_.compare(path_.size() - ext.size(), ext.size(), ext) != 0)
    throw ConfigError("video file", path_, "a name ending in .mp4");
  // OpenCV picks the container by extension: the temporary name keeps it.
  tmp_path_ = path_.substr(0, path_.size() - ext.size()) + ".tmp.mp4";
}

StepVideo::~StepVideo() {
  if (writer_.isOpened()) {
    writer_.release();
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
  }
}

void StepVideo::Add(const cv::Mat& observation, const StepResult& result, const HudContext& context) {
  cv::Mat frame = HudFrame(observation, result, context, view_px_);
  // H.264 wants even sizes.
  if (frame.cols % 2 || frame.rows % 2)
    cv::copyMakeBorder(frame, frame, 0, frame.rows % 2, 0, frame.cols % 2, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  if (!writer_.isOpened()) {
    if (frames_ > 0) throw IoError(path_, "a video that is still open (Add after Close)");
    writer_.open(tmp_path_, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 10.0, frame.size());
    if (!writer_.isOpened())
      throw IoError(tmp_path_, "a writable H.264 MP4 (OpenCV's avc1 writer through FFmpeg)");
  }
  writer_.write(frame);
  ++frames_;
}

void StepVideo::Close() {
  if (!writer_.isOpened()) throw IoError(path_, "a video with at least one frame");
  writer_.release();
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw IoError(path_, "a writable video path", ec.message());
}

}  // namespace egads
