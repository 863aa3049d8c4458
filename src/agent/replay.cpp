#include "egads/agent/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "egads/common/error.h"

namespace egads::agent {

namespace {

// Format 3 adds the route targets and expert labels (route_dim and 0/1
// after the header, their floats after the flags); format 2 files load into
// buffers without them.
constexpr char kMagic[8] = {'E', 'G', 'R', 'P', 'L', 'Y', '0', '3'};

// FNV-1a over 8-byte words of the byte stream (independent of how it is
// split into Add calls): cheap enough for GB-sized buffers.
struct Checksum {
  uint64_t h = 1469598103934665603ull;
  uint8_t pending[8] = {};
  int num_pending = 0;
  void Word(const uint8_t* p) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    h = (h ^ w) * 1099511628211ull;
  }
  void Add(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    size_t i = 0;
    while (num_pending > 0 && num_pending < 8 && i < n) {
      pending[num_pending++] = p[i++];
      if (num_pending == 8) {
        Word(pending);
        num_pending = 0;
      }
    }
    for (; i + 8 <= n; i += 8) Word(p + i);
    // Fewer than 8 bytes are left, and pending is empty unless they are none.
    std::memcpy(pending + num_pending, p + i, n - i);
    num_pending += static_cast<int>(n - i);
  }
  uint64_t Final() {
    for (int i = 0; i < num_pending; ++i) h = (h ^ pending[i]) * 1099511628211ull;
    num_pending = 0;
    return h;
  }
};

struct Header {
  char magic[8];
  int64_t height, width, channels, action_dim, size, total_added;
};

}  // namespace

ReplayBuffer::ReplayBuffer(int64_t capacity_steps, int height, int width, int channels, int action_dim,
                           int route_dim, bool expert_labels)
    : capacity_(capacity_steps),
      height_(height),
      width_(width),
      channels_(channels),
      action_dim_(action_dim),
      route_dim_(route_dim),
      expert_labels_(expert_labels) {
  EGADS_CHECK(capacity_steps >= 1 && height >= 1 && width >= 1 && channels >= 1 && action_dim >= 1 && route_dim >= 0,
              "replay dimensions must be positive: capacity " << capacity_steps << ", " << height << "x" << width
                                                              << "x" << channels << ", action " << action_dim
                                                              << ", route " << route_dim);
  image_bytes_ = static_cast<int64_t>(height) * width * channels;
  images_.resize(static_cast<size_t>(capacity_ * image_bytes_));
  actions_.resize(static_cast<size_t>(capacity_ * action_dim_));
  rewards_.resize(static_cast<size_t>(capacity_));
  route_.resize(static_cast<size_t>(capacity_ * route_dim_));
  expert_.resize(expert_labels_ ? static_cast<size_t>(capacity_ * action_dim_) : 0);
  first_.resize(static_cast<size_t>(capacity_));
  flags_.resize(static_cast<size_t>(capacity_));
}

void ReplayBuffer::Add(const uint8_t* image_hwc, const float* action, float reward, bool first, bool terminal,
                       bool focus, const float* route, const float* expert_action) {
  EGADS_CHECK((route != nullptr) == (route_dim_ > 0),
              "a replay of route_dim " << route_dim_ << (route ? " got" : " needs") << " a route target");
  EGADS_CHECK((expert_action != nullptr) == expert_labels_,
              "a replay " << (expert_labels_ ? "with" : "without") << " expert labels"
                          << (expert_action ? " got" : " needs") << " an expert action");
  int64_t slot;
  if (size_ < capacity_) {
    slot = Physical(size_);
    ++size_;
  } else {
    slot = head_;  // overwrite the oldest
    head_ = (head_ + 1) % capacity_;
  }
  std::memcpy(&images_[static_cast<size_t>(slot * image_bytes_)], image_hwc, static_cast<size_t>(image_bytes_));
  std::memcpy(&actions_[static_cast<size_t>(slot * action_dim_)], action, sizeof(float) * action_dim_);
  rewards_[static_cast<size_t>(slot)] = reward;
  if (route_dim_ > 0) std::memcpy(&route_[static_cast<size_t>(slot * route_dim_)], route, sizeof(float) * route_dim_);
  if (expert_labels_)
    std::memcpy(&expert_[static_cast<size_t>(slot * action_dim_)], expert_action, sizeof(float) * action_dim_);
  first_[static_cast<size_t>(slot)] = first ? 1 : 0;
  flags_[static_cast<size_t>(slot)] = (terminal ? kTerminal : 0) | (focus ? kFocus : 0);
  if (focus) focus_.push_back(total_added_);
  if (terminal) ends_.push_back(total_added_);
  ++total_added_;
  if (tracks_returns()) {
    return_valid_[static_cast<size_t>(slot)] = 0;
    if (terminal) BackfillReturns(size_ - 1);
  }
  for (std::deque<int64_t>* marked : {&focus_, &ends_})  // drop the evicted
    while (!marked->empty() && marked->front() < total_added_ - size_) marked->pop_front();
}

