// egads train / eval / imagine: train the NFRL agent on a network, evaluate
// a trained run on several networks, and show what its world model imagines.
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "egads/cli/commands.h"
#include "egads/common/child_process.h"
#include "egads/common/error.h"
#include "egads/train/evaluate.h"
#include "egads/env/route_follower.h"
#include "egads/env/step_csv.h"
#include "egads/train/probe.h"
#include "egads/train/trainer.h"

namespace egads::cli {
namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  std::string net, routes, mode, config = DefaultConfigPath(), out, demos;
  std::vector<std::string> sets;
  int64_t steps = 0;
  bool resume = false, quiet = false;
  uint64_t seed = 0;
  bool seed_given = false;
  ScenarioFlags scenario;
  int threads = 0;
};

void RunTrain(const TrainArgs& a) {
  RunConfig config;
  if (a.resume) {
    config = LoadRunDirConfig(a.out);
    for (const std::string& s : a.sets)
      if (s.rfind("train.total_steps=", 0) != 0)
        throw egads::ConfigError("--set", s, "only train.total_steps (or --steps) when resuming");
  } else {
    config = LoadRunConfig(a.config, a.sets);
  }
  if (!a.net.empty()) config.env.net_file = a.net;
  if (a.resume && (!a.scenario.sumocfg.empty() || !a.scenario.additional.empty()))
    throw egads::ConfigError("--sumocfg/--additional", a.scenario.sumocfg + a.scenario.additional,
                             "no value when resuming: the run keeps its scenario");
  ApplyScenarioFlags(a.scenario, a.net, &config.env);
  if (!a.routes.empty()) config.env.routes_file = a.routes;
  if (!a.mode.empty()) config.env.mode = ParseRouteMode(a.mode, "--mode");
  if (a.seed_given) config.seed = a.seed;
  if (a.threads > 0) config.agent.threads = a.threads;
  if (!a.demos.empty()) {
    if (a.resume) throw egads::ConfigError("--demos", a.demos, "no value when resuming: the run keeps its demos");
    config.train.demos = SplitList(a.demos);
  }
  if (a.steps > 0) config.train.total_steps = a.steps;
  if (a.resume && !a.sets.empty()) {
    // The same grammar and checks as a new run's --set (train.total_steps only).
    nlohmann::json j = config.ToJson();
    for (const std::string& s : a.sets) ApplyOverride(&j, s);
    config.train.total_steps = RunConfigFromJson(j).train.total_steps;
  }
  if (config.env.net_file.empty()) throw egads::ConfigError("--net", "", "a SUMO network (.net.xml)");
  config.Validate();
  Trainer trainer(config, a.out, {.resume = a.resume, .quiet = a.quiet});
  trainer.Run();
}

struct EvalArgs {
  std::string checkpoint, mode, frames, steps_csv;
  std::vector<std::string> nets, sets;
  int episodes = 10, threads = 0;
  uint64_t seed = 1;
  bool json = false, sample_actions = false, trained_actor = false, best = false;
  ScenarioFlags scenario;
  GuiFlags gui;
};

