#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "egads/agent/agent.h"
#include "egads/common/error.h"
#include "test_helpers.h"

using namespace egads;
using agent::Agent;

namespace {
std::string TempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("egads_agent_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}
}  // namespace

TEST_CASE("Agent acts in [-1, 1] and Train reports every loss term", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  Agent a(c, 1);
  CHECK(a.NumParameters() > 0);
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 3);
  agent::ActState s = a.InitialState();
  for (int t = 0; t < 3; ++t) {
    for (bool explore : {true, false}) {
      std::vector<float> act = a.Act({b.images.data(), c.image_size, c.image_size, c.channels}, &s, explore);
      REQUIRE(act.size() == 2u);
      for (float x : act) CHECK((x >= -1.0f && x <= 1.0f));
    }
  }
  nlohmann::json l = a.Train(b);
  for (const char* key : {"loss_model", "loss_actor", "loss_value", "kl", "recon", "reward_loss", "entropy",
                          "grad_norm_model", "imag_return"}) {
    INFO(key);
    REQUIRE(l.contains(key));
    CHECK(l[key].is_number());
    CHECK(std::isfinite(l[key].get<double>()));
  }
  CHECK_FALSE(l.contains("loss_bc"));
  agent::AgentConfig cb = c;
  cb.bc_weight = 1.5;
  Agent bc(cb, 1);
  agent::SequenceBatch demos = agent::testing::SyntheticBatch(c, 2, 4, 4);
  nlohmann::json lb = bc.Train(b, &demos);
  CHECK(lb.contains("loss_bc"));
  CHECK(a.train_steps() == 1);
  CHECK_FALSE(l.contains("imag_reward_bounded"));
  agent::AgentConfig bounded = c;
  bounded.reward_bound = 1;
  nlohmann::json lr = Agent(bounded, 1).Train(b);
  REQUIRE(lr.contains("imag_reward_bounded"));
  CHECK(lr["imag_reward_bounded"].get<double>() >= 0.0);
  CHECK(lr["imag_reward_bounded"].get<double>() <= 1.0);
}

