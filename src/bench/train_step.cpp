#include "egads/bench/train_step.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "egads/agent/world_model.h"
#include "egads/common/error.h"
#include "egads/optim/adam.h"

namespace egads::bench {

namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Core clock in GHz from a chain of dependent integer adds (1 per cycle).
double MeasureClockGhz() {
  const int64_t iters = 50'000'000;
  double best = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    int64_t x = 0;
    const auto t0 = Clock::now();
    for (int64_t i = 0; i < iters; ++i) {
      asm volatile(
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          : "+r"(x));
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    best = std::max(best, 10.0 * static_cast<double>(iters) / s / 1e9);
  }
  return best;
}

// A random batch shaped like a replay batch: every column starts an episode
// at t = 0, and the odd columns end one (terminal) at T/2 - 1 and start the
// next at T/2, so the resets and the continuation targets are exercised
// (tools/bench/train_step_torch.py's random_batch has the same layout).
agent::SequenceBatch RandomBatch(const agent::AgentConfig& c, int t_len, int batch, ad::Rng& rng) {
  agent::SequenceBatch b;
  b.chunk = t_len;
  b.batch = batch;
  b.height = b.width = c.image_size;
  b.channels = c.channels;
  const ad::Tensor pixels = ad::Tensor::Uniform({int64_t(t_len) * batch * c.image_size * c.image_size * c.channels}, rng, 0.0f, 255.0f);
  b.images.resize(static_cast<size_t>(pixels.numel()));
  for (int64_t i = 0; i < pixels.numel(); ++i) b.images[static_cast<size_t>(i)] = static_cast<uint8_t>(pixels[i]);
  const ad::Tensor actions = ad::Tensor::Uniform({int64_t(t_len) * batch * c.action_dim}, rng, -1.0f, 1.0f);
  b.actions.assign(actions.data(), actions.data() + actions.numel());
  const ad::Tensor rewards = ad::Tensor::Randn({int64_t(t_len) * batch}, rng, 3.0f);
  b.rewards.assign(rewards.data(), rewards.data() + rewards.numel());
  b.first.assign(static_cast<size_t>(t_len * batch), 0);
  b.terminal.assign(static_cast<size_t>(t_len * batch), 0);
  for (int j = 0; j < batch; ++j) {
    b.first[static_cast<size_t>(j)] = 1;
    if (j % 2 == 1) {
      b.first[static_cast<size_t>((t_len / 2) * batch + j)] = 1;
      b.terminal[static_cast<size_t>((t_len / 2 - 1) * batch + j)] = 1;
    }
  }
  return b;
}

}  // namespace

nlohmann::json RunTrainStep(const TrainStepBenchOptions& options) {
  if (options.image_size != 64 && options.image_size != 128)
    throw ConfigError("image_size", std::to_string(options.image_size), "64 or 128");
  if (options.threads < 1) throw ConfigError("threads", std::to_string(options.threads), "an integer >= 1");
  if (options.seq < 2) throw ConfigError("seq", std::to_string(options.seq), "an integer >= 2");
  ad::SetNumThreads(options.threads);
  agent::AgentConfig config;  // the paper-sized agent
  config.image_size = options.image_size;
  config.batch = options.batch;
  config.chunk = options.seq;
  ad::Rng rng(options.seed);
  agent::WorldModel model(config, rng);
  optim::Adam adam(model.Parameters(),
                   {.lr = static_cast<float>(config.model_lr), .eps = static_cast<float>(config.adam_eps),
                    .clip_norm = static_cast<float>(config.grad_clip)});
  const agent::SequenceBatch batch = RandomBatch(config, options.seq, options.batch, rng);
  const ad::Tensor noise = ad::Tensor::Randn({options.seq, options.batch, config.stoch}, rng);

  ad::Tape tape;
  double parts[3] = {0, 0, 0};
  std::vector<double> steps_ms;
  double flop_per_step = 0.0;
  float loss_value = 0.0f;
  for (int step = 0; step < options.repeats + 1; ++step) {
    const auto t0 = Clock::now();
    tape.Reset();
    tape.ResetFlops();
    agent::WorldModelLoss out = model.Loss(tape, batch, rng, &noise);
    const auto t1 = Clock::now();
    adam.ZeroGrad();
    tape.Backward(out.loss);
    const auto t2 = Clock::now();
    adam.Step();
    const auto t3 = Clock::now();
    loss_value = out.loss.item();
    if (step == 0) continue;  // warm-up: first-touch of the arena and scratch
    const double p[3] = {Ms(t0, t1), Ms(t1, t2), Ms(t2, t3)};
    for (int i = 0; i < 3; ++i) parts[i] += p[i];
    steps_ms.push_back(Ms(t0, t3));
    flop_per_step = tape.flops();
  }
  // The step's GEMM limit: the GEMMs of one step, recorded and run alone.
  std::vector<ad::GemmCall> calls;
  {
    ad::GemmRecorder recorder(&calls);
    tape.Reset();
    agent::WorldModelLoss out = model.Loss(tape, batch, rng, &noise);
    adam.ZeroGrad();
    tape.Backward(out.loss);
  }
  double gemm_s = 1e300;
  for (int r = 0; r < std::max(2, options.repeats); ++r) gemm_s = std::min(gemm_s, ad::TimeGemms(calls));
  const double n = options.repeats;
  double total = 0.0;
  for (double s : steps_ms) total += s;
  const double ms = total / n;
  return {{"image_size", options.image_size},
          {"threads", options.threads},
          {"batch", options.batch},
          {"seq", options.seq},
          {"repeats", options.repeats},
          {"ms_per_step", ms},
          {"gflop_per_step", flop_per_step / 1e9},
          {"gflops", flop_per_step / 1e9 / (ms / 1e3)},
          {"loss", loss_value},
          {"gemm_calls", calls.size()},
          {"gemm_only_ms", gemm_s * 1e3},                   // the step's GEMMs alone (best of the repeats)
          {"gemm_only_gflops", flop_per_step / 1e9 / gemm_s},
          {"step_over_gemm_only", ms / (gemm_s * 1e3)},     // the bar: <= 1.5
          {"steps_ms", steps_ms},
          {"parts_ms", {{"forward", parts[0] / n}, {"backward", parts[1] / n}, {"adam", parts[2] / n}}}};
}