void RunEval(const EvalArgs& a) {
  if (a.episodes < 1) throw egads::ConfigError("--episodes", std::to_string(a.episodes), "an integer >= 1");
  RunConfig config = WithEnvOverrides(LoadRunDirConfig(a.checkpoint), a.sets);
  if (a.threads > 0) config.agent.threads = a.threads;
  if (config.agent.actor_ema > 0.0)
    std::cerr << "[eval] driving the " << (a.trained_actor ? "trained actor" : "actor's weight average")
              << " (agent.actor_ema " << config.agent.actor_ema << ")\n";
  if (a.trained_actor) config.agent.actor_ema = 0.0;  // an agent without the average loads the actor alone
  EnvOptions scenario_env;
  ApplyScenarioFlags(a.scenario, JoinList(a.nets), &scenario_env);
  std::vector<std::string> nets = !a.scenario.sumocfg.empty() ? std::vector<std::string>{scenario_env.net_file}
                                  : a.nets.empty()            ? std::vector<std::string>{config.env.net_file}
                                                              : a.nets;
  for (const std::string& n : nets)
    if (!fs::exists(n)) throw egads::IoError(n, "an existing SUMO .net.xml file");
  // Loaded here so that a bad checkpoint fails at once; it runs no parallel
  // region, so the children below may fork from it (RunInChild).
  std::unique_ptr<agent::Agent> agent = LoadRunAgent(a.checkpoint, config, a.best ? kBestCheckpoint : "checkpoint");
  if (a.best) std::cerr << "[eval] " << DescribeBest(a.checkpoint) << "\n";
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::pair<std::string, Summary>> rows;
  // Each network in a child process of its own: a failure on one, even a
  // SUMO assertion that aborts, keeps and prints what the others finished,
  // then fails naming it.
  std::exception_ptr failed;
  const std::vector<std::string> names = UniqueNetNames(nets);
  for (size_t k = 0; k < nets.size(); ++k) {
    const std::string &net = nets[k], &name = names[k];
    try {
      const nlohmann::json result = nlohmann::json::parse(RunInChild("evaluating on " + net, [&] {
        EnvOptions env_opts = config.env;
        env_opts.net_file = net;
        env_opts.routes_file = BundledRoutesFor(net);
        env_opts.sumo_route_files = scenario_env.sumo_route_files;
        env_opts.additional_files = scenario_env.additional_files;
        if (!a.mode.empty()) env_opts.mode = ParseRouteMode(a.mode, "--mode");
        env_opts.seed = a.seed;
        ApplyGuiFlags(a.gui, &env_opts);
        DrivingEnv env(env_opts);
        const EvalObserver frames = a.frames.empty() ? EvalObserver() : WriteFramesTo(a.frames + "/" + name);
        std::optional<StepCsv> csv;
        if (!a.steps_csv.empty()) {
          std::error_code ignored;  // a directory that cannot be made fails below, naming the file
          fs::create_directories(a.steps_csv, ignored);
          csv.emplace(a.steps_csv + "/" + name + ".csv");
        }
        const EvalResult r = EvaluatePolicy(env, *agent, a.episodes, a.seed, &config.train, [&](const EvalStep& s) {
          if (frames) frames(s);
          if (csv) csv->Write(s.episode + 1, s.step + 1, env, *s.result);
        }, a.sample_actions);
        nlohmann::json episodes = nlohmann::json::array();
        for (size_t i = 0; i < r.episodes.size(); ++i) {
          episodes.push_back(r.episodes[i].ToJson());
          episodes.back()["return_train"] = r.returns_train[i];
        }
        nlohmann::json summary = r.summary.ToJson();
        summary["AR_train"] = r.avg_return_train;
        return nlohmann::json{{"name", name}, {"net", net}, {"summary", summary}, {"episodes", episodes}}.dump();
      }));
      // Keyed by the path as given: two nets may share a file name (DRT/osm.net.xml, A10KW/osm.net.xml).
      out[net] = result;
      const Summary summary = Summary::FromJson(result["summary"]);
      rows.push_back({name, summary});
      std::cerr << "[eval] " << name << ": " << FormatSummaryLine(summary) << "\n";
    } catch (const egads::Error& e) {
      std::cerr << "[eval] " << net << ": failed: " << e.what() << "\n";
      if (!failed) failed = std::current_exception();
    }
  }
  // The table goes to the terminal either way; with --json, stdout is JSON only.
  if (a.json) {
    std::cout << out.dump(2) << "\n";
    std::cerr << FormatSummaryTable(rows);
  } else {
    std::cout << FormatSummaryTable(rows);
  }
  if (failed) std::rethrow_exception(failed);  // exit 2 for a bad file, 1 for a simulator failure
}

struct ImagineArgs {
  std::string checkpoint, net, out;
  int context = 15, horizon = 15;
  uint64_t seed = 1;
};

