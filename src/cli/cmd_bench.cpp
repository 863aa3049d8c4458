// egads bench: the hot paths measured next to their peers in the same run.
//   bench env         env steps/s next to SUMO-only steps/s on the same traffic
//   bench train-step  one world-model training step (ms, GFLOP/s)
//   bench tape        tape overhead per tiny op
//   bench gemm        GEMM GFLOP/s against the CPU's peak
#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>

#include "egads/bench/train_step.h"
#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/env/route_follower.h"
#include "egads/train/run_config.h"

namespace egads::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchEnvArgs {
  std::string net, routes, obs = "birdeye";
  int vehicles = 100, steps = 3000, image_size = 128;
  uint64_t seed = 1;
  bool json = false;
  ScenarioFlags scenario;
  std::vector<std::string> sets;
};

// Runs the agent path (own bicycle, moveToXY) with a route follower, then
// SUMO alone (step + state query) on the same seeds and traffic.
nlohmann::json BenchEnv(const BenchEnvArgs& a) {
  if (a.steps < 10) throw egads::ConfigError("--steps", std::to_string(a.steps), "an integer >= 10");
  EnvOptions opts;
  opts.net_file = a.net;
  opts.routes_file = a.routes;
  opts.seed = a.seed;
  opts.traffic.vehicles = a.vehicles;
  opts.obs.types = a.obs == "none" ? std::vector<std::string>{} : SplitList(a.obs);
  for (const std::string& t : opts.obs.types) ObservationChannels(t, "--obs");  // errors name the flag
  opts.obs.image_size_px = a.image_size;
  ApplyScenarioFlags(a.scenario, a.net, &opts);
  if (opts.net_file.empty()) throw egads::ConfigError("--net", "", "a SUMO network (.net.xml), or --sumocfg FILE");
  ApplyEnvOverrides(a.sets, &opts);
  // Both sides of the comparison run in this env: the same SUMO demand.
  DrivingEnv env(opts);
  RouteFollower follow;

  double env_s = 0.0;
  int done_steps = 0, episodes = 0;
  uint64_t episode_seed = a.seed;
  env.Reset(episode_seed);
  ++episodes;
  while (done_steps < a.steps) {
    Eigen::Vector2d act = follow.Action(env.ego(), env.route().polyline_m, opts.ego);
    auto t0 = Clock::now();
    bool done = env.Step(act.x(), act.y()).done;
    env_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++done_steps;
    if (done) {
      env.Reset(++episode_seed);  // resets are not timed: SUMO-only has none either
      ++episodes;
    }
  }
  const DrivingEnv::Timing timing = env.timing();

  // SUMO alone on the same episodes: step plus the batched state query.
  double sumo_s = 0.0;
  std::vector<VehicleState> states;
  episode_seed = a.seed;
  env.Reset(episode_seed);
  int sumo_steps = 0;
  const int episode_len = std::max(1, a.steps / episodes);
  while (sumo_steps < a.steps) {
    auto t0 = Clock::now();
    env.sumo().Step();
    env.sumo().QueryVehicles(&states);
    sumo_s += std::chrono::duration<double>(Clock::now() - t0).count();
    if (++sumo_steps % episode_len == 0 && sumo_steps < a.steps) env.Reset(++episode_seed);
  }
  auto ms = [&](double s) { return 1000.0 * s / std::max(1, timing.steps); };
  nlohmann::json out;
  out["env_steps_per_s"] = done_steps / env_s;
  out["sumo_only_steps_per_s"] = sumo_steps / sumo_s;
  out["ratio_env_over_sumo_time"] = (env_s / done_steps) / (sumo_s / sumo_steps);
  out["breakdown_ms"] = {{"sim", ms(timing.sim_s)}, {"query", ms(timing.query_s)},
                         {"raster", ms(timing.raster_s)}, {"safety", ms(timing.safety_s)}};
  out["steps"] = done_steps;
  out["episodes"] = episodes;
  out["vehicles"] = a.vehicles;
  out["obs"] = opts.obs.types;
  out["image_size"] = a.image_size;
  out["net"] = opts.net_file;
  out["episode_steps_max"] = opts.termination.max_steps;
  return out;
}

