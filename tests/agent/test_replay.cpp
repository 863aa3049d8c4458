#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <utility>

#include "egads/agent/replay.h"
#include "egads/common/error.h"

using egads::agent::ReplayBuffer;
using egads::agent::SequenceBatch;

namespace {
// Step i: image filled with i % 251, action (i, -i), reward i, first every 10 steps.
void AddSteps(ReplayBuffer* r, int begin, int end) {
  std::vector<uint8_t> img(4 * 4 * 3);
  for (int i = begin; i < end; ++i) {
    std::fill(img.begin(), img.end(), static_cast<uint8_t>(i % 251));
    const float a[2] = {static_cast<float>(i), static_cast<float>(-i)};
    r->Add(img.data(), a, static_cast<float>(i), i % 10 == 0);
  }
}
std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("egads_agent_" + name)).string();
}
// Saves r to path, loads it into q, and samples both with the same seed.
std::pair<SequenceBatch, SequenceBatch> SaveLoadSample(const ReplayBuffer& r, ReplayBuffer* q, const std::string& path) {
  r.Save(path);
  q->Load(path);
  std::mt19937_64 a(6), b(6);
  return {r.Sample(3, 5, a), q->Sample(3, 5, b)};
}
}  // namespace

TEST_CASE("Replay samples have the documented shapes and consecutive steps", "[agent][replay]") {
  ReplayBuffer r(100, 4, 4, 3, 2);
  CHECK_FALSE(r.CanSample(5));
  AddSteps(&r, 0, 50);
  REQUIRE(r.CanSample(8));
  CHECK_FALSE(r.CanSample(51));
  std::mt19937_64 rng(3);
  SequenceBatch b = r.Sample(6, 8, rng);
  CHECK(b.chunk == 8);
  CHECK(b.batch == 6);
  CHECK(b.images.size() == 8u * 6 * 4 * 4 * 3);
  CHECK(b.actions.size() == 8u * 6 * 2);
  CHECK(b.rewards.size() == 48u);
  CHECK(b.first.size() == 48u);
  CHECK(b.action_dim() == 2);
  for (int j = 0; j < 6; ++j) {
    const int start = static_cast<int>(b.rewards[j]);
    for (int t = 0; t < 8; ++t) {
      const size_t o = static_cast<size_t>(t) * 6 + j;
      const int step = start + t;
      CHECK(b.rewards[o] == Approx(step));
      CHECK(b.actions[o * 2] == Approx(step));
      CHECK(b.actions[o * 2 + 1] == Approx(-step));
      CHECK(b.images[o * 48] == step % 251);
      CHECK(b.images[o * 48 + 47] == step % 251);
      CHECK(b.first[o] == (step % 10 == 0 ? 1 : 0));  // episode boundaries inside a sequence
    }
  }
}

TEST_CASE("Replay evicts the oldest steps and never splices across the write position", "[agent][replay]") {
  ReplayBuffer r(30, 4, 4, 3, 2);
  AddSteps(&r, 0, 75);  // keeps steps 45..74
  CHECK(r.size() == 30);
  CHECK(r.total_added() == 75);
  std::mt19937_64 rng(5);
  bool saw_oldest = false, saw_newest = false;
  for (int rep = 0; rep < 50; ++rep) {
    SequenceBatch b = r.Sample(4, 10, rng);
    for (int j = 0; j < 4; ++j) {
      const int start = static_cast<int>(b.rewards[j]);
      CHECK(start >= 45);
      CHECK(start + 9 <= 74);
      saw_oldest = saw_oldest || start == 45;
      saw_newest = saw_newest || start + 9 == 74;
      for (int t = 1; t < 10; ++t) CHECK(b.rewards[t * 4 + j] == Approx(start + t));
      // The oldest retained step starts the retained history.
      if (start == 45) CHECK(b.first[j] == 1);
    }
  }
  CHECK(saw_oldest);
  CHECK(saw_newest);
}

