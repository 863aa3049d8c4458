// Demonstration datasets (`egads demo convert`) as a replay buffer the
// trainer samples demo sequences from.
//
//   egads::DemoReplay demos = egads::LoadDemoReplay({"runs/demos/town03.h5"}, config);
//   agent::SequenceBatch b = demos.buffer->Sample(2, config.agent.chunk, rng);
//
// Each episode is stored as the environment's episodes are: N steps
// (o_t, a_t, r_t) and the final observation o_N (terminal when the episode
// terminated, not when it was truncated). The reward is recomputed from the
// stored reward terms with the run's own training reward (train.reward and
// the lane weights), so one dataset serves f1 and f2 runs alike.
//
// The buffer tracks returns to go with gamma = agent.gamma (replay.h): every
// step of an episode that terminated (the expert reached its destination)
// carries the discounted return of the expert's own drive from there on,
// for agent.demo_value_scale and agent.return_value_scale.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "egads/agent/replay.h"
#include "egads/train/run_config.h"

namespace egads {

struct DemoReplay {
  std::unique_ptr<agent::ReplayBuffer> buffer;
  int episodes = 0;
  int64_t steps = 0;
  double mean_return = 0.0;  // of the training reward, per episode
};

// IoError naming the dataset when it lacks the run's observation type at the
// run's image size, or an episode is too short to sample a chunk from.
DemoReplay LoadDemoReplay(const std::vector<std::string>& paths, const RunConfig& config);

}  // namespace egads