void RunImagine(const ImagineArgs& a) {
  if (a.context < 1 || a.horizon < 1) throw egads::ConfigError("--context/--horizon", "", "integers >= 1");
  RunConfig config = LoadRunDirConfig(a.checkpoint);
  std::unique_ptr<agent::Agent> agent = LoadRunAgent(a.checkpoint, config);
  if (config.agent.action_repeat != 1)
    throw egads::ConfigError("agent.action_repeat", std::to_string(config.agent.action_repeat),
                             "1 for egads imagine (it predicts frame by frame)");
  EnvOptions env_opts = config.env;
  if (!a.net.empty()) {
    env_opts.net_file = a.net;
    env_opts.routes_file = BundledRoutesFor(a.net);
  }
  DrivingEnv env(env_opts);
  const int s = config.agent.image_size, c = config.agent.channels, total = a.context + a.horizon;
  const size_t frame = static_cast<size_t>(s) * s * c;
  // Drive with the policy and record context + horizon real frames with
  // their actions. A policy that ends its episodes sooner (early in
  // training) hands over to the route follower: the open-loop prediction
  // needs real frames and the actions taken, whoever chose them.
  std::vector<uint8_t> images;
  std::vector<float> actions;
  RouteFollower follower;
  const char* driver = "the policy";
  for (int attempt = 0; attempt < 10 && static_cast<int>(actions.size()) < 2 * total; ++attempt) {
    const bool use_policy = attempt < 5;
    if (!use_policy) driver = "the route follower (the policy's episodes were too short)";
    images.clear();
    actions.clear();
    const Observation* obs = &env.Reset(a.seed + attempt);
    agent::ActState state = agent->InitialState();
    for (int t = 0; t < total; ++t) {
      const cv::Mat& m = obs->Get(config.obs_type());
      images.insert(images.end(), m.data, m.data + frame);
      std::vector<float> act;
      if (use_policy) {
        act = agent->Act(ViewOf(m), &state, /*explore=*/false);
      } else {
        Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env_opts.ego);
        act = {static_cast<float>(f.x()), static_cast<float>(f.y())};
      }
      actions.insert(actions.end(), act.begin(), act.end());
      const StepResult& r = env.Step(act[0], act[1]);
      obs = r.obs;
      if (r.done) break;
    }
  }
  if (static_cast<int>(actions.size()) < 2 * total)
    throw egads::Error("no episode on " + env_opts.net_file + " lasted " + std::to_string(total) +
                       " steps in 10 tries; nothing to imagine");
  std::cerr << "real frames driven by " << driver << "\n";
  std::vector<uint8_t> context(images.begin(), images.begin() + a.context * frame);
  std::vector<float> context_actions(actions.begin(), actions.begin() + 2 * a.context);
  std::vector<float> future(actions.begin() + 2 * a.context, actions.end());
  std::vector<std::vector<uint8_t>> imagined = agent->PredictOpenLoop(context, context_actions, a.context, future);
  auto frames = [&](int from, int count) {
    std::vector<std::vector<uint8_t>> out;
    for (int t = from; t < from + count; ++t)
      out.emplace_back(images.begin() + t * frame, images.begin() + (t + 1) * frame);
    return out;
  };
  imagined.resize(a.horizon);
  cv::Mat grid;
  // Row 1: the context; row 2: what really came next; row 3: what the model imagined.
  grid = LabelledRows({FrameRow(frames(0, a.context), s, c, 1), FrameRow(frames(a.context, a.horizon), s, c, 1),
                       FrameRow(imagined, s, c, 1)},
                      {"context", "real", "imagined"});
  cv::cvtColor(grid, grid, cv::COLOR_RGB2BGR);
  const std::string out = a.out.empty() ? a.checkpoint + "/imagine.png" : a.out;
  if (!cv::imwrite(out, grid)) throw egads::IoError(out, "a writable PNG file");
  std::cerr << "wrote " << out << ": context (row 1), real future (row 2), imagined future (row 3)\n";
}

struct ProbeArgs {
  std::string checkpoint, net, prefix = "policy", at = "anywhere", termination = "train";
  ProbeOptions options;
  int episodes = 0;  // 0: 8 with --open-loop, 30 with --features
  bool json = false, open_loop = false, features = false, turns = false, horizon_given = false;
  double min_steer = TurnProbeOptions{}.min_steer;
};