void MirrorSequences(SequenceBatch& b, const std::vector<uint8_t>& mirror, int steer_dim, int keep_edge_px) {
  EGADS_CHECK(static_cast<int>(mirror.size()) == b.batch,
              "mirror flags: " << mirror.size() << " for a batch of " << b.batch << " sequences");
  const int ad = b.action_dim(), rd = b.route_dim();
  EGADS_CHECK(steer_dim >= 0 && steer_dim < ad, "steer dimension " << steer_dim << " of a " << ad << "-d action");
  EGADS_CHECK(keep_edge_px >= 0 && 2 * keep_edge_px <= b.width,
              "keep " << keep_edge_px << " px at each edge of a " << b.width << " px wide image");
  const size_t C = static_cast<size_t>(b.channels), row = b.width * C, frame = b.height * row;
  for (int t = 0; t < b.chunk; ++t) {
    for (int j = 0; j < b.batch; ++j) {
      if (!mirror[static_cast<size_t>(j)]) continue;
      const size_t at = static_cast<size_t>(t) * b.batch + j;
      uint8_t* image = &b.images[at * frame];
      for (int y = 0; y < b.height; ++y) {
        uint8_t* r = image + y * row;
        for (int x = keep_edge_px; x < b.width / 2; ++x)
          std::swap_ranges(r + x * C, r + (x + 1) * C, r + (b.width - 1 - x) * C);
      }
      b.actions[at * ad + steer_dim] = -b.actions[at * ad + steer_dim];
      if (!b.expert_actions.empty()) b.expert_actions[at * ad + steer_dim] = -b.expert_actions[at * ad + steer_dim];
      for (int k = 1; k < rd; k += 2) b.route[at * rd + k] = -b.route[at * rd + k];
    }
  }
}

