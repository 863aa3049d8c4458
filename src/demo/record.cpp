#include "egads/demo/record.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/common/seed.h"

namespace egads::demo {
namespace fs = std::filesystem;

namespace {

std::string EpisodeStem(const std::string& dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "episode_%04d", k);
  return (fs::path(dir) / name).string();
}

void Rename(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw IoError(to, "a writable file", ec.message());
}

}  // namespace

std::vector<RecordedEpisode> RecordDemos(const RecordOptions& options,
                                         const std::function<void(const RecordedEpisode&)>& on_episode) {
  if (options.episodes < 1) throw ConfigError("--episodes", std::to_string(options.episodes), "an integer >= 1");
  if (options.out_dir.empty()) throw ConfigError("--out", "", "a directory for the recorded episodes");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw IoError(options.out_dir, "a writable directory", ec.message());

  EnvOptions env_options = options.env;
  env_options.control = EgoControl::kSumoExpert;
  env_options.obs.types.clear();
  std::vector<RecordedEpisode> episodes;
  std::string pending_fcd;  // the FCD SUMO is still writing (closed at the next reload)
  {
    DrivingEnv env(env_options);
    for (int k = 0; k < options.episodes; ++k) {
      const std::string stem = EpisodeStem(options.out_dir, k);
      const uint64_t seed = MixSeed(env_options.seed + 1000003ULL * k);
      env.sumo().set_extra_args({"--fcd-output", stem + ".fcd.xml.tmp", "--precision", "6"});
      env.Reset(seed);  // reloads SUMO: the previous episode's FCD file is complete
      if (!pending_fcd.empty()) Rename(pending_fcd + ".tmp", pending_fcd);
      pending_fcd = stem + ".fcd.xml";

      std::map<std::string, std::pair<double, double>> sizes;  // vehicle id -> (length, width)
      auto note_sizes = [&] {
        sizes[env.ego().id] = {env.ego().length_m, env.ego().width_m};
        for (const VehicleState& v : env.neighbours()) sizes.emplace(v.id, std::make_pair(v.length_m, v.width_m));
      };
      // SUMO labels a step's output with the time the step began: the state
      // libsumo shows at time T is FCD's timestep T - dt.
      const double dt = env_options.ego.dt_s;
      const double start_time = env.sumo().time_s() - dt;
      note_sizes();
      for (;;) {
        if (env.Step(0, 0).done) break;
        note_sizes();
      }
      RecordedEpisode e;
      e.fcd_path = pending_fcd;
      e.manifest_path = stem + ".json";
      e.record = env.episode();
      nlohmann::json sizes_json = nlohmann::json::object();
      for (const auto& [id, lw] : sizes) sizes_json[id] = {{"length_m", lw.first}, {"width_m", lw.second}};
      e.manifest = {{"format", kManifestFormat},
                    {"fcd", fs::path(pending_fcd).filename().string()},
                    {"net", env_options.net_file},
                    {"routes", env_options.routes_file},
                    {"mode", ToString(env_options.mode)},
                    {"episode", k},
                    {"seed", seed},
                    {"ego_id", env.ego().id},
                    {"route_edges", env.route().edges},
                    {"start_time_s", start_time},
                    {"end_time_s", env.sumo().time_s() - dt},
                    {"steps", e.record.steps},
                    {"episode_record", e.record.ToJson()},
                    {"vehicle_sizes", sizes_json}};
      WriteFileAtomically(e.manifest_path, e.manifest.dump(1));
      episodes.push_back(e);
      if (on_episode) on_episode(e);
    }
  }  // closing SUMO completes the last FCD file
  Rename(pending_fcd + ".tmp", pending_fcd);
  return episodes;
}

std::vector<nlohmann::json> ReadManifests(const std::string& dir) {
  if (!fs::is_directory(dir)) throw IoError(dir, "a directory written by `egads demo record`");
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().filename().string().rfind("episode_", 0) == 0)
      paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) throw IoError(dir, "episode_<k>.json manifests written by `egads demo record`");
  std::vector<nlohmann::json> manifests;
  for (const std::string& p : paths) {
    std::ifstream in(p);
    nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || j.value("format", "") != kManifestFormat)
      throw IoError(p, std::string("a demo manifest in the ") + kManifestFormat + " format");
    for (const char* key : {"fcd", "net", "ego_id", "route_edges", "start_time_s", "end_time_s"})
      if (!j.contains(key)) throw IoError(p, std::string("the key '") + key + "' in the demo manifest");
    j["dir"] = dir;
    manifests.push_back(std::move(j));
  }
  return manifests;
}

}  // namespace egads::demo