void RunProbe(const ProbeArgs& a) {
  if (a.prefix != "policy" && a.prefix != "follower")
    throw egads::ConfigError("--prefix", a.prefix, "policy or follower");
  RunConfig config = LoadRunDirConfig(a.checkpoint);
  std::unique_ptr<agent::Agent> agent = LoadRunAgent(a.checkpoint, config);
  EnvOptions env_opts = config.env;
  if (!a.net.empty()) {
    if (!fs::exists(a.net)) throw egads::IoError(a.net, "an existing SUMO .net.xml file");
    env_opts.net_file = a.net;
    env_opts.routes_file = BundledRoutesFor(a.net);
  }
  if (a.at != "anywhere" && a.at != "corners") throw egads::ConfigError("--at", a.at, "anywhere or corners");
  ProbeOptions o = a.options;
  o.follower_prefix = a.prefix == "follower";
  o.at_corners = a.at == "corners";
  o.horizon = o.horizon > 0 ? o.horizon : config.agent.horizon;
  DrivingEnv env(env_opts);
  // SUMO drives the plans under the rule the world model learnt (training
  // episodes may end sooner than evaluation's) unless asked for evaluation's.
  env.SetTermination(a.termination == "train" ? TrainingTermination(config) : config.env.termination);
  if (a.turns) {
    if (a.features || a.open_loop) throw egads::ConfigError("--turns", a.features ? "--features" : "--open-loop", "one of --turns, --features and --open-loop");
    if (a.at != "anywhere" || a.prefix != "policy")
      throw egads::ConfigError("--at/--prefix", a.at + "/" + a.prefix, "no value with --turns (the route follower drives to the turns)");
    const TurnProbeReport r = ProbeTurns(env, *agent, config.train,
                                         {.states = a.options.states, .horizon = a.horizon_given ? a.options.horizon : 40,
                                          .min_steer = a.min_steer, .seed = o.seed});
    std::cout << (a.json ? r.ToJson().dump(2) + "\n" : r.Table());
    return;
  }
  if (a.features) {
    if (a.open_loop) throw egads::ConfigError("--features", "--open-loop", "one of --features and --open-loop");
    if (a.at != "anywhere" || a.prefix != "policy")
      throw egads::ConfigError("--at/--prefix", a.at + "/" + a.prefix, "no value with --features (the route follower drives)");
    const FeatureProbeReport r = ProbeFeatures(env, *agent, {.episodes = a.episodes > 0 ? a.episodes : 30, .seed = o.seed});
    std::cout << (a.json ? r.ToJson().dump(2) + "\n" : r.Table());
    return;
  }
  if (a.open_loop) {
    if (a.at != "anywhere") throw egads::ConfigError("--at", a.at, "no value with --open-loop (it reports corners and elsewhere)");
    const OpenLoopReport r = ProbeOpenLoop(
        env, *agent, config.train,
        {.episodes = a.episodes > 0 ? a.episodes : 8, .horizon = o.horizon, .seed = o.seed, .follower = o.follower_prefix});
    std::cout << (a.json ? r.ToJson().dump(2) + "\n" : r.Table());
    return;
  }
  ProbeReport r = ProbePlans(env, *agent, config.train, o);
  if (a.json) {
    std::cout << r.ToJson().dump(2) << "\n";
    std::cerr << r.Table();
  } else {
    std::cout << r.Table();
  }
}

}  // namespace