TEST_CASE("Agent save -> load gives identical actions and Train losses", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 5);
  Agent a(c, 7);
  a.Train(b);
  const std::string dir = TempDir("ckpt");
  a.Save(dir);
  Agent other(c, 99);  // different init and RNG
  other.Load(dir);
  CHECK(other.train_steps() == 1);
  const auto trained_range = a.world_model().TrainedRewardRange();
  CHECK(trained_range.first <= trained_range.second);
  CHECK(other.world_model().TrainedRewardRange() == trained_range);
  agent::ActState sa = a.InitialState(), sb = other.InitialState();
  for (int t = 0; t < 3; ++t) {
    const uint8_t* img = b.images.data() + static_cast<size_t>(t) * 2 * 64 * 64 * 3;
    const agent::ImageView view{img, c.image_size, c.image_size, c.channels};
    CHECK(a.Act(view, &sa, false) == other.Act(view, &sb, false));
  }
  a.Save(dir);  // same RNG position for both
  other.Load(dir);
  nlohmann::json la = a.Train(b), lb = other.Train(b);
  for (const char* timing : {"ms_model", "ms_actor", "ms_value"}) {
    la.erase(timing);
    lb.erase(timing);
  }
  CHECK(la.dump() == lb.dump());
  // A checkpoint of another architecture names the first differing setting.
  agent::AgentConfig wide = c;
  wide.belief = 20;
  Agent w(wide, 1);
  CHECK_THROWS_AS(w.Load(dir), egads::IoError);
  CHECK_THROWS_WITH(w.Load(dir), Catch::Contains("agent.json") && Catch::Contains("agent.belief = 20") &&
                                     Catch::Contains("16"));
  agent::AgentConfig lidar = c;
  lidar.channels = 2;
  CHECK_THROWS_WITH(Agent(lidar, 1).Load(dir), Catch::Contains("agent.channels"));
  agent::AgentConfig twohot = c;  // a twohot reward head is another model
  twohot.reward_bins = 41;
  CHECK_THROWS_WITH(Agent(twohot, 1).Load(dir), Catch::Contains("agent.reward_bins"));
  CHECK_THROWS_AS(w.Load(dir + "/missing"), egads::IoError);
  // Flipped bytes in the weights fail the checksum; NaN weights are refused.
  {
    const std::string ckpt = dir + "/actor.ckpt";
    std::fstream f(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const std::streamoff size = f.tellg();
    for (int i = 0; i < 200; ++i) {
      f.seekp(size - 1 - 7 * i);
      f.put(static_cast<char>(0x5a));
    }
    f.close();
    CHECK_THROWS_WITH(other.Load(dir), Catch::Contains("actor.ckpt") && Catch::Contains("checksum"));
    a.Save(dir);
    std::fstream g(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    g.seekp(size - 4);
    const float nan = std::nanf("");
    g.write(reinterpret_cast<const char*>(&nan), 4);
    g.close();
    CHECK_THROWS_WITH(other.Load(dir), Catch::Contains("actor.ckpt") && Catch::Contains("NaN"));
  }
  {  // A reward range that is not [lowest, highest] is named.
    a.Save(dir);
    nlohmann::json meta;
    std::ifstream(dir + "/agent.json") >> meta;
    meta["reward_range"] = "wide";
    std::ofstream(dir + "/agent.json") << meta.dump();
    CHECK_THROWS_WITH(other.Load(dir), Catch::Contains("agent.json") && Catch::Contains("reward_range"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("Tiny agent's model loss decreases on a fixed batch", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  Agent a(c, 3);
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 8);
  std::vector<double> losses;
  for (int step = 0; step < 30; ++step) losses.push_back(a.Train(b)["loss_model"].get<double>());
  const double first = (losses[0] + losses[1] + losses[2]) / 3, last = (losses[27] + losses[28] + losses[29]) / 3;
  INFO("first " << first << " last " << last);
  CHECK(last < 0.7 * first);
}

TEST_CASE("Behaviour cloning raises the log-likelihood of the expert actions", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.actor_lr = 3e-3;
  Agent a(c, 4);
  agent::SequenceBatch demos = agent::testing::SyntheticBatch(c, 2, 4, 9);
  const double first = a.TrainBehaviourCloning(demos)["loss_bc"].get<double>();
  double last = first;
  for (int step = 0; step < 80; ++step) last = a.TrainBehaviourCloning(demos)["loss_bc"].get<double>();
  INFO("first " << first << " last " << last);
  CHECK(last < first - 0.5);
}

TEST_CASE("Imagine and Reconstruct return uint8 frames of the image size", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  Agent a(c, 5);
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 1, 4, 10);
  std::vector<uint8_t> ctx(b.images.begin(), b.images.begin() + 2 * 64 * 64 * 3);
  std::vector<float> ctx_a(b.actions.begin(), b.actions.begin() + 4);
  std::vector<float> fut(b.actions.begin() + 4, b.actions.end());
  auto frames = a.PredictOpenLoop(ctx, ctx_a, 2, fut);
  REQUIRE(frames.size() == 2u);
  CHECK(frames[0].size() == 64u * 64 * 3);
  CHECK(a.PredictOpenLoop(ctx, ctx_a, 2, fut) == frames);  // deterministic
  auto rec = a.Reconstruct(b);
  REQUIRE(rec.size() == 4u);
  CHECK(rec[3].size() == 64u * 64 * 3);
}

// Wall time of one Train call; set EGADS_AGENT_TIMING=1 to run.
TEST_CASE("Train wall time at the default and a small config", "[agent][.timing]") {
  if (std::getenv("EGADS_AGENT_TIMING") == nullptr) return;
  for (int size : {16, 32}) {
    agent::AgentConfig c;
    c.batch = c.chunk = size;
    if (const char* k = std::getenv("EGADS_AGENT_TIMING_K")) c.flow_steps = std::atoi(k);
    if (const char* t = std::getenv("EGADS_AGENT_TIMING_THREADS")) c.threads = std::atoi(t);
    Agent a(c, 1);
    agent::SequenceBatch b = agent::testing::SyntheticBatch(c, size, size, 1);
    a.Train(b);  // warm-up
    double best = 1e300, total = 0;
    const int reps = size == 32 ? 1 : 2;
    for (int r = 0; r < reps; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      nlohmann::json l = a.Train(b);
      std::cout << "  parts ms: model " << l["ms_model"] << ", actor " << l["ms_actor"] << ", value " << l["ms_value"] << "\n";
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::min(best, s);
      total += s;
    }
    std::cout << "Train " << size << "x" << size << " image 64 K=" << c.flow_steps << ": best " << best << " s, mean " << total / reps
              << " s\n";
  }
}

TEST_CASE("agent: Act refuses an observation of another size or channel count") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  Agent a(c, 1);
  std::vector<uint8_t> img(static_cast<size_t>(128 * 128 * 3), 0);
  agent::ActState s = a.InitialState();
  CHECK_NOTHROW(a.Act({img.data(), c.image_size, c.image_size, c.channels}, &s, false));
  CHECK_THROWS_WITH(a.Act({img.data(), 128, 128, c.channels}, &s, false), Catch::Contains("128x128"));
  CHECK_THROWS_WITH(a.Act({img.data(), c.image_size, c.image_size, c.channels + 1}, &s, false),
                    Catch::Contains("vs the agent's"));
}

TEST_CASE("agent: with action_repeat k, Act decides every k-th call and holds the action in between") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.action_repeat = 3;
  Agent a(c, 1);
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 1, 6, 3);
  agent::ActState s = a.InitialState();
  std::vector<std::vector<float>> acts;
  const size_t frame = static_cast<size_t>(c.image_size) * c.image_size * c.channels;
  for (int t = 0; t < 6; ++t)
    acts.push_back(a.Act({b.images.data() + t * frame, c.image_size, c.image_size, c.channels}, &s, /*explore=*/true));
  CHECK(acts[1] == acts[0]);
  CHECK(acts[2] == acts[0]);
  CHECK(acts[3] != acts[0]);  // a new (sampled) decision
  CHECK(acts[4] == acts[3]);
  CHECK(acts[5] == acts[3]);
}

