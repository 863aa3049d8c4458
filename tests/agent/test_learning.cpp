// Learning test without SUMO: the full agent (world model with continuation
// head, actor-critic in imagination) must learn a small lane task within a
// fixed number of updates, for every seed listed.
//
// The task: a car at lateral position x in a lane |x| <= 1, shown as a bright
// block on a 64 x 64 grey image. Action a in [-1, 1] moves it by 0.4 a per
// step. The reward 0.2 + |x| grows towards the lane edges, and leaving the
// lane ends the episode with -1: an agent that does not know episodes end
// (no terminal state in its data, no continuation) runs for the edge and off
// it within a few steps; one that does keeps close to the edge for the whole
// 30 steps. Truncation at 30 steps is not a terminal state.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "egads/agent/agent.h"
#include "egads/agent/replay.h"
#include "test_helpers.h"

namespace {

using egads::agent::Agent;
using egads::agent::AgentConfig;
using egads::agent::ReplayBuffer;

constexpr int kSize = 64, kMaxSteps = 30;

struct LaneTask {
  double x = 0.0;
  int steps = 0;
  std::vector<uint8_t> image = std::vector<uint8_t>(kSize * kSize, 0);

  void Reset(std::mt19937_64& rng) {
    x = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    steps = 0;
    Draw();
  }
  void Draw() {
    std::fill(image.begin(), image.end(), 0);
    const int lane_l = 8, lane_r = 56;
    for (int y = 0; y < kSize; ++y)
      for (int c = lane_l; c < lane_r; ++c) image[y * kSize + c] = 70;
    const int cx = static_cast<int>(std::lround(32 + 24 * std::clamp(x, -1.3, 1.3)));
    for (int y = 36; y < 52; ++y)
      for (int c = cx - 3; c <= cx + 3; ++c)
        if (c >= 0 && c < kSize) image[y * kSize + c] = 255;
  }
  struct Step {
    float reward;
    bool terminal, truncated;
  };
  Step Act(float a) {
    x += 0.4 * std::clamp(a, -1.0f, 1.0f);
    ++steps;
    Draw();
    if (std::abs(x) > 1.0) return {-1.0f, true, false};
    return {static_cast<float>(0.2 + std::abs(x)), false, steps >= kMaxSteps};
  }
};

AgentConfig LaneConfig() {
  AgentConfig c = egads::agent::testing::TinyConfig();
  c.channels = 1;
  c.action_dim = 1;
  c.belief = 32;
  c.stoch = 8;
  c.hidden = 32;
  c.batch = 12;
  c.chunk = 12;
  c.horizon = 10;
  c.actor_units = 32;
  c.value_units = 32;
  c.reward_units = 32;
  c.actor_lr = c.value_lr = 5e-4;  // a small task: faster than Dreamer's 8e-5
  return c;
}

struct EpisodeResult {
  double ret = 0.0;
  int steps = 0;
};

// One episode; stores every step and the final observation when replay is given.
EpisodeResult RunEpisode(LaneTask& task, Agent& agent, std::mt19937_64& rng, ReplayBuffer* replay, bool random,
                         bool explore) {
  task.Reset(rng);
  egads::agent::ActState state = agent.InitialState();
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  EpisodeResult r;
  bool first = true;
  for (;;) {
    std::vector<uint8_t> obs = task.image;
    std::vector<float> a = random ? std::vector<float>{u(rng)} : agent.Act({obs.data(), kSize, kSize, 1}, &state, explore);
    LaneTask::Step s = task.Act(a[0]);
    if (replay) replay->Add(obs.data(), a.data(), s.reward, first);
    first = false;
    r.ret += s.reward;
    ++r.steps;
    if (s.terminal || s.truncated) {
      const float none = 0.0f;
      if (replay) replay->Add(task.image.data(), &none, 0.0f, false, s.terminal);
      return r;
    }
  }
}

EpisodeResult Evaluate(LaneTask& task, Agent& agent, std::mt19937_64& rng, bool random, int episodes = 10) {
  EpisodeResult mean;
  for (int e = 0; e < episodes; ++e) {
    EpisodeResult r = RunEpisode(task, agent, rng, nullptr, random, false);
    mean.ret += r.ret / episodes;
    mean.steps += r.steps;
  }
  mean.steps /= episodes;
  return mean;
}

}  // namespace

TEST_CASE("The agent learns the lane task: it stays in a lane whose edges pay more, to the step limit", "[agent][learning]") {
  // World-model updates on the random episodes first, then full updates.
  const int kPretrain = 100, kUpdates = 400, kUpdatesPerEpisode = 20;
  for (uint64_t seed : {1ull, 2ull}) {
    INFO("seed " << seed);
    AgentConfig c = LaneConfig();
    Agent agent(c, seed);
    ReplayBuffer replay(20000, kSize, kSize, 1, 1);
    LaneTask task;
    std::mt19937_64 rng(seed);
    for (int e = 0; e < 10; ++e) RunEpisode(task, agent, rng, &replay, /*random=*/true, true);
    std::mt19937_64 eval_rng(seed + 100);
    const EpisodeResult random = Evaluate(task, agent, eval_rng, /*random=*/true);
    for (int i = 0; i < kPretrain; ++i) agent.TrainWorldModel(replay.Sample(c.batch, c.chunk, rng));
    int updates = 0;
    while (updates < kUpdates) {
      RunEpisode(task, agent, rng, &replay, false, /*explore=*/true);
      for (int i = 0; i < kUpdatesPerEpisode; ++i, ++updates) agent.Train(replay.Sample(c.batch, c.chunk, rng));
    }
    const EpisodeResult learned = Evaluate(task, agent, eval_rng, false);
    INFO("random: return " << random.ret << ", " << random.steps << " steps; learned: return " << learned.ret << ", "
                           << learned.steps << " steps");
    // Stays in the lane to the step limit, earning more than the 0.2 per step
    // of the lane centre. (Without terminal states and the continuation head,
    // seed 1 leaves the lane after 2 steps.)
    CHECK(learned.steps >= 27);
    CHECK(learned.ret >= 0.25 * kMaxSteps);
  }
}
