// Driving a trained policy through whole episodes: the evaluation rounds of
// egads train and study, egads eval (and its --frames), egads render.
//
//   egads::RunConfig config = egads::LoadRunDirConfig("runs/nfrl_sc");
//   auto agent = egads::LoadRunAgent("runs/nfrl_sc", config);
//   egads::DrivingEnv env(config.env);
//   egads::EvalResult r = egads::EvaluatePolicy(env, *agent, 10, /*seed=*/1, &config.train,
//       [](const egads::EvalStep& s) { /* s.observation before the step, *s.result after it */ });
//   std::cout << r.summary.avg_safe_distance_m;
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "egads/agent/agent.h"
#include "egads/env/driving_env.h"
#include "egads/train/checkpoint_dir.h"
#include "egads/train/run_config.h"

namespace egads {

// An observation image as the agent takes it (Agent::Act checks its shape).
inline agent::ImageView ViewOf(const cv::Mat& image) {
  return {image.data, image.rows, image.cols, image.channels()};
}

// Evaluation of a policy on one network: deterministic actions.
// With a schedule, each episode's return of the training reward too (f1/f2
// plus the lane terms, TrainingReward); the summary's AR stays the paper's f1.
struct EvalResult {
  std::vector<EpisodeRecord> episodes;
  std::vector<double> returns_train;  // per episode, when a schedule was given
  double avg_return_train = 0.0;
  Summary summary;
  bool stopped = false;  // g_stop_requested cut the round short: episodes are incomplete
};

// One step of an evaluation episode, as the observer sees it.
struct EvalStep {
  int episode = 0;                     // 0-based within the round
  int step = 0;                        // 0-based within the episode
  const cv::Mat* observation = nullptr;  // the image the policy acted on (the agent's type)
  const StepResult* result = nullptr;  // what the step did (its obs is the next image)
  double return_train = 0.0;           // training-reward return so far (with a schedule)
};
using EvalObserver = std::function<void(const EvalStep&)>;

// Stops early (stopped = true) when g_stop_requested is set. The observer,
// if any, is called after every step. Actions are the policy's mode, or with
// sample_actions its samples as in training (what the mode loses).
EvalResult EvaluatePolicy(DrivingEnv& env, agent::Agent& agent, int episodes, uint64_t seed,
                          const TrainSchedule* schedule = nullptr, const EvalObserver& observer = {},
                          bool sample_actions = false);

// An observer that writes every observation the policy acted on as
// DIR/epEE_SSSS.png (DIR is created).
EvalObserver WriteFramesTo(const std::string& dir);

// Frames (uint8 HWC, size x size x channels) side by side as one RGB image;
// one channel is shown grey, more than three by their first three.
cv::Mat FrameRow(const std::vector<std::vector<uint8_t>>& frames, int size, int channels, int border_px = 0);

// RGB rows (FrameRow results) stacked with a label to the left of each
// ("context", "real", "imagined"); rows of different widths are padded on
// the right with black.
cv::Mat LabelledRows(const std::vector<cv::Mat>& rows, const std::vector<std::string>& labels);

// Reads RUN/config.json of a training run.
RunConfig LoadRunDirConfig(const std::string& run_dir);
// The agent of RUN/<checkpoint>/agent, built from the run's config:
// "checkpoint" (the last one) or "best" (Trainer::SaveBest).
std::unique_ptr<agent::Agent> LoadRunAgent(const std::string& run_dir, const RunConfig& config,
                                           const std::string& checkpoint = "checkpoint");
// Where a run's best checkpoint (Trainer::SaveBest) stood: RUN/best/state.json.
struct BestCheckpoint {
  int64_t env_steps = 0;
  int eval_round = 0;
  Summary summary;  // its evaluation round's
};
// nullopt when the run has no best checkpoint; an IoError naming the file
// when its state.json lacks a field.
std::optional<BestCheckpoint> ReadBestCheckpoint(const std::string& run_dir);
// "best checkpoint: step 12 345, evaluation round 4, ASD 170.2 m, OR 0.05, ..."
std::string DescribeBest(const std::string& run_dir);

// The bundled towns keep their route pools beside them:
// networks/<name>/<name>.net.xml goes with routes/<name>.rou.xml. Returns that
// file when it exists, else "" (the environment then samples its own).
std::string BundledRoutesFor(const std::string& net_file);
// "town03" for ".../town03.net.xml": the file name up to its first dot.
std::string NetName(const std::string& net_file);
// NetName of each file, made unique within the list: where two share one
// (DRT/osm.net.xml, A10KW/osm.net.xml) each is prefixed by its folder's name
// ("DRT-osm", "A10KW-osm"), and a name still shared gets "-2", "-3", ... in
// list order. Per-network outputs (frames, CSVs, table rows) are named by
// these, so no network's files overwrite another's.
std::vector<std::string> UniqueNetNames(const std::vector<std::string>& net_files);

}  // namespace egads