TEST_CASE("Replay returns to go: along episodes that terminated, none where the end is unknown", "[agent][replay]") {
  // Episode A: 3 steps (rewards 1, 2, 3), terminal observation. Episode B: 2
  // steps, truncated. Episode C: 2 steps so far, still running.
  ReplayBuffer r(100, 4, 4, 3, 2);
  std::vector<uint8_t> img(4 * 4 * 3, 0);
  const float a[2] = {0.0f, 0.0f};
  auto add = [&](float reward, bool first, bool terminal = false) { r.Add(img.data(), a, reward, first, terminal); };
  add(1, true), add(2, false), add(3, false), add(0, false, /*terminal=*/true);
  add(5, true), add(6, false), add(0, false);  // truncated: its last observation is not terminal
  add(7, true);
  r.TrackReturns(0.5);  // computed for what is there
  add(8, false);
  std::mt19937_64 rng(1);
  auto all = [&] { return r.Sample(1, static_cast<int>(r.size()), rng); };
  SequenceBatch b = all();
  REQUIRE(b.returns_to_go.size() == 9);
  const std::vector<uint8_t> valid = {1, 1, 1, 0, 0, 0, 0, 0, 0};
  CHECK(b.return_valid == valid);
  CHECK(b.returns_to_go[2] == Approx(3.0));
  CHECK(b.returns_to_go[1] == Approx(2.0 + 0.5 * 3.0));
  CHECK(b.returns_to_go[0] == Approx(1.0 + 0.5 * 3.5));
  // C terminates: its steps get returns as it ends.
  add(0, false, /*terminal=*/true);
  b = all();
  CHECK(b.return_valid[7] == 1);
  CHECK(b.returns_to_go[7] == Approx(7.0 + 0.5 * 8.0));
  CHECK(b.returns_to_go[8] == Approx(8.0));
  CHECK(b.return_valid[9] == 0);  // the terminal observation itself is no target
  // Not stored in the file: recomputed on Load by a buffer that tracks them.
  const std::string path = TempPath("returns.bin");
  r.Save(path);
  ReplayBuffer q(100, 4, 4, 3, 2);
  q.TrackReturns(0.5);
  q.Load(path);
  std::mt19937_64 rng2(1);
  const SequenceBatch c = q.Sample(1, static_cast<int>(q.size()), rng2);
  CHECK(c.returns_to_go == b.returns_to_go);
  CHECK(c.return_valid == b.return_valid);
  std::filesystem::remove(path);
  // An episode whose first steps were evicted still gets returns for the rest.
  ReplayBuffer small(4, 4, 4, 3, 2);
  small.TrackReturns(1.0);
  small.Add(img.data(), a, 1, true), small.Add(img.data(), a, 1, false), small.Add(img.data(), a, 1, false);
  small.Add(img.data(), a, 1, false), small.Add(img.data(), a, 1, false);  // the first step is gone
  small.Add(img.data(), a, 0, false, /*terminal=*/true);
  std::mt19937_64 rng3(1);
  const SequenceBatch e = small.Sample(1, 4, rng3);
  CHECK(e.returns_to_go[0] == Approx(3.0));
  CHECK(e.return_valid == std::vector<uint8_t>{1, 1, 1, 0});
  // A buffer that does not track them gives batches without them.
  ReplayBuffer plain(100, 4, 4, 3, 2);
  AddSteps(&plain, 0, 20);
  CHECK_FALSE(plain.tracks_returns());
  CHECK(plain.Sample(2, 5, rng).returns_to_go.empty());
}

TEST_CASE("Replay save/load round trip and corruption errors", "[agent][replay]") {
  ReplayBuffer r(30, 4, 4, 3, 2);
  AddSteps(&r, 0, 47);
  const std::string path = TempPath("replay.bin");
  r.Save(path);
  ReplayBuffer q(30, 4, 4, 3, 2);
  q.Load(path);
  CHECK(q.size() == r.size());
  CHECK(q.total_added() == 47);
  std::mt19937_64 a(9), b(9);
  SequenceBatch x = r.Sample(5, 7, a), y = q.Sample(5, 7, b);
  CHECK(x.images == y.images);
  CHECK(x.actions == y.actions);
  CHECK(x.rewards == y.rewards);
  CHECK(x.first == y.first);
  // Another shape.
  ReplayBuffer other(30, 8, 4, 3, 2);
  CHECK_THROWS_WITH(other.Load(path), Catch::Contains(path));
  // Corrupt one byte of data.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    char c = 0;
    f.read(&c, 1);
    f.seekp(100);
    c = static_cast<char>(c ^ 0x5a);
    f.write(&c, 1);
  }
  CHECK_THROWS_AS(q.Load(path), egads::IoError);
  // Truncated.
  std::filesystem::resize_file(path, 200);
  CHECK_THROWS_WITH(q.Load(path), Catch::Contains("truncated"));
  std::filesystem::remove(path);
  CHECK_THROWS_AS(q.Load(path), egads::IoError);
}

