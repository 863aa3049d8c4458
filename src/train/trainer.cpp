#include "egads/train/trainer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/train/evaluate.h"
#include "egads/common/seed.h"
#include "egads/env/route_follower.h"
#include "egads/sim/route_planner.h"
#include "egads/train/checkpoint_dir.h"

namespace egads {

std::atomic<bool> g_stop_requested{false};

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string FormatDuration(double s) {
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

void OnSignal(int) { g_stop_requested = true; }

// Means of the numeric fields of several loss objects.
nlohmann::json MeanLosses(const std::vector<nlohmann::json>& all) {
  nlohmann::json mean = nlohmann::json::object();
  for (const auto& l : all)
    for (auto it = l.begin(); it != l.end(); ++it)
      if (it->is_number()) mean[it.key()] = mean.value(it.key(), 0.0) + it->get<double>() / all.size();
  return mean;
}

}  // namespace

Trainer::Trainer(RunConfig config, std::string out_dir, TrainerOptions options)
    : config_(std::move(config)), out_dir_(std::move(out_dir)), options_(options), rng_(MixSeed(config_.seed)) {
  if (out_dir_.empty()) throw ConfigError("--out", "", "an output directory");
  if (config_.train.demos.empty()) {
    // Demo settings without demos would silently do nothing.
    if (config_.agent.bc_weight > 0.0)
      throw ConfigError("agent.bc_weight", FormatValue(config_.agent.bc_weight),
                        "0 without demonstrations (--demos D.h5)");
    if (config_.agent.demo_value_scale > 0.0)
      throw ConfigError("agent.demo_value_scale", FormatValue(config_.agent.demo_value_scale),
                        "0 without demonstrations (--demos D.h5)");
    if (config_.train.bc_only) throw ConfigError("train.bc_only", "true", "false without demonstrations (--demos D.h5)");
  }
  CreateDirectories(out_dir_, "the run directory, --out");
  LockOutDir();
  CheckpointDir slots(out_dir_);
  if (!options_.resume && slots.HasAny())
    throw ConfigError("--out", out_dir_, "a new directory, or --resume to continue the run in it");
  if (options_.resume && !slots.Recover())
    throw IoError(slots.path() + "/state.json", "a checkpoint to resume from");
  config_.env.seed = config_.seed;
  env_ = std::make_unique<DrivingEnv>(config_.env);
  agent_ = std::make_unique<agent::Agent>(config_.agent, config_.seed);
  const int s = config_.agent.image_size;
  replay_ = std::make_unique<agent::ReplayBuffer>(config_.train.replay_capacity, s, s, config_.agent.channels,
                                                  config_.agent.action_dim, 2 * config_.agent.route_points,
                                                  /*expert_labels=*/config_.agent.expert_bc_weight > 0.0);
  if (config_.agent.return_value_scale > 0.0) replay_->TrackReturns(config_.agent.gamma);
  if (!config_.train.demos.empty()) demos_ = LoadDemoReplay(config_.train.demos, config_);
  if (!options_.resume) WriteFileAtomically(out_dir_ + "/config.json", config_.ToJson().dump(2) + "\n");
  next_eval_ = config_.train.eval_every;
  next_checkpoint_ = config_.train.checkpoint_every;
  next_preview_ = config_.train.prefill_steps + config_.train.train_every;
  if (options_.resume) LoadCheckpoint();
  // A new run starts a new history: lines left by a run killed before its
  // first checkpoint are not this run's.
  metrics_.open(out_dir_ + "/metrics.jsonl", options_.resume ? std::ios::app : std::ios::trunc);
  if (!metrics_) throw IoError(out_dir_ + "/metrics.jsonl", "a writable file");
}

Trainer::~Trainer() = default;

Trainer::DirLock::~DirLock() {
  if (fd >= 0) ::close(fd);  // releases the flock
}

void Trainer::LockOutDir() {
  const std::string path = out_dir_ + "/.lock";
  lock_.fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_.fd < 0) throw IoError(path, "a writable lock file in the run directory");
  if (::flock(lock_.fd, LOCK_EX | LOCK_NB) != 0)
    throw ConfigError("--out", out_dir_, "a run directory that no other egads train is using");
}

double Trainer::WallSeconds() const { return wall_before_s_ + Since(start_); }

