// What the agent sees: which images, how large, and the frame they live in.
//
//   egads::ObservationOptions opts;
//   opts.types = {"birdeye", "lidar_noground", "fusion:birdeye+lidar.obstacle"};
//   opts.image_size_px = 64;
//   opts.Validate();                                  // throws egads::ConfigError
//   int c = egads::ObservationChannels("fusion:birdeye+lidar");   // 6
//
// Frame (gym-carla): ego-centred, the ego's heading points to the top of the
// image, the view is range_m x range_m, and the ego sits d_behind_m above the
// bottom edge. Pixels per metre = image_size_px / range_m (4 at 128 px).
// Images are uint8 HWC, channels in RGB order.
//
// Types and their channels:
//   birdeye         r, g, b: road grey, lane markings light, route blue,
//                   vehicles green, ego red; past `history` frames of all
//                   vehicles fade towards the road colour.
//   lidar           ground, obstacle, route: 2-D ray casting from the ego
//                   centre (lidar_rays rays over 360 degrees, lidar_range_m);
//                   obstacle = first vehicle-box hit of each ray, ground =
//                   road surface the rays reach before they hit something,
//                   route = the route polyline.
//   lidar_noground  the same, ground channel all zero (with traffic_lights:
//                   the stop bars of red (255) and yellow (128) lights).
//   semantic        r, g, b: one colour per class (see SemanticClass).
//   fusion:<a>+<b>+...  channels stacked in order; each part is a type
//                   (all its channels) or type.channel, e.g.
//                   "fusion:birdeye+lidar" (6 channels) or
//                   "fusion:lidar.obstacle+lidar.route+birdeye.r" (3).
//
// Run configs set some of these in their "env" section
// (src/train/run_config.cpp): obs (one type), image_size, obs_range_m,
// d_behind_m, history, speed_gauge_mps; the rest keep their defaults.
#pragma once

#include <string>
#include <vector>

namespace egads {

// Classes of the semantic image, and their colours (RGB).
enum class SemanticClass : unsigned char {
  kOffRoad = 0,   // (0, 0, 0)
  kRoad = 1,      // (128, 64, 128)
  kMarking = 2,   // (157, 234, 50)
  kRoute = 3,     // (0, 160, 255)
  kVehicle = 4,   // (0, 0, 142)
  kEgo = 5,       // (220, 20, 60)
};

// Width in pixels of the speed gauge's bar up the left edge of an S x S image
// (and of the out-of-lane gauge's up the right edge).
int SpeedGaugeWidthPx(int image_size_px);

struct ObservationOptions {
  std::vector<std::string> types;  // empty: no images at all
  int image_size_px = 128;         // S: images are S x S; a positive multiple of 8
  double range_m = 32.0;           // side of the square view
  double d_behind_m = 12.0;        // ego centre to the bottom edge
  int history = 4;                 // birdeye frames drawn, current one included (1 = no fading)
  // The ego's speed as a gauge: a white bar up the left edge of every image,
  // its height speed / speed_gauge_mps of the image (full at or above). The
  // faded history shows speed only as a few pixels of trail; with the gauge
  // the world model can tell 8 from 12 m/s. 0 = no gauge.
  double speed_gauge_mps = 0.0;
  // The ego's wheel angle as a gauge: a white bar along the bottom edge of
  // every image from its centre, to the left for a left (positive) angle and
  // to the right for a right one, half the width at this many radians. The
  // wheel lags the command (ego.steer_rate_radps), and r_lat, steer^2 and
  // r_sc are paid on the actual angle, which the image shows only as the
  // bend of the trail. 0 = no gauge.
  double steer_gauge_rad = 0.0;
  // Where the route goes as a gauge: a white bar along the top edge of every
  // image from its centre, toward the side of the route point this many
  // metres ahead along the route (its bearing from the ego's heading), half
  // the width at 45 degrees. The route line is 2 px wide at 64 px, and the
  // latent state reads the turn ahead from it poorly; the gauge is what a
  // pure-pursuit driver steers by. 0 = no gauge.
  double route_gauge_m = 0.0;
  // How far the ego has driven out of lane this episode as a gauge: a white
  // bar up the right edge (as wide as the speed gauge), full at this many
  // metres. The rule that ends an episode counts metres already driven out
  // of lane (env.max_out_of_lane_m, train.train_out_of_lane_m), history no
  // single frame shows; with the gauge the continuation head can see the
  // end coming. 0 = no gauge.
  double out_of_lane_gauge_m = 0.0;
  // Width of the route line (birdeye, semantic, the lidar route channel).
  // At 64 px over 32 m the default is 2 px: a thin feature for the world
  // model's reconstruction loss to care about.
  double route_width_m = 0.75;
  // Traffic lights: the environment draws a bar across the end of each
  // signalised lane whose light is red (magenta) or yellow (yellow), in
  // birdeye and semantic images, and as 255 / 128 in lidar_noground's first
  // channel (TrafficSignals). lidar shows no lights (its first channel is
  // the ground). 0 = off: the images carry no signal state.
  int traffic_lights = 0;
  int lidar_rays = 360;            // rays over the full circle
  double lidar_range_m = 32.0;     // maximum ray length

  double pixels_per_m() const { return image_size_px / range_m; }
  // Columns at each edge that a left-right mirror of the images leaves in
  // place: the speed and out-of-lane gauges (0 when both are off).
  int UprightGaugeEdgePx() const;

  // Throws egads::ConfigError naming the key ("obs.image_size", ...), the
  // bad value and what is allowed.
  void Validate() const;
};

// The plain types, without fusions.
const std::vector<std::string>& BaseObservationTypes();  // birdeye, lidar, lidar_noground, semantic
// Channel names of a base type ("lidar" -> ground, obstacle, route).
const std::vector<std::string>& ChannelNames(const std::string& base_type);
// Number of channels of any valid type, fusions included; throws ConfigError
// naming `key` (the flag or config key the type came from) for an invalid one.
int ObservationChannels(const std::string& type, const std::string& key = "obs.types");

}  // namespace egads