TEST_CASE("Replay focus steps: a share of the sequences contains one, through eviction and save/load", "[agent][replay]") {
  ReplayBuffer r(60, 4, 4, 3, 2);
  std::vector<uint8_t> img(4 * 4 * 3, 0);
  // Steps 0..119, reward = step; focus on every 25th (0, 25, 50, 75, 100);
  // the buffer keeps 60..119, so 75 and 100 are the retained focus steps.
  for (int i = 0; i < 120; ++i) {
    const float a[2] = {0.0f, 0.0f};
    r.Add(img.data(), a, static_cast<float>(i), i % 10 == 0, /*terminal=*/false, /*focus=*/i % 25 == 0);
  }
  CHECK(r.focus_steps() == 2);
  auto contains_focus = [](const SequenceBatch& b, int j) {
    for (int t = 0; t < b.chunk; ++t) {
      const int step = static_cast<int>(b.rewards[static_cast<size_t>(t) * b.batch + j]);
      if (step == 75 || step == 100) return true;
    }
    return false;
  };
  auto focused_share = [&](const ReplayBuffer& buffer, double fraction) {
    std::mt19937_64 rng(9);
    int focused = 0, total = 0;
    for (int rep = 0; rep < 200; ++rep) {
      const SequenceBatch b = buffer.Sample(8, 6, rng, fraction);
      for (int j = 0; j < 8; ++j) {
        if (j < 4 && fraction == 0.5) CHECK(contains_focus(b, j));  // the first half asked for
        focused += contains_focus(b, j) ? 1 : 0;
        ++total;
      }
    }
    return static_cast<double>(focused) / total;
  };
  // Uniform: 12 of the 55 start positions hold a focus step (22 %).
  CHECK(focused_share(r, 0.0) < 0.3);
  CHECK(focused_share(r, 0.5) > 0.5);
  const std::string path = TempPath("focus.bin");
  r.Save(path);
  ReplayBuffer loaded(60, 4, 4, 3, 2);
  loaded.Load(path);
  CHECK(loaded.focus_steps() == 2);
  CHECK(focused_share(loaded, 0.5) > 0.5);
  std::filesystem::remove(path);
  // Without focus steps a fraction changes nothing.
  ReplayBuffer plain(60, 4, 4, 3, 2);
  AddSteps(&plain, 0, 30);
  std::mt19937_64 rng(2);
  CHECK(plain.Sample(4, 5, rng, 1.0).batch == 4);
}