TEST_CASE("Expert labels on the batch's own states pull the actor toward them", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.actor_lr = 3e-3;
  c.expert_bc_weight = 10.0;
  Agent a(c, 4);
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 9);
  // The expert steers hard left at full throttle everywhere; the batch's own
  // actions (the RSSM's inputs) stay random.
  b.expert_actions.assign(b.actions.size(), 0.0f);
  for (size_t i = 0; i < b.expert_actions.size(); i += 2) b.expert_actions[i] = 0.8f, b.expert_actions[i + 1] = -0.8f;
  const nlohmann::json first_line = a.Train(b);
  const double first = first_line["loss_expert_bc"].get<double>();
  nlohmann::json last_line;
  for (int step = 0; step < 60; ++step) last_line = a.Train(b);
  const double last = last_line["loss_expert_bc"].get<double>();
  INFO("first " << first << " last " << last);
  CHECK(last < first - 0.5);
  // Every row steers hard, so every row counts toward the turn fit, and the
  // mode's steer moves toward the labels' -0.8.
  CHECK(last_line["expert_hard_rows"].get<int>() == static_cast<int>(b.expert_actions.size() / 2));
  INFO("toward " << first_line["expert_steer_toward"] << " -> " << last_line["expert_steer_toward"]);
  CHECK(last_line["expert_steer_toward"].get<double>() > first_line["expert_steer_toward"].get<double>() + 0.2);
  CHECK(last_line["expert_steer_mae"].get<double>() < first_line["expert_steer_mae"].get<double>());
  // Without labels in the batch the term is absent.
  b.expert_actions.clear();
  CHECK_FALSE(a.Train(b).contains("loss_expert_bc"));
}