void AddTrainCommands(CLI::App& app) {
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "Train the NFRL agent on a SUMO network");
  train->add_option("--net", t->net, "SUMO network (.net.xml)");
  train->add_option("--routes", t->routes, "Routes file");
  AddScenarioFlags(train, &t->scenario);
  train->add_option("--mode", t->mode, "Ego route mode: random | roundabout (default: the config's)");
  train->add_option("--config", t->config, "Config file (configs/*.json)")->capture_default_str();
  train->add_option("--set", t->sets, "Override a config key: section.key=value (repeatable)");
  train->add_option("--steps", t->steps, "Environment steps in total (overrides train.total_steps)")->check(kPositiveInt);
  train->add_option("--run,--out", t->out, "Run directory to write (config.json, metrics.jsonl, checkpoint/); --out is the older name")->required();
  train->add_option("--demos", t->demos, "Demonstration datasets (.h5 from `egads demo convert`), comma-separated");
  train->add_flag("--resume", t->resume, "Continue the run in --out from its last checkpoint");
  train->add_option("--seed", t->seed, "Seed")->check(kNonNegativeInt)->each([t](const std::string&) { t->seed_given = true; });
  train->add_flag("--quiet", t->quiet, "No progress line");
  train->add_option("--threads", t->threads, "Threads for the agent (overrides agent.threads)")->check(kPositiveInt);
  train->callback([t] { RunTrain(*t); });

  auto e = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Evaluate a trained run on one or more networks (OR, ER, ASD, AR, DS)");
  eval->add_option("--run,--checkpoint", e->checkpoint, "Run directory written by egads train")->required();
  eval->add_option("--net,--nets", e->nets, "Networks: repeat --net, or a comma list (default: the training network)")
      ->delimiter(',');
  eval->add_option("--set", e->sets, "Override an env key of the run's config: env.key=value (repeatable)");
  eval->add_option("--threads", e->threads, "Threads for the agent (default: the run's agent.threads)")->check(kPositiveInt);
  AddScenarioFlags(eval, &e->scenario);
  eval->add_option("--mode", e->mode, "random | roundabout (default: the run's)");
  eval->add_option("--episodes", e->episodes, "Episodes per network")->capture_default_str();
  eval->add_option("--seed", e->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  eval->add_option("--frames", e->frames, "Write every observation as PNG under this directory");
  eval->add_flag("--sample-actions", e->sample_actions, "Act with policy samples, as in training, instead of the policy's mode");
  eval->add_flag("--trained-actor", e->trained_actor,
                 "With agent.actor_ema > 0: drive the actor as trained, not the average of its weights");
  eval->add_flag("--best", e->best,
                 "Drive RUN/best, the agent of the training evaluation round with the highest ASD x (1 - OR) x "
                 "(1 - collision rate), instead of the last checkpoint");
  eval->add_option("--steps-csv", e->steps_csv, "Write every step as DIR/<net>.csv (as egads drive --steps-csv)");
  eval->add_flag("--json", e->json, "Print JSON keyed by the network file as given, each with its name, summary and episodes");
  AddGuiFlags(eval, &e->gui);
  eval->callback([e] { RunEval(*e); });

  auto im = std::make_shared<ImagineArgs>();
  CLI::App* imagine = app.add_subcommand("imagine", "PNG grid of real and imagined frames (the paper's Figure 3)");
  imagine->add_option("--run,--checkpoint", im->checkpoint, "Run directory written by egads train")->required();
  imagine->add_option("--net", im->net, "Network to drive on (default: the training network)");
  imagine->add_option("--out", im->out, "PNG to write (default: CHECKPOINT/imagine.png)");
  imagine->add_option("--context", im->context, "Real frames given to the model")->capture_default_str();
  imagine->add_option("--horizon", im->horizon, "Frames it imagines")->capture_default_str();
  imagine->add_option("--seed", im->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  imagine->callback([im] { RunImagine(*im); });

  auto pr = std::make_shared<ProbeArgs>();
  pr->options.horizon = 0;
  CLI::App* probe = app.add_subcommand(
      "probe", "Imagined vs real (SUMO) return of fixed plans and of the policy, from states the car reaches");
  probe->add_option("--run,--checkpoint", pr->checkpoint, "Run directory written by egads train")->required();
  probe->add_option("--net", pr->net, "Network to drive on (default: the training network and routes)");
  probe->add_option("--states", pr->options.states, "Probe states")->capture_default_str();
  probe->add_option("--horizon", pr->options.horizon, "Steps per plan (default: the agent's imagination horizon)");
  probe->add_option("--prefix", pr->prefix, "Who drives to the probe states: policy | follower")->capture_default_str();
  probe->add_option("--prefix-min", pr->options.prefix_min, "Fewest steps before a probe state")->capture_default_str();
  probe->add_option("--prefix-max", pr->options.prefix_max, "Most steps before a probe state")->capture_default_str();
  probe->add_option("--at", pr->at,
                    "anywhere | corners (each probe state just before the route turns >= 45 deg within 20 m)")
      ->capture_default_str();
  probe->add_option("--seed", pr->options.seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  probe->add_option("--termination", pr->termination,
                    "When SUMO ends an episode: train (the training rule the model learnt: train.train_out_of_lane_m, "
                    "train.train_max_offset_m) | eval (env.termination)")
      ->check(CLI::IsMember({"train", "eval"}))
      ->capture_default_str();
  probe->add_flag("--open-loop", pr->open_loop,
                  "Instead: drive whole episodes (--prefix decides who) and report the open-loop reward error by steps "
                  "ahead, before turns and elsewhere");
  probe->add_flag("--features", pr->features,
                  "Instead: how well a linear read-out of the latent state tells the route's turn ahead, the lane offset "
                  "and the speed (held-out R^2 over the route follower's episodes)");
  probe->add_flag("--turns", pr->turns,
                  "Instead: before left and right turns, the actor's objective (imagined return + value) and the real "
                  "return of the follower's way, its mirror (steer negated) and straight on; --states per direction, "
                  "--horizon SUMO steps (default 40)");
  probe->add_option("--min-steer", pr->min_steer,
                    "With --turns: probe where the follower steers toward the turn by at least this (steer action; 0 = at first sight of the turn)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  probe->add_option("--episodes", pr->episodes, "With --open-loop or --features: episodes driven (default 8 and 30)")
      ->check(kPositiveInt);
  probe->add_flag("--json", pr->json, "Print JSON (imagined and real return per plan and state)");
  probe->callback([pr, probe] {
    pr->horizon_given = probe->count("--horizon") > 0;
    RunProbe(*pr);
  });
}

}  // namespace egads::cli