nlohmann::json RunTapeOverhead(int ops, int repeats) {
  ad::Parameter x(ad::Shape{1, 8});
  x.value.Fill(0.5f);
  ad::Tape tape;
  double best_ns = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    tape.Reset();
    ad::Var y = tape.Param(x);
    for (int i = 0; i < ops; ++i) y = (i % 2 == 0) ? ad::MulScalar(y, 0.999f) : ad::AddScalar(y, 0.001f);
    tape.Backward(ad::SumAll(y));
    const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (ops + 1);
    best_ns = std::min(best_ns, ns);
  }
  return {{"ns_per_op", best_ns}, {"ops", ops}, {"repeats", repeats}, {"what", "forward + backward, (1, 8) tensors, best repeat"}};
}

nlohmann::json RunGemm(int threads) {
  ad::SetNumThreads(threads);
  // (M, K) x (K, N) shapes of the 64 px encoder/decoder im2col GEMMs, run
  // through ad::MatMul (the same threaded GEMM the convolutions use).
  const int64_t shapes[][3] = {{64, 512, 7840}, {128, 1024, 8192}, {256, 2048, 4096}, {1152, 64, 16224}, {3200, 128, 8192}};
  nlohmann::json rows = nlohmann::json::array();
  double best = 0.0;
  ad::Rng rng(3);
  for (const auto& s : shapes) {
    const int64_t m = s[0], k = s[1], n = s[2];
    const ad::Tensor a = ad::Tensor::Uniform({m, k}, rng, -1.0f, 1.0f), b = ad::Tensor::Uniform({k, n}, rng, -1.0f, 1.0f);
    ad::NoGradGuard no_grad;
    ad::Tape tape;
    double best_s = 1e300;
    for (int r = 0; r < 6; ++r) {
      tape.Reset();
      ad::Var va = tape.Constant(a), vb = tape.Constant(b);
      const auto t0 = Clock::now();
      ad::MatMul(va, vb);
      if (r > 0) best_s = std::min(best_s, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    const double gf = 2.0 * m * n * k / best_s / 1e9;
    best = std::max(best, gf);
    rows.push_back({{"m", m}, {"k", k}, {"n", n}, {"gflops", gf}});
  }
  const double ghz = MeasureClockGhz();
  // Zen 5: two 512-bit FMA pipes per core = 2 x 16 lanes x 2 flop per cycle.
  const double peak = threads * 2 * 16 * 2 * ghz;
  return {{"gflops", best}, {"shapes", rows}, {"clock_ghz", ghz}, {"peak_gflops", peak}, {"fraction_of_peak", best / peak},
          {"threads", threads}};
}

}  // namespace egads::bench