SequenceBatch ConcatBatches(const SequenceBatch& a, const SequenceBatch& b) {
  EGADS_CHECK(a.chunk == b.chunk && a.height == b.height && a.width == b.width && a.channels == b.channels &&
                  a.action_dim() == b.action_dim(),
              "batches of different shapes: chunk " << a.chunk << " vs " << b.chunk << ", image " << a.height << "x"
                                                    << a.width << "x" << a.channels << " vs " << b.height << "x"
                                                    << b.width << "x" << b.channels);
  SequenceBatch c = a;
  c.batch = a.batch + b.batch;
  const size_t frame = static_cast<size_t>(a.height) * a.width * a.channels;
  const size_t ad = static_cast<size_t>(a.action_dim());
  c.images.resize(static_cast<size_t>(a.chunk) * c.batch * frame);
  c.actions.resize(static_cast<size_t>(a.chunk) * c.batch * ad);
  c.rewards.resize(static_cast<size_t>(a.chunk) * c.batch);
  c.first.resize(c.rewards.size());
  const bool terminal = !a.terminal.empty() || !b.terminal.empty();
  c.terminal.assign(terminal ? c.rewards.size() : 0, 0);
  const size_t rd = static_cast<size_t>(std::max(a.route_dim(), b.route_dim()));
  EGADS_CHECK(a.route.empty() || b.route.empty() || a.route_dim() == b.route_dim(),
              "batches of different route targets: " << a.route_dim() << " vs " << b.route_dim());
  c.route.assign(c.rewards.size() * rd, 0.0f);
  c.route_valid.assign(rd > 0 ? c.rewards.size() : 0, 0);
  const bool expert = !a.expert_actions.empty() || !b.expert_actions.empty();
  c.expert_actions.assign(expert ? c.actions.size() : 0, 0.0f);
  if (!a.sample_weight.empty() || !b.sample_weight.empty()) {
    c.sample_weight.assign(static_cast<size_t>(c.batch), 1.0f);
    for (int j = 0; j < c.batch; ++j) {
      const SequenceBatch& src = j < a.batch ? a : b;
      if (!src.sample_weight.empty()) c.sample_weight[static_cast<size_t>(j)] = src.sample_weight[j < a.batch ? j : j - a.batch];
    }
  }
  const bool returns = !a.returns_to_go.empty() || !b.returns_to_go.empty();
  c.returns_to_go.assign(returns ? c.rewards.size() : 0, 0.0f);
  c.return_valid.assign(returns ? c.rewards.size() : 0, 0);
  // (T, B) layout: row t holds a's B_a sequences, then b's B_b.
  for (int t = 0; t < a.chunk; ++t) {
    for (int j = 0; j < c.batch; ++j) {
      const SequenceBatch& src = j < a.batch ? a : b;
      const size_t from = static_cast<size_t>(t) * src.batch + (j < a.batch ? j : j - a.batch);
      const size_t to = static_cast<size_t>(t) * c.batch + j;
      std::memcpy(&c.images[to * frame], &src.images[from * frame], frame);
      std::memcpy(&c.actions[to * ad], &src.actions[from * ad], sizeof(float) * ad);
      c.rewards[to] = src.rewards[from];
      c.first[to] = src.first[from];
      if (terminal) c.terminal[to] = src.terminal.empty() ? 0 : src.terminal[from];
      if (returns && !src.returns_to_go.empty()) {
        c.returns_to_go[to] = src.returns_to_go[from];
        c.return_valid[to] = src.return_valid[from];
      }
      if (expert) {
        const std::vector<float>& labels = src.expert_actions.empty() ? src.actions : src.expert_actions;
        std::memcpy(&c.expert_actions[to * ad], &labels[from * ad], sizeof(float) * ad);
      }
      if (rd > 0 && !src.route.empty()) {
        std::memcpy(&c.route[to * rd], &src.route[from * rd], sizeof(float) * rd);
        c.route_valid[to] = src.route_valid[from];
      }
    }
  }
  return c;
}