void Trainer::Log(nlohmann::json line) {
  line["env_steps"] = env_steps_;
  line["episodes"] = episodes_;
  line["wall_s"] = WallSeconds();
  metrics_ << line.dump() << "\n";
  metrics_.flush();
  // A lost line is lost history: stop the run (its checkpoint is intact) rather than go on without it.
  if (!metrics_) throw IoError(out_dir_ + "/metrics.jsonl", "a writable file", "write failed (disk full?)");
}

const uint8_t* Trainer::ObsImage(const Observation& obs) const { return obs.Get(config_.obs_type()).data; }

void Trainer::Progress(bool force) {
  if (options_.quiet) return;
  const double since = std::chrono::duration<double>(Clock::now() - last_progress_).count();
  if (!force && since < config_.train.log_every_s) return;
  last_progress_ = Clock::now();
  const double elapsed = Since(start_);
  const double rate = (env_steps_ - steps_at_start_) / std::max(elapsed, 1e-9);
  const double eta = rate > 0 ? std::max<double>(0.0, config_.train.total_steps - env_steps_) / rate : 0.0;
  std::fprintf(stderr, "[train] %lld/%lld steps | %lld episodes | %lld updates | %.1f steps/s | ETA %s | last return %.1f",
               static_cast<long long>(env_steps_), static_cast<long long>(config_.train.total_steps),
               static_cast<long long>(episodes_), static_cast<long long>(updates_), rate, FormatDuration(eta).c_str(),
               last_return_);
  if (last_losses_.contains("loss_model"))
    std::fprintf(stderr, " | loss_model %.2f kl %.2f", last_losses_["loss_model"].get<double>(),
                 last_losses_["kl"].get<double>());
  std::fprintf(stderr, "\n");
}

// A world-model batch: with demos, train.demo_fraction of its sequences
// come from them; of the replay's own, train.focus_fraction hold a turn
// (train.focus_turn_deg) and train.end_fraction an episode end; with
// train.mirror_fraction, that share of all of them is mirrored.
agent::SequenceBatch Trainer::SampleBatch() {
  const int batch = config_.agent.batch, chunk = config_.agent.chunk;
  const double focus = config_.train.focus_turn_deg > 0.0 ? config_.train.focus_fraction : 0.0;
  const int from_demos =
      demos_.buffer ? std::clamp(static_cast<int>(std::lround(config_.train.demo_fraction * batch)), 0, batch - 1) : 0;
  agent::SequenceBatch b = replay_->Sample(batch - from_demos, chunk, rng_, focus, config_.train.end_fraction);
  if (from_demos > 0) b = agent::ConcatBatches(b, demos_.buffer->Sample(from_demos, chunk, rng_));
  if (config_.train.mirror_fraction > 0.0) MirrorShare(b);
  return b;
}

// Mirrors round(train.mirror_fraction * B) of the batch's sequences, drawn
// at random.
void Trainer::MirrorShare(agent::SequenceBatch& b) {
  const int n = std::clamp(static_cast<int>(std::lround(config_.train.mirror_fraction * b.batch)), 0, b.batch);
  std::vector<uint8_t> mirror(static_cast<size_t>(b.batch), 0);
  std::fill_n(mirror.begin(), n, 1);
  std::shuffle(mirror.begin(), mirror.end(), rng_);
  agent::MirrorSequences(b, mirror, agent::kSteerAction, config_.env.obs.UprightGaugeEdgePx());
}

// A full batch of demo sequences (pretraining and the BC term).
agent::SequenceBatch Trainer::SampleDemos() {
  return demos_.buffer->Sample(config_.agent.batch, config_.agent.chunk, rng_);
}

// Before the first environment step: the world model learns the demos, then
// the actor clones the expert's actions on the model's features of them.
void Trainer::PretrainOnDemos() {
  if (!demos_.buffer || demo_pretrained_) return;
  auto t0 = Clock::now();
  std::vector<nlohmann::json> model_losses, bc_losses;
  for (int i = 0; i < config_.train.demo_model_updates && !g_stop_requested; ++i)
    model_losses.push_back(agent_->TrainWorldModel(SampleDemos()));
  for (int i = 0; i < config_.train.demo_bc_updates && !g_stop_requested; ++i)
    bc_losses.push_back(agent_->TrainBehaviourCloning(SampleDemos()));
  if (g_stop_requested) return;  // done again in full on resume
  demo_pretrained_ = true;
  update_s_ += Since(t0);
  nlohmann::json line = {{"kind", "demo_pretrain"},
                         {"demo_episodes", demos_.episodes},
                         {"demo_steps", demos_.steps},
                         {"demo_mean_return", demos_.mean_return},
                         {"model_updates", model_losses.size()},
                         {"bc_updates", bc_losses.size()},
                         {"seconds", Since(t0)}};
  if (!model_losses.empty()) line["model"] = MeanLosses(model_losses);
  if (!bc_losses.empty()) line["bc"] = MeanLosses(bc_losses);
  Log(line);
  if (!options_.quiet)
    std::fprintf(stderr, "[train] demos: %d episodes, %lld steps; %zu world-model and %zu BC updates in %.0f s\n",
                 demos_.episodes, static_cast<long long>(demos_.steps), model_losses.size(), bc_losses.size(),
                 Since(t0));
}

