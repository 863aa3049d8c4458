// Turns one simulation step (ego, nearby vehicles, route) into the images
// the agent sees (birdeye, lidar, lidar_noground, semantic, fusions; see
// observation.h for the frame and the channels).
//
//   egads::ObservationOptions opts;
//   opts.types = {"birdeye", "lidar"};
//   egads::Rasterizer raster(net, opts);      // net must outlive raster
//   raster.Reset();                            // new episode: forget the history
//   const egads::Observation& obs = raster.Render(ego, others, route);
//   const cv::Mat& bev = obs.Get("birdeye");   // 128 x 128, CV_8UC3, RGB
//   raster.WritePngs("out/step42_");           // out/step42_birdeye.png, ...
//
// The images live in buffers the rasterizer reuses: they are overwritten by
// the next Render (clone them to keep them). With no types requested Render
// returns an empty Observation and does nothing else.
//
// Measured costs: docs/benchmarks.md
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "egads/sense/observation.h"
#include "egads/sense/road_layer.h"
#include "egads/sense/traffic_signals.h"
#include "egads/sim/road_network.h"
#include "egads/sim/vehicle_state.h"

namespace egads {

struct NamedImage {
  std::string name;   // the type as requested, e.g. "birdeye" or "fusion:birdeye+lidar"
  cv::Mat image;      // S x S x channels, CV_8U, continuous (HWC)
};

struct Observation {
  std::vector<NamedImage> images;  // in the order of ObservationOptions::types

  bool empty() const { return images.empty(); }
  const cv::Mat* Find(const std::string& name) const;
  const cv::Mat& Get(const std::string& name) const;  // throws std::out_of_range
};

// What the gauges show besides the ego's own state (ObservationOptions).
struct EgoGauges {
  double steer_rad = 0.0;      // the actual wheel angle (steer_gauge_rad)
  double out_of_lane_m = 0.0;  // distance driven out of lane this episode (out_of_lane_gauge_m)
};

class Rasterizer {
 public:
  // Throws ConfigError when options do not validate.
  Rasterizer(const RoadNetwork& net, ObservationOptions options);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  // Forgets the vehicle history (call at the start of every episode).
  void Reset();

  // Renders every requested type for this step and records the step in the
  // history. `others` may hold vehicles anywhere; those outside the view are
  // skipped, and so is one with the ego's id (when the id is not empty). `route_polyline`: world points the ego should follow.
  // `signals`: stop bars of red and yellow lights (TrafficSignals::Marks),
  // drawn in birdeye and semantic under the vehicles, and in lidar_noground's
  // empty first channel (red 255, yellow 128). `gauges`: drawn only by the
  // gauges that are on (steer_gauge_rad, out_of_lane_gauge_m > 0).
  const Observation& Render(const VehicleState& ego, const std::vector<VehicleState>& others,
                            const std::vector<Eigen::Vector2d>& route_polyline,
                            const std::vector<SignalMark>& signals = {}, const EgoGauges& gauges = {});

  // The last Render's images as PNG files path_prefix + <name> + ".png"
  // (fusion names with ':' and '+' replaced by '_'). Images with other than
  // 1 or 3 channels are written as a row of RGB panels (3 channels each,
  // zero-padded). Throws IoError when a file cannot be written.
  void WritePngs(const std::string& path_prefix) const;
  // PNG of an observation image: 1 channel grey, 3 as RGB, more as a row of
  // RGB panels (ToBgr). Throws IoError naming the path.
  static void WritePng(const cv::Mat& image, const std::string& path);
  // An observation image as OpenCV's BGR for display: 1 channel grey, 3
  // channels RGB -> BGR, more as a row of RGB panels (the last zero-padded).
  static cv::Mat ToBgr(const cv::Mat& image);

  const ObservationOptions& options() const { return options_; }
  const Observation& last() const { return obs_; }
  // The last frame's road layer (SemanticClass per pixel, S x S CV_8UC1).
  const cv::Mat& road_classes() const { return classes_; }

 private:
  struct Box {  // one vehicle's footprint in world coordinates
    Eigen::Vector2d center, axis_f, axis_l;  // unit heading / left axes
    double half_len, half_wid;
  };
  static Box MakeBox(const VehicleState& v);
  // Both draw `value` into a one-channel canvas.
  void DrawBox(cv::Mat& canvas, const ViewFrame& view, const Box& b, int value) const;
  void DrawRoute(cv::Mat& canvas, const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                 int value) const;
  bool BoxInView(const ViewFrame& view, const Box& b) const;
  // Stop bars as red_value / yellow_value into a one-channel canvas.
  void DrawSignals(cv::Mat& canvas, const ViewFrame& view, const std::vector<SignalMark>& signals, int red_value,
                   int yellow_value) const;
  void RenderBirdeye(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                     const std::vector<SignalMark>& signals);
  void RenderSemantic(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                      const std::vector<SignalMark>& signals);
  void RenderLidar(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                   const std::vector<SignalMark>& signals, bool ground);
  void CastRays(const ViewFrame& view);

  struct FusionPart {
    int source;   // index of the base type
    int channel;  // channel in it
  };
  struct Output {
    std::string name;
    int base = -1;                   // base type index, or -1 for a fusion
    std::vector<FusionPart> parts;   // fusion only
  };

  const RoadNetwork& net_;
  ObservationOptions options_;
  std::vector<Output> outputs_;
  bool need_[4] = {false, false, false, false};  // base types to render this step
  cv::Mat base_[4];                               // their buffers
  std::unique_ptr<LaneMarkings> markings_;
  std::unique_ptr<RoadLayer> road_;
  cv::Mat classes_;                               // road layer of this frame
  // Birdeye and semantic are drawn as palette indices into one channel
  // (one byte per pixel is what OpenCV fills fastest), then coloured.
  // Indices: SemanticClass values 0-5, then vehicle / ego drawn k frames ago
  // at 6 + 2 (k - 1) / 7 + 2 (k - 1); red and yellow stop bars at 250, 251.
  cv::Mat canvas_;
  std::uint32_t bev_palette_[256] = {}, sem_palette_[256] = {};  // index -> 0x00BBGGRR
  Observation obs_;

  // History ring: frames_[(head_ - k) mod history] is k frames ago.
  struct Frame {
    Box ego;
    std::vector<Box> others;
  };
  std::vector<Frame> frames_;
  int head_ = -1, filled_ = 0;

  // Lidar scratch.
  std::vector<double> ray_cos_, ray_sin_;  // ray directions in the ego frame (0 = ahead, CCW)
  std::vector<double> hit_m_;              // per ray: distance to the first box, or lidar range
  std::vector<cv::Point> fan_;             // visibility polygon, fixed point
  cv::Mat lidar_ch_[3];                    // ground, obstacle, route
  std::vector<const unsigned char*> fusion_src_;  // scratch: channel sources of one fusion
  cv::Mat zeros_;                          // the empty ground channel of lidar_noground
  cv::Mat signal_ch_;                      // ... or its stop bars, when there are any
};

// The whole network as one north-up PNG (road grey, markings light,
// off-road black) at pixels_per_m, e.g. for checking an imported network.
// The image is capped at max_side_px on its longer side (pixels_per_m is
// lowered to fit). Throws IoError when the file cannot be written.
void WriteNetworkOverview(const RoadNetwork& net, const std::string& path,
                          double pixels_per_m = 2.0, int max_side_px = 8192);

}  // namespace egads
