// The random policy of `egads drive --policy random` (and of the Python
// binding's egads.RandomPolicy): i.i.d. U(-1, 1) accel and steer, drawn in
// that order from one seeded generator, so any front end that asks it for
// actions drives the same episodes for a seed.
//
//   egads::RandomPolicy random(seed);
//   Eigen::Vector2d a = random.Action();   // (accel, steer)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace egads {

class RandomPolicy {
 public:
  explicit RandomPolicy(uint64_t seed) : rng_(seed ^ 0x5eedULL) {}
  Eigen::Vector2d Action() {
    const double accel = uniform_(rng_);
    const double steer = uniform_(rng_);
    return {accel, steer};
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};

}  // namespace egads