namespace {
std::vector<float> Flat(nn::Module& module) {
  std::vector<float> out;
  for (auto& [name, p] : module.Parameters()) out.insert(out.end(), p->value.data(), p->value.data() + p->value.numel());
  return out;
}

// A copy that follows `fast` a fraction of the way: how far fast moved from
// the copy's old weights, and the largest deviation of the copy's new weights
// from old + fraction (fast - old).
struct Follow {
  double moved = 0.0, max_error = 0.0;
};
Follow Followed(const std::vector<float>& old_copy, const std::vector<float>& fast, const std::vector<float>& new_copy,
                float fraction) {
  REQUIRE(new_copy.size() == old_copy.size());
  REQUIRE(fast.size() == old_copy.size());
  Follow f;
  for (size_t i = 0; i < old_copy.size(); ++i) {
    f.moved += std::fabs(fast[i] - old_copy[i]);
    const float expected = old_copy[i] + fraction * (fast[i] - old_copy[i]);
    f.max_error = std::max(f.max_error, static_cast<double>(std::fabs(new_copy[i] - expected)));
  }
  return f;
}
}  // namespace

TEST_CASE("A slow critic moves agent.slow_critic of the way toward the critic and is checkpointed", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  {
    Agent plain(c, 1);
    CHECK(&plain.target_critic() == &plain.critic());  // 0: the critic bootstraps itself
  }
  c.slow_critic = 0.25;
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 5);
  Agent a(c, 3);
  REQUIRE(&a.target_critic() != &a.critic());
  const std::vector<float> slow0 = Flat(a.target_critic());
  CHECK(slow0 == Flat(a.critic()));  // starts as a copy
  a.Train(b);
  const std::vector<float> fast1 = Flat(a.critic()), slow1 = Flat(a.target_critic());
  const Follow f = Followed(slow0, fast1, slow1, 0.25f);
  CHECK(f.moved > 0.0);       // the critic was updated ...
  CHECK(f.max_error < 1e-6);  // ... and the slow copy followed a quarter of the way
  CHECK(slow1 != fast1);

  const std::string dir = TempDir("slow_critic");
  a.Save(dir);
  REQUIRE(std::filesystem::exists(dir + "/value_slow.bin"));
  Agent other(c, 99);
  other.Load(dir);
  CHECK(Flat(other.target_critic()) == slow1);
  // A checkpoint written without a slow critic starts it from the critic.
  std::filesystem::remove(dir + "/value_slow.bin");
  Agent fresh(c, 42);
  fresh.Load(dir);
  CHECK(Flat(fresh.target_critic()) == fast1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Two critics train, both move, are checkpointed, and a one-critic checkpoint does not load into two", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.critics = 2;
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 5);
  Agent a(c, 3);
  auto head = [](Agent& agent, const std::string& prefix) {
    std::vector<float> v;
    for (auto& p : agent.critic().Parameters())
      if (p.name.rfind(prefix, 0) == 0) v.insert(v.end(), p.param->value.data(), p.param->value.data() + p.param->value.numel());
    return v;
  };
  const std::vector<float> first0 = head(a, "mlp."), second0 = head(a, "mlp2.");
  REQUIRE(!second0.empty());
  a.Train(b);
  CHECK(head(a, "mlp.") != first0);
  CHECK(head(a, "mlp2.") != second0);
  const std::string dir = TempDir("two_critics");
  a.Save(dir);
  Agent other(c, 99);
  other.Load(dir);
  CHECK(Flat(other.critic()) == Flat(a.critic()));
  agent::AgentConfig one = agent::testing::TinyConfig();
  Agent single(one, 5);
  const std::string dir1 = TempDir("one_critic");
  single.Save(dir1);
  Agent two(c, 6);
  CHECK_THROWS_WITH(two.Load(dir1), Catch::Contains("value.ckpt"));  // the error names the critic's file
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir1);
}

