#include "egads/train/demo_replay.h"

#include "egads/common/error.h"
#include "egads/demo/dataset.h"

namespace egads {

namespace {

double TrainingRewardOf(const demo::DemoEpisode& e, int k, const TrainSchedule& schedule) {
  auto term = [&](const char* name) {
    auto it = e.infos.find(name);
    return it == e.infos.end() ? 0.0 : static_cast<double>(it->second[static_cast<size_t>(k)]);
  };
  if (!e.infos.count("f1") || !e.infos.count("f2")) return e.rewards[static_cast<size_t>(k)];
  RewardTerms r;
  r.f1 = term("f1");
  r.f2 = term("f2");
  r.r_lane = term("r_lane");
  r.r_o = term("r_o");
  r.steer_sq = term("steer_sq");
  r.r_lat = term("r_lat");
  return TrainingReward(r, schedule);
}

}  // namespace

DemoReplay LoadDemoReplay(const std::vector<std::string>& paths, const RunConfig& config) {
  if (config.env.obs.traffic_lights)
    throw ConfigError("env.traffic_lights", "1",
                      "0 in a run with demonstrations: they are drawn from FCD recordings, which hold no light states");
  const int size = config.agent.image_size, channels = config.agent.channels;
  const std::string& type = config.obs_type();
  std::vector<std::pair<std::string, int>> episodes;  // (path, index)
  int64_t total = 0;
  for (const std::string& path : paths) {
    demo::DatasetInfo info = demo::ReadDatasetInfo(path);
    for (int i = 0; i < info.episodes; ++i) episodes.emplace_back(path, i);
    total += info.steps + info.episodes;
  }
  if (episodes.empty()) throw IoError(paths.empty() ? "--demos" : paths.front(), "a dataset with episodes");
  DemoReplay out;
  out.buffer = std::make_unique<agent::ReplayBuffer>(std::max<int64_t>(total, 1), size, size, channels, 2);
  const size_t frame = static_cast<size_t>(size) * size * channels;
  for (const auto& [path, index] : episodes) {
    demo::DemoEpisode e = demo::ReadDemoEpisode(path, index);
    auto obs = e.observations.find(type);
    if (obs == e.observations.end() || e.height != size || e.width != size || e.channels.at(type) != channels) {
      std::string has;
      for (const auto& [t, c] : e.channels)
        has += (has.empty() ? "" : ", ") + t + " " + std::to_string(e.height) + "x" + std::to_string(e.width);
      throw IoError(path, "observations '" + type + "' at " + std::to_string(size) + "x" + std::to_string(size) +
                              " (the run's env.obs and env.image_size; convert with --obs " + type +
                              " --image-size " + std::to_string(size) + ")",
                    "episode_" + std::to_string(index) + " has " + (has.empty() ? "none" : has));
    }
    // The frame the images were drawn in must be the run's, or the demos show
    // a different world from the one the agent drives in.
    if (const auto m = demo::CompareFrame(e.obs_options, config.env.obs))
      throw IoError(path, "observations drawn with env." + m->key + " = " + FormatValue(m->want) +
                              " (convert with --config of this run)",
                    "episode_" + std::to_string(index) + " has " + FormatValue(m->has));
    const int n = e.steps();
    double ret = 0.0;
    for (int k = 0; k < n; ++k) {
      const float reward = static_cast<float>(TrainingRewardOf(e, k, config.train));
      ret += reward;
      out.buffer->Add(obs->second.data() + k * frame, &e.actions[static_cast<size_t>(2 * k)], reward, k == 0);
    }
    const float no_action[2] = {0.0f, 0.0f};
    const bool terminal = n > 0 && e.terminations[static_cast<size_t>(n - 1)];
    out.buffer->Add(obs->second.data() + n * frame, no_action, 0.0f, n == 0, terminal);
    ++out.episodes;
    out.steps += n;
    out.mean_return += ret;
  }
  out.mean_return /= out.episodes;
  out.buffer->TrackReturns(config.agent.gamma);
  if (!out.buffer->CanSample(config.agent.chunk))
    throw IoError(paths.front(), "at least agent.chunk = " + std::to_string(config.agent.chunk) + " demo steps");
  return out;
}

}  // namespace egads
