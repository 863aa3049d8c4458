#include "egads/sense/observation.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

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
int PartChannels(const std::string& type, const std::string& part) {
  const std::size_t dot = part.find('.');
  const std::string base = part.substr(0, dot);
  if (BaseIndex(base) < 0) {
    throw ConfigError("obs.types", type,
                      "fusion parts among " + Join(BaseObservationTypes()) + " (got '" + base + "')");
  }
  if (dot == std::string::npos) return int(ChannelNames(base).size());
  const std::string ch = part.substr(dot + 1);
  const auto& names = ChannelNames(base);
  if (std::find(names.begin(), names.end(), ch) == names.end()) {
    throw ConfigError("obs.types", type,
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

int ObservationChannels(const std::string& type) {
  if (BaseIndex(type) >= 0) return int(ChannelNames(type).size());
  const std::string prefix = "fusion:";
  if (type.rfind(prefix, 0) != 0) throw ConfigError("obs.types", type, AllowedTypes());
  const std::string spec = type.substr(prefix.size());
  if (spec.empty()) throw ConfigError("obs.types", type, AllowedTypes());
  int channels = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = spec.find('+', start);
    const std::string part = spec.substr(start, plus == std::string::npos ? plus : plus - start);
    if (part.empty()) throw ConfigError("obs.types", type, AllowedTypes());
    channels += PartChannels(type, part);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  return channels;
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
  if (tile_px < 32 || tile_px > 4096) {
    throw ConfigError("obs.tile_px", std::to_string(tile_px), "an integer in [32, 4096]");
  }
  if (!(tile_cache_mb > 0.0) || !std::isfinite(tile_cache_mb)) {
    throw ConfigError("obs.tile_cache_mb", FormatValue(tile_cache_mb), "a memory budget > 0 in MB");
  }
}

ObservationOptions ObservationOptions::FromJson(const nlohmann::json& root) {
  const nlohmann::json& j = (root.is_object() && root.contains("obs")) ? root.at("obs") : root;
  if (!j.is_object()) throw ConfigError("obs", j.dump(), "an object");
  ObservationOptions o;

  auto get_int = [&](const char* key, int& out) {
    const auto& v = j.at(key);
    if (!v.is_number_integer()) {
      throw ConfigError(std::string("obs.") + key, v.dump(), "an integer");
    }
    out = v.get<int>();
  };
  auto get_double = [&](const char* key, double& out) {
    const auto& v = j.at(key);
    if (!v.is_number()) throw ConfigError(std::string("obs.") + key, v.dump(), "a number");
    out = v.get<double>();
  };

  for (const auto& [key, value] : j.items()) {
    if (key == "types") {
      o.types.clear();
      if (value.is_string()) {
        // "birdeye,lidar"
        std::string s = value.get<std::string>();
        std::size_t start = 0;
        while (start <= s.size()) {
          std::size_t comma = s.find(',', start);
          std::string t = s.substr(start, comma == std::string::npos ? comma : comma - start);
          t.erase(0, t.find_first_not_of(" \t"));
          t.erase(t.find_last_not_of(" \t") + 1);
          if (!t.empty()) o.types.push_back(t);
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      } else if (value.is_array()) {
        for (const auto& t : value) {
          if (!t.is_string()) throw ConfigError("obs.types", t.dump(), "type names as strings");
          o.types.push_back(t.get<std::string>());
        }
      } else {
        throw ConfigError("obs.types", value.dump(), "an array of type names or a comma-separated string");
      }
    } else if (key == "image_size") {
      get_int("image_size", o.image_size_px);
    } else if (key == "range_m") {
      get_double("range_m", o.range_m);
    } else if (key == "d_behind_m") {
      get_double("d_behind_m", o.d_behind_m);
    } else if (key == "history") {
      get_int("history", o.history);
    } else if (key == "speed_gauge_mps") {
      get_double("speed_gauge_mps", o.speed_gauge_mps);
    } else if (key == "lidar_rays") {
      get_int("lidar_rays", o.lidar_rays);
    } else if (key == "lidar_range_m") {
      get_double("lidar_range_m", o.lidar_range_m);
    } else if (key == "tile_px") {
      get_int("tile_px", o.tile_px);
    } else if (key == "tile_cache_mb") {
      get_double("tile_cache_mb", o.tile_cache_mb);
    } else if (key == "road_layer") {
      const std::string s = value.is_string() ? value.get<std::string>() : value.dump();
      if (s == "direct") {
        o.road_layer = RoadLayerStrategy::kDirect;
      } else if (s == "tiles") {
        o.road_layer = RoadLayerStrategy::kTiles;
      } else {
        throw ConfigError("obs.road_layer", s, "\"direct\" or \"tiles\"");
      }
    } else {
      throw ConfigError("obs." + key, value.dump(),
                        "no such key; known keys: types, image_size, range_m, d_behind_m, history, "
                        "lidar_rays, lidar_range_m, road_layer, tile_px, tile_cache_mb");
    }
  }
  o.Validate();
  return o;
}

}  // namespace egads