TEST_CASE("An averaged actor follows agent.actor_ema of the way, drives evaluation and is checkpointed", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  {
    Agent plain(c, 1);
    CHECK(&plain.eval_actor() == &plain.actor());  // 0: evaluation drives the actor
  }
  c.actor_ema = 0.25;
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 5);
  Agent a(c, 3);
  REQUIRE(&a.eval_actor() != &a.actor());
  const std::vector<float> ema0 = Flat(a.eval_actor());
  CHECK(ema0 == Flat(a.actor()));  // starts as a copy
  a.Train(b);
  const std::vector<float> fast1 = Flat(a.actor()), ema1 = Flat(a.eval_actor());
  const Follow f = Followed(ema0, fast1, ema1, 0.25f);
  CHECK(f.moved > 0.0);       // the actor was updated ...
  CHECK(f.max_error < 1e-6);  // ... and the average followed a quarter of the way
  for (int i = 0; i < 3; ++i) a.Train(b);

  // Without exploring the agent drives the average: the same checkpoint
  // loaded into an agent without one acts like it only once its actor holds
  // the averaged weights.
  const std::string dir = TempDir("actor_ema");
  a.Save(dir);
  REQUIRE(std::filesystem::exists(dir + "/actor_ema.bin"));
  agent::AgentConfig c0 = c;
  c0.actor_ema = 0.0;
  Agent trained(c0, 7), averaged(c0, 8);
  trained.Load(dir);
  averaged.Load(dir);
  std::vector<nn::NamedParameter> to = averaged.actor().Parameters(), from = a.eval_actor().Parameters();
  for (size_t i = 0; i < to.size(); ++i) to[i].param->value = from[i].param->value;
  const std::vector<uint8_t> img(static_cast<size_t>(c.image_size * c.image_size * c.channels), 90);
  const agent::ImageView view{img.data(), c.image_size, c.image_size, c.channels};
  agent::ActState sa = a.InitialState(), st = trained.InitialState(), sv = averaged.InitialState();
  const std::vector<float> act_a = a.Act(view, &sa, false);
  CHECK(act_a == averaged.Act(view, &sv, false));
  CHECK(act_a != trained.Act(view, &st, false));

  Agent other(c, 99);
  other.Load(dir);
  CHECK(Flat(other.eval_actor()) == Flat(a.eval_actor()));
  // A checkpoint written without the average starts it from the actor.
  std::filesystem::remove(dir + "/actor_ema.bin");
  Agent fresh(c, 42);
  fresh.Load(dir);
  CHECK(Flat(fresh.eval_actor()) == Flat(a.actor()));
  std::filesystem::remove_all(dir);
}

TEST_CASE("The replay value loss trains the critic toward the replay's own returns", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 6, 7);
  for (float& r : b.rewards) r = 4.0f;  // every replayed step pays 4 ...
  c.gamma = 0.0;                         // ... and that is its whole return: G_t = r_t
  c.value_lr = 1e-2;
  Agent plain(c, 5);
  const nlohmann::json l0 = plain.Train(b);
  CHECK_FALSE(l0.contains("loss_value_replay"));
  c.replay_value_scale = 50.0;  // far above the imagined term, so the replay's returns lead
  Agent a(c, 5);
  const nlohmann::json l1 = a.Train(b);
  REQUIRE(l1.contains("loss_value_replay"));
  CHECK(l1["replay_return"].get<double>() == Approx(4.0));
  CHECK(Flat(a.critic()) != Flat(plain.critic()));
  double first_loss = l1["loss_value_replay"].get<double>(), last_loss = first_loss;
  for (int i = 0; i < 30; ++i) last_loss = a.Train(b)["loss_value_replay"].get<double>();
  CHECK(last_loss < 0.5 * first_loss);
}