TEST_CASE("Replay episode ends: a share of the sequences holds a terminal observation, beside focus steps and after load",
          "[agent][replay]") {
  ReplayBuffer r(60, 4, 4, 3, 2);
  std::vector<uint8_t> img(4 * 4 * 3, 0);
  // Steps 0..119, reward = step; episodes of 30 steps end at 29, 59, 89, 119
  // (terminal) and the next starts after; focus on 70. The buffer keeps
  // 60..119: 89 and 119 are the retained ends.
  for (int i = 0; i < 120; ++i) {
    const float a[2] = {0.0f, 0.0f};
    r.Add(img.data(), a, static_cast<float>(i), i % 30 == 0, /*terminal=*/i % 30 == 29, /*focus=*/i == 70);
  }
  CHECK(r.terminal_steps() == 2);
  auto holds = [](const SequenceBatch& b, int j, std::initializer_list<int> steps) {
    for (int t = 0; t < b.chunk; ++t)
      for (int s : steps)
        if (static_cast<int>(b.rewards[static_cast<size_t>(t) * b.batch + j]) == s) return true;
    return false;
  };
  auto share_with_end = [&](const ReplayBuffer& buffer, double focus, double ends) {
    std::mt19937_64 rng(9);
    int with_end = 0, total = 0;
    for (int rep = 0; rep < 200; ++rep) {
      const SequenceBatch b = buffer.Sample(8, 6, rng, focus, ends);
      for (int j = 0; j < 8; ++j) {
        if (j < 2 && focus == 0.25) CHECK(holds(b, j, {70}));         // the focused ones come first ...
        if (j >= 2 && j < 6 && focus == 0.25) CHECK(holds(b, j, {89, 119}));  // ... then those with an end
        if (j < 4 && focus == 0.0 && ends == 0.5) CHECK(holds(b, j, {89, 119}));
        with_end += holds(b, j, {89, 119}) ? 1 : 0;
        ++total;
      }
    }
    return static_cast<double>(with_end) / total;
  };
  // Uniform: 7 of the 55 start positions hold 89 (119 is the last step, in one).
  CHECK(share_with_end(r, 0.0, 0.0) < 0.25);
  CHECK(share_with_end(r, 0.0, 0.5) > 0.5);
  CHECK(share_with_end(r, 0.25, 0.5) > 0.5);
  // Weighted by sample_weight, the drawn batches hold ends as uniform ones do.
  auto weighted_share = [&](double focus, double ends) {
    std::mt19937_64 rng(11);
    double with_end = 0.0, weight = 0.0;
    for (int rep = 0; rep < 2000; ++rep) {
      const SequenceBatch b = r.Sample(8, 6, rng, focus, ends);
      REQUIRE(b.sample_weight.size() == 8u);
      for (int j = 0; j < 8; ++j) {
        const double w = b.sample_weight[static_cast<size_t>(j)];
        with_end += holds(b, j, {89, 119}) ? w : 0.0;
        weight += w;
      }
    }
    INFO("mean weight " << weight / 16000);
    CHECK(weight / 16000 == Approx(1.0).margin(0.05));
    return with_end / 16000;
  };
  const double uniform = 7.0 / 55.0 + 1.0 / 55.0;  // the starts whose chunk holds 89 or 119
  CHECK(weighted_share(0.0, 0.5) == Approx(uniform).margin(0.02));
  CHECK(weighted_share(0.25, 0.5) == Approx(uniform).margin(0.02));
  std::mt19937_64 plain_rng(3);
  CHECK(r.Sample(8, 6, plain_rng, 0.0, 0.0).sample_weight.empty());  // uniform batches carry none
  const std::string path = TempPath("ends.bin");
  r.Save(path);
  ReplayBuffer loaded(60, 4, 4, 3, 2);
  loaded.Load(path);
  CHECK(loaded.terminal_steps() == 2);
  CHECK(share_with_end(loaded, 0.0, 0.5) > 0.5);
  std::filesystem::remove(path);
}

