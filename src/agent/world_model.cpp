#include "egads/agent/world_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "egads/common/error.h"

namespace egads::agent {

using ad::Var;

namespace {

std::vector<int64_t> Hidden(int layers, int units) { return std::vector<int64_t>(static_cast<size_t>(layers), units); }

// (B, 2S) -> Normal(mean, softplus(raw) + 0.1).
nn::Normal SplitNormal(Var ms, int64_t s) {
  return {ad::Slice(ms, 1, 0, s), ad::Softplus(ad::Slice(ms, 1, s, 2 * s)) + 0.1f};
}

}  // namespace

Var Symexp(Var x) { return ad::Exp(ad::Relu(x)) - ad::Exp(ad::Relu(-x)); }

WorldModel::WorldModel(const AgentConfig& c, ad::Rng& rng)
    : c_(c),
      fc_input_(c.stoch + c.action_dim, c.hidden, rng),
      gru_(c.hidden, c.belief, rng),
      fc_prior_(c.belief, c.hidden, rng),
      fc_prior_out_(c.hidden, 2 * c.stoch, rng),
      fc_post_(c.belief + [&] {
        // Encoder output side: 4 convs (k4 s2) at 64 px, 5 at 128 px; 2 x 2 either way.
        int64_t side = c.image_size;
        const int convs = c.image_size == 128 ? 5 : 4;
        for (int i = 0; i < convs; ++i) side = (side - 4) / 2 + 1;
        return static_cast<int64_t>(c.cnn_depth) * (1 << (convs - 1)) * side * side;
      }(), c.hidden, rng),
      fc_post_out_(c.hidden, 2 * c.stoch, rng),
      prior_flow_(c.stoch, c.belief, c.flow_steps, c.flow_hidden, rng),
      post_flow_(c.stoch, c.belief, c.flow_steps, c.flow_hidden, rng),
      dec_fc_(c.belief + c.stoch, 32 * c.cnn_depth, rng),
      reward_(c.belief + c.stoch, Hidden(c.reward_layers, c.reward_units), std::max(1, c.reward_bins),
              nn::Activation::kElu, rng) {
  c.Validate();
  if (c.reward_bins > 0) {
    reward_bins_ = RewardBinValues(c.reward_bins);
    // Zero output weights: the first prediction is the bins' mean, 0, not a
    // random mix of +-2980 (as DreamerV3 initialises its twohot heads).
    nn::Linear& out = reward_.layer(reward_.num_layers() - 1);
    out.weight().value.Fill(0.0f);
    if (out.bias()) out.bias()->value.Fill(0.0f);
  }
  const int d = c.cnn_depth;
  const int convs = c.image_size == 128 ? 5 : 4;
  // Encoder: (N, C, S, S) -> depth x (1, 2, 4, 8[, 16]) channels, kernel 4, stride 2.
  int64_t in = c.channels, side = c.image_size;
  for (int i = 0; i < convs; ++i) {
    const int64_t out = static_cast<int64_t>(d) << i;
    encoder_.push_back(std::make_unique<nn::Conv2d>(in, out, 4, 2, 0, rng));
    RegisterModule("encoder.conv" + std::to_string(i), *encoder_.back());
    in = out;
    side = (side - 4) / 2 + 1;
  }
  embed_dim_ = in * side * side;
  RegisterModule("rssm.fc_input", fc_input_);
  RegisterModule("rssm.gru", gru_);
  RegisterModule("rssm.fc_prior", fc_prior_);
  RegisterModule("rssm.fc_prior_out", fc_prior_out_);
  RegisterModule("rssm.fc_post", fc_post_);
  RegisterModule("rssm.fc_post_out", fc_post_out_);
  RegisterModule("prior_flow", prior_flow_);
  RegisterModule("post_flow", post_flow_);
  RegisterModule("decoder.fc", dec_fc_);
  // Decoder: (N, 32d, 1, 1) -> 5 -> 13 -> 30 -> 64 (-> 128) px.
  dec_input_ = 32 * d;
  std::vector<Deconv> deconvs = {{4 * d, 5, 0}, {2 * d, 5, 0}, {d, 6, 0}};
  if (c.image_size == 128) {
    deconvs.push_back({std::max(1, d / 2), 6, 0});
    deconvs.push_back({c.channels, 6, 2});
  } else {
    deconvs.push_back({c.channels, 6, 0});
  }
  in = dec_input_;
  for (size_t i = 0; i < deconvs.size(); ++i) {
    decoder_.push_back(std::make_unique<nn::ConvTranspose2d>(in, deconvs[i].out, deconvs[i].kernel, 2, deconvs[i].pad, rng));
    RegisterModule("decoder.deconv" + std::to_string(i), *decoder_.back());
    in = deconvs[i].out;
  }
  RegisterModule("reward", reward_);
  if (c.continuation) {
    cont_ = std::make_unique<nn::Mlp>(c.belief + c.stoch, Hidden(c.reward_layers, c.reward_units), 1,
                                      nn::Activation::kElu, rng);
    RegisterModule("continuation", *cont_);
  }
  if (c.terminal_reward) {
    const bool end_over_all_rows = c.terminal_reward == 2;
    end_reward_ = std::make_unique<nn::Mlp>(c.belief + c.stoch, Hidden(c.reward_layers, c.reward_units),
                                            end_over_all_rows ? 1 : std::max(1, c.reward_bins), nn::Activation::kElu,
                                            rng);
    // Zero output at the start: no bin favoured, and (over all rows) no end
    // priced before any was seen.
    if (c.reward_bins > 0 || end_over_all_rows) {
      nn::Linear& out = end_reward_->layer(end_reward_->num_layers() - 1);
      out.weight().value.Fill(0.0f);
      if (out.bias()) out.bias()->value.Fill(0.0f);
    }
    RegisterModule("terminal_reward", *end_reward_);
  }
  if (c.route_points > 0) {
    route_ = std::make_unique<nn::Mlp>(c.belief + c.stoch, Hidden(c.reward_layers, c.reward_units),
                                       2 * c.route_points, nn::Activation::kElu, rng);
    RegisterModule("route", *route_);
  }
  FixFlowPermutations(prior_flow_, 0x9e3779b97f4a7c15ull);
  FixFlowPermutations(post_flow_, 0xc2b2ae3d27d4eb4full);
}

// The flows' permutations are structure, not parameters: they are not in the
// checkpoint files, so they are drawn from a fixed seed (not the agent's) and
// every WorldModel of a given config has the same ones.
void WorldModel::FixFlowPermutations(nn::FlowStack& flow, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int64_t> perm(static_cast<size_t>(c_.stoch));
  for (size_t i = 0; i < flow.num_layers(); ++i) {
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    if (auto* p = dynamic_cast<nn::Permutation*>(&flow.layer(i))) p->set_perm(perm);
    if (auto* lu = dynamic_cast<nn::LuLinear*>(&flow.layer(i))) lu->set_permutation(perm);
  }
}

Var WorldModel::ImagesToVar(ad::Tape& tape, const uint8_t* images_hwc, int64_t n) const {
  const int64_t s = c_.image_size, ch = c_.channels, plane = s * s;
  Var v = tape.AddNode({n, ch, s, s}, {}, nullptr);
  float* out = tape.node(v.id()).value;
  constexpr float kScale = 1.0f / 255.0f;
#pragma omp parallel for schedule(static)
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t* src = images_hwc + i * plane * ch;
    float* dst = out + i * plane * ch;
    for (int64_t p = 0; p < plane; ++p)
      for (int64_t k = 0; k < ch; ++k) dst[k * plane + p] = static_cast<float>(src[p * ch + k]) * kScale - 0.5f;
  }
  return v;
}