SequenceBatch ReplayBuffer::Sample(int batch, int chunk, std::mt19937_64& rng, double focus_fraction,
                                   double end_fraction) const {
  EGADS_CHECK(batch >= 1, "batch must be >= 1, got " << batch);
  EGADS_CHECK(CanSample(chunk), "cannot sample chunks of " << chunk << " from " << size_ << " steps");
  SequenceBatch b;
  b.chunk = chunk;
  b.batch = batch;
  b.height = height_;
  b.width = width_;
  b.channels = channels_;
  const size_t tb = static_cast<size_t>(chunk) * batch;
  b.images.resize(tb * static_cast<size_t>(image_bytes_));
  b.actions.resize(tb * action_dim_);
  b.rewards.resize(tb);
  b.first.resize(tb);
  b.terminal.resize(tb);
  b.route.resize(tb * route_dim_);
  b.route_valid.assign(route_dim_ > 0 ? tb : 0, 1);
  b.expert_actions.resize(expert_labels_ ? tb * action_dim_ : 0);
  std::uniform_int_distribution<int64_t> start_dist(0, size_ - chunk);
  const int focused = focus_.empty() ? 0 : std::clamp(static_cast<int>(std::lround(focus_fraction * batch)), 0, batch);
  const int ending =
      ends_.empty() ? 0 : std::clamp(static_cast<int>(std::lround(end_fraction * batch)), 0, batch - focused);
  const int64_t oldest = total_added_ - size_;  // the number of logical step 0
  // A start whose chunk holds one of the marked steps, drawn uniformly.
  auto start_around = [&](const std::deque<int64_t>& marked) {
    const int64_t f = marked[std::uniform_int_distribution<size_t>(0, marked.size() - 1)(rng)] - oldest;
    const auto [lo, hi] = StartsHolding(f, chunk);
    return std::uniform_int_distribution<int64_t>(lo, hi)(rng);
  };
  if (tracks_returns()) {
    b.returns_to_go.resize(tb);
    b.return_valid.resize(tb);
  }
  if (ending > 0) b.sample_weight.resize(static_cast<size_t>(batch));
  for (int j = 0; j < batch; ++j) {
    const int64_t start =
        j < focused ? start_around(focus_) : j < focused + ending ? start_around(ends_) : start_dist(rng);
    if (ending > 0) {
      // The batch as one draw from the mixture of its three ways of drawing
      // a start (the balance heuristic): weight = uniform / mixture.
      const double uniform = 1.0 / static_cast<double>(size_ - chunk + 1);
      double mixture = static_cast<double>(batch - focused - ending) / batch * uniform +
                       static_cast<double>(ending) / batch * AroundProbability(ends_, start, chunk);
      if (focused > 0) mixture += static_cast<double>(focused) / batch * AroundProbability(focus_, start, chunk);
      b.sample_weight[static_cast<size_t>(j)] = static_cast<float>(uniform / mixture);
    }
    for (int t = 0; t < chunk; ++t) {
      const int64_t logical = start + t;
      const int64_t p = Physical(logical);
      const size_t o = static_cast<size_t>(t) * batch + j;
      std::memcpy(&b.images[o * image_bytes_], &images_[static_cast<size_t>(p * image_bytes_)],
                  static_cast<size_t>(image_bytes_));
      std::memcpy(&b.actions[o * action_dim_], &actions_[static_cast<size_t>(p * action_dim_)],
                  sizeof(float) * action_dim_);
      b.rewards[o] = rewards_[static_cast<size_t>(p)];
      if (route_dim_ > 0)
        std::memcpy(&b.route[o * route_dim_], &route_[static_cast<size_t>(p * route_dim_)], sizeof(float) * route_dim_);
      if (expert_labels_)
        std::memcpy(&b.expert_actions[o * action_dim_], &expert_[static_cast<size_t>(p * action_dim_)],
                    sizeof(float) * action_dim_);
      // The oldest retained step may be mid-episode (its start was evicted):
      // it still starts the retained history.
      b.first[o] = (first_[static_cast<size_t>(p)] || logical == 0) ? 1 : 0;
      b.terminal[o] = (flags_[static_cast<size_t>(p)] & kTerminal) ? 1 : 0;
      if (tracks_returns()) {
        b.returns_to_go[o] = returns_[static_cast<size_t>(p)];
        b.return_valid[o] = return_valid_[static_cast<size_t>(p)];
      }
    }
  }
  return b;
}

std::pair<int64_t, int64_t> ReplayBuffer::StartsHolding(int64_t logical, int chunk) const {
  return {std::max<int64_t>(0, logical - chunk + 1), std::min(logical, size_ - chunk)};
}

double ReplayBuffer::AroundProbability(const std::deque<int64_t>& marked, int64_t start, int chunk) const {
  if (marked.empty()) return 0.0;
  const int64_t oldest = total_added_ - size_;
  // The marked steps inside [start, start + chunk), found by bisection (marked is ascending).
  auto it = std::lower_bound(marked.begin(), marked.end(), oldest + start);
  double p = 0.0;
  for (; it != marked.end() && *it - oldest < start + chunk; ++it) {
    const auto [lo, hi] = StartsHolding(*it - oldest, chunk);
    p += 1.0 / static_cast<double>(hi - lo + 1);
  }
  return p / static_cast<double>(marked.size());
}

