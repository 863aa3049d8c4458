// A browser-playable video of a drive: every frame is the observation
// (nearest-upscaled to view_px, so pixels stay pixels) with a HUD panel
// beside it: step, speed, the action and the actual steer, every reward term
// of the step and the return so far, front and lateral TTC, route progress,
// and on the last frame why the episode ended.
//
//   egads::StepVideo video("out/drive.mp4", /*view_px=*/512);
//   ...each step:
//   video.Add(observation_before_the_step, step_result, {.episode = 0, .step = t, .return_so_far = ret});
//   video.Close();   // out/drive.mp4 appears only now (written as out/drive.tmp.mp4)
//
// H.264 in MP4 (OpenCV's "avc1" through FFmpeg), 10 frames per second: one
// frame per 0.1 s step, real time.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "egads/env/step_scorer.h"

namespace egads {

struct HudContext {
  int episode = 0;             // 0-based
  int step = 0;                // 0-based within the episode
  double return_so_far = 0.0;  // of the reward named by return_name
  std::string return_name = "f2";
  double speed_mps = 0.0;      // ego speed after the step
};

// One video frame (BGR): the observation upscaled to view_px high, the HUD
// panel (hud_width_px) on its right.
cv::Mat HudFrame(const cv::Mat& observation, const StepResult& result, const HudContext& context, int view_px,
                 int hud_width_px = 300);

class StepVideo {
 public:
  // path must end in .mp4; the directory must exist. Throws ConfigError for
  // a bad view_px or extension.
  explicit StepVideo(std::string path, int view_px = 512);
  ~StepVideo();  // without Close(), the partial file is removed
  StepVideo(const StepVideo&) = delete;
  StepVideo& operator=(const StepVideo&) = delete;

  void Add(const cv::Mat& observation, const StepResult& result, const HudContext& context);
  // Finishes the file and renames it into place; IoError if it cannot.
  void Close();
  int frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_path_;
  int view_px_;
  int frames_ = 0;
  cv::VideoWriter writer_;
};

}  // namespace egads
