#include "egads/sense/observation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "egads/common/error.h"

namespace egads {
namespace {

std::string Join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string AllowedTypes() {
  return "one of " + Join(BaseObservationTypes()) +
         ", or fusion:<part>+<part>... with a part being a type or type.channel "
         "(e.g. fusion:birdeye+lidar, fusion:lidar.obstacle+lidar.route)";
}

int BaseIndex(const std::string& name) {
  const auto& b = BaseObservationTypes();
  auto it = std::find(b.begin(), b.end(), name);
  return it == b.end() ? -1 : int(it - b.begin());
}

// Channels of one fusion part ("lidar" or "lidar.obstacle"); throws for a bad one.
int PartChannels(const std::string& type, const std::string& part, const std::string& key) {
  const std::size_t dot = part.find('.');
  const std::string base = part.substr(0, dot);
  if (BaseIndex(base) < 0) {
    throw ConfigError(key, type,
                      "fusion parts among " + Join(BaseObservationTypes()) + " (got '" + base + "')");
  }
  if (dot == std::string::npos) return int(ChannelNames(base).size());
  const std::string ch = part.substr(dot + 1);
  const auto& names = ChannelNames(base);
  if (std::find(names.begin(), names.end(), ch) == names.end()) {
    throw ConfigError(key, type,
                      "channels of " + base + " among " + Join(names) + " (got '" + ch + "')");
  }
  return 1;
}

}  // namespace

const std::vector<std::string>& BaseObservationTypes() {
  static const std::vector<std::string> kTypes = {"birdeye", "lidar", "lidar_noground", "semantic"};
  return kTypes;
}

const std::vector<std::string>& ChannelNames(const std::string& base_type) {
  static const std::vector<std::string> kRgb = {"r", "g", "b"};
  static const std::vector<std::string> kLidar = {"ground", "obstacle", "route"};
  switch (BaseIndex(base_type)) {
    case 0:
    case 3:
      return kRgb;
    case 1:
    case 2:
      return kLidar;
    default:
      throw ConfigError("obs.types", base_type, AllowedTypes());
  }
}

int ObservationChannels(const std::string& type, const std::string& key) {
  if (BaseIndex(type) >= 0) return int(ChannelNames(type).size());
  const std::string prefix = "fusion:";
  if (type.rfind(prefix, 0) != 0) throw ConfigError(key, type, AllowedTypes());
  const std::string spec = type.substr(prefix.size());
  if (spec.empty()) throw ConfigError(key, type, AllowedTypes());
  int channels = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = spec.find('+', start);
    const std::string part = spec.substr(start, plus == std::string::npos ? plus : plus - start);
    if (part.empty()) throw ConfigError(key, type, AllowedTypes());
    channels += PartChannels(type, part, key);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  return channels;
}

int ObservationOptions::UprightGaugeEdgePx() const {
  return speed_gauge_mps > 0.0 || out_of_lane_gauge_m > 0.0 ? SpeedGaugeWidthPx(image_size_px) : 0;
}

void ObservationOptions::Validate() const {
  std::vector<std::string> seen;
  for (const auto& t : types) {
    ObservationChannels(t);  // throws for an unknown type
    if (std::find(seen.begin(), seen.end(), t) != seen.end()) {
      throw ConfigError("obs.types", t, "each type at most once");
    }
    seen.push_back(t);
  }
  if (image_size_px <= 0 || image_size_px % 8 != 0 || image_size_px > 4096) {
    throw ConfigError("obs.image_size", std::to_string(image_size_px),
                      "a positive multiple of 8 (e.g. 64 or 128), at most 4096");
  }
  if (!(range_m > 0.0) || !std::isfinite(range_m)) {
    throw ConfigError("obs.range_m", FormatValue(range_m), "a length > 0 in metres (e.g. 32)");
  }
  if (!(d_behind_m >= 0.0 && d_behind_m < range_m)) {
    throw ConfigError("obs.d_behind_m", FormatValue(d_behind_m),
                      "a length in [0, obs.range_m = " + FormatValue(range_m) + ") metres (e.g. 12)");
  }
  if (history < 1 || history > 32) {
    throw ConfigError("obs.history", std::to_string(history),
                      "a number of frames in [1, 32] (1 = current frame only)");
  }
  if (traffic_lights != 0 && traffic_lights != 1)
    throw ConfigError("obs.traffic_lights", std::to_string(traffic_lights), "0 or 1");
  if (!(route_width_m > 0.0 && route_width_m <= 10.0))
    throw ConfigError("obs.route_width_m", FormatValue(route_width_m), "a width in (0, 10] m");
  if (!(route_gauge_m >= 0.0 && route_gauge_m <= 100.0))
    throw ConfigError("obs.route_gauge_m", FormatValue(route_gauge_m), "a look-ahead in [0, 100] m (0 = no gauge)");
  if (!(out_of_lane_gauge_m >= 0.0 && out_of_lane_gauge_m <= 1000.0))
    throw ConfigError("obs.out_of_lane_gauge_m", FormatValue(out_of_lane_gauge_m),
                      "a distance in [0, 1000] m shown as a full gauge (0 = no gauge)");
  if (!(steer_gauge_rad >= 0.0 && steer_gauge_rad <= 10.0)) {
    throw ConfigError("obs.steer_gauge_rad", FormatValue(steer_gauge_rad), "a number of radians in [0, 10] (0 = no gauge)");
  }
  if (!(speed_gauge_mps >= 0.0 && speed_gauge_mps <= 1000.0)) {
    throw ConfigError("obs.speed_gauge_mps", FormatValue(speed_gauge_mps),
                      "a speed in [0, 1000] m/s shown as a full gauge (0 = no gauge)");
  }
  if (lidar_rays < 8 || lidar_rays > 8192) {
    throw ConfigError("obs.lidar_rays", std::to_string(lidar_rays), "an integer in [8, 8192]");
  }
  if (!(lidar_range_m > 0.0) || !std::isfinite(lidar_range_m)) {
    throw ConfigError("obs.lidar_range_m", FormatValue(lidar_range_m), "a length > 0 in metres");
  }
}

}  // namespace egads
