// Replay of environment steps with uint8 images and bounded memory; sampling
// of fixed-length sequences for world-model training.
//
//   egads::agent::ReplayBuffer replay(/*capacity_steps=*/100000, 64, 64, 3, /*action_dim=*/2);
//   replay.Add(obs_hwc, action, reward, /*first=*/true);   // first step of an episode
//   ...
//   replay.Add(final_obs_hwc, zeros, 0.0f, false, /*terminal=*/true);  // the state it ended in
//   std::mt19937_64 rng(1);
//   if (replay.CanSample(32)) {
//     egads::agent::SequenceBatch b = replay.Sample(/*batch=*/32, /*chunk=*/32, rng);
//     // b.images (T, B, H, W, C), b.actions (T, B, A), b.rewards (T, B), b.first (T, B),
//     // b.terminal (T, B)
//   }
//   replay.Save("run/replay.bin");   // atomic; Load checks shapes and a checksum
//
// Convention: step t stores the observation o_t, the action a_t taken after
// seeing o_t, the reward r_t received for a_t, and first_t = true when o_t
// starts an episode. The world model (world_model.h) therefore feeds a_{t-1}
// into the transition to s_t, and regresses reward r_{t-1} from s_t (skipped
// when first_t, since r_{t-1} then belongs to the previous episode).
//
// Episode ends: the observation an episode ends in is stored as a step of
// its own (its action and reward are zeros and never used), so the reward of
// the last action is regressed from the state it led to. terminal_t = true
// when o_t is a terminal state (collision, out of lane, destination,
// standstill): the continuation head learns 1 - terminal_t. An episode cut
// by the step limit (truncation) stores its last observation with terminal
// false: time running out is not a property of the state.
//
// Route targets: a buffer made with route_dim > 0 stores that many floats
// per step (where the route goes next in the ego's frame, for the world
// model's route head: agent.route_points); batches carry them as `route`
// with `route_valid` = 1. A batch from a buffer without them (e.g.
// demonstrations) has both empty, and ConcatBatches marks its rows invalid.
//
// Expert labels: a buffer made with expert_labels = true also stores, with
// every step, the action an expert controller would have taken there (for
// agent.expert_bc_weight); batches carry them as `expert_actions`. A batch
// without them joined by ConcatBatches gets its own actions as labels
// (demonstrations are expert actions).
//
// Returns to go: after TrackReturns(gamma), every step of an episode that
// ended in a terminal state carries its Monte-Carlo return
// G_t = r_t + gamma G_{t+1} to the episode's end (G = 0 at the terminal
// observation, itself no target); batches carry them as `returns_to_go`
// with `return_valid` = 1. Steps of an episode that is still running or was
// truncated carry none (return_valid = 0): what followed is unknown.
//
// Focus steps: a step added with focus = true (e.g. the route turns just
// ahead) can be asked for: Sample(..., focus_fraction) draws that share of
// its sequences so that each contains a focus step, the rest uniformly.
// Episode ends likewise: Sample(..., end_fraction) draws that share so that
// each contains a terminal observation.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace egads::agent {

struct SequenceBatch {
  int chunk = 0, batch = 0;  // T, B
  int height = 0, width = 0, channels = 0;
  std::vector<uint8_t> images;  // (T, B, H, W, C)
  std::vector<float> actions;   // (T, B, A)
  std::vector<float> rewards;   // (T, B)
  std::vector<uint8_t> first;   // (T, B)
  std::vector<uint8_t> terminal;  // (T, B); empty = no terminal states (e.g. demonstrations)
  std::vector<float> route;        // (T, B, route_dim); empty = no route targets
  std::vector<uint8_t> route_valid;  // (T, B); whether a row's route target is real
  std::vector<float> expert_actions;  // (T, B, A); empty = no expert labels
  std::vector<float> returns_to_go;    // (T, B) discounted returns to the episode's end; empty = not tracked
  std::vector<uint8_t> return_valid;   // (T, B); whether a row's return is a target
  // (B) per sequence: its probability under uniform sampling over that
  // under the draw that made the batch (Sample with end_fraction > 0), so a
  // loss weighted by it has the expectation of uniform batches; empty = 1.
  std::vector<float> sample_weight;
  int action_dim() const { return chunk * batch == 0 ? 0 : static_cast<int>(actions.size() / (chunk * batch)); }
  int route_dim() const { return chunk * batch == 0 ? 0 : static_cast<int>(route.size() / (chunk * batch)); }
};

// The sequences of a and then of b in one batch (same chunk, image size and
// action size): how demonstration sequences join a world-model batch.
SequenceBatch ConcatBatches(const SequenceBatch& a, const SequenceBatch& b);

