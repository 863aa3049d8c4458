// Sample-complexity studies: several configs x seeds trained on one network,
// each an ordinary `egads train` run directory, summarised as the paper's
// Tables 1-2 (episodes, env steps and wall hours to first reach an eval ASD
// of 50 / 100 / 200 m) and one chart of every run's eval ASD and DS.
//
//   std::vector<egads::StudyRun> runs = {{"nfrl_sc", 1, "runs/study/nfrl_sc_s1"}, ...};
//   std::vector<egads::RunCurve> curves;
//   for (const auto& r : runs) curves.push_back(egads::ReadRunCurve(r));
//   egads::WriteStudyReport("runs/study", curves, {50, 100, 200});
//   // runs/study/study.json, study.md, study.png
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "egads/env/metrics.h"

namespace egads {

struct StudyRun {
  std::string config;  // name of the config (its file stem)
  uint64_t seed = 1;
  std::string dir;     // the run directory
  std::string Name() const { return config + "_s" + std::to_string(seed); }
};

// One evaluation round of a run (the "summary" of its last eval line).
struct EvalPoint {
  int64_t env_steps = 0, episodes = 0;  // training episodes so far
  double wall_s = 0.0;
  double asd_m = 0.0, ds = 0.0, ar = 0.0, off_road_rate = 0.0, collision_rate = 0.0, route_completion = 0.0;
  // Summary::stuck_rate and destination_rate; NaN in runs logged before them.
  double stuck_rate = 0.0, destination_rate = 0.0;
};

struct RunCurve {
  StudyRun run;
  std::vector<EvalPoint> evals;  // in order
  // The final checkpoint evaluated on more episodes than a round has
  // (`egads study --final-episodes`): RUN/final_eval.json, the JSON of
  // `egads eval --json` on the training network, when present.
  std::optional<Summary> final_eval;
  // The same for the run's best checkpoint (RUN/best, `egads eval --best`):
  // RUN/final_eval_best.json, and the env steps it was saved at.
  std::optional<Summary> final_eval_best;
  std::optional<int64_t> best_env_steps;
  int64_t env_steps = 0;         // the last line's count
  int64_t total_steps = 0;       // the run's target (config.json), 0 when unknown
  bool finished() const { return total_steps > 0 && env_steps >= total_steps; }
};

// Reads DIR/metrics.jsonl (and DIR/config.json for the target step count,
// DIR/final_eval.json, final_eval_best.json and best/state.json when
// present). A missing metrics file gives an empty
// curve; a malformed line is an IoError naming the file and line, a
// malformed final_eval.json one naming that file.
RunCurve ReadRunCurve(const StudyRun& run);

struct Milestone {
  int64_t episodes = 0, env_steps = 0;
  double wall_h = 0.0;
};
// The first evaluation round with ASD >= asd_m, if any.
std::optional<Milestone> FirstReach(const std::vector<EvalPoint>& evals, double asd_m);

nlohmann::json StudyToJson(const std::vector<RunCurve>& curves, const std::vector<double>& thresholds_m);
// Markdown: one row per run (episodes / env steps / wall hours to each
// threshold, "—" when not reached; the last round's ASD, DS, OR and collision
// rate; the final evaluation's when any run has one), the per-config medians
// over seeds, each config's final evaluations seed by seed (every rate with
// its standard error over the run's episodes; mean and standard deviation
// over the seeds), then every round of every run (and its final evaluation) with
// the shares of episodes stuck and at the destination, which tell a policy
// that drives its routes from one that keeps its lane by standing still.
std::string StudyMarkdown(const std::vector<RunCurve>& curves, const std::vector<double>& thresholds_m);
// study.json, study.md and study.png (eval ASD and DS against env steps, all
// runs) in dir, each written to a temporary name and renamed.
void WriteStudyReport(const std::string& dir, const std::vector<RunCurve>& curves,
                      const std::vector<double>& thresholds_m);

}  // namespace egads