void Trainer::TrainUpdates() {
  if (!replay_->CanSample(config_.agent.chunk)) return;
  auto t0 = Clock::now();
  std::vector<nlohmann::json> losses;
  agent::SequenceBatch batch;
  const auto& schedule = config_.train;
  const double model_lr = ScheduledLearningRate(config_.agent.model_lr, schedule.model_lr_end, schedule, env_steps_);
  const double actor_lr = ScheduledLearningRate(config_.agent.actor_lr, schedule.actor_lr_end, schedule, env_steps_);
  const double value_lr = ScheduledLearningRate(config_.agent.value_lr, schedule.value_lr_end, schedule, env_steps_);
  agent_->SetLearningRates(model_lr, actor_lr, value_lr);
  // Once, when the prefill is in: the world model alone, so that the actor's
  // first plans run in a model that has seen where episodes end.
  for (; pretrained_ < config_.train.pretrain_updates && !g_stop_requested; ++pretrained_) {
    batch = SampleBatch();
    agent_->TrainWorldModel(batch);
    ++updates_;
  }
  for (int i = 0; i < config_.train.train_iters && !g_stop_requested; ++i) {
    batch = SampleBatch();
    if (config_.train.bc_only) {
      // BC+Demo: the world model as usual, the actor by behaviour cloning only.
      nlohmann::json l = agent_->Train(batch, nullptr, /*behaviour=*/false);
      l.update(agent_->TrainBehaviourCloning(SampleDemos()));
      losses.push_back(l);
    } else if (demos_.buffer && (config_.agent.bc_weight > 0.0 || config_.agent.demo_value_scale > 0.0)) {
      const agent::SequenceBatch demo_batch = SampleDemos();
      losses.push_back(agent_->Train(batch, &demo_batch));
    } else {
      losses.push_back(agent_->Train(batch));
    }
    ++updates_;
  }
  update_s_ += Since(t0);
  if (losses.empty()) return;
  last_losses_ = MeanLosses(losses);
  nlohmann::json line = last_losses_;
  line["model_lr"] = model_lr;
  line["actor_lr"] = actor_lr;
  line["value_lr"] = value_lr;
  // What the behaviour policy collected since the last train line.
  if (action_count_ > 0) {
    for (size_t k = 0; k < action_hist_.size(); ++k) {
      line["action_edge_" + std::to_string(k)] = static_cast<double>(action_edge_[k]) / action_count_;
      line["action_hist_" + std::to_string(k)] = action_hist_[k];
      std::fill(action_hist_[k].begin(), action_hist_[k].end(), 0);
      action_edge_[k] = 0;
    }
    action_count_ = 0;
  }
  line["kind"] = "train";
  line["updates"] = updates_;
  line["sim_errors"] = sim_errors_;
  if (config_.train.focus_turn_deg > 0.0)
    line["focus_share"] = static_cast<double>(replay_->focus_steps()) / std::max<int64_t>(1, replay_->size());
  const double total = env_s_ + act_s_ + update_s_;
  line["time_share"] = {{"env", env_s_ / total}, {"act", act_s_ / total}, {"update", update_s_ / total}};
  Log(line);
  if (env_steps_ >= next_preview_) {
    next_preview_ = env_steps_ + config_.train.preview_every;
    // Real frames above their reconstructions.
    const int s = config_.agent.image_size, c = config_.agent.channels, t = std::min(batch.chunk, 16);
    std::vector<std::vector<uint8_t>> real, recon = agent_->Reconstruct(batch);
    const size_t frame = static_cast<size_t>(s) * s * c;
    for (int k = 0; k < t; ++k) {
      const uint8_t* p = batch.images.data() + static_cast<size_t>(k) * batch.batch * frame;  // (T, B, ...) b = 0
      real.emplace_back(p, p + frame);
    }
    recon.resize(t);
    cv::Mat grid;
    grid = LabelledRows({FrameRow(real, s, c), FrameRow(recon, s, c)}, {"real", "decoded"});
    CreateDirectories(out_dir_ + "/previews", "the run's reconstruction previews");
    Rasterizer::WritePng(grid, out_dir_ + "/previews/recon_" + std::to_string(env_steps_) + ".png");
  }
}

