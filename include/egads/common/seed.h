// Seed derivation shared by everything that draws per-episode seeds.
//
//   uint64_t episode_seed = egads::MixSeed(base_seed + episode);
#pragma once

#include <cstdint>

namespace egads {

// SplitMix64 finaliser: nearby inputs (base + 1, base + 2, ...) give
// unrelated outputs, so per-episode seeds drawn from one base do not share
// their RNG streams.
inline uint64_t MixSeed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace egads