std::vector<std::vector<uint8_t>> WorldModel::ToFrames(const float* nchw, int64_t n) const {
  const int64_t s = c_.image_size, ch = c_.channels, plane = s * s;
  std::vector<std::vector<uint8_t>> frames(static_cast<size_t>(n), std::vector<uint8_t>(static_cast<size_t>(plane * ch)));
  for (int64_t i = 0; i < n; ++i) {
    const float* src = nchw + i * plane * ch;
    uint8_t* dst = frames[static_cast<size_t>(i)].data();
    for (int64_t p = 0; p < plane; ++p)
      for (int64_t k = 0; k < ch; ++k) {
        const float v = std::round((src[k * plane + p] + 0.5f) * 255.0f);
        dst[p * ch + k] = static_cast<uint8_t>(std::clamp(v, 0.0f, 255.0f));
      }
  }
  return frames;
}

Var WorldModel::Encode(Var images) {
  EGADS_CHECK(images.shape().ndim() == 4 && images.dim(1) == c_.channels && images.dim(2) == c_.image_size,
              "encoder input must be (N, " << c_.channels << ", " << c_.image_size << ", " << c_.image_size
                                           << "), got " << images.shape().ToString());
  Var x = images;
  for (auto& conv : encoder_) x = conv->Forward(x, ad::ConvActivation::kRelu);
  return ad::Reshape(x, {images.dim(0), -1});
}

Var WorldModel::Decode(Var features) {
  Var d = ad::Reshape(dec_fc_.Forward(features), {features.dim(0), dec_input_, 1, 1});
  for (size_t i = 0; i < decoder_.size(); ++i)
    d = decoder_[i]->Forward(d, i + 1 < decoder_.size() ? ad::ConvActivation::kRelu : ad::ConvActivation::kNone);
  return d;
}

