// Records expert drives: SUMO's own driver model drives the ego on the same
// ego routes and traffic as training (EgoControl::kSumoExpert, the expert of
// `egads drive --policy sumo`), and SUMO itself writes each episode's
// trajectories as FCD output (every vehicle, every 0.1 s step), beside a
// JSON manifest of the episode.
//
//   egads::demo::RecordOptions opts;
//   opts.env.net_file = "networks/town03/town03.net.xml";
//   opts.episodes = 20;
//   opts.out_dir = "runs/demos/town03";
//   auto episodes = egads::demo::RecordDemos(opts, [](const auto& e) { print(e); });
//
// OUT/episode_<k>.fcd.xml is a plain SUMO FCD file (positions to 6
// decimals); OUT/episode_<k>.json names the net, routes file, ego id and
// route edges, the seed, the episode's window in the FCD's timestep times
// (start_time_s: the state the episode starts in; end_time_s: its last
// step), how it ended, and the length and width of every vehicle that came
// within the observation range (FCD carries no sizes). Both are written
// under a temporary name and renamed once complete.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "egads/env/driving_env.h"

namespace egads::demo {

inline constexpr const char* kManifestFormat = "egads-demo-record-1";

struct RecordOptions {
  EnvOptions env;   // control is set to the SUMO expert; obs types are not needed
  int episodes = 20;
  std::string out_dir;
};

struct RecordedEpisode {
  std::string fcd_path, manifest_path;
  nlohmann::json manifest;
  EpisodeRecord record;
};

std::vector<RecordedEpisode> RecordDemos(const RecordOptions& options,
                                         const std::function<void(const RecordedEpisode&)>& on_episode = {});

// The manifests of a record directory, in episode order; IoError when it
// has none or one is malformed.
std::vector<nlohmann::json> ReadManifests(const std::string& dir);

}  // namespace egads::demo
