// The training loop: collect SUMO experience with the agent, train it every
// C steps, evaluate and checkpoint now and then, and log everything.
//
//   egads::RunConfig config = egads::LoadRunConfig("configs/nfrl_sc.json", {});
//   config.env.net_file = "networks/town03/town03.net.xml";
//   egads::Trainer trainer(config, "runs/nfrl_sc", {.resume = false});
//   trainer.Run();
//
// The output directory holds config.json (as resolved), metrics.jsonl (one
// JSON object per line, kind = "episode" | "train" | "eval"), previews/
// (reconstructions) and checkpoint/ (agent weights and optimiser states,
// replay contents, RNG states and counters; a link to the newest complete
// checkpoint-<step>/, see checkpoint_dir.h). With resume, the run continues
// from the last checkpoint, and metrics.jsonl is cut back to what had been
// logged when it was written. A run directory is locked (flock on OUT/.lock)
// while a Trainer uses it: a second one is refused.
#pragma once

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "egads/common/error.h"
#include "egads/agent/agent.h"
#include "egads/agent/replay.h"
#include "egads/env/driving_env.h"
#include "egads/train/demo_replay.h"
#include "egads/train/evaluate.h"
#include "egads/train/run_config.h"

namespace egads {

struct TrainerOptions {
  bool resume = false;
  bool quiet = false;  // no progress line on stderr
};

// Set by SIGINT/SIGTERM: the loop checkpoints and returns.
extern std::atomic<bool> g_stop_requested;

class Trainer {
 public:
  Trainer(RunConfig config, std::string out_dir, TrainerOptions options);
  ~Trainer();
  void Run();

  int64_t env_steps() const { return env_steps_; }
  int64_t episodes() const { return episodes_; }

 private:
  void RunEpisode();
  // A SUMO failure ends the episode: logged as a "sim_error" line, the
  // simulation restarted, training goes on. Rethrows after
  // kMaxSimErrorsInARow failures without a finished episode between them.
  void RecoverFromSimError(const SimError& error, const char* during);
  void CountAction(const std::vector<float>& action);
  void TrainUpdates();
  void PretrainOnDemos();
  agent::SequenceBatch SampleBatch();
  void MirrorShare(agent::SequenceBatch& b);
  agent::SequenceBatch SampleDemos();
  // One evaluation round; false (nothing logged) when a stop request cut it
  // short, so that the resumed run does the round again.
  bool Evaluate();
  // RUN/best: the agent after the round with the highest SafeDrivingScore so
  // far, with that round's summary in its state.json. The training
  // checkpoint records which one it is; a kill between the two leaves the
  // older best in place, and resuming returns to it.
  void SaveBest(double score, const Summary& summary);
  void LockOutDir();
  void SaveCheckpoint();
  void LoadCheckpoint();
  void Log(nlohmann::json line);
  void Progress(bool force);
  double WallSeconds() const;
  const uint8_t* ObsImage(const Observation& obs) const;

  RunConfig config_;
  std::string out_dir_;
  TrainerOptions options_;
  std::unique_ptr<DrivingEnv> env_;
  std::unique_ptr<agent::Agent> agent_;
  std::unique_ptr<agent::ReplayBuffer> replay_;
  DemoReplay demos_;  // buffer null without --demos
  std::mt19937_64 rng_;
  std::ofstream metrics_;
  // The flock on OUT/.lock; a member, so that it is released also when the
  // constructor throws.
  struct DirLock {
    int fd = -1;
    ~DirLock();
  } lock_;

  int64_t env_steps_ = 0, episodes_ = 0, updates_ = 0, pretrained_ = 0;
  int64_t sim_errors_ = 0;  // SUMO failures survived in the whole run
  int sim_errors_in_a_row_ = 0;
  static constexpr int kMaxSimErrorsInARow = 5;
  bool demo_pretrained_ = false;
  int64_t next_eval_ = 0, next_checkpoint_ = 0, next_preview_ = 0;
  int eval_rounds_ = 0;
  double best_score_ = 0.0;
  std::optional<int64_t> best_step_;        // env steps of RUN/best, none before the first round
  std::optional<int64_t> best_checkpointed_;  // best_step_ as the training checkpoint last recorded it
  double wall_before_s_ = 0.0;  // wall time of earlier sessions (resume)
  std::chrono::steady_clock::time_point start_, last_progress_;
  int64_t steps_at_start_ = 0;
  double env_s_ = 0, act_s_ = 0, update_s_ = 0;  // time shares
  double last_return_ = 0.0;
  nlohmann::json last_losses_;
  // Collected actions since the last train line: histogram over [-1, 1] in
  // kActionBins bins and the count beyond |a| > 0.95, per dimension.
  static constexpr int kActionBins = 10;
  std::vector<std::vector<int64_t>> action_hist_;
  std::vector<int64_t> action_edge_;
  int64_t action_count_ = 0;
};

}  // namespace egads