std::vector<float> RewardBinValues(int n) {
  EGADS_CHECK(n >= 3, "reward bins: " << n << ", need >= 3");
  std::vector<float> bins(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    bins[static_cast<size_t>(i)] = Symexp(static_cast<float>(kRewardBinRange * (2.0 * i / (n - 1) - 1.0)));
  return bins;
}

void Twohot(const std::vector<float>& bins, float y, float* weights) {
  const size_t n = bins.size();
  std::fill(weights, weights + n, 0.0f);
  if (!(y > bins.front())) {
    weights[0] = 1.0f;
    return;
  }
  if (!(y < bins.back())) {
    weights[n - 1] = 1.0f;
    return;
  }
  const size_t hi = static_cast<size_t>(std::upper_bound(bins.begin(), bins.end(), y) - bins.begin());
  const size_t lo = hi - 1;
  const float w_hi = (y - bins[lo]) / (bins[hi] - bins[lo]);
  weights[lo] = 1.0f - w_hi;
  weights[hi] = w_hi;
}

namespace {

// log softmax over axis 1 of (N, K) logits; the row maxima are constants
// (they cancel in the value and carry no gradient).
Var LogSoftmaxRows(ad::Tape& tape, Var logits) {
  const int64_t n = logits.dim(0), k = logits.dim(1);
  std::vector<float> max(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i)
    max[static_cast<size_t>(i)] = *std::max_element(logits.data() + i * k, logits.data() + (i + 1) * k);
  Var z = logits - tape.Constant({n, 1}, max.data());
  return z - ad::Log(ad::Sum(ad::Exp(z), 1, /*keepdim=*/true));
}

}  // namespace

Var WorldModel::RewardFromHead(Var head) {
  const int64_t n = head.dim(0);
  Var r;
  if (!reward_bins_.empty()) {
    ad::Tape& tape = *head.tape();
    Var p = ad::Exp(LogSoftmaxRows(tape, head));
    const auto k = static_cast<int64_t>(reward_bins_.size());
    r = ad::Reshape(ad::MatMul(p, tape.Constant({k, 1}, reward_bins_.data())), {n});
  } else {
    r = ad::Reshape(head, {n});
    if (c_.reward_symlog) r = Symexp(r);
  }
  return BoundReward(r);
}

Var WorldModel::BoundReward(Var r) {
  if (!RewardBounded()) return r;
  const int64_t n = r.dim(0);
  for (int64_t i = 0; i < n; ++i) bound_hits_ += r.data()[i] < reward_lo_ || r.data()[i] > reward_hi_;
  bound_checked_ += n;
  return ad::Clamp(r, reward_lo_, reward_hi_);
}

Var WorldModel::EndRewardFromHead(Var end_head) {
  if (!EndOverAllRows()) return RewardFromHead(end_head);
  return BoundReward(ad::Reshape(end_head, {end_head.dim(0)}) * kEndRewardUnit);
}

Var WorldModel::EndRowLoss(ad::Tape& tape, Var end_head, const std::vector<float>& rewards,
                           const std::vector<float>& mask, const std::vector<uint8_t>& terminal_row) {
  if (!EndOverAllRows()) return RewardRowLoss(tape, end_head, rewards, mask);
  // The target is the row's reward where its state is terminal and 0
  // elsewhere, so the head's mean is E[terminal x r | s]: no symlog, whose
  // mean would drop the rare spike again.
  const int64_t n = end_head.dim(0);
  std::vector<float> target(static_cast<size_t>(n), 0.0f);
  for (size_t i = 0; i < target.size() && i < terminal_row.size(); ++i)
    if (terminal_row[i] && mask[i] != 0.0f) target[i] = rewards[i] / kEndRewardUnit;
  return ad::Square(ad::Reshape(end_head, {n}) - tape.Constant({n}, target.data())) * tape.Constant({n}, mask.data());
}

bool WorldModel::RewardBounded() const { return c_.reward_bound && reward_lo_ <= reward_hi_; }

float WorldModel::BoundReward(float r) const {
  return RewardBounded() ? std::clamp(r, reward_lo_, reward_hi_) : r;
}

Var WorldModel::RewardRowLoss(ad::Tape& tape, Var head, const std::vector<float>& rewards,
                              const std::vector<float>& mask) {
  const int64_t n = head.dim(0);
  if (!reward_bins_.empty()) {
    const size_t k = reward_bins_.size();
    std::vector<float> target(static_cast<size_t>(n) * k, 0.0f);
    for (int64_t i = 0; i < n; ++i)
      if (mask[static_cast<size_t>(i)] != 0.0f) Twohot(reward_bins_, rewards[static_cast<size_t>(i)], &target[i * k]);
    return -ad::Sum(tape.Constant({n, static_cast<int64_t>(k)}, target.data()) * LogSoftmaxRows(tape, head), 1);
  }
  std::vector<float> target(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const float r = rewards[static_cast<size_t>(i)];
    target[static_cast<size_t>(i)] = c_.reward_symlog ? Symlog(r) : r;
  }
  return ad::Square(ad::Reshape(head, {n}) - tape.Constant({n}, target.data())) * tape.Constant({n}, mask.data());
}

float WorldModel::PredictedEndReward(const Var& end_head, int64_t i) const {
  if (!EndOverAllRows()) return PredictedReward(end_head, i);
  const float r = end_head.data()[i] * kEndRewardUnit;
  return BoundReward(r);
}

float WorldModel::PredictedReward(const Var& head, int64_t i) const {
  float r;
  if (!reward_bins_.empty()) {
    const auto k = static_cast<int64_t>(reward_bins_.size());
    const float* z = head.data() + i * k;
    const float m = *std::max_element(z, z + k);
    double num = 0.0, den = 0.0;
    for (int64_t j = 0; j < k; ++j) {
      const double e = std::exp(static_cast<double>(z[j] - m));
      num += e * reward_bins_[static_cast<size_t>(j)];
      den += e;
    }
    r = static_cast<float>(num / den);
  } else {
    const float h = head.data()[i];
    r = c_.reward_symlog ? Symexp(h) : h;
  }
  return BoundReward(r);
}

Var WorldModel::Reward(Var features, Var cont_logit) {
  Var r = RewardFromHead(reward_.Forward(features));
  if (!end_reward_) return r;
  Var p = ad::Sigmoid((cont_logit.valid() ? cont_logit : ContinueLogit(features)) + TerminalLogitShift());
  Var r_end = EndRewardFromHead(end_reward_->Forward(features));
  if (EndOverAllRows()) return p * r + r_end;  // r_end is already E[terminal x r | s]
  return r_end + p * (r - r_end);
}

double WorldModel::TakeBoundedShare() {
  const double share = bound_checked_ ? static_cast<double>(bound_hits_) / static_cast<double>(bound_checked_) : 0.0;
  bound_hits_ = bound_checked_ = 0;
  return share;
}

float WorldModel::SampleWeight(const SequenceBatch& batch, int64_t j) {
  return batch.sample_weight.empty() ? 1.0f : batch.sample_weight[static_cast<size_t>(j)];
}

float WorldModel::TerminalLogitShift() const {
  return c_.terminal_weight > 0.0 ? static_cast<float>(std::log(c_.terminal_weight)) : 0.0f;
}

void WorldModel::SplitRewardMask(const std::vector<float>& mask, const std::vector<uint8_t>& terminal_row,
                                 std::vector<float>* reward_mask, std::vector<float>* end_mask) const {
  *reward_mask = mask;
  end_mask->assign(mask.size(), 0.0f);
  if (!end_reward_) return;
  if (EndOverAllRows()) *end_mask = mask;
  if (terminal_row.empty()) return;
  for (size_t i = 0; i < mask.size(); ++i)
    if (terminal_row[i]) (*end_mask)[i] = mask[i], (*reward_mask)[i] = 0.0f;
}

float WorldModel::PredictedMixedReward(const Var& head, const Var& end_head, const Var& logit, int64_t i) const {
  const float r = PredictedReward(head, i);
  if (!end_reward_) return r;
  const float p = 1.0f / (1.0f + std::exp(-(logit.data()[i] + TerminalLogitShift())));
  if (EndOverAllRows()) return p * r + PredictedEndReward(end_head, i);
  return p * r + (1.0f - p) * PredictedEndReward(end_head, i);
}

Var WorldModel::ContinueLogit(Var features) {
  EGADS_CHECK(cont_ != nullptr, "the continuation head is off (agent.continuation = 0)");
  return ad::Reshape(cont_->Forward(features), {features.dim(0)});
}

Var WorldModel::RouteAhead(Var features) {
  EGADS_CHECK(route_ != nullptr, "the route head is off (agent.route_points = 0)");
  return route_->Forward(features);
}

Var WorldModel::Transition(Var belief, Var stoch, Var action) {
  Var x = ad::Elu(fc_input_.Forward(ad::Concat({stoch, action}, 1)));
  return gru_.Forward(x, belief);
}

nn::Normal WorldModel::PriorBase(Var belief) {
  return SplitNormal(fc_prior_out_.Forward(ad::Elu(fc_prior_.Forward(belief))), c_.stoch);
}

nn::Normal WorldModel::PosteriorBase(Var belief, Var embed) {
  return SplitNormal(fc_post_out_.Forward(ad::Elu(fc_post_.Forward(ad::Concat({belief, embed}, 1)))), c_.stoch);
}

Var WorldModel::SamplePrior(Var belief, Var eps) {
  Var z0 = PriorBase(belief).SampleWith(eps);
  if (c_.flow_steps == 0) return z0;
  return prior_flow_.Forward(z0, belief).value;
}

WorldModel::PosteriorStep WorldModel::Posterior(Var belief, Var embed, Var eps, bool want_kl, KlMode mode) {
  nn::Normal q0 = PosteriorBase(belief, embed);
  Var s0 = eps.valid() ? q0.SampleWith(eps) : q0.mean;
  PosteriorStep out;
  Var logdet_post;
  if (c_.flow_steps > 0) {
    nn::FlowOutput f = post_flow_.Forward(s0, belief);  // s = f_psi(s0 | h)
    out.stoch = f.value;
    logdet_post = f.log_det;
  } else {
    out.stoch = s0;
  }
  if (!want_kl) return out;
  nn::Normal p0 = PriorBase(belief);
  const bool closed = mode == KlMode::kClosedForm || (mode == KlMode::kAuto && c_.flow_steps == 0);
  if (closed) {
    EGADS_CHECK(c_.flow_steps == 0, "the closed-form KL needs flow_steps = 0");
    out.kl = nn::KlDivergence(q0, p0);
    if (c_.kl_balance > 0.0) out.kl_prior_side = nn::KlDivergence({ad::Detach(q0.mean), ad::Detach(q0.std)}, p0);
    return out;
  }
  EGADS_CHECK(eps.valid(), "the one-sample KL needs posterior noise");
  // log q_K(s) = log q0(s0) - log|det df_psi/ds0|.
  Var log_q = q0.LogProb(s0);
  if (logdet_post.valid()) log_q = log_q - logdet_post;
  // log p_K(s) = log p0(f_omega^-1(s | h)) + log|det df_omega^-1/ds|.
  Var log_p;
  if (c_.flow_steps > 0) {
    nn::FlowOutput b = prior_flow_.Inverse(out.stoch, belief);
    log_p = p0.LogProb(b.value) + b.log_det;
  } else {
    log_p = p0.LogProb(out.stoch);
  }
  out.kl = log_q - log_p;
  if (c_.kl_balance > 0.0) {
    const Var s_fixed = ad::Detach(out.stoch);
    Var log_p_fixed;
    if (c_.flow_steps > 0) {
      nn::FlowOutput b = prior_flow_.Inverse(s_fixed, belief);
      log_p_fixed = p0.LogProb(b.value) + b.log_det;
    } else {
      log_p_fixed = p0.LogProb(s_fixed);
    }
    out.kl_prior_side = ad::Detach(log_q) - log_p_fixed;
  }
  return out;
}

FilterResult WorldModel::Filter(ad::Tape& tape, const SequenceBatch& batch, ad::Rng& rng, bool want_kl, KlMode mode,
                               const ad::Tensor* posterior_noise) {
  const int64_t t_len = batch.chunk, b = batch.batch, a_dim = c_.action_dim;
  EGADS_CHECK(batch.height == c_.image_size && batch.width == c_.image_size && batch.channels == c_.channels,
              "batch images " << batch.height << "x" << batch.width << "x" << batch.channels << " vs model "
                              << c_.image_size << "x" << c_.image_size << "x" << c_.channels);
  EGADS_CHECK(static_cast<int64_t>(batch.actions.size()) == t_len * b * a_dim &&
                  static_cast<int64_t>(batch.first.size()) == t_len * b,
              "batch arrays do not match (T, B, A) = (" << t_len << ", " << b << ", " << a_dim << ")");
  EGADS_CHECK(!posterior_noise || posterior_noise->shape() == ad::Shape({t_len, b, c_.stoch}),
              "posterior noise must be (T, B, stoch) = (" << t_len << ", " << b << ", " << c_.stoch << ")");
  Var images = ImagesToVar(tape, batch.images.data(), t_len * b);  // (T*B, C, S, S)
  Var embed = Encode(images);                                       // (T*B, E)
  Var h = tape.Zeros({b, c_.belief});
  Var s = tape.Zeros({b, c_.stoch});
  Var a = tape.Zeros({b, a_dim});
  std::vector<Var> hs, ss, kls, kls_prior;
  hs.reserve(static_cast<size_t>(t_len));
  ss.reserve(static_cast<size_t>(t_len));
  std::vector<float> keep(static_cast<size_t>(b));
  for (int64_t t = 0; t < t_len; ++t) {
    // Reset at episode starts: h_{t-1}, s_{t-1}, a_{t-1} -> 0 where first_t.
    bool any_first = false;
    for (int64_t j = 0; j < b; ++j) {
      keep[static_cast<size_t>(j)] = batch.first[static_cast<size_t>(t * b + j)] ? 0.0f : 1.0f;
      any_first = any_first || batch.first[static_cast<size_t>(t * b + j)];
    }
    if (t > 0 && any_first) {
      Var m = tape.Constant({b, 1}, keep.data());
      h = h * m;
      s = s * m;
      a = a * m;
    }
    h = Transition(h, s, a);                                 // (B, D)
    Var e_t = ad::Slice(embed, 0, t * b, (t + 1) * b);       // (B, E)
    Var eps = posterior_noise ? tape.Constant({b, c_.stoch}, posterior_noise->data() + t * b * c_.stoch)
                              : tape.Randn({b, c_.stoch}, rng);
    PosteriorStep post = Posterior(h, e_t, eps, want_kl, mode);
    s = post.stoch;
    if (want_kl) kls.push_back(post.kl);
    if (post.kl_prior_side.valid()) kls_prior.push_back(post.kl_prior_side);
    hs.push_back(h);
    ss.push_back(s);
    a = tape.Constant({b, a_dim}, batch.actions.data() + t * b * a_dim);  // a_t, input of step t + 1
  }
  FilterResult r;
  r.beliefs = ad::Reshape(ad::Stack(hs, 0), {t_len * b, c_.belief});
  r.stochs = ad::Reshape(ad::Stack(ss, 0), {t_len * b, c_.stoch});
  r.features = ad::Concat({r.beliefs, r.stochs}, 1);
  if (want_kl) r.kl = ad::Stack(kls, 0);  // (T, B)
  if (!kls_prior.empty()) r.kl_prior_side = ad::Stack(kls_prior, 0);
  r.images = images;
  return r;
}

WorldModelLoss WorldModel::Loss(ad::Tape& tape, const SequenceBatch& batch, ad::Rng& rng,
                                const ad::Tensor* posterior_noise) {
  const int64_t t_len = batch.chunk, b = batch.batch, n = t_len * b;
  FilterResult f = Filter(tape, batch, rng, /*want_kl=*/true, KlMode::kAuto, posterior_noise);
  WorldModelLoss out;
  out.beliefs = f.beliefs;
  out.stochs = f.stochs;
  out.features = f.features;
  out.kl_per_step = f.kl;
  // Reconstruction: 0.5 |x_hat - x|^2 summed per image, mean over (t, b).
  Var images = f.images;
  Var recon = Decode(f.features);
  EGADS_CHECK(recon.shape() == images.shape(), "decoder output " << recon.shape().ToString() << " vs images "
                                                                 << images.shape().ToString());
  out.recon = ad::MeanAll(ad::Sum(ad::Reshape(ad::Square(recon - images), {n, -1}), 1)) * 0.5f;
  // Reward: r_hat(s_t) ~ r_{t-1} (symlog'd when reward_symlog), masked at
  // t = 0 and episode starts.
  EGADS_CHECK(batch.terminal.empty() || batch.terminal.size() == batch.first.size(),
              "batch.terminal must be (T, B) or empty (no terminal states)");
  auto terminal = [&](int64_t i) { return !batch.terminal.empty() && batch.terminal[static_cast<size_t>(i)] != 0; };
  reward_target_.assign(static_cast<size_t>(n), 0.0f);
  reward_mask_.assign(static_cast<size_t>(n), 0.0f);
  float count = 0.0f;
  for (int64_t t = 1; t < t_len; ++t)
    for (int64_t j = 0; j < b; ++j) {
      const size_t i = static_cast<size_t>(t * b + j);
      if (batch.first[i]) continue;
      reward_target_[i] = batch.rewards[i - static_cast<size_t>(b)];
      reward_mask_[i] = 1.0f;
      count += 1.0f;
      reward_lo_ = std::min(reward_lo_, reward_target_[i]), reward_hi_ = std::max(reward_hi_, reward_target_[i]);
    }
  Var head = reward_.Forward(f.features);  // (T*B, 1 or bins)
  Var logit = cont_ ? ContinueLogit(f.features) : Var();
  Var end_head;
  if (end_reward_) {
    // Each head's squared error is averaged over its own rows: the terminal
    // ones are ~1 % of the replay, and a mean over all rows would leave the
    // terminal head all but untrained.
    SplitRewardMask(reward_mask_, batch.terminal, &dense_mask_, &end_mask_);
    float dense_count = 0.0f, end_count = 0.0f;
    for (size_t i = 0; i < dense_mask_.size(); ++i) dense_count += dense_mask_[i], end_count += end_mask_[i];
    end_head = end_reward_->Forward(f.features);
    out.reward = ad::SumAll(RewardRowLoss(tape, head, reward_target_, dense_mask_)) *
                     (RewardLossScale() / std::max(1.0f, dense_count)) +
                 ad::SumAll(EndRowLoss(tape, end_head, reward_target_, end_mask_, batch.terminal)) *
                     (RewardLossScale() / std::max(1.0f, end_count));
  } else {
    out.reward = ad::SumAll(RewardRowLoss(tape, head, reward_target_, reward_mask_)) *
                 (RewardLossScale() / std::max(1.0f, count));
  }
  // Stats in reward units, of the reward imagination uses.
  WorldModelStats& st = out.stats;
  double se_all = 0.0, se_term = 0.0, se_end_head = 0.0;
  int n_term_targets = 0;
  for (int64_t i = 0; i < n; ++i) {
    if (reward_mask_[static_cast<size_t>(i)] == 0.0f) continue;
    const float pred = PredictedMixedReward(head, end_head, logit, i);
    const float target = batch.rewards[static_cast<size_t>(i - b)];
    const double e2 = static_cast<double>(pred - target) * (pred - target);
    se_all += e2;
    if (!terminal(i)) continue;
    se_term += e2, ++n_term_targets;
    if (end_reward_) se_end_head += std::pow(static_cast<double>(PredictedEndReward(end_head, i) - target), 2);
  }
  st.reward_rmse = std::sqrt(se_all / std::max(1.0f, count));
  st.reward_rmse_terminal = n_term_targets ? std::sqrt(se_term / n_term_targets) : 0.0;
  st.terminal_head_rmse = n_term_targets ? std::sqrt(se_end_head / n_term_targets) : 0.0;
  // Continuation: weighted Bernoulli NLL softplus(x) - y x of y = 1 - terminal.
  if (cont_) {
    cont_target_.resize(static_cast<size_t>(n));
    cont_weight_.resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
      const bool term = terminal(i);
      cont_target_[static_cast<size_t>(i)] = term ? 0.0f : 1.0f;
      cont_weight_[static_cast<size_t>(i)] =
          (term ? static_cast<float>(c_.terminal_weight) : 1.0f) * SampleWeight(batch, i % b);
    }
    Var nll = ad::Softplus(logit) - logit * tape.Constant({n}, cont_target_.data());
    out.cont = ad::MeanAll(nll * tape.Constant({n}, cont_weight_.data()));
    int right_term = 0, right_other = 0;
    for (int64_t i = 0; i < n; ++i) {
      const bool term = terminal(i), says_continue = logit.data()[i] >= 0.0f;
      st.terminal_rows += term ? 1 : 0;
      right_term += term && !says_continue ? 1 : 0;
      right_other += !term && says_continue ? 1 : 0;
    }
    st.cont_acc_terminal = st.terminal_rows ? static_cast<double>(right_term) / st.terminal_rows : 0.0;
    st.cont_acc_nonterminal = n > st.terminal_rows ? static_cast<double>(right_other) / (n - st.terminal_rows) : 0.0;
  }
  if (route_) out.route = RouteLoss(tape, batch, f.features, &st);
  // KL with free nats per (t, b).
  out.kl = ad::MeanAll(f.kl);
  Var free_nats = tape.Full({}, static_cast<float>(c_.free_nats));
  Var kl_clipped = ad::MeanAll(ad::Maximum(f.kl, free_nats));
  if (f.kl_prior_side.valid()) {
    // KL balancing: gradient a to the prior side, 1 - a to the posterior
    // side. kl carries both, kl_prior_side the prior's only, and the two
    // have the same values (so the same free-nats mask):
    // (1 - a) kl + (2a - 1) kl_prior_side.
    const float a = static_cast<float>(c_.kl_balance);
    kl_clipped = kl_clipped * (1.0f - a) + ad::MeanAll(ad::Maximum(f.kl_prior_side, free_nats)) * (2.0f * a - 1.0f);
  }
  out.loss = out.recon * static_cast<float>(c_.recon_scale) + out.reward * static_cast<float>(c_.reward_scale) +
             kl_clipped * static_cast<float>(c_.kl_scale);
  if (out.cont.valid()) out.loss = out.loss + out.cont * static_cast<float>(c_.cont_scale);
  if (out.route.valid()) out.loss = out.loss + out.route * static_cast<float>(c_.route_scale);
  if (c_.open_loop_steps > 0) {
    out.open_loop = OpenLoopLoss(tape, batch, f, rng, &out.stats);
    out.loss = out.loss + out.open_loop * static_cast<float>(c_.open_loop_scale);
  }
  return out;
}

