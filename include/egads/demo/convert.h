// Turns FCD files into a demonstration dataset (HDF5, Minari layout): for
// each ego trajectory, Ceres fits the actions of our bicycle model
// (action_fit.h), the rasterizer renders the observations from the FCD
// states of every vehicle (no SUMO needed), and the environment's own
// StepScorer computes rewards, TTCs and termination flags.
//
//   egads::demo::ConvertOptions opts;
//   opts.env.net_file = "networks/town03/town03.net.xml";
//   opts.env.obs.types = {"birdeye"};
//   opts.sources = SourcesFromRecordDir("runs/demos/town03");   // or {{.fcd = "my.fcd.xml", .ego_ids = {"veh3"}}}
//   opts.out = "runs/demos/town03.h5";
//   egads::demo::ConvertStats s = egads::demo::ConvertFcd(opts);
//
// The FCD is streamed: only the trajectories of the egos being converted
// (and the vehicles near them) are held, so memory does not grow with the
// file. An ego's episode is its time in the file (or the window its record
// manifest names), split where it jumps (SUMO changes lanes in one step
// unless run with --lanechange.duration; it teleports stuck vehicles), and
// cut where the environment's termination rules end it.
// Any error leaves no dataset behind (written to a temporary name).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "egads/demo/action_fit.h"
#include "egads/env/driving_env.h"

namespace egads::demo {

struct ConvertSource {
  std::string fcd;
  std::vector<std::string> ego_ids;  // egos by id ...
  std::string ego_type;              // ... or every vehicle of this type ...
  bool all = false;                  // ... or every vehicle
  nlohmann::json manifest;           // from `demo record` (route, window, sizes); null for plain FCD
};

// One source per episode of a `demo record` directory.
std::vector<ConvertSource> SourcesFromRecordDir(const std::string& dir);

struct ConvertOptions {
  EnvOptions env;  // net, observation, reward, TTC, termination and ego options
  std::vector<ConvertSource> sources;
  std::string out;  // .h5 path
  // The per-step training reward stored as `rewards` (all terms are in infos).
  std::function<double(const RewardTerms&)> training_reward = [](const RewardTerms& r) { return r.f2; };
  FitOptions fit;
  int min_steps = 10;                       // shorter trajectories are skipped (and reported)
  // Where the fitted actions lose the recorded track by more than this (a
  // U-turn or a stop harder than the bicycle can do), the episode is cut
  // (truncated) before that state: later states are not what its actions do.
  double max_fit_error_m = 2.0;
  double default_length_m = 5.0;            // sizes of vehicles no manifest names:
  double default_width_m = 1.8;             // SUMO's default passenger car
};

struct ConvertStats {
  int episodes = 0;
  long long steps = 0;
  long long fcd_timesteps = 0;
  long long fcd_bytes = 0;
  double seconds = 0, fit_seconds = 0, render_seconds = 0;
  double worst_rms_position_m = 0, worst_max_position_m = 0;  // over the kept states
  int cut_episodes = 0;              // episodes cut where the fit lost the track
  int split_jumps = 0;               // jumps (instant lane changes, teleports) a trajectory was split at
  std::vector<std::string> skipped;  // "<fcd>: <ego>: why"
};

ConvertStats ConvertFcd(const ConvertOptions& options,
                        const std::function<void(const std::string&)>& log = {});

}  // namespace egads::demo
