// The configuration of a training run: environment, agent and schedule, read
// from a JSON file with comments (configs/*.json) plus `--set key=value`
// overrides, every key validated.
//
//   egads::RunConfig c = egads::LoadRunConfig("configs/nfrl_sc.json", {"agent.batch=16"});
//   c.env.net_file = "networks/town03/town03.net.xml";
//   nlohmann::json resolved = c.ToJson();   // written to OUT/config.json
//
// Layout of the file: {"env": {...}, "agent": {...}, "train": {...}}; a
// key's name in errors is "<section>.<key>". "agent" holds the keys of
// agent::AgentConfig (image size and channels follow from "env").
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egads/agent/config.h"
#include "egads/env/driving_env.h"

namespace egads {

enum class RewardKind { kF1, kF2 };

struct TrainSchedule {
  RewardKind reward = RewardKind::kF2;
  // Training reward = f1 or f2 + lane_centre_weight r_lane + out_lane_weight r_o
  // (the EGADS code's lane terms: r_o counted twice in all, -2 |d| per step).
  // Metrics keep the paper's f1 (AR) and f2.
  double lane_centre_weight = 2.0;
  double out_lane_weight = 1.0;
  // The training reward counts f1's steering terms (SteeringCost: -5 α² +
  // 0.2 r_lat) this many times instead of once; 1 = as f1 and f2. They are
  // paid on every step the wheel is turned, while what a turn saves comes
  // later; 0 was measured (docs/learning.md) and did not make the policy
  // take the turns.
  double steer_cost_weight = 1.0;
  int64_t total_steps = 100000;    // environment steps
  int64_t prefill_steps = 5000;    // random actions before the first update
  // The random policy of the prefill. "uniform": i.i.d. U(-1, 1) per step (a
  // new steer command every 0.1 s jerks the wheel, so f2's r_sc fires on most
  // steps and the data never shows smooth driving). "smooth": an
  // Ornstein-Uhlenbeck process per dimension, a += 0.15 (0 - a) + 0.2 N(0, 1),
  // clipped to [-1, 1] (stationary std 0.37), reset to 0 at episode starts.
  // "policy": the agent's own policy (after demo pretraining, the cloned one).
  std::string prefill_policy = "smooth";
  // Exploration noise on the policy's training actions: an Ornstein-Uhlenbeck
  // process per dimension, added before the tanh (a = tanh(atanh(a_pi) + n)),
  // with stationary std explore_noise and correlation time
  // explore_noise_time_s, reset to 0 at episode starts. Unlike i.i.d. noise,
  // which the steering-rate limit averages away, it holds a steer for about
  // that long: enough to take (or miss) a turn. 0 = off.
  double explore_noise = 0.0;
  double explore_noise_time_s = 1.0;
  // Turn-aimed exploration: > 0 applies that noise only while the route turns
  // at least this many degrees within the next 20 m, so the replay gets turns
  // taken both ways without noise on the straights. 0 = everywhere.
  double explore_turn_deg = 0.0;
  // Turns taken well in the replay: in this share of the training episodes
  // after the prefill, the route follower (pure pursuit at 7 m/s, blind to
  // traffic) takes the wheel wherever the route turns at least
  // follower_turn_deg within the next 20 m; its actions are executed and
  // stored as the episode's own. The policy's turns all fail at first, so
  // without them the model never sees a turn succeed. 0 = off.
  double follower_turns = 0.0;
  double follower_turn_deg = 30.0;
  // Turn-focused replay: > 0 marks the steps where the route turns at least
  // this many degrees within the next 20 m, and focus_fraction of every
  // world-model batch's own sequences each contain such a step (the
  // imagination starts from their states too). 0 = uniform sampling.
  double focus_turn_deg = 0.0;
  double focus_fraction = 0.5;
  // Episode-end replay: this share of every world-model batch's own
  // sequences each contain a terminal observation (a collision, the end out
  // of lane, arriving, standing). They are ~1 % of the replay steps, so
  // uniform batches hold about one: the continuation head and the terminal
  // reward head (agent.terminal_reward) learn from that one, and few
  // imagination starts lie just before an end. The continuation loss and
  // the imagination starts weigh each sequence by its uniform over its
  // actual sampling probability, so p(continue) and the actor's states stay
  // those of the replay (without, the oversampled ends
  // skew its odds about five-fold at 0.25 and the policy stands still:
  // docs/learning.md). 0 = uniform sampling.
  double end_fraction = 0.0;
  // Mirrored replay: this share of every world-model batch's sequences is
  // mirrored left to right (agent::MirrorSequences: images flipped about the
  // ego's axis, the speed gauge kept on the left edge, steer negated). The
  // policy takes one side of every junction well and fails the other; a
  // mirrored right turn is a left turn the model and the imagination then
  // see succeed (in a world that drives on the left). 0 = off.
  double mirror_fraction = 0.0;
  // Training episodes end after this many metres driven out of lane
  // (0 = env.max_out_of_lane_m, as evaluation always does): a longer leash
  // lets the replay hold the way back to a route that turned.
  double train_out_of_lane_m = 0.0;
  // > 0: training episodes also end the moment the ego is more than this
  // far from the lane centre (evaluation keeps env.max_lateral_offset_m).
  // The out-of-lane distance is history the image does not show; an
  // offset is, so the continuation head can tell where such an end is.
  double train_max_offset_m = 0.0;
  // Subtracted from the training reward on the step an episode ends out of
  // lane (0 = off). A collision costs f1's -200; leaving the lane costs
  // only r_o, so where f2's TTC terms make a left turn cost more than it
  // earns, ending the episode by driving straight through was the cheaper
  // plan (egads probe --turns).
  double out_of_lane_end_penalty = 0.0;
  // The actor's learning rate falls linearly with the environment steps,
  // from agent.actor_lr at step 0 to this fraction of it at total_steps
  // (1 = constant), so late updates refine the policy instead of moving it
  // as far as early ones did.
  double actor_lr_end = 1.0;
  // The same for the world model (agent.model_lr) and the critic
  // (agent.value_lr): the actor's schedule alone leaves what it optimizes
  // moving at full speed.
  double model_lr_end = 1.0;
  double value_lr_end = 1.0;
  int train_every = 100;           // C: collect this many steps, then
  int train_iters = 100;           //    run this many updates
  int pretrain_updates = 0;        // world-model-only updates once the prefill is collected
  int64_t replay_capacity = 100000;
  int64_t eval_every = 10000;      // environment steps between evaluations
  int eval_episodes = 5;
  int64_t checkpoint_every = 5000;
  int64_t preview_every = 20000;   // reconstructions written to OUT/previews
  double log_every_s = 10.0;       // progress line period
  std::string comment;             // free text, kept in config.json
  // Demonstrations (`egads train --demos`): HDF5 datasets of `egads demo
  // convert`, kept in a replay of their own.
  std::vector<std::string> demos;
  double demo_fraction = 0.25;     // share of every world-model batch's sequences taken from the demos
  int demo_model_updates = 0;      // before the first env step: world-model updates on demo batches ...
  int demo_bc_updates = 0;         // ... then behaviour-cloning updates of the actor on their features
  bool bc_only = false;            // BC+Demo: the actor learns by behaviour cloning alone (no imagination)
};

// The reward the agent trains on (see TrainSchedule).
double TrainingReward(const RewardTerms& terms, const TrainSchedule& schedule);
// The same for a whole step: with train.out_of_lane_end_penalty on the
// step that ends an episode out of lane.
double TrainingReward(const StepResult& step, const TrainSchedule& schedule);

// A learning rate after env_steps environment steps: lr times
// 1 - (1 - end_fraction) * min(1, env_steps / train.total_steps), for
// end_fraction one of train.actor_lr_end, model_lr_end, value_lr_end.
double ScheduledLearningRate(double lr, double end_fraction, const TrainSchedule& schedule, int64_t env_steps);

struct RunConfig {
  // env.net_file etc. come from the command line; env.obs.types holds the
  // one observation type the agent sees (env.obs in a config).
  EnvOptions env = [] {
    EnvOptions e;
    e.obs.types = {"birdeye"};
    return e;
  }();
  agent::AgentConfig agent = [this] {  // its image size follows the observation's, as in a config file
    agent::AgentConfig a;
    a.image_size = env.obs.image_size_px;
    return a;
  }();
  TrainSchedule train;
  // The agent's observation type: env.obs.types' only entry.
  const std::string& obs_type() const {
    static const std::string none;
    return env.obs.types.empty() ? none : env.obs.types.front();
  }
  uint64_t seed = 1;