void Trainer::CountAction(const std::vector<float>& a) {
  if (action_hist_.size() != a.size()) {
    action_hist_.assign(a.size(), std::vector<int64_t>(kActionBins, 0));
    action_edge_.assign(a.size(), 0);
  }
  for (size_t k = 0; k < a.size(); ++k) {
    const int bin = std::clamp(static_cast<int>((a[k] + 1.0f) * 0.5f * kActionBins), 0, kActionBins - 1);
    ++action_hist_[k][static_cast<size_t>(bin)];
    action_edge_[k] += std::abs(a[k]) > 0.95f ? 1 : 0;
  }
  ++action_count_;
}

void Trainer::RecoverFromSimError(const SimError& error, const char* during) {
  ++sim_errors_;
  ++episodes_;  // the next episode gets a seed of its own
  if (!options_.quiet) std::fprintf(stderr, "[train] %s; restarting SUMO\n", error.what());
  Log({{"kind", "sim_error"}, {"during", during}, {"error", error.what()}, {"sim_errors", sim_errors_}});
  if (++sim_errors_in_a_row_ > kMaxSimErrorsInARow) throw;
  env_->RestartSimulation();
}

void Trainer::RunEpisode() {
  const TrainSchedule& sched = config_.train;
  auto t0 = Clock::now();
  const Observation* obs = nullptr;
  try {
    env_->SetTermination(TrainingTermination(config_));
    obs = &env_->Reset(MixSeed(config_.seed * 1000003ULL + episodes_));
  } catch (const SimError& e) {
    RecoverFromSimError(e, "reset");
    return;
  }
  env_s_ += Since(t0);
  agent::ActState state = agent_->InitialState();
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<float> smooth(2, 0.0f);  // the prefill's Ornstein-Uhlenbeck state
  std::vector<float> noise(2, 0.0f);   // the exploration noise's (train.explore_noise)
  // x += -theta x + sigma N(0, 1): stationary std sigma / sqrt(1 - (1 - theta)^2).
  const float theta = static_cast<float>(std::min(1.0, config_.env.ego.dt_s / sched.explore_noise_time_s));
  const float sigma = static_cast<float>(sched.explore_noise * std::sqrt(1.0 - (1.0 - theta) * (1.0 - theta)));
  std::vector<uint8_t> image;
  bool first = true;
  double ret = 0.0;
  // train.follower_turns: whether the route follower drives this episode's turns.
  const bool follower_turns = sched.follower_turns > 0.0 && env_steps_ >= sched.prefill_steps &&
                              std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < sched.follower_turns;
  int follower_steps = 0;
  // agent.action_repeat = k: an action (the policy's or the prefill's) is
  // decided every k env steps and held in between; the replay gets one step
  // per decision, its frame, the action and the k rewards summed.
  const int repeat = config_.agent.action_repeat;
  int hold_left = 0;
  std::vector<float> a;
  float held_reward = 0.0f;
  // Whether the route turns just ahead of the ego: where train.explore_turn_deg
  // aims its noise and which steps train.focus_turn_deg marks.
  auto turn_ahead_deg = [&] { return RouteTurnAheadDeg(env_->route().polyline_m, env_->ego().center_m, kCornerLookAheadM); };
  auto focus_here = [&] { return sched.focus_turn_deg > 0.0 && turn_ahead_deg() >= sched.focus_turn_deg; };
  bool focus = false;
  // The route head's target (agent.route_points > 0): where the route goes
  // next, seen from where the ego is when the frame is taken.
  std::vector<float> route_ahead;
  auto take_route_ahead = [&] {
    if (config_.agent.route_points > 0)
      route_ahead = RouteAheadInEgoFrame(env_->route().polyline_m, env_->ego().center_m, env_->ego().yaw_rad,
                                         config_.agent.route_points, agent::kRouteSpacingM);
  };
  auto route_or_null = [&] { return route_ahead.empty() ? nullptr : route_ahead.data(); };
  // The expert label (agent.expert_bc_weight > 0): the route follower's
  // action where the frame is taken.
  std::vector<float> expert;
  auto take_expert = [&] {
    if (config_.agent.expert_bc_weight <= 0.0) return;
    const Eigen::Vector2d e = RouteFollower().Action(env_->ego(), env_->route().polyline_m, env_->options().ego);
    expert = {static_cast<float>(e.x()), static_cast<float>(e.y())};
  };
  auto expert_or_null = [&] { return expert.empty() ? nullptr : expert.data(); };
  for (;;) {
    const cv::Mat& m = obs->Get(config_.obs_type());
    const bool decision = hold_left == 0;
    if (decision) {
      image.assign(m.data, m.data + m.total() * m.elemSize());
      focus = focus_here();
      take_route_ahead();
      take_expert();
    }
    hold_left = decision ? repeat - 1 : hold_left - 1;
    auto t1 = Clock::now();
    if (!decision) {
      // a is held
    } else if (env_steps_ < sched.prefill_steps && sched.prefill_policy == "uniform") {
      a = {uniform(rng_), uniform(rng_)};
    } else if (env_steps_ < sched.prefill_steps && sched.prefill_policy == "smooth") {
      for (float& x : smooth) x = std::clamp(x - 0.15f * x + 0.2f * normal(rng_), -1.0f, 1.0f);
      a = smooth;
    } else {
      state.repeat_left = 0;  // the loop holds the action itself
      a = agent_->Act(ViewOf(m), &state, /*explore=*/true);
      if (follower_turns && turn_ahead_deg() >= sched.follower_turn_deg) {
        const Eigen::Vector2d f = RouteFollower().Action(env_->ego(), env_->route().polyline_m, env_->options().ego);
        a = {static_cast<float>(f.x()), static_cast<float>(f.y())};
        state.prev_action = a;  // the model is fed the action taken
        follower_steps += repeat;
      } else if (sched.explore_noise > 0.0) {
        for (float& n : noise) n += -theta * n + sigma * normal(rng_);  // runs everywhere, applied where aimed
        const bool aimed = sched.explore_turn_deg <= 0.0 || turn_ahead_deg() >= sched.explore_turn_deg;
        if (aimed) {
          for (size_t k = 0; k < a.size(); ++k)
            a[k] = std::tanh(std::atanh(std::clamp(a[k], -0.999999f, 0.999999f)) + noise[k]);
          state.prev_action = a;  // the model is fed the action taken
        }
      }
    }
    act_s_ += Since(t1);
    auto t2 = Clock::now();
    const StepResult* step = nullptr;
    try {
      step = &env_->Step(a[0], a[1]);
    } catch (const SimError& e) {
      // The step's outcome is unknown: what the replay holds of this episode
      // ends at the last observed step, neither terminal nor a target.
      RecoverFromSimError(e, "step");
      return;
    }
    const StepResult& r = *step;
    env_s_ += Since(t2);
    const float reward = static_cast<float>(TrainingReward(r, sched));
    held_reward += reward;
    if (hold_left == 0 || r.done || env_steps_ + 1 >= sched.total_steps) {
      replay_->Add(image.data(), a.data(), held_reward, first, /*terminal=*/false, focus, route_or_null(),
                   expert_or_null());
      first = false;
      held_reward = 0.0f;
    }
    CountAction(a);
    ret += reward;
    ++env_steps_;
    obs = r.obs;
    if (r.done || env_steps_ >= sched.total_steps) {
      // The state the episode ended in: the last reward is regressed from it,
      // and it is a terminal example unless a step limit (the episode's or
      // the run's) cut the episode.
      const cv::Mat& last = obs->Get(config_.obs_type());
      const std::vector<float> no_action(a.size(), 0.0f);
      take_route_ahead();
      take_expert();
      replay_->Add(last.data, no_action.data(), 0.0f, false, IsTerminal(r),
                   focus_here(), route_or_null(), expert_or_null());
    }
    if (env_steps_ >= sched.prefill_steps && env_steps_ % sched.train_every == 0) TrainUpdates();
    Progress(false);
    // The step budget ends a run on the step, not at the end of an episode.
    if (r.done || g_stop_requested || env_steps_ >= sched.total_steps) break;
  }
  ++episodes_;
  sim_errors_in_a_row_ = 0;
  last_return_ = ret;
  EpisodeRecord e = env_->episode();
  nlohmann::json line = e.ToJson();
  line["kind"] = "episode";
  line["return_train"] = ret;  // the training reward; return_f1 and return_f2 are the paper's
  if (sched.follower_turns > 0.0) line["follower_steps"] = follower_steps;
  line["collided"] = e.collided;
  line["off_road"] = e.off_road;
  Log(line);
}

