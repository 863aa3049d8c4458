#include "egads/train/evaluate.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/common/seed.h"
#include "egads/sense/rasterizer.h"
#include "egads/train/trainer.h"

namespace egads {

namespace fs = std::filesystem;

EvalResult EvaluatePolicy(DrivingEnv& env, agent::Agent& agent, int episodes, uint64_t seed,
                          const TrainSchedule* schedule, const EvalObserver& observer, bool sample_actions) {
  EvalResult result;
  const std::string type = env.options().obs.types.at(0);
  for (int e = 0; e < episodes; ++e) {
    if (g_stop_requested) {
      result.stopped = true;
      return result;
    }
    const Observation* obs = &env.Reset(MixSeed(seed + 7919ULL * e));
    agent::ActState state = agent.InitialState();
    double ret_train = 0.0;
    for (int step = 0;; ++step) {
      const cv::Mat& image = obs->Get(type);
      std::vector<float> a = agent.Act(ViewOf(image), &state, /*explore=*/sample_actions);
      // The step redraws the image buffers: the observer gets a copy.
      const cv::Mat acted_on = observer ? image.clone() : cv::Mat();
      const StepResult& r = env.Step(a[0], a[1]);
      if (schedule) ret_train += TrainingReward(r, *schedule);
      if (observer)
        observer({.episode = e, .step = step, .observation = &acted_on, .result = &r, .return_train = ret_train});
      obs = r.obs;
      if (r.done) break;
      if (g_stop_requested) {
        result.stopped = true;
        return result;
      }
    }
    result.episodes.push_back(env.episode());
    if (schedule) {
      result.returns_train.push_back(ret_train);
      result.avg_return_train += ret_train / episodes;
    }
  }
  result.summary = Summarize(result.episodes);
  return result;
}

EvalObserver WriteFramesTo(const std::string& dir) {
  CreateDirectories(dir, "the evaluation frames");
  return [dir](const EvalStep& s) {
    char name[64];
    std::snprintf(name, sizeof(name), "/ep%02d_%04d.png", s.episode, s.step);
    Rasterizer::WritePng(*s.observation, dir + name);
  };
}

cv::Mat FrameRow(const std::vector<std::vector<uint8_t>>& frames, int size, int channels, int border_px) {
  std::vector<cv::Mat> tiles;
  for (const auto& f : frames) {
    cv::Mat m(size, size, CV_8UC(channels), const_cast<uint8_t*>(f.data()));
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    if (channels == 1) ch = {ch[0], ch[0], ch[0]};
    while (ch.size() < 3) ch.push_back(cv::Mat::zeros(size, size, CV_8U));
    ch.resize(3);  // more than 3 channels: the first three as RGB
    cv::Mat rgb;
    cv::merge(ch, rgb);
    if (border_px > 0)
      cv::copyMakeBorder(rgb, rgb, border_px, border_px, border_px, border_px, cv::BORDER_CONSTANT,
                         cv::Scalar(255, 255, 255));
    tiles.push_back(rgb);
  }
  cv::Mat row;
  cv::hconcat(tiles, row);
  return row;
}

cv::Mat LabelledRows(const std::vector<cv::Mat>& rows, const std::vector<std::string>& labels) {
  EGADS_CHECK(rows.size() == labels.size() && !rows.empty(), "one label per row");
  int width = 0;
  for (const cv::Mat& r : rows) width = std::max(width, r.cols);
  const int label_px = 96;
  std::vector<cv::Mat> out;
  for (size_t i = 0; i < rows.size(); ++i) {
    cv::Mat row(rows[i].rows, label_px + width, CV_8UC3, cv::Scalar(0, 0, 0));
    rows[i].copyTo(row(cv::Rect(label_px, 0, rows[i].cols, rows[i].rows)));
    const double font = std::clamp(rows[i].rows / 80.0, 0.35, 0.6);
    cv::putText(row, labels[i], cv::Point(6, rows[i].rows / 2 + 5), cv::FONT_HERSHEY_SIMPLEX, font,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    out.push_back(row);
  }
  cv::Mat grid;
  cv::vconcat(out, grid);
  return grid;
}

RunConfig LoadRunDirConfig(const std::string& run_dir) {
  const std::string path = run_dir + "/config.json";
  if (!fs::exists(path)) throw IoError(path, "the config.json of a training run (egads train --run DIR)");
  return RunConfigFromJson(ReadJsonWithComments(path));
}

std::unique_ptr<agent::Agent> LoadRunAgent(const std::string& run_dir, const RunConfig& config,
                                           const std::string& checkpoint) {
  auto agent = std::make_unique<agent::Agent>(config.agent, config.seed);
  const std::string dir = run_dir + "/" + checkpoint + "/agent";
  if (!fs::exists(dir))
    throw IoError(dir, checkpoint == kBestCheckpoint ? "the best checkpoint of a run (written after its first evaluation round)"
                                            : "a checkpoint written by egads train");
  agent->Load(dir);
  return agent;
}

std::optional<BestCheckpoint> ReadBestCheckpoint(const std::string& run_dir) {
  const std::string path = run_dir + "/" + kBestCheckpoint + "/state.json";
  if (!fs::exists(path)) return std::nullopt;
  const nlohmann::json state = ReadJsonWithComments(path);
  try {
    return BestCheckpoint{state.at("env_steps").get<int64_t>(), state.at("eval_round").get<int>(),
                          Summary::FromJson(state.at("summary"))};
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, "the state.json of a best checkpoint (env_steps, eval_round, summary)", e.what());
  }
}

std::string DescribeBest(const std::string& run_dir) {
  const std::optional<BestCheckpoint> best = ReadBestCheckpoint(run_dir);
  if (!best) throw IoError(run_dir + "/" + kBestCheckpoint + "/state.json", "the state.json of a best checkpoint");
  std::ostringstream os;
  os << "best checkpoint: step " << best->env_steps << ", evaluation round " << best->eval_round << ", "
     << FormatSummaryLine(best->summary);
  return os.str();
}

std::string NetName(const std::string& net_file) {
  std::string name = fs::path(net_file).filename().string();
  const size_t dot = name.find('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

std::vector<std::string> UniqueNetNames(const std::vector<std::string>& net_files) {
  std::vector<std::string> names;
  std::map<std::string, int> uses;
  for (const std::string& f : net_files) ++uses[NetName(f)];
  for (const std::string& f : net_files) {
    std::string name = NetName(f);
    if (uses[name] > 1) {
      std::string folder = fs::path(f).lexically_normal().parent_path().filename().string();
      if (!folder.empty() && folder != ".") name = folder.append("-").append(name);
    }
    names.push_back(name);
  }
  // Still shared (the same folder name, or the same file twice): number the repeats.
  std::map<std::string, int> seen;
  for (std::string& name : names)
    if (const int k = ++seen[name]; k > 1) name.append("-").append(std::to_string(k));
  return names;
}

std::string BundledRoutesFor(const std::string& net_file) {
  const fs::path routes =
      fs::path(net_file).parent_path().parent_path() / ".." / "routes" / (NetName(net_file) + ".rou.xml");
  return fs::exists(routes) ? routes.string() : "";
}

}  // namespace egads