void ReplayBuffer::TrackReturns(double gamma) {
  EGADS_CHECK(gamma >= 0.0 && gamma <= 1.0, "return discount must be in [0, 1], got " << gamma);
  return_gamma_ = gamma;
  returns_.assign(static_cast<size_t>(capacity_), 0.0f);
  return_valid_.assign(static_cast<size_t>(capacity_), 0);
  RecomputeReturns();
}

void ReplayBuffer::RecomputeReturns() {
  std::fill(return_valid_.begin(), return_valid_.end(), 0);
  for (int64_t k = 0; k < size_; ++k)
    if (flags_[static_cast<size_t>(Physical(k))] & kTerminal) BackfillReturns(k);
}

void ReplayBuffer::BackfillReturns(int64_t last) {
  // The terminal observation's own row holds no step (zero action and reward).
  // An episode of no steps starts at it: nothing before it is this episode's.
  if (first_[static_cast<size_t>(Physical(last))]) return;
  double g = 0.0;
  for (int64_t k = last - 1; k >= 0; --k) {
    const size_t p = static_cast<size_t>(Physical(k));
    g = rewards_[p] + return_gamma_ * g;
    returns_[p] = static_cast<float>(g);
    return_valid_[p] = 1;
    if (first_[p]) break;  // the episode's first step; one whose start was evicted runs to the oldest retained
  }
}

void ReplayBuffer::Save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp, "a writable replay file");
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.height = height_;
    h.width = width_;
    h.channels = channels_;
    h.action_dim = action_dim_;
    h.size = size_;
    h.total_added = total_added_;
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    const int64_t extras[2] = {route_dim_, expert_labels_ ? 1 : 0};
    out.write(reinterpret_cast<const char*>(extras), sizeof(extras));
    Checksum sum;
    auto write = [&](const void* p, size_t n) {
      out.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
      sum.Add(p, n);
    };
    // Oldest first, in at most two contiguous runs per array.
    const int64_t run1 = std::min(size_, capacity_ - head_), run2 = size_ - run1;
    auto arrays = [&](int64_t begin, int64_t n) {
      if (n <= 0) return;
      write(&images_[static_cast<size_t>(begin * image_bytes_)], static_cast<size_t>(n * image_bytes_));
    };
    arrays(head_, run1);
    arrays(0, run2);
    write(&actions_[static_cast<size_t>(head_ * action_dim_)], sizeof(float) * run1 * action_dim_);
    if (run2 > 0) write(actions_.data(), sizeof(float) * run2 * action_dim_);
    write(&rewards_[static_cast<size_t>(head_)], sizeof(float) * run1);
    if (run2 > 0) write(rewards_.data(), sizeof(float) * run2);
    write(&first_[static_cast<size_t>(head_)], static_cast<size_t>(run1));
    if (run2 > 0) write(first_.data(), static_cast<size_t>(run2));
    write(&flags_[static_cast<size_t>(head_)], static_cast<size_t>(run1));
    if (run2 > 0) write(flags_.data(), static_cast<size_t>(run2));
    if (route_dim_ > 0) {
      write(&route_[static_cast<size_t>(head_ * route_dim_)], sizeof(float) * run1 * route_dim_);
      if (run2 > 0) write(route_.data(), sizeof(float) * run2 * route_dim_);
    }
    if (expert_labels_) {
      write(&expert_[static_cast<size_t>(head_ * action_dim_)], sizeof(float) * run1 * action_dim_);
      if (run2 > 0) write(expert_.data(), sizeof(float) * run2 * action_dim_);
    }
    const uint64_t digest = sum.Final();
    out.write(reinterpret_cast<const char*>(&digest), sizeof(digest));
    out.flush();
    if (!out) throw IoError(tmp, "a writable replay file", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path, "a writable replay file", ec.message());
}