bool Trainer::Evaluate() {
  const uint64_t seed = MixSeed(config_.seed ^ 0xe7a1ULL) + eval_rounds_;
  env_->SetTermination(config_.env.termination);  // evaluation keeps the standard rule
  EvalResult r = EvaluatePolicy(*env_, *agent_, config_.train.eval_episodes, seed, &config_.train);
  if (r.stopped) return false;
  for (size_t i = 0; i < r.episodes.size(); ++i) {
    nlohmann::json line = r.episodes[i].ToJson();
    line["kind"] = "eval";
    line["eval_round"] = eval_rounds_;
    line["return_train"] = r.returns_train[i];
    if (i + 1 == r.episodes.size()) {
      line["summary"] = r.summary.ToJson();
      line["summary"]["AR_train"] = r.avg_return_train;
    }
    Log(line);
  }
  ++eval_rounds_;
  if (!options_.quiet)
    std::fprintf(stderr, "[eval] %lld steps: %s\n", static_cast<long long>(env_steps_),
                 FormatSummaryLine(r.summary).c_str());
  const double score = SafeDrivingScore(r.summary);
  if (!best_step_ || score > best_score_) SaveBest(score, r.summary);
  return true;
}

void Trainer::SaveBest(double score, const Summary& summary) {
  CheckpointDir best(out_dir_, kBestCheckpoint);
  const std::string tmp = best.BeginSave(env_steps_);
  fs::create_directories(tmp + "/agent");
  agent_->Save(tmp + "/agent");
  const nlohmann::json state = {{"env_steps", env_steps_},      {"episodes", episodes_},
                                {"eval_round", eval_rounds_ - 1}, {"safe_driving_score", score},
                                {"summary", summary.ToJson()}};
  WriteFileAtomically(tmp + "/state.json", state.dump(2));  // last: marks the directory complete
  best.Commit(tmp, env_steps_, best_checkpointed_);
  best_score_ = score;
  best_step_ = env_steps_;
  if (!options_.quiet)
    std::fprintf(stderr, "[eval] best so far (ASD x (1 - OR) x (1 - collisions) = %.1f): %s\n", score,
                 best.path().c_str());
}