// The route head regresses every row's route points (batch.route, metres)
// from the posterior features; rows without a target (demonstrations) are
// masked. A batch with no route targets at all gives a zero loss.
Var WorldModel::RouteLoss(ad::Tape& tape, const SequenceBatch& batch, Var features, WorldModelStats* stats) {
  const int64_t n = static_cast<int64_t>(batch.first.size()), r = 2 * c_.route_points;
  if (batch.route.empty()) return tape.Full({}, 0.0f);
  EGADS_CHECK(batch.route_dim() == r && batch.route_valid.size() == static_cast<size_t>(n),
              "batch route targets: " << batch.route_dim() << " per row, want agent.route_points x 2 = " << r);
  route_target_.resize(static_cast<size_t>(n * r));
  route_mask_.resize(static_cast<size_t>(n * r));
  int rows = 0;
  for (int64_t i = 0; i < n; ++i) {
    const bool valid = batch.route_valid[static_cast<size_t>(i)] != 0;
    rows += valid ? 1 : 0;
    for (int64_t k = 0; k < r; ++k) {
      const size_t e = static_cast<size_t>(i * r + k);
      route_target_[e] = valid ? static_cast<float>(batch.route[e] / kRouteUnitM) : 0.0f;
      route_mask_[e] = valid ? 1.0f : 0.0f;
    }
  }
  Var pred = RouteAhead(features);
  Var err = ad::Square(pred - tape.Constant({n, r}, route_target_.data())) * tape.Constant({n, r}, route_mask_.data());
  Var loss = ad::SumAll(err) * (0.5f / static_cast<float>(std::max(1, rows)));
  double se = 0.0;
  for (int64_t e = 0; e < n * r; ++e) {
    const double d = (pred.data()[e] - route_target_[static_cast<size_t>(e)]) * route_mask_[static_cast<size_t>(e)];
    se += d * d;
  }
  stats->route_rows = rows;
  stats->route_rmse_m = rows ? kRouteUnitM * std::sqrt(se / (static_cast<double>(rows) * r)) : 0.0;
  return loss;
}

