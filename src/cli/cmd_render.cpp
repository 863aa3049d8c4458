// egads render: a drive as PNG frames and an H.264 video per observation
// type with a HUD (speed, action, reward terms, TTCs, why it ended), driven
// by a trained policy (--run), SUMO's expert or random actions.
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>

#include "egads/cli/commands.h"
#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/env/step_video.h"
#include "egads/train/evaluate.h"

namespace egads::cli {
namespace {

struct RenderArgs {
  std::string run, net, routes, out, obs, mode, policy = "sumo";
  std::vector<std::string> sets;
  int image_size = 128, steps = 1000, episodes = 1, video_px = 512, vehicles = TrafficOptions{}.vehicles;
  uint64_t seed = 1;
  bool no_png = false, best = false;
  ScenarioFlags scenario;
  GuiFlags gui;
};

std::string FileName(std::string type) {
  for (char& c : type)
    if (c == ':' || c == '+') c = '_';
  return type;
}

void RunRender(const RenderArgs& a) {
  if (a.steps < 1) throw egads::ConfigError("--steps", std::to_string(a.steps), "an integer >= 1");
  if (a.episodes < 1) throw egads::ConfigError("--episodes", std::to_string(a.episodes), "an integer >= 1");
  const bool use_policy = !a.run.empty();
  if (a.best && !use_policy) throw egads::ConfigError("--best", "", "--run as well: the best checkpoint of a run");
  EnvOptions opts;
  std::unique_ptr<agent::Agent> agent;
  std::string reward_name = "f2";
  if (use_policy) {
    const RunConfig config = WithEnvOverrides(LoadRunDirConfig(a.run), a.sets);
    agent = LoadRunAgent(a.run, config, a.best ? kBestCheckpoint : "checkpoint");
    if (a.best) std::cerr << "[render] " << DescribeBest(a.run) << "\n";
    opts = config.env;
    if (!a.net.empty()) {
      opts.net_file = a.net;
      opts.routes_file = BundledRoutesFor(a.net);
    }
    if (!a.obs.empty()) throw egads::ConfigError("--obs", a.obs, "no value with --run: the policy sees its own type");
    reward_name = config.train.reward == RewardKind::kF1 ? "f1" : "f2";
  } else {
    if (a.net.empty() && a.scenario.sumocfg.empty())
      throw egads::ConfigError("--net", "", "a SUMO network (.net.xml) or --sumocfg FILE, or --run DIR to watch a policy");
    if (a.policy != "sumo" && a.policy != "random")
      throw egads::ConfigError("--policy", a.policy, "one of: sumo, random (or --run DIR for a trained policy)");
    opts.net_file = a.net;
    opts.control = a.policy == "sumo" ? EgoControl::kSumoExpert : EgoControl::kAgent;
    opts.traffic.vehicles = a.vehicles;
    opts.obs.types = a.obs.empty() ? BaseObservationTypes() : SplitList(a.obs);
    for (const std::string& t : opts.obs.types) ObservationChannels(t, "--obs");  // errors name the flag
    opts.obs.image_size_px = a.image_size;
    opts.obs.Validate();
    ApplyEnvOverrides(a.sets, &opts);
  }
  if (!a.scenario.sumocfg.empty() && use_policy) opts.routes_file = "";  // the run's routes belong to its network
  ApplyScenarioFlags(a.scenario, a.net, &opts);
  if (!a.routes.empty()) opts.routes_file = a.routes;
  if (!a.mode.empty()) opts.mode = ParseRouteMode(a.mode, "--mode");
  opts.seed = a.seed;
  ApplyGuiFlags(a.gui, &opts);
  DrivingEnv env(opts);
  CreateDirectories(a.out, "the rendered drive, --out");
  std::vector<std::unique_ptr<StepVideo>> videos;
  for (const std::string& type : opts.obs.types) {
    videos.push_back(std::make_unique<StepVideo>(a.out + "/" + FileName(type) + ".mp4", a.video_px));
    if (!a.no_png) CreateDirectories(a.out + "/" + FileName(type), "the rendered frames, --out");
  }
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int written = 0, episode = 0;
  std::vector<std::string> endings;
  while (episode < a.episodes && written < a.steps) {
    const Observation* obs = &env.Reset(a.seed + 7919ULL * episode);
    agent::ActState state = use_policy ? agent->InitialState() : agent::ActState{};
    double ret = 0.0;
    for (int step = 0; written < a.steps; ++step) {
      // The step redraws the image buffers: keep what the driver saw.
      std::vector<cv::Mat> seen;
      for (const NamedImage& im : obs->images) seen.push_back(im.image.clone());
      double accel = u(rng), steer = u(rng);
      if (use_policy) {
        std::vector<float> act = agent->Act(ViewOf(seen[0]), &state, /*explore=*/false);
        accel = act[0], steer = act[1];
      }
      const StepResult& r = env.Step(accel, steer);
      ret += reward_name == "f1" ? r.reward.f1 : r.reward.f2;
      const HudContext hud{.episode = episode, .step = step, .return_so_far = ret, .return_name = reward_name,
                           .speed_mps = env.ego().speed_mps};
      for (size_t i = 0; i < seen.size(); ++i) {
        videos[i]->Add(seen[i], r, hud);
        if (!a.no_png) {
          char name[40];
          std::snprintf(name, sizeof(name), "/ep%02d_%04d.png", episode, step);
          Rasterizer::WritePng(seen[i], a.out + "/" + FileName(opts.obs.types[i]) + name);
        }
      }
      ++written;
      obs = r.obs;
      if (r.done) {
        endings.push_back(ToString(r.reason) + " after " + std::to_string(step + 1) + " steps");
        break;
      }
    }
    ++episode;
  }
  for (auto& v : videos) v->Close();
  std::cerr << "wrote " << written << " frames of " << opts.obs.types.size() << " observation type(s), "
            << episode << " episode(s) driven by " << (use_policy ? "the policy of " + a.run : a.policy) << ", to "
            << a.out << " (" << FileName(opts.obs.types[0]) << ".mp4, H.264 at " << a.video_px << " px"
            << (a.no_png ? "" : "; PNGs under <type>/") << ")\n";
  for (size_t i = 0; i < endings.size(); ++i) std::cerr << "  episode " << i + 1 << ": " << endings[i] << "\n";
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Watch a drive: H.264 video with a HUD and PNG frames per observation type (a trained policy, SUMO or random)");
  cmd->add_option("--run,--checkpoint", args->run, "Run directory of egads train: its policy drives (deterministic)");
  cmd->add_flag("--best", args->best, "With --run: its best checkpoint drives (egads eval --best), not the last one");
  cmd->add_option("--net", args->net, "SUMO network (.net.xml); with --run, default the training network");
  cmd->add_option("--routes", args->routes, "Routes file");
  cmd->add_option("--set", args->sets, "Override an env key as a config file would (with --run: of the run's config), env.key=value (repeatable)");
  AddScenarioFlags(cmd, &args->scenario);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--obs", args->obs,
                  "Observation types, comma-separated (birdeye, lidar, lidar_noground, semantic, fusion:a+b); "
                  "default all (not with --run)");
  cmd->add_option("--image-size", args->image_size, "Observation size in pixels, a multiple of 8 (not with --run)")
      ->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Episodes to drive")->capture_default_str();
  cmd->add_option("--steps", args->steps, "Frames at most, over all episodes")->capture_default_str();
  cmd->add_option("--video-size", args->video_px, "Height of the video's observation view (nearest upscale)")
      ->capture_default_str();
  cmd->add_flag("--no-png", args->no_png, "Only the videos, no PNG per frame");
  cmd->add_option("--policy", args->policy, "Without --run: sumo | random")->capture_default_str();
  cmd->add_option("--mode", args->mode, "random | roundabout (default: the run's, else random)");
  cmd->add_option("--vehicles", args->vehicles, "Background vehicles (not with --run)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  AddGuiFlags(cmd, &args->gui);
  cmd->callback([args] { RunRender(*args); });
}

}  // namespace egads::cli