TEST_CASE("Replay route targets: stored per step, sampled with their steps, saved, and marked in joined batches",
          "[agent][replay]") {
  ReplayBuffer r(40, 4, 4, 3, 2, /*route_dim=*/4);
  std::vector<uint8_t> img(4 * 4 * 3, 0);
  const float a[2] = {0.0f, 0.0f};
  for (int i = 0; i < 50; ++i) {  // keeps 10..49
    const float route[4] = {static_cast<float>(i), 1.0f, -static_cast<float>(i), 2.0f};
    r.Add(img.data(), a, static_cast<float>(i), i % 10 == 0, false, false, route);
  }
  CHECK_THROWS_WITH(r.Add(img.data(), a, 0.0f, false), Catch::Contains("route"));
  std::mt19937_64 rng(4);
  const SequenceBatch b = r.Sample(3, 5, rng);
  REQUIRE(b.route_dim() == 4);
  REQUIRE(b.route_valid.size() == 15u);
  for (size_t o = 0; o < 15; ++o) {
    CHECK(b.route_valid[o] == 1);
    CHECK(b.route[o * 4] == b.rewards[o]);  // the step's own target
    CHECK(b.route[o * 4 + 2] == -b.rewards[o]);
  }
  // Save and load; a buffer of another route size refuses the file, naming it.
  const std::string path = TempPath("route.bin");
  ReplayBuffer q(40, 4, 4, 3, 2, 4);
  const auto [saved, loaded] = SaveLoadSample(r, &q, path);
  CHECK(saved.route == loaded.route);
  ReplayBuffer plain(40, 4, 4, 3, 2);
  CHECK_THROWS_WITH(plain.Load(path), Catch::Contains(path) && Catch::Contains("route targets"));
  std::filesystem::remove(path);
  // Joined with a batch without targets (demonstrations): those rows are invalid.
  AddSteps(&plain, 0, 20);
  const SequenceBatch demo = plain.Sample(2, 5, rng);
  CHECK(demo.route.empty());
  const SequenceBatch c = egads::agent::ConcatBatches(b, demo);
  REQUIRE(c.route_dim() == 4);
  for (int t = 0; t < 5; ++t)
    for (int j = 0; j < 5; ++j) {
      const size_t o = static_cast<size_t>(t) * 5 + j;
      CHECK(c.route_valid[o] == (j < 3 ? 1 : 0));
      if (j < 3) CHECK(c.route[o * 4] == b.route[(static_cast<size_t>(t) * 3 + j) * 4]);
    }
}

TEST_CASE("Replay files of format 2 (before route targets) still load", "[agent][replay]") {
  ReplayBuffer r(30, 4, 4, 3, 2);
  AddSteps(&r, 0, 25);
  const std::string path = TempPath("format2.bin");
  r.Save(path);
  // Format 3 = format 2 with magic '3' and two int64 (route size, expert
  // labels) after the 56-byte header.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  REQUIRE(bytes[7] == '3');
  bytes[7] = '2';
  bytes.erase(56, 16);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  ReplayBuffer q(30, 4, 4, 3, 2);
  q.Load(path);
  CHECK(q.size() == 25);
  std::mt19937_64 a(3), b(3);
  CHECK(r.Sample(2, 4, a).rewards == q.Sample(2, 4, b).rewards);
  // Such a file has no route targets for a buffer that wants them.
  ReplayBuffer routed(30, 4, 4, 3, 2, 2);
  CHECK_THROWS_WITH(routed.Load(path), Catch::Contains("route targets"));
  std::filesystem::remove(path);
}

TEST_CASE("Replay expert labels: stored per step, saved, and a demo batch's own actions when joined", "[agent][replay]") {
  ReplayBuffer r(40, 4, 4, 3, 2, /*route_dim=*/0, /*expert_labels=*/true);
  std::vector<uint8_t> img(4 * 4 * 3, 0);
  for (int i = 0; i < 30; ++i) {
    const float a[2] = {0.1f, 0.2f}, expert[2] = {static_cast<float>(i), -static_cast<float>(i)};
    r.Add(img.data(), a, static_cast<float>(i), i % 10 == 0, false, false, nullptr, expert);
  }
  const float a[2] = {0.0f, 0.0f};
  CHECK_THROWS_WITH(r.Add(img.data(), a, 0.0f, false), Catch::Contains("expert"));
  std::mt19937_64 rng(4);
  const SequenceBatch b = r.Sample(3, 5, rng);
  REQUIRE(b.expert_actions.size() == b.actions.size());
  for (size_t o = 0; o < 15; ++o) CHECK(b.expert_actions[o * 2] == b.rewards[o]);
  const std::string path = TempPath("expert.bin");
  ReplayBuffer q(40, 4, 4, 3, 2, 0, true);
  const auto [saved, loaded] = SaveLoadSample(r, &q, path);
  CHECK(saved.expert_actions == loaded.expert_actions);
  ReplayBuffer plain(40, 4, 4, 3, 2);
  CHECK_THROWS_WITH(plain.Load(path), Catch::Contains(path) && Catch::Contains("expert labels"));
  std::filesystem::remove(path);
  AddSteps(&plain, 0, 20);
  const SequenceBatch demo = plain.Sample(2, 5, rng);
  const SequenceBatch c = egads::agent::ConcatBatches(b, demo);
  for (int t = 0; t < 5; ++t)
    for (int j = 3; j < 5; ++j) {
      const size_t o = static_cast<size_t>(t) * 5 + j, from = static_cast<size_t>(t) * 2 + (j - 3);
      CHECK(c.expert_actions[o * 2] == demo.actions[from * 2]);
      CHECK(c.expert_actions[o * 2 + 1] == demo.actions[from * 2 + 1]);
    }
}