// Mirrors the sequences j of b (0 <= j < B) with mirror[j] != 0 left to
// right, in place: every image flipped about its vertical centre line (the
// ego's axis in every view), except `keep_edge_px` columns at each edge left
// as they are (the speed gauge up the left edge stays there, and so do the
// scene's pixels in those columns); action
// `steer_dim` and its expert label negated; the route targets' lateral
// coordinates (the odd ones of each (forward, left) pair) negated. Rewards,
// episode starts, terminal flags and returns to go are the same in a mirrored
// world. train.mirror_fraction uses it so that a left turn learnt is a right
// turn learnt.
void MirrorSequences(SequenceBatch& b, const std::vector<uint8_t>& mirror, int steer_dim, int keep_edge_px);

// Ring buffer of steps. Memory: capacity * (H W C + 4 A + 4 R + 6) bytes, and
// 4 A more with expert labels (5 more when tracking returns), all allocated
// up front.
class ReplayBuffer {
 public:
  ReplayBuffer(int64_t capacity_steps, int height, int width, int channels, int action_dim, int route_dim = 0,
               bool expert_labels = false);

  // Appends one step; beyond capacity the oldest step is dropped. route:
  // route_dim floats, required iff route_dim > 0; expert_action: action_dim
  // floats, required iff the buffer stores expert labels.
  void Add(const uint8_t* image_hwc, const float* action, float reward, bool first, bool terminal = false,
           bool focus = false, const float* route = nullptr, const float* expert_action = nullptr);
  int route_dim() const { return route_dim_; }
  bool expert_labels() const { return expert_labels_; }
  int64_t size() const { return size_; }
  int64_t focus_steps() const { return static_cast<int64_t>(focus_.size()); }  // retained ones
  int64_t terminal_steps() const { return static_cast<int64_t>(ends_.size()); }  // retained ones
  int64_t total_added() const { return total_added_; }
  int64_t capacity() const { return capacity_; }
  bool CanSample(int chunk) const { return chunk >= 1 && size_ >= chunk; }
  // B sequences of T consecutive steps, uniform over start positions; a
  // sequence never spans the write position (no splice of newest and oldest).
  // Episode boundaries inside a sequence are marked by first = 1; the step
  // at which the buffer's retained history begins is always marked first.
  // With focus_fraction > 0, round(focus_fraction * batch) of the sequences
  // each contain a retained focus step (uniform over those steps), when there
  // are any; with end_fraction > 0, round(end_fraction * batch) of the
  // others each contain a retained terminal observation, and the batch
  // carries every sequence's sample_weight (the world model weighs its
  // continuation loss and the agent its imagination starts by it, so that
  // p(continue) and the actor's states stay the replay's).
  SequenceBatch Sample(int batch, int chunk, std::mt19937_64& rng, double focus_fraction = 0.0,
                       double end_fraction = 0.0) const;
  // From now on the buffer keeps every step's return to go (see the file
  // comment), computed at once for the steps it holds; Load recomputes them
  // (they are not stored in the file). gamma in [0, 1].
  void TrackReturns(double gamma);
  bool tracks_returns() const { return return_gamma_ >= 0.0; }
  // Binary file of the retained steps (oldest first), written to path.tmp and
  // renamed into place.
  void Save(const std::string& path) const;
  // Replaces the contents; IoError naming path when the file is missing, of
  // other dimensions, truncated or corrupt (the buffer is then left empty).
  // Keeps the newest `capacity` steps; reads straight into the ring.
  void Load(const std::string& path);

 private:
  int64_t Physical(int64_t logical) const { return (head_ + logical) % capacity_; }  // logical 0 = oldest
  // Returns to go of the episode whose terminal observation is logical step `last`.
  void BackfillReturns(int64_t last);
  void RecomputeReturns();
  // The first and last chunk starts whose chunk holds logical step `logical`
  // and does not span the write position.
  std::pair<int64_t, int64_t> StartsHolding(int64_t logical, int chunk) const;
  // The probability that a start drawn around one of `marked` (uniform over
  // them, then over the starts whose chunk holds it) is `start`.
  double AroundProbability(const std::deque<int64_t>& marked, int64_t start, int chunk) const;
  int64_t capacity_;
  int height_, width_, channels_, action_dim_, route_dim_;
  bool expert_labels_;
  int64_t image_bytes_;
  std::vector<uint8_t> images_;
  std::vector<float> actions_, rewards_, route_, expert_;
  // Per step: bit 0 terminal, bit 1 focus (a file written before focus
  // steps existed has bit 1 clear, so it loads as it was).
  static constexpr uint8_t kTerminal = 1, kFocus = 2;
  std::vector<uint8_t> first_, flags_;
  std::deque<int64_t> focus_;  // focus steps' numbers in the order added (total_added_ at their Add)
  std::deque<int64_t> ends_;   // the same for terminal observations
  double return_gamma_ = -1.0;  // < 0: returns to go not tracked
  std::vector<float> returns_;
  std::vector<uint8_t> return_valid_;
  int64_t head_ = 0;  // physical index of the oldest step
  int64_t size_ = 0, total_added_ = 0;
};

}  // namespace egads::agent
