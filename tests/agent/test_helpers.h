// Tiny configs and synthetic batches shared by the agent tests.
#pragma once

#include <cmath>
#include <random>

#include "egads/agent/config.h"
#include "egads/agent/replay.h"

namespace egads::agent::testing {

inline AgentConfig TinyConfig() {
  AgentConfig c;
  c.image_size = 64;
  c.cnn_depth = 4;
  c.belief = 16;
  c.stoch = 4;
  c.hidden = 16;
  c.flow_steps = 2;
  c.flow_hidden = 16;
  c.actor_layers = 2;
  c.actor_units = 16;
  c.value_layers = 2;
  c.value_units = 16;
  c.reward_layers = 2;
  c.reward_units = 16;
  c.batch = 2;
  c.chunk = 4;
  c.horizon = 3;
  c.threads = 1;
  return c;
}

// A square whose position follows the actions; reward = first action.
inline SequenceBatch SyntheticBatch(const AgentConfig& c, int batch, int chunk, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  SequenceBatch b;
  b.chunk = chunk;
  b.batch = batch;
  b.height = b.width = c.image_size;
  b.channels = c.channels;
  const int s = c.image_size;
  b.images.assign(static_cast<size_t>(chunk) * batch * s * s * c.channels, 20);
  b.actions.resize(static_cast<size_t>(chunk) * batch * c.action_dim);
  b.rewards.resize(static_cast<size_t>(chunk) * batch);
  b.first.assign(static_cast<size_t>(chunk) * batch, 0);
  for (int j = 0; j < batch; ++j) {
    float x = 0.5f * u(rng), y = 0.5f * u(rng);
    for (int t = 0; t < chunk; ++t) {
      const size_t o = static_cast<size_t>(t) * batch + j;
      b.first[o] = t == 0;
      const int cx = static_cast<int>((x + 1.0f) * 0.5f * (s - 12)) + 6, cy = static_cast<int>((y + 1.0f) * 0.5f * (s - 12)) + 6;
      for (int py = cy - 6; py < cy + 6; ++py)
        for (int px = cx - 6; px < cx + 6; ++px)
          for (int k = 0; k < c.channels; ++k)
            b.images[((o * s + py) * s + px) * c.channels + k] = static_cast<uint8_t>(k == 0 ? 230 : 120);
      for (int a = 0; a < c.action_dim; ++a) b.actions[o * c.action_dim + a] = u(rng);
      b.rewards[o] = b.actions[o * c.action_dim];
      x = std::clamp(x + 0.2f * b.actions[o * c.action_dim], -1.0f, 1.0f);
      if (c.action_dim > 1) y = std::clamp(y + 0.2f * b.actions[o * c.action_dim + 1], -1.0f, 1.0f);
    }
  }
  return b;
}

}  // namespace egads::agent::testing
