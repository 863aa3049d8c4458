// egads demo record | convert | info: expert demonstrations as SUMO FCD
// files and as HDF5 datasets (Minari layout) for training with --demos.
#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>

#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/demo/convert.h"
#include "egads/demo/dataset.h"
#include "egads/demo/record.h"
#include "egads/train/run_config.h"

namespace egads::cli {
namespace {

struct RecordArgs {
  std::string net, routes, mode = "random", config = DefaultConfigPath(), out;
  std::vector<std::string> sets;
  int episodes = 20;
  uint64_t seed = 1;
  bool quiet = false;
};

void RunRecord(const RecordArgs& a) {
  RunConfig config = LoadRunConfig(a.config, a.sets);
  demo::RecordOptions opts;
  opts.env = config.env;
  opts.env.net_file = a.net;
  opts.env.routes_file = a.routes;
  opts.env.mode = ParseRouteMode(a.mode, "--mode");
  opts.env.seed = a.seed;
  opts.episodes = a.episodes;
  opts.out_dir = a.out;
  int ended_well = 0;
  demo::RecordDemos(opts, [&](const demo::RecordedEpisode& e) {
    ended_well += e.record.termination == TerminationReason::kDestination;
    if (!a.quiet)
      std::cerr << "episode " << e.manifest["episode"].get<int>() + 1 << "/" << a.episodes << ": "
                << ToString(e.record.termination) << " after " << e.record.steps << " steps, "
                << static_cast<int>(e.record.distance_m) << " m -> " << e.fcd_path << "\n";
  });
  std::cout << "recorded " << a.episodes << " expert episodes (" << ended_well << " reached the destination) in "
            << a.out << "\n";
}

struct ConvertArgs {
  std::string fcd, from, net, ego, ego_type, obs, config = DefaultConfigPath(), out;
  std::vector<std::string> sets;
  int image_size = 0, min_steps = 10;
  double heading_weight = demo::ConvertOptions{}.fit.heading_weight;
  double max_fit_error = demo::ConvertOptions{}.max_fit_error_m;
  bool all = false, quiet = false, json = false;
};

void RunConvert(const ConvertArgs& a) {
  RunConfig config = LoadRunConfig(a.config, a.sets);
  demo::ConvertOptions opts;
  opts.env = config.env;
  opts.env.obs.types = a.obs.empty() ? std::vector<std::string>{config.obs_type()} : SplitList(a.obs);
  if (a.image_size) opts.env.obs.image_size_px = a.image_size;
  for (const std::string& t : opts.env.obs.types) ObservationChannels(t, "--obs");  // names a bad type and the flag
  const TrainSchedule schedule = config.train;
  opts.training_reward = [schedule](const RewardTerms& r) { return TrainingReward(r, schedule); };
  opts.min_steps = a.min_steps;
  opts.fit.heading_weight = a.heading_weight;
  opts.max_fit_error_m = a.max_fit_error;
  opts.out = a.out;
  if (!a.from.empty() && !a.fcd.empty()) throw ConfigError("--from", a.from, "either --from or --fcd, not both");
  if (!a.from.empty()) {
    opts.sources = demo::SourcesFromRecordDir(a.from);
    std::string net = a.net.empty() ? opts.sources.front().manifest.at("net").get<std::string>() : a.net;
    opts.env.net_file = net;
  } else {
    if (a.fcd.empty()) throw ConfigError("--fcd", "", "FCD files (comma-separated) or --from DIR");
    if (a.net.empty()) throw ConfigError("--net", "", "the SUMO network the FCD was recorded on");
    const int selectors = !a.ego.empty() + !a.ego_type.empty() + a.all;
    if (selectors != 1) throw ConfigError("--ego", a.ego, "exactly one of --ego ID[,ID], --ego-type T, --all");
    opts.env.net_file = a.net;
    for (const std::string& f : SplitList(a.fcd))
      opts.sources.push_back({.fcd = f, .ego_ids = SplitList(a.ego), .ego_type = a.ego_type, .all = a.all});
  }
  demo::ConvertStats s = demo::ConvertFcd(opts, [&](const std::string& line) {
    if (!a.quiet) std::cerr << line << "\n";
  });
  for (const std::string& why : s.skipped) std::cerr << "skipped " << why << "\n";
  std::printf("wrote %s: %d episodes, %lld steps; %lld FCD timesteps (%.1f MB) in %.1f s (%.0f steps/s; fit %.1f s, "
              "render %.1f s); worst fit RMS %.3f m, max %.3f m; %d cut where the fit lost the track, %d jumps split at\n",
              a.out.c_str(), s.episodes, s.steps, s.fcd_timesteps, s.fcd_bytes / 1e6, s.seconds,
              s.steps / std::max(s.seconds, 1e-9), s.fit_seconds, s.render_seconds, s.worst_rms_position_m,
              s.worst_max_position_m, s.cut_episodes, s.split_jumps);
}

struct InfoArgs {
  std::string path;
  bool json = false;
};

void RunInfo(const InfoArgs& a) {
  demo::DatasetInfo info = demo::ReadDatasetInfo(a.path);
  std::array<std::array<long long, 10>, 2> hist{};
  double worst_rms = 0, sum_rms = 0;
  nlohmann::json episodes = nlohmann::json::array();
  std::vector<std::string> types;
  for (int i = 0; i < info.episodes; ++i) {
    demo::DemoEpisode e = demo::ReadDemoEpisode(a.path, i);
    if (i == 0)
      for (const auto& [t, c] : e.channels) types.push_back(t);
    for (size_t k = 0; k < e.actions.size(); ++k) {
      const int bin = std::clamp(static_cast<int>((e.actions[k] + 1.0f) * 5.0f), 0, 9);
      ++hist[k % 2][bin];
    }
    worst_rms = std::max(worst_rms, e.fit_rms_position_m);
    sum_rms += e.fit_rms_position_m;
    double ret = 0;
    for (float r : e.rewards) ret += r;
    episodes.push_back({{"ego_id", e.ego_id}, {"source", e.source}, {"steps", e.steps()},
                        {"return", ret}, {"terminated", !e.terminations.empty() && e.terminations.back()},
                        {"fit_rms_position_m", e.fit_rms_position_m}, {"fit_max_position_m", e.fit_max_position_m},
                        {"fit_rms_heading_rad", e.fit_rms_heading_rad}, {"fit_rms_speed_mps", e.fit_rms_speed_mps}});
  }
  nlohmann::json out = {{"path", a.path}, {"episodes", info.episodes}, {"steps", info.steps},
                        {"format_version", info.format_version}, {"observations", types},
                        {"attributes", info.attributes},
                        {"mean_fit_rms_position_m", info.episodes ? sum_rms / info.episodes : 0.0},
                        {"worst_fit_rms_position_m", worst_rms},
                        {"accel_histogram", hist[0]}, {"steer_histogram", hist[1]},
                        {"per_episode", episodes}};
  if (a.json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("%s: %d episodes, %lld steps (%s)\nobservations:", a.path.c_str(), info.episodes, info.steps,
              info.format_version.c_str());
  for (const std::string& t : types) std::printf(" %s", t.c_str());
  std::printf("\nfit position RMS: mean %.3f m, worst %.3f m\n", info.episodes ? sum_rms / info.episodes : 0.0,
              worst_rms);
  for (int d = 0; d < 2; ++d) {
    std::printf("%s histogram over [-1, 1] (10 bins):", d == 0 ? "accel" : "steer");
    for (long long n : hist[d]) std::printf(" %lld", n);
    std::printf("\n");
  }
  std::printf("%-5s %-10s %6s %10s %9s %9s\n", "ep", "ego", "steps", "return", "fit RMS", "fit max");
  for (size_t i = 0; i < episodes.size(); ++i) {
    const auto& e = episodes[i];
    std::printf("%-5zu %-10s %6d %10.1f %8.3fm %8.3fm\n", i, e["ego_id"].get<std::string>().c_str(),
                e["steps"].get<int>(), e["return"].get<double>(), e["fit_rms_position_m"].get<double>(),
                e["fit_max_position_m"].get<double>());
  }
}

}  // namespace

void AddDemoCommands(CLI::App& app) {
  CLI::App* demo = app.add_subcommand("demo", "Expert demonstrations: record SUMO drives, convert FCD to a dataset");
  demo->require_subcommand(1);

  auto r = std::make_shared<RecordArgs>();
  CLI::App* record = demo->add_subcommand(
      "record", "SUMO's driver model drives the ego on training routes; SUMO writes FCD + a manifest per episode");
  record->add_option("--net", r->net, "SUMO network (.net.xml)")->required();
  record->add_option("--routes", r->routes, "Routes file (route pools and/or SUMO traffic)");
  record->add_option("--mode", r->mode, "Ego route mode: random | roundabout")->capture_default_str();
  record->add_option("--episodes", r->episodes, "Episodes to record")->capture_default_str();
  record->add_option("--seed", r->seed, "Base seed (routes and traffic follow from it)")->check(kNonNegativeInt)->capture_default_str();
  record->add_option("--config", r->config, "Training config whose env section (traffic, termination) is used")
      ->capture_default_str();
  record->add_option("--set", r->sets, "Override a config key: section.key=value (repeatable)");
  record->add_option("--out", r->out, "Output directory (episode_<k>.fcd.xml, episode_<k>.json)")->required();
  record->add_flag("--quiet", r->quiet, "No line per episode");
  record->callback([r] { RunRecord(*r); });

  auto c = std::make_shared<ConvertArgs>();
  CLI::App* convert = demo->add_subcommand(
      "convert", "FCD files -> HDF5 demo dataset (Ceres-fitted actions, rendered observations, rewards)");
  convert->add_option("--fcd", c->fcd, "FCD files, comma-separated (from demo record or plain sumo --fcd-output)");
  convert->add_option("--from", c->from, "A `demo record` directory: every episode, egos from its manifests");
  convert->add_option("--net", c->net, "SUMO network the FCD was recorded on (default with --from: the manifest's)");
  convert->add_option("--ego", c->ego, "Ego vehicle ids, comma-separated");
  convert->add_option("--ego-type", c->ego_type, "Every vehicle of this vType is an ego");
  convert->add_flag("--all", c->all, "Every vehicle is an ego");
  convert->add_option("--obs", c->obs, "Observation types, comma-separated (default: the config's)");
  convert->add_option("--image-size", c->image_size, "64 or 128 (default: the config's)");
  convert->add_option("--config", c->config, "Training config (observation, reward, termination options)")
      ->capture_default_str();
  convert->add_option("--set", c->sets, "Override a config key: section.key=value (repeatable)");
  convert->add_option("--fit-heading-weight", c->heading_weight,
                      "Weight of heading errors in the action fit, per rad (position: 1 per m)")
      ->capture_default_str();
  convert->add_option("--max-fit-error", c->max_fit_error,
                      "Cut an episode where the fitted actions miss the recorded track by more (m)")
      ->capture_default_str();
  convert->add_option("--min-steps", c->min_steps, "Skip ego trajectories shorter than this")->capture_default_str();
  convert->add_option("--out", c->out, "Dataset to write (.h5)")->required();
  convert->add_flag("--quiet", c->quiet, "No line per episode");
  convert->callback([c] { RunConvert(*c); });

  auto i = std::make_shared<InfoArgs>();
  CLI::App* info = demo->add_subcommand("info", "Episodes, steps, fit quality and action histograms of a dataset");
  info->add_option("path", i->path, "Dataset (.h5)")->required();
  info->add_flag("--json", i->json, "Print JSON");
  info->callback([i] { RunInfo(*i); });
}

}  // namespace egads::cli
