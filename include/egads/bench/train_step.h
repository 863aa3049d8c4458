// Benchmarks of the autodiff stack: one Dreamer-sized world-model training
// step, tape overhead per tiny op, and GEMM throughput.
//
//   egads::bench::TrainStepBenchOptions opt;
//   opt.image_size = 64;   // 64 or 128
//   opt.threads = 2;
//   nlohmann::json r = egads::bench::RunTrainStep(opt);
//   // r["ms_per_step"], r["gflops"] (achieved GFLOP/s), r["gflop_per_step"],
//   // r["parts_ms"] = {"encoder", "rssm", "decoder_and_losses", "backward", "adam"}
//   nlohmann::json t = egads::bench::RunTapeOverhead();  // t["ns_per_op"]
//   nlohmann::json g = egads::bench::RunGemm(2);         // g["gflops"], g["peak_gflops"]
//
// Measured on the 2-core Zen 5 (AVX-512), 2 threads, batch 32 x seq 32, with
// the machine otherwise quiet (load < 1):
//   64 px : egads 2.30 s/step, 106 GFLOP/s (245 GFLOP/step); PyTorch 1.13 18.5 s/step (ratio 0.12)
//   128 px: egads 7.27 s/step, 107 GFLOP/s (774 GFLOP/step); PyTorch 1.13 54.4 s/step (ratio 0.13)
//   tape overhead 37 ns per tiny op (forward + backward); GEMM 200-255 GFLOP/s
//   on the im2col shapes, 55% of the 460 GFLOP/s peak at 3.59 GHz.
// Under load from other processes both slow down, PyTorch far more (at load
// ~5: egads 6.9 s vs PyTorch 106 s at 64 px).
//
// The world model (BenchWorldModel below) is defined inline in this header so
// that the nn tests can compare it with its PyTorch twin
// (tools/bench/train_step_torch.py) without linking the bench library:
//   images (T*B, 3, H, W) -> conv encoder (ReLU) -> embed
//   RSSM over T steps: x = elu(fc_input([s, a])); h = GRU(x, h)
//     prior q0/p0: Normal(mean, softplus(.) + 0.1) from elu(fc(h)) / elu(fc([h, embed]))
//     posterior sample s = f_post(q_mean + q_std eps | h) (FlowStack)
//     KL_t = log q0(s0) - logdet_post - [log p0(f_prior^-1(s | h)) + logdet_prior_inv]
//   decoder: fc -> (32 depth, 1, 1) -> deconvs (ReLU between) -> images
//   reward: MLP(400, 400, ELU) on [h, s]
//   loss = mean 0.5 |recon - x|^2 (summed per image) + mean 0.5 (r_pred - r)^2
//          + mean max(KL_t, free_nats)
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egads/ad/ops.h"
#include "egads/common/error.h"
#include "egads/nn/distributions.h"
#include "egads/nn/flows.h"
#include "egads/nn/layers.h"

namespace egads::bench {

struct TrainStepBenchOptions {
  int image_size = 64;  // 64 or 128
  int threads = 2;
  int batch = 32;
  int seq = 32;
  int repeats = 3;  // timed steps, after one warm-up step
  uint64_t seed = 1;
};

// One world-model training step (forward, backward, Adam) at the EGADS
// shapes. Returns {"ms_per_step", "gflops", "gflop_per_step", "parts_ms",
// "loss", "image_size", "threads", "batch", "seq", "repeats", "steps_ms"}.
nlohmann::json RunTrainStep(const TrainStepBenchOptions& options);

// Tape overhead: a chain of `ops` tiny elementwise ops on (1, 8) tensors,
// forward + backward, repeated. Returns {"ns_per_op", "ops", "repeats"}.
nlohmann::json RunTapeOverhead(int ops = 1000, int repeats = 200);

// Float GEMM through Eigen on im2col-like shapes; returns
// {"gflops" (best shape), "shapes": [...], "peak_gflops", "fraction_of_peak"}.
// peak = threads x 2 FMA pipes x 16 floats x 2 flop x measured clock (GHz).
nlohmann::json RunGemm(int threads = 2);

// ---------------------------------------------------------------------------
// The benchmark world model.
// ---------------------------------------------------------------------------
struct WorldModelConfig {
  int image_size = 64;
  int channels = 3;
  std::vector<int64_t> enc_channels{32, 64, 128, 256};  // kernel 4, stride 2
  struct Deconv {
    int64_t out, kernel, stride, pad;
  };
  int64_t dec_input = 1024;  // fc output reshaped to (dec_input, 1, 1)
  std::vector<Deconv> deconvs{{128, 5, 2, 0}, {64, 5, 2, 0}, {32, 6, 2, 0}, {3, 6, 2, 0}};
  int64_t action_dim = 2;
  int64_t belief = 200;
  int64_t stoch = 30;
  int64_t hidden = 200;
  std::vector<int64_t> reward_hidden{400, 400};
  int flow_steps = 5;
  int64_t flow_hidden = 128;
  float free_nats = 3.0f;