void PrintBenchEnv(const nlohmann::json& r) {
  std::printf("env:       %8.0f steps/s   (obs %s, %d px, %d vehicles)\n", r["env_steps_per_s"].get<double>(),
              r["obs"].dump().c_str(), r["image_size"].get<int>(), r["vehicles"].get<int>());
  std::printf("SUMO only: %8.0f steps/s   env step costs %.2fx SUMO's\n", r["sumo_only_steps_per_s"].get<double>(),
              r["ratio_env_over_sumo_time"].get<double>());
  const auto& b = r["breakdown_ms"];
  std::printf("breakdown per step: sim %.3f ms, query %.3f ms, raster %.3f ms, safety %.3f ms\n",
              b["sim"].get<double>(), b["query"].get<double>(), b["raster"].get<double>(), b["safety"].get<double>());
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of the hot paths, each next to its peer");
  bench->require_subcommand(1);

  auto env_args = std::make_shared<BenchEnvArgs>();
  CLI::App* env = bench->add_subcommand("env", "Env steps/s next to SUMO-only steps/s on the same traffic");
  env->add_option("--net", env_args->net, "SUMO network (.net.xml)");
  env->add_option("--routes", env_args->routes, "Routes file");
  AddScenarioFlags(env, &env_args->scenario);
  env->add_option("--set", env_args->sets, "Override an env key as a config file would: env.key=value (repeatable)");
  env->add_option("--vehicles", env_args->vehicles, "Background vehicles")->capture_default_str();
  env->add_option("--steps", env_args->steps, "Timed steps")->capture_default_str();
  env->add_option("--obs", env_args->obs, "Observation types, comma-separated, or none")->capture_default_str();
  env->add_option("--image-size", env_args->image_size, "Image size in pixels")->capture_default_str();
  env->add_option("--seed", env_args->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  env->add_flag("--json", env_args->json, "Print JSON");
  env->callback([env_args] {
    nlohmann::json r = BenchEnv(*env_args);
    if (env_args->json) std::cout << r.dump(2) << "\n";
    else PrintBenchEnv(r);
  });

  auto ts = std::make_shared<bench::TrainStepBenchOptions>();
  auto ts_json = std::make_shared<bool>(false);
  CLI::App* train = bench->add_subcommand("train-step", "One training step (loss, backward, Adam) of the paper-sized agent's world model");
  train->add_option("--image-size", ts->image_size, "64 or 128")->capture_default_str();
  train->add_option("--threads", ts->threads, "Threads")->check(kPositiveInt)->capture_default_str();
  train->add_option("--batch", ts->batch, "Batch")->capture_default_str();
  train->add_option("--seq", ts->seq, "Sequence length")->capture_default_str();
  train->add_option("--repeats", ts->repeats, "Timed steps after one warm-up")->capture_default_str();
  train->add_flag("--json", *ts_json, "Print JSON");
  train->callback([ts, ts_json] {
    if (ts->image_size != 64 && ts->image_size != 128)
      throw egads::ConfigError("--image-size", std::to_string(ts->image_size), "64 or 128");
    if (ts->threads < 1) throw egads::ConfigError("--threads", std::to_string(ts->threads), "an integer >= 1");
    nlohmann::json r = bench::RunTrainStep(*ts);
    if (*ts_json) std::cout << r.dump(2) << "\n";
    else
      std::printf("train step: %.1f ms, %.1f GFLOP/s (%d px, batch %d x seq %d, %d threads)\n"
                  "its %d GEMMs alone: %.1f ms, %.1f GFLOP/s; step / GEMMs alone = %.2f\n",
                  r["ms_per_step"].get<double>(), r["gflops"].get<double>(), ts->image_size, ts->batch, ts->seq,
                  ts->threads, r["gemm_calls"].get<int>(), r["gemm_only_ms"].get<double>(),
                  r["gemm_only_gflops"].get<double>(), r["step_over_gemm_only"].get<double>());
  });

  auto tape_json = std::make_shared<bool>(false);
  CLI::App* tape = bench->add_subcommand("tape", "Tape overhead per tiny op (a chain of 1000 ops)");
  tape->add_flag("--json", *tape_json, "Print JSON");
  tape->callback([tape_json] {
    nlohmann::json r = bench::RunTapeOverhead();
    if (*tape_json) std::cout << r.dump(2) << "\n";
    else std::printf("tape: %.1f ns per op (forward + backward)\n", r["ns_per_op"].get<double>());
  });

  auto gemm_threads = std::make_shared<int>(2);
  auto gemm_json = std::make_shared<bool>(false);
  CLI::App* gemm = bench->add_subcommand("gemm", "GEMM GFLOP/s on im2col shapes against the CPU's peak");
  gemm->add_option("--threads", *gemm_threads, "Threads")->check(kPositiveInt)->capture_default_str();
  gemm->add_flag("--json", *gemm_json, "Print JSON");
  gemm->callback([gemm_threads, gemm_json] {
    nlohmann::json r = bench::RunGemm(*gemm_threads);
    if (*gemm_json) std::cout << r.dump(2) << "\n";
    else std::printf("gemm: %.1f GFLOP/s, peak %.1f (%.0f%%)\n", r["gflops"].get<double>(),
                     r["peak_gflops"].get<double>(), 100.0 * r["fraction_of_peak"].get<double>());
  });
}

}  // namespace egads::cli