void Trainer::SaveCheckpoint() {
  // Every line logged so far belongs to this checkpoint's history; resuming
  // cuts the file back to this size.
  metrics_.flush();
  if (!metrics_) throw IoError(out_dir_ + "/metrics.jsonl", "a writable file", "write failed");
  const int64_t metrics_bytes = static_cast<int64_t>(fs::file_size(out_dir_ + "/metrics.jsonl"));
  CheckpointDir slots(out_dir_);
  const std::string tmp = slots.BeginSave(env_steps_);
  fs::create_directories(tmp + "/agent");
  agent_->Save(tmp + "/agent");
  replay_->Save(tmp + "/replay.bin");
  std::ostringstream rng_state;
  rng_state << rng_;
  nlohmann::json state = {{"env_steps", env_steps_},   {"episodes", episodes_},
                          {"updates", updates_},       {"eval_rounds", eval_rounds_},
                          {"pretrained", pretrained_}, {"metrics_bytes", metrics_bytes},
                          {"demo_pretrained", demo_pretrained_},
                          {"next_eval", next_eval_},   {"next_checkpoint", next_checkpoint_},
                          {"next_preview", next_preview_}, {"wall_s", WallSeconds()},
                          {"rng", rng_state.str()},    {"env_s", env_s_},
                          {"act_s", act_s_},           {"update_s", update_s_},
                          {"sim_errors", sim_errors_}, {"best_score", best_score_},
                          {"best_step", best_step_ ? nlohmann::json(*best_step_) : nlohmann::json(nullptr)}};
  WriteFileAtomically(tmp + "/state.json", state.dump(2));  // last: marks the directory complete
  slots.Commit(tmp, env_steps_);
  best_checkpointed_ = best_step_;
  CheckpointDir(out_dir_, kBestCheckpoint).KeepOnly(best_checkpointed_);  // bests of rounds before it are history now
}

