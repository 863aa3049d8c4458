// Demonstration episodes on disk: one HDF5 file in the Minari layout, one
// group per episode, readable from Python with h5py.
//
//   egads::demo::DatasetWriter writer("demos.h5", {{"net", "a.net.xml"}});
//   writer.Add(episode);                 // episode_0, written at once
//   writer.Add(other);                   // episode_1
//   writer.Close();                      // demos.h5.tmp -> demos.h5
//
//   egads::demo::DatasetInfo info = egads::demo::ReadDatasetInfo("demos.h5");
//   egads::demo::DemoEpisode e = egads::demo::ReadDemoEpisode("demos.h5", 1);
//
// Layout (N = steps of the episode; H, W, C as in DemoEpisode):
//   /episode_<i>/observations/<type>   uint8   (N+1, H, W, C), deflate, one frame a chunk
//   /episode_<i>/actions               float32 (N, 2)   accel, steer in [-1, 1]
//   /episode_<i>/rewards               float32 (N)
//   /episode_<i>/terminations          uint8   (N)      0/1
//   /episode_<i>/truncations           uint8   (N)      0/1
//   /episode_<i>/infos/<name>          float32 (N)
//   attributes of /episode_<i>: id, total_steps, net, source, ego_id,
//     fit_rms_position_m, fit_rms_heading_rad, fit_rms_speed_mps,
//     fit_max_position_m, obs_options (a JSON string)
//   attributes of /: total_episodes, total_steps (int64), format_version
//     ("egads-demo-1") and the writer's root_attributes
//
// Strings are variable-length UTF-8 (h5py reads them as str). The file only
// appears under its name once Close() succeeds; a writer destroyed before
// (e.g. by an exception) removes its temporary file.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "egads/sense/observation.h"

namespace egads::demo {

inline constexpr const char* kFormatVersion = "egads-demo-1";

// The frame an episode's images were drawn in, as its obs_options attribute
// stores it: image types and size, the env.* keys that change what the
// images show, and the lidar's rays and range.
nlohmann::json ObsOptionsJson(const ObservationOptions& o);

// The first env.* frame key (obs_range_m, d_behind_m, history,
// speed_gauge_mps, route_width_m, traffic_lights) on which a stored
// obs_options differs from a run's options, with both values; nullopt when
// they agree. A key missing from `stored` (a dataset written before it
// existed) counts as its default. Image types and size are checked apart.
struct FrameMismatch {
  std::string key;
  double want = 0.0, has = 0.0;
};
std::optional<FrameMismatch> CompareFrame(const nlohmann::json& stored, const ObservationOptions& run);

struct DemoEpisode {
  // Attributes.
  std::string net;     // net file path
  std::string source;  // source FCD file
  std::string ego_id;
  double fit_rms_position_m = 0, fit_rms_heading_rad = 0, fit_rms_speed_mps = 0,
         fit_max_position_m = 0;
  nlohmann::json obs_options =
      nlohmann::json::object();  // stored as the JSON string attribute "obs_options"

  // Data; N = number of actions (steps).
  int height = 0, width = 0;            // image size of every obs type
  std::map<std::string, int> channels;  // obs type -> C
  std::map<std::string, std::vector<uint8_t>>
      observations;                                // obs type -> (N+1)*H*W*C bytes, HWC, row-major
  std::vector<float> actions;                      // N*2 (accel, steer) in [-1, 1]
  std::vector<float> rewards;                      // N
  std::vector<uint8_t> terminations, truncations;  // N each, 0/1
  std::map<std::string, std::vector<float>>
      infos;  // name -> N values each (f1, f2, r_c, speed, ...)

  int steps() const { return static_cast<int>(rewards.size()); }

  // Throws std::logic_error (EGADS_CHECK) naming the field whose size or
  // values do not fit: every obs type needs a channel count > 0 and
  // (N+1)*H*W*C bytes (H, W > 0 when there are observations), actions N*2
  // values in [-1, 1], terminations/truncations N values of 0/1, every info
  // N values. Names must be non-empty and contain no '/'.
  void Validate() const;
};

class DatasetWriter {
 public:
  // Creates path + ".tmp" (IoError when it cannot). root_attributes is null
  // or an object of string/number values, written by Close(); it must not
  // use the names total_episodes, total_steps or format_version.
  explicit DatasetWriter(std::string path, nlohmann::json root_attributes = {});
  ~DatasetWriter();  // without Close(): removes path.tmp
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Validates the episode and writes it as group episode_<episodes()>;
  // nothing is kept in memory. A failed write leaves no partial group.
  void Add(const DemoEpisode& episode);

  // Writes the root attributes, closes the file and renames path.tmp to path
  // (replacing an existing file). Call once; no Add() afterwards.
  void Close();

  int episodes() const { return episodes_; }
  long long steps() const { return steps_; }

 private:
  std::string path_;
  std::string tmp_path_;
  nlohmann::json root_attributes_;
  std::int64_t file_ = -1;  // hid_t of the open .tmp file, -1 when closed
  int episodes_ = 0;
  long long steps_ = 0;
  bool closed_ = false;
};

struct DatasetInfo {
  int episodes = 0;
  long long steps = 0;
  std::string format_version;
  nlohmann::json attributes =
      nlohmann::json::object();  // root attributes other than the three above
};

// IoError naming path when it is missing, not HDF5, or not an egads demo
// dataset (format_version must be kFormatVersion).
DatasetInfo ReadDatasetInfo(const std::string& path);

// Episode `index` (0-based); IoError naming path and "episode_<index>" when
// the group is missing or its data has the wrong type or shape.
DemoEpisode ReadDemoEpisode(const std::string& path, int index);

}  // namespace egads::demo