  // EGADS shapes at 64 or 128 px (128 px adds a fifth deconv, 64 -> 128).
  static WorldModelConfig Egads(int image_size) {
    WorldModelConfig c;
    c.image_size = image_size;
    if (image_size == 128) c.deconvs = {{128, 5, 2, 0}, {64, 5, 2, 0}, {32, 6, 2, 0}, {16, 6, 2, 0}, {3, 6, 2, 2}};
    return c;
  }
  int64_t EncoderSide() const {
    int64_t s = image_size;
    for (size_t i = 0; i < enc_channels.size(); ++i) s = (s - 4) / 2 + 1;
    return s;
  }
  int64_t embed() const { return enc_channels.back() * EncoderSide() * EncoderSide(); }
};

struct WorldModelLosses {
  ad::Var loss, recon, reward, kl;  // scalars
  ad::Var embed, features;          // for the breakdown / tests
};

class BenchWorldModel : public nn::Module {
 public:
  BenchWorldModel(const WorldModelConfig& c, ad::Rng& rng)
      : c_(c),
        fc_input_(c.stoch + c.action_dim, c.hidden, rng),
        gru_(c.hidden, c.belief, rng),
        fc_prior_(c.belief, c.hidden, rng),
        fc_prior_out_(c.hidden, 2 * c.stoch, rng),
        fc_post_(c.belief + c.embed(), c.hidden, rng),
        fc_post_out_(c.hidden, 2 * c.stoch, rng),
        prior_flow_(c.stoch, c.belief, c.flow_steps, c.flow_hidden, rng),
        post_flow_(c.stoch, c.belief, c.flow_steps, c.flow_hidden, rng),
        dec_fc_(c.belief + c.stoch, c.dec_input, rng),
        reward_(c.belief + c.stoch, c.reward_hidden, 1, nn::Activation::kElu, rng) {
    int64_t in = c.channels;
    for (size_t i = 0; i < c.enc_channels.size(); ++i) {
      encoder_.push_back(std::make_unique<nn::Conv2d>(in, c.enc_channels[i], 4, 2, 0, rng));
      RegisterModule("encoder.conv" + std::to_string(i), *encoder_.back());
      in = c.enc_channels[i];
    }
    RegisterModule("rssm.fc_input", fc_input_);
    RegisterModule("rssm.gru", gru_);
    RegisterModule("rssm.fc_prior", fc_prior_);
    RegisterModule("rssm.fc_prior_out", fc_prior_out_);
    RegisterModule("rssm.fc_post", fc_post_);
    RegisterModule("rssm.fc_post_out", fc_post_out_);
    RegisterModule("prior_flow", prior_flow_);
    RegisterModule("post_flow", post_flow_);
    RegisterModule("decoder.fc", dec_fc_);
    in = c.dec_input;
    for (size_t i = 0; i < c.deconvs.size(); ++i) {
      const auto& d = c.deconvs[i];
      decoder_.push_back(std::make_unique<nn::ConvTranspose2d>(in, d.out, static_cast<int>(d.kernel),
                                                               static_cast<int>(d.stride), static_cast<int>(d.pad), rng));
      RegisterModule("decoder.deconv" + std::to_string(i), *decoder_.back());
      in = d.out;
    }
    RegisterModule("reward", reward_);
  }

  const WorldModelConfig& config() const { return c_; }
  nn::FlowStack& prior_flow() { return prior_flow_; }
  nn::FlowStack& post_flow() { return post_flow_; }

  // images: (T*B, C, H, W) time-major, actions: (T, B, A), rewards: (T, B),
  // noise: (T, B, stoch) posterior-sample noise -> losses.
  WorldModelLosses Loss(ad::Var images, ad::Var actions, ad::Var rewards, ad::Var noise) {
    WorldModelLosses out;
    out.embed = Encode(images);
    ad::Var kl;
    out.features = Rssm(out.embed, actions, noise, &kl);
    Heads(out.features, images, rewards, kl, &out);
    return out;
  }