void Trainer::LoadCheckpoint() {
  const std::string dir = out_dir_ + "/checkpoint";
  agent_->Load(dir + "/agent");
  replay_->Load(dir + "/replay.bin");
  const std::string state_path = dir + "/state.json";
  nlohmann::json state = ReadJsonWithComments(state_path);
  try {
    env_steps_ = state.at("env_steps");
    episodes_ = state.at("episodes");
    updates_ = state.at("updates");
    pretrained_ = state.value("pretrained", config_.train.pretrain_updates);
    demo_pretrained_ = state.value("demo_pretrained", true);
    eval_rounds_ = state.at("eval_rounds");
    next_eval_ = state.at("next_eval");
    next_checkpoint_ = state.at("next_checkpoint");
    next_preview_ = state.at("next_preview");
    wall_before_s_ = state.at("wall_s");
    env_s_ = state.at("env_s");
    act_s_ = state.at("act_s");
    update_s_ = state.at("update_s");
    sim_errors_ = state.value("sim_errors", int64_t{0});
    best_score_ = state.value("best_score", 0.0);
    if (state.contains("best_step") && !state["best_step"].is_null()) best_step_ = state["best_step"].get<int64_t>();
    best_checkpointed_ = best_step_;
    // A best written after this checkpoint (before a kill) belongs to rounds
    // that will be run again.
    CheckpointDir(out_dir_, kBestCheckpoint).KeepOnly(best_step_);
    // Lines logged after this checkpoint (before a kill) are history that
    // will be lived again: cut them.
    const std::string metrics = out_dir_ + "/metrics.jsonl";
    if (state.contains("metrics_bytes") && fs::exists(metrics) &&
        static_cast<int64_t>(fs::file_size(metrics)) > state["metrics_bytes"].get<int64_t>())
      fs::resize_file(metrics, state["metrics_bytes"].get<uintmax_t>());
    std::istringstream rng_state(state.at("rng").get<std::string>());
    rng_state >> rng_;
    std::string rest;
    if (rng_state.fail() || (rng_state >> rest))
      throw IoError(state_path, "the RNG state of a checkpoint (\"rng\": 312 integers)");
  } catch (const nlohmann::json::exception& e) {
    throw IoError(state_path, "a checkpoint state with every counter", e.what());
  }
}

void Trainer::Run() {
  start_ = last_progress_ = Clock::now();
  steps_at_start_ = env_steps_;
  auto previous_int = std::signal(SIGINT, OnSignal);
  auto previous_term = std::signal(SIGTERM, OnSignal);
  if (!options_.quiet)
    std::fprintf(stderr, "[train] %s: %lld parameters, %s reward, %s%s\n", out_dir_.c_str(),
                 static_cast<long long>(agent_->NumParameters()),
                 config_.train.reward == RewardKind::kF1 ? "f1" : "f2", config_.env.net_file.c_str(),
                 options_.resume ? (", resumed at step " + std::to_string(env_steps_)).c_str() : "");
  PretrainOnDemos();
  auto evaluate_if_due = [&] {
    if ((env_steps_ >= next_eval_ || env_steps_ >= config_.train.total_steps) && Evaluate())
      while (next_eval_ <= env_steps_) next_eval_ += config_.train.eval_every;
  };
  // A round a stop cut short (it logged nothing) is done first on resume.
  if (options_.resume && env_steps_ >= next_eval_ && !g_stop_requested) {
    evaluate_if_due();
    if (!g_stop_requested) SaveCheckpoint();  // the round is now part of the checkpoint's history
  }
  while (env_steps_ < config_.train.total_steps && !g_stop_requested) {
    RunEpisode();
    if (g_stop_requested) break;
    evaluate_if_due();
    if (g_stop_requested) break;
    if (env_steps_ >= next_checkpoint_ || env_steps_ >= config_.train.total_steps) {
      SaveCheckpoint();
      while (next_checkpoint_ <= env_steps_) next_checkpoint_ += config_.train.checkpoint_every;
    }
  }
  if (g_stop_requested) {
    std::fprintf(stderr, "[train] stopping: writing a checkpoint at step %lld\n", static_cast<long long>(env_steps_));
    SaveCheckpoint();
  }
  Progress(true);
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
}

}  // namespace egads