  nlohmann::json ToJson() const;
  void Validate() const;
};

// The termination rule of training episodes: env.termination with
// train.train_out_of_lane_m as the out-of-lane distance and
// train.train_max_offset_m as the largest offset when set. Evaluation keeps
// env.termination; the probes drive SUMO under either (egads probe
// --termination), since the world model learnt the training rule.
TerminationOptions TrainingTermination(const RunConfig& config);

// Parses JSON that may hold // and /* */ comments; IoError names the path
// and the line of a syntax error.
nlohmann::json ReadJsonWithComments(const std::string& path);

// Applies "a.b=value" (value parsed as JSON, else taken as a string) to j.
// ConfigError when the key is malformed.
void ApplyOverride(nlohmann::json* j, const std::string& assignment);
// The config with --set overrides of env keys only (eval and render of a
// trained run: the agent's keys are the checkpoint's). A key outside env is
// a ConfigError naming it; values are checked as a new run's would be.
RunConfig WithEnvOverrides(const RunConfig& config, const std::vector<std::string>& assignments);

// --set env.key=value on commands that build their environment from flags
// (drive, render without a run): each key is read into *env as a config
// file's env section would be, with the same names and checks; the keys not
// set keep their values (the DrivingEnv built from *env checks the whole).
// env.obs and env.image_size are the commands' own
// flags (--obs, --image-size) and are refused here.
void ApplyEnvOverrides(const std::vector<std::string>& assignments, EnvOptions* env);

// Builds a RunConfig from a config JSON (see the layout above). Unknown
// keys are ConfigErrors naming the key and listing the known ones.
RunConfig RunConfigFromJson(const nlohmann::json& j);

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace egads
