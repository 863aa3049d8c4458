// Benchmarks of the autodiff stack: one training step of the agent's world
// model (agent::WorldModel, the paper-sized AgentConfig), tape overhead per
// tiny op, and GEMM throughput. Figures and the commands that produce them:
// docs/benchmarks.md.
//
//   egads::bench::TrainStepBenchOptions opt;
//   opt.image_size = 64;   // 64 or 128
//   opt.threads = 2;
//   nlohmann::json r = egads::bench::RunTrainStep(opt);
//   // r["ms_per_step"], r["gflops"] (achieved GFLOP/s), r["gflop_per_step"],
//   // r["parts_ms"] = {"forward", "backward", "adam"}
//   nlohmann::json t = egads::bench::RunTapeOverhead();  // t["ns_per_op"]
//   nlohmann::json g = egads::bench::RunGemm(2);         // g["gflops"], g["peak_gflops"]
//
// The step is WorldModel::Loss (encoder, RSSM with flows on posterior and
// prior, decoder, reward and continuation heads) on a random batch with fixed
// posterior noise, then backward and Adam. Its PyTorch twin,
// tools/bench/train_step_torch.py, computes the same loss; the parity test
// tests/agent/test_world_model_reference.cpp holds the two together.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace egads::bench {

struct TrainStepBenchOptions {
  int image_size = 64;  // 64 or 128
  int threads = 2;
  int batch = 32;
  int seq = 32;
  int repeats = 3;  // timed steps, after one warm-up step
  uint64_t seed = 1;
};

// One world-model training step (forward, backward, Adam) of the paper-sized
// agent. Returns {"ms_per_step", "gflops", "gflop_per_step", "parts_ms",
// "loss", "image_size", "threads", "batch", "seq", "repeats", "steps_ms"}.
nlohmann::json RunTrainStep(const TrainStepBenchOptions& options);

// Tape overhead: a chain of `ops` tiny elementwise ops on (1, 8) tensors,
// forward + backward, repeated. Returns {"ns_per_op", "ops", "repeats"}.
nlohmann::json RunTapeOverhead(int ops = 1000, int repeats = 200);

// Float GEMM through Eigen on im2col-like shapes; returns
// {"gflops" (best shape), "shapes": [...], "peak_gflops", "fraction_of_peak"}.
// peak = threads x 2 FMA pipes x 16 floats x 2 flop x measured clock (GHz).
nlohmann::json RunGemm(int threads = 2);

}  // namespace egads::bench