TEST_CASE("Mirrored sequences are flipped about the ego's axis with the gauge kept and steer negated",
          "[agent][replay]") {
  // T = 2, B = 2, 2 x 6 images of 2 channels; pixel (y, x) channel c holds
  // 100 y + 10 x + c. Action (accel, steer), an expert label, one route point.
  SequenceBatch b;
  b.chunk = 2, b.batch = 2, b.height = 2, b.width = 6, b.channels = 2;
  for (int o = 0; o < 4; ++o)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 6; ++x)
        for (int c = 0; c < 2; ++c) b.images.push_back(static_cast<uint8_t>(100 * y + 10 * x + c + o));
  b.actions = {0.5f, 0.25f, -0.5f, -1.0f, 0.1f, 0.7f, 0.2f, 0.0f};
  b.expert_actions = {0.0f, 0.3f, 0.0f, -0.4f, 0.0f, 0.5f, 0.0f, -0.6f};
  b.rewards = {1, 2, 3, 4};
  b.first = {1, 0, 0, 1};
  b.terminal = {0, 0, 1, 0};
  b.route = {10, 2, 11, -3, 12, 4, 13, -5};
  b.route_valid = {1, 1, 1, 1};
  const SequenceBatch before = b;
  egads::agent::MirrorSequences(b, /*mirror=*/{0, 1}, /*steer_dim=*/1, /*keep_edge_px=*/1);
  auto px = [](const SequenceBatch& s, int o, int y, int x, int c) {
    return s.images[((static_cast<size_t>(o) * s.height + y) * s.width + x) * s.channels + c];
  };
  for (int t = 0; t < 2; ++t) {
    const int kept = t * 2, mirrored = t * 2 + 1;  // (T, B) rows: sequence 0 untouched, 1 mirrored
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 6; ++x)
        for (int c = 0; c < 2; ++c) {
          CHECK(px(b, kept, y, x, c) == px(before, kept, y, x, c));
          const int from = (x == 0 || x == 5) ? x : 5 - x;  // the edge columns stay
          CHECK(px(b, mirrored, y, x, c) == px(before, mirrored, y, from, c));
        }
    CHECK(b.actions[kept * 2 + 1] == before.actions[kept * 2 + 1]);
    CHECK(b.actions[mirrored * 2] == before.actions[mirrored * 2]);  // accel
    CHECK(b.actions[mirrored * 2 + 1] == -before.actions[mirrored * 2 + 1]);
    CHECK(b.expert_actions[mirrored * 2 + 1] == -before.expert_actions[mirrored * 2 + 1]);
    CHECK(b.route[mirrored * 2] == before.route[mirrored * 2]);  // forward
    CHECK(b.route[mirrored * 2 + 1] == -before.route[mirrored * 2 + 1]);  // left
    CHECK(b.route[kept * 2 + 1] == before.route[kept * 2 + 1]);
  }
  CHECK(b.rewards == before.rewards);
  CHECK(b.first == before.first);
  CHECK(b.terminal == before.terminal);
  // Mirroring twice gives the batch back; wrong arguments name what is wrong.
  egads::agent::MirrorSequences(b, {0, 1}, 1, 1);
  CHECK(b.images == before.images);
  CHECK(b.actions == before.actions);
  CHECK(b.route == before.route);
  CHECK_THROWS_WITH(egads::agent::MirrorSequences(b, {1}, 1, 0), Catch::Contains("mirror flags"));
  CHECK_THROWS_WITH(egads::agent::MirrorSequences(b, {1, 1}, 2, 0), Catch::Contains("steer dimension"));
  CHECK_THROWS_WITH(egads::agent::MirrorSequences(b, {1, 1}, 1, 4), Catch::Contains("keep 4 px"));
}
