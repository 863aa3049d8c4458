// egads drive: drive episodes with a fixed policy (SUMO's expert driver,
// the pure-pursuit route follower on the ego's own dynamics, or random
// actions) and print the paper's metrics.
#include <iostream>
#include <memory>
#include <optional>
#include <random>

#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/env/metrics.h"
#include "egads/env/random_policy.h"
#include "egads/env/route_follower.h"
#include "egads/env/step_csv.h"
#include "egads/train/run_config.h"

namespace egads::cli {
namespace {

struct DriveArgs {
  std::string net, routes, mode = "random", policy = "sumo";
  int episodes = 5;
  uint64_t seed = 1;
  int vehicles = TrafficOptions{}.vehicles;
  int max_steps = TerminationOptions{}.max_steps;
  double brake_ttc_s = 0.0;
  bool json = false;
  std::string steps_csv;
  ScenarioFlags scenario;
  GuiFlags gui;
  std::vector<std::string> sets;
};

void RunDrive(const DriveArgs& a) {
  EnvOptions opts;
  opts.net_file = a.net;
  ApplyScenarioFlags(a.scenario, a.net, &opts);
  if (opts.net_file.empty()) throw egads::ConfigError("--net", "", "a SUMO network (.net.xml), or --sumocfg FILE");
  opts.routes_file = a.routes;
  opts.mode = ParseRouteMode(a.mode, "--mode");
  if (a.policy != "sumo" && a.policy != "random" && a.policy != "follower")
    throw egads::ConfigError("--policy", a.policy, "one of: sumo, follower, random");
  opts.control = a.policy == "sumo" ? EgoControl::kSumoExpert : EgoControl::kAgent;
  if (a.episodes < 1) throw egads::ConfigError("--episodes", std::to_string(a.episodes), "an integer >= 1");
  opts.seed = a.seed;
  ApplyGuiFlags(a.gui, &opts);
  opts.traffic.vehicles = a.vehicles;
  opts.termination.max_steps = a.max_steps;
  ApplyEnvOverrides(a.sets, &opts);
  DrivingEnv env(opts);
  RandomPolicy random_policy(a.seed);
  if (!(a.brake_ttc_s >= 0.0)) throw egads::ConfigError("--brake-ttc", std::to_string(a.brake_ttc_s), "a number of seconds >= 0");
  const RouteFollower follower({.brake_ttc_s = a.brake_ttc_s});
  std::vector<EpisodeRecord> episodes;
  std::optional<StepCsv> csv;
  if (!a.steps_csv.empty()) csv.emplace(a.steps_csv);
  for (int e = 0; e < a.episodes; ++e) {
    env.Reset();
    const StepResult* r = nullptr;
    int step = 0;
    do {
      if (a.policy == "follower") {
        const std::optional<double> ttc = r ? r->safety.front_ttc_s : std::nullopt;
        const Eigen::Vector2d act = follower.Action(env.ego(), env.route().polyline_m, opts.ego, ttc);
        r = &env.Step(act.x(), act.y());
      } else {
        const Eigen::Vector2d act = random_policy.Action();
        r = &env.Step(act.x(), act.y());
      }
      if (csv) csv->Write(e + 1, ++step, env, *r);
    } while (!r->done);
    episodes.push_back(env.episode());
    const EpisodeRecord& m = episodes.back();
    std::cerr << "episode " << e + 1 << "/" << a.episodes << ": " << ToString(m.termination) << " after "
              << m.steps << " steps, " << static_cast<int>(m.distance_m) << " m, route "
              << static_cast<int>(100 * m.route_completion) << "%, return f1 " << static_cast<int>(m.return_f1)
              << "\n";
  }
  Summary summary = Summarize(episodes);
  if (a.json) {
    nlohmann::json out;
    out["net"] = opts.net_file;
    out["policy"] = a.policy;
    out["mode"] = a.mode;
    out["seed"] = a.seed;
    out["episodes"] = nlohmann::json::array();
    for (const EpisodeRecord& m : episodes) out["episodes"].push_back(m.ToJson());
    out["summary"] = summary.ToJson();
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << FormatSummaryTable({{a.policy + " on " + opts.net_file, summary}});
  }
}

}  // namespace

void AddDriveCommand(CLI::App& app) {
  auto args = std::make_shared<DriveArgs>();
  CLI::App* cmd = app.add_subcommand("drive", "Drive episodes with SUMO's expert or random actions; print OR, ER, ASD, AR, DS");
  cmd->add_option("--net", args->net, "SUMO network (.net.xml)");
  AddScenarioFlags(cmd, &args->scenario);
  cmd->add_option("--routes", args->routes, "Routes file (route pools bg_*, ego_random_*, ego_roundabout_*, or SUMO traffic)");
  cmd->add_option("--mode", args->mode, "Ego route mode: random | roundabout")->capture_default_str();
  cmd->add_option("--policy", args->policy, "sumo (SUMO's driver model, capped at the desired speed) | follower (pure pursuit at 7 m/s on the "
                  "ego's own bicycle model, as the agent drives) | random")
      ->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Number of episodes")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Base seed (episodes, traffic and routes follow from it)")->check(kNonNegativeInt)->capture_default_str();
  cmd->add_option("--vehicles", args->vehicles, "Background vehicles kept in the network")->capture_default_str();
  cmd->add_option("--max-steps", args->max_steps, "Steps per episode at most (0.1 s each)")->capture_default_str();
  cmd->add_option("--brake-ttc", args->brake_ttc_s, "With --policy follower: brake fully while the front TTC (env.front_ttc's corridor) "
                  "is at most this many seconds; 0 = blind to traffic")
      ->capture_default_str();
  cmd->add_option("--set", args->sets, "Override an env key as a config file would: env.key=value (repeatable)");
  AddGuiFlags(cmd, &args->gui);
  cmd->add_flag("--json", args->json, "Print one JSON object with `episodes` and `summary`");
  cmd->add_option("--steps-csv", args->steps_csv, "Also write every step to this CSV: position, speed, action, wheel angle, "
                  "lane offset, the route's signed turn within 20 m, front and lateral TTC with their vehicles, every reward term");
  cmd->callback([args] { RunDrive(*args); });
}

}  // namespace egads::cli