TEST_CASE("The demo and return value losses train the critic toward returns to go, where they are known", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 6, 7);
  agent::SequenceBatch demos = agent::testing::SyntheticBatch(c, 2, 6, 8);
  demos.returns_to_go.assign(demos.rewards.size(), 30.0f);
  demos.return_valid.assign(demos.rewards.size(), 1);
  demos.returns_to_go[0] = 1e6f;  // a row without a known return is no target
  demos.return_valid[0] = 0;
  c.value_lr = 1e-2;
  Agent plain(c, 5);
  CHECK_FALSE(plain.Train(b, &demos).contains("loss_value_demo"));  // demo_value_scale 0: off
  c.demo_value_scale = 50.0;
  Agent a(c, 5);
  const nlohmann::json l1 = a.Train(b, &demos);
  REQUIRE(l1.contains("loss_value_demo"));
  CHECK(l1["demo_return"].get<double>() == Approx(30.0));
  CHECK_FALSE(l1.contains("loss_bc"));  // bc_weight 0: the demos feed the critic alone
  double first_loss = l1["loss_value_demo"].get<double>(), last_loss = first_loss;
  for (int i = 0; i < 30; ++i) last_loss = a.Train(b, &demos)["loss_value_demo"].get<double>();
  CHECK(last_loss < 0.5 * first_loss);
  // Demos without returns to go (none known) add no term.
  agent::SequenceBatch bare = agent::testing::SyntheticBatch(c, 2, 6, 8);
  CHECK_FALSE(a.Train(b, &bare).contains("loss_value_demo"));

  // agent.return_value_scale: the same on the world-model batch's own rows.
  c.demo_value_scale = 0.0;
  c.return_value_scale = 50.0;
  Agent r(c, 5);
  CHECK_FALSE(r.Train(b).contains("loss_value_return"));  // a batch without returns to go
  const nlohmann::json l2 = r.Train(demos);
  REQUIRE(l2.contains("loss_value_return"));
  CHECK(l2["batch_return"].get<double>() == Approx(30.0));
  first_loss = last_loss = l2["loss_value_return"].get<double>();
  for (int i = 0; i < 30; ++i) last_loss = r.Train(demos)["loss_value_return"].get<double>();
  CHECK(last_loss < 0.5 * first_loss);
}

TEST_CASE("The same seed trains the same agent wherever the heap places it", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  c.belief = c.hidden = c.actor_units = c.value_units = c.reward_units = 32;
  c.batch = c.chunk = 8;
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, c.batch, c.chunk, 11);
  // Agents built one after another, each after a block of 16 more bytes
  // (malloc's granule), so their tensors start at every offset within a
  // 64-byte line.
  std::vector<std::unique_ptr<Agent>> agents;
  std::vector<std::vector<float>> pads;
  for (size_t k = 0; k < 4; ++k) {
    pads.emplace_back(4 * k + 1, 0.0f);
    agents.push_back(std::make_unique<Agent>(c, 5));
  }
  std::vector<std::string> losses(agents.size());
  for (int step = 0; step < 3; ++step)
    for (size_t k = 0; k < agents.size(); ++k) {
      nlohmann::json l = agents[k]->Train(b);
      for (const char* timing : {"ms_model", "ms_actor", "ms_value"}) l.erase(timing);
      losses[k] += l.dump();
    }
  for (size_t k = 1; k < agents.size(); ++k) {
    INFO("agent " << k);
    CHECK(losses[k] == losses[0]);
  }
}

TEST_CASE("Imagination starts weigh by their sequence's sample weight", "[agent]") {
  agent::AgentConfig c = agent::testing::TinyConfig();
  agent::SequenceBatch b = agent::testing::SyntheticBatch(c, 2, 4, 3);
  Agent plain(c, 1), weighted(c, 1), zero(c, 1);
  const double value = plain.Train(b)["loss_value"].get<double>();
  b.sample_weight = {2.0f, 2.0f};  // the critic's loss is linear in the start weights
  CHECK(weighted.Train(b)["loss_value"].get<double>() == Approx(2.0 * value).epsilon(1e-3));
  b.sample_weight = {0.0f, 0.0f};  // no start counts: nothing for the critic to fit
  CHECK(zero.Train(b)["loss_value"].get<double>() == 0.0);
}