// Row (t0, j) starts at the posterior state of step t0 and steps the prior
// under a_{t0}, a_{t0+1}, ...; after k steps its state stands for step
// t = t0 + k, so the reward head regresses r_{t-1} and the continuation head
// 1 - terminal_t, as on the posterior. A row is dead from the first k whose
// t is past the chunk or starts an episode. Gradients reach the start states,
// so the encoder and the posterior learn to hold what the prior needs.
Var WorldModel::OpenLoopLoss(ad::Tape& tape, const SequenceBatch& batch, const FilterResult& f, ad::Rng& rng,
                             WorldModelStats* stats) {
  const int64_t t_len = batch.chunk, b = batch.batch, a_dim = c_.action_dim;
  const int64_t rows = (t_len - 1) * b;  // start steps 0 .. T-2 (from T-1 nothing lies ahead)
  if (rows <= 0) return tape.Full({}, 0.0f);
  Var h = ad::Slice(f.beliefs, 0, 0, rows);
  Var s = ad::Slice(f.stochs, 0, 0, rows);
  std::vector<uint8_t> alive(static_cast<size_t>(rows), 1), terminal_row(static_cast<size_t>(rows), 0);
  std::vector<float> dense_mask, end_mask;
  std::vector<float> actions(static_cast<size_t>(rows * a_dim)), target(static_cast<size_t>(rows)),
      mask(static_cast<size_t>(rows)), cont_target(static_cast<size_t>(rows)), cont_weight(static_cast<size_t>(rows));
  auto terminal = [&](size_t i) { return !batch.terminal.empty() && batch.terminal[i] != 0; };
  Var reward_sum, cont_sum;
  double se = 0.0;
  int count = 0;
  for (int64_t k = 1; k <= c_.open_loop_steps; ++k) {
    int live = 0;
    for (int64_t t0 = 0; t0 + 1 < t_len; ++t0)
      for (int64_t j = 0; j < b; ++j) {
        const size_t row = static_cast<size_t>(t0 * b + j);
        const int64_t t = t0 + k;
        if (alive[row] && (t >= t_len || batch.first[static_cast<size_t>(t * b + j)])) alive[row] = 0;
        const size_t prev = static_cast<size_t>((t - 1) * b + j);  // step t - 1: its action leads to t
        for (int64_t d = 0; d < a_dim; ++d)
          actions[row * a_dim + d] = alive[row] ? batch.actions[prev * a_dim + d] : 0.0f;
        mask[row] = alive[row] ? 1.0f : 0.0f;
        target[row] = 0.0f;
        cont_target[row] = 1.0f;
        terminal_row[row] = 0;
        if (alive[row]) {
          target[row] = batch.rewards[prev];
          const bool term = terminal(static_cast<size_t>(t * b + j));
          terminal_row[row] = term ? 1 : 0;
          cont_target[row] = term ? 0.0f : 1.0f;
          cont_weight[row] = (term ? static_cast<float>(c_.terminal_weight) : 1.0f) * SampleWeight(batch, j);
          ++live;
        } else {
          cont_weight[row] = 0.0f;
        }
      }
    if (live == 0) break;
    h = Transition(h, s, tape.Constant({rows, a_dim}, actions.data()));
    s = SamplePrior(h, tape.Randn({rows, c_.stoch}, rng));
    Var feat = ad::Concat({h, s}, 1);
    Var head = reward_.Forward(feat);
    Var logit = cont_ ? ContinueLogit(feat) : Var();
    Var end_head = end_reward_ ? end_reward_->Forward(feat) : Var();
    // Here every head's error is summed over its rows and the total divided
    // by the live targets, as before the terminal head: the open-loop term
    // is an auxiliary of the posterior one.
    SplitRewardMask(mask, terminal_row, &dense_mask, &end_mask);
    Var err = ad::SumAll(RewardRowLoss(tape, head, target, dense_mask));
    if (end_reward_) err = err + ad::SumAll(EndRowLoss(tape, end_head, target, end_mask, terminal_row));
    reward_sum = reward_sum.valid() ? reward_sum + err : err;
    for (int64_t i = 0; i < rows; ++i) {
      if (mask[static_cast<size_t>(i)] == 0.0f) continue;
      const float pred = PredictedMixedReward(head, end_head, logit, i), real = target[static_cast<size_t>(i)];
      se += static_cast<double>(pred - real) * (pred - real);
    }
    if (cont_) {
      Var nll = (ad::Softplus(logit) - logit * tape.Constant({rows}, cont_target.data())) *
                tape.Constant({rows}, cont_weight.data());
      Var sum = ad::SumAll(nll);
      cont_sum = cont_sum.valid() ? cont_sum + sum : sum;
    }
    count += live;
  }
  stats->open_loop_targets = count;
  stats->open_loop_rmse = count ? std::sqrt(se / count) : 0.0;
  if (count == 0) return tape.Full({}, 0.0f);
  Var loss = reward_sum * (RewardLossScale() / static_cast<float>(count));
  if (cont_sum.valid()) loss = loss + cont_sum * (static_cast<float>(c_.cont_scale) / static_cast<float>(count));
  return loss;
}

}  // namespace egads::agent