void ReplayBuffer::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "a replay file");
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof(h));
  if (!in || std::memcmp(h.magic, kMagic, 7) != 0) throw IoError(path, "a replay file", "bad magic");
  if (h.magic[7] != kMagic[7] && h.magic[7] != '2')
    throw IoError(path, "a replay file of format 2 or " + std::string(1, kMagic[7]),
                  std::string("format ") + h.magic[7] + " (written before terminal flags were stored)");
  int64_t extras[2] = {0, 0};  // route_dim, expert labels
  if (h.magic[7] != '2') in.read(reinterpret_cast<char*>(extras), sizeof(extras));
  if (!in) throw IoError(path, "a replay file", "truncated");
  if (extras[0] != route_dim_)
    throw IoError(path, "a replay with " + std::to_string(route_dim_) + " route targets per step (agent.route_points x 2)",
                  "file has " + std::to_string(extras[0]));
  if ((extras[1] != 0) != expert_labels_)
    throw IoError(path, std::string("a replay ") + (expert_labels_ ? "with" : "without") +
                            " expert labels (agent.expert_bc_weight " + (expert_labels_ ? "> 0" : "= 0") + ")",
                  extras[1] ? "file has them" : "file has none");
  if (h.height != height_ || h.width != width_ || h.channels != channels_ || h.action_dim != action_dim_) {
    throw IoError(path, "a replay of " + std::to_string(height_) + "x" + std::to_string(width_) + "x" +
                            std::to_string(channels_) + " images and " + std::to_string(action_dim_) + " actions",
                  "file has " + std::to_string(h.height) + "x" + std::to_string(h.width) + "x" +
                      std::to_string(h.channels) + " and " + std::to_string(h.action_dim));
  }
  if (h.size < 0 || h.total_added < h.size) throw IoError(path, "a replay file", "bad step counts");
  const int64_t n = h.size, keep = std::min(n, capacity_), skip = n - keep;
  Checksum sum;
  auto fail = [&](const std::string& why) {
    head_ = size_ = total_added_ = 0;  // never leave a half-loaded buffer behind
    focus_.clear();
    ends_.clear();
    throw IoError(path, "a replay file", why);
  };
  // Reads `count` records of `record` bytes, dropping the first `skip` (only
  // when the file holds more than the capacity), into dst.
  std::vector<uint8_t> scratch;
  auto read = [&](void* dst, int64_t record) {
    if (skip > 0) {
      scratch.resize(static_cast<size_t>(skip * record));
      in.read(reinterpret_cast<char*>(scratch.data()), static_cast<std::streamsize>(scratch.size()));
      if (!in) fail("truncated");
      sum.Add(scratch.data(), scratch.size());
    }
    const size_t bytes = static_cast<size_t>(keep * record);
    in.read(static_cast<char*>(dst), static_cast<std::streamsize>(bytes));
    if (!in) fail("truncated");
    sum.Add(dst, bytes);
  };
  read(images_.data(), image_bytes_);
  read(actions_.data(), static_cast<int64_t>(sizeof(float)) * action_dim_);
  read(rewards_.data(), sizeof(float));
  read(first_.data(), 1);
  read(flags_.data(), 1);
  if (route_dim_ > 0) read(route_.data(), static_cast<int64_t>(sizeof(float)) * route_dim_);
  if (expert_labels_) read(expert_.data(), static_cast<int64_t>(sizeof(float)) * action_dim_);
  uint64_t stored = 0;
  in.read(reinterpret_cast<char*>(&stored), sizeof(stored));
  if (!in || stored != sum.Final()) fail("checksum mismatch");
  head_ = 0;
  size_ = keep;
  total_added_ = h.total_added;
  focus_.clear();
  ends_.clear();
  for (int64_t i = 0; i < size_; ++i) {
    if (flags_[static_cast<size_t>(i)] & kFocus) focus_.push_back(total_added_ - size_ + i);
    if (flags_[static_cast<size_t>(i)] & kTerminal) ends_.push_back(total_added_ - size_ + i);
  }
  if (tracks_returns()) RecomputeReturns();
}

}  // namespace egads::agent