  // images: (T*B, C, H, W) -> embed (T*B, E).
  ad::Var Encode(ad::Var images) {
    ad::Var x = images;
    for (auto& conv : encoder_) x = ad::Relu(conv->Forward(x));
    return ad::Reshape(x, {images.dim(0), -1});
  }

  // embed: (T*B, E), actions: (T, B, A), noise: (T, B, S)
  //   -> features [h, s]: (T*B, belief + stoch); *kl_out: (T, B).
  ad::Var Rssm(ad::Var embed, ad::Var actions, ad::Var noise, ad::Var* kl_out) {
    using namespace ad;
    Tape& tape = *embed.tape();
    const int64_t t_len = actions.dim(0), batch = actions.dim(1);
    EGADS_CHECK(embed.dim(0) == t_len * batch, "embed must be (T*B, E)");
    Var h = tape.Zeros({batch, c_.belief});
    Var s = tape.Zeros({batch, c_.stoch});
    std::vector<Var> hs, ss, kls;
    for (int64_t t = 0; t < t_len; ++t) {
      Var a_t = Reshape(Slice(actions, 0, t, t + 1), {batch, c_.action_dim});
      Var in = Elu(fc_input_.Forward(Concat({s, a_t}, 1)));
      h = gru_.Forward(in, h);
      nn::Normal prior = Split(fc_prior_out_.Forward(Elu(fc_prior_.Forward(h))));
      Var e_t = Slice(embed, 0, t * batch, (t + 1) * batch);
      nn::Normal post = Split(fc_post_out_.Forward(Elu(fc_post_.Forward(Concat({h, e_t}, 1)))));
      Var eps = Reshape(Slice(noise, 0, t, t + 1), {batch, c_.stoch});
      Var s0 = post.SampleWith(eps);
      nn::FlowOutput f = post_flow_.Forward(s0, h);
      s = f.value;
      Var log_q = post.LogProb(s0) - f.log_det;
      nn::FlowOutput b = prior_flow_.Inverse(s, h);
      Var log_p = prior.LogProb(b.value) + b.log_det;
      kls.push_back(log_q - log_p);  // (B)
      hs.push_back(h);
      ss.push_back(s);
    }
    *kl_out = Stack(kls, 0);  // (T, B)
    return Concat({Reshape(Stack(hs, 0), {t_len * batch, c_.belief}), Reshape(Stack(ss, 0), {t_len * batch, c_.stoch})},
                  1);
  }

  // Decoder, reward head and the three loss terms (into *out).
  void Heads(ad::Var feat, ad::Var images, ad::Var rewards, ad::Var kl, WorldModelLosses* out) {
    using namespace ad;
    Tape& tape = *feat.tape();
    const int64_t t_len = rewards.dim(0), batch = rewards.dim(1);
    // Decoder: (T*B, F) -> (T*B, C, H, W).
    Var d = Reshape(dec_fc_.Forward(feat), {t_len * batch, c_.dec_input, 1, 1});
    for (size_t i = 0; i < decoder_.size(); ++i) {
      d = decoder_[i]->Forward(d);
      if (i + 1 < decoder_.size()) d = Relu(d);
    }
    EGADS_CHECK(d.shape() == images.shape(),
                "decoder output " << d.shape().ToString() << " != images " << images.shape().ToString());
    out->recon = MeanAll(Sum(Reshape(Square(d - images), {t_len * batch, -1}), 1)) * 0.5f;
    Var r_pred = Reshape(reward_.Forward(feat), {t_len, batch});
    out->reward = MeanAll(Square(r_pred - rewards)) * 0.5f;
    out->kl = MeanAll(Maximum(kl, tape.Full({}, c_.free_nats)));
    out->loss = out->recon + out->reward + out->kl;
  }

 private:
  // (B, 2S) -> Normal(mean, softplus(raw std) + 0.1).
  nn::Normal Split(ad::Var ms) {
    return {ad::Slice(ms, 1, 0, c_.stoch), ad::Softplus(ad::Slice(ms, 1, c_.stoch, 2 * c_.stoch)) + 0.1f};
  }

  WorldModelConfig c_;
  std::vector<std::unique_ptr<nn::Conv2d>> encoder_;
  nn::Linear fc_input_;
  nn::GRUCell gru_;
  nn::Linear fc_prior_, fc_prior_out_, fc_post_, fc_post_out_;
  nn::FlowStack prior_flow_, post_flow_;
  nn::Linear dec_fc_;
  std::vector<std::unique_ptr<nn::ConvTranspose2d>> decoder_;
  nn::Mlp reward_;
};

}  // namespace egads::bench
