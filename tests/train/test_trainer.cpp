// Run configs and the training loop end to end (tiny agent, short run).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <tuple>

#include "egads/common/error.h"
#include "egads/train/trainer.h"

namespace fs = std::filesystem;

namespace {

std::string Source(const std::string& rel) { return std::string(EGADS_SOURCE_DIR) + "/" + rel; }

// A tiny agent and a short schedule: the loop's mechanics, not learning.
egads::RunConfig TinyRun() {
  nlohmann::json j = egads::ReadJsonWithComments(Source("configs/smoke.json"));
  j["env"]["vehicles"] = 30;
  j["agent"] = {{"belief", 16}, {"stoch", 4},        {"hidden", 16},       {"cnn_depth", 4},  {"flow_steps", 1},
                {"flow_hidden", 8}, {"horizon", 3},  {"actor_layers", 1},  {"actor_units", 16},
                {"value_layers", 1}, {"value_units", 16}, {"reward_layers", 1}, {"reward_units", 16},
                {"batch", 2},       {"chunk", 4}};
  j["train"] = {{"total_steps", 300}, {"prefill_steps", 100}, {"train_every", 50},    {"train_iters", 2},
                {"replay_capacity", 2000}, {"eval_every", 300}, {"eval_episodes", 1}, {"checkpoint_every", 150},
                {"preview_every", 100}};
  egads::RunConfig c = egads::RunConfigFromJson(j);
  c.env.net_file = Source("networks/town05/town05.net.xml");
  return c;
}

// 200 steps of config, one checkpoint, no evaluation, in test_data/NAME
// (emptied first); returns that directory.
std::string RunShort(const std::string& name, egads::RunConfig* config) {
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/" + name;
  fs::remove_all(out);
  config->train.total_steps = 200;
  config->train.checkpoint_every = 200;
  config->train.eval_every = 1000;
  egads::Trainer(*config, out, {.resume = false, .quiet = true}).Run();
  return out;
}

std::vector<nlohmann::json> ReadLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// TinyRun in test_data/NAME (emptied first) with uniform random actions
// for its first prefill_steps and `set` applied last; its metrics lines.
std::vector<nlohmann::json> RunRandomActions(const std::string& name, int prefill_steps,
                                             const std::function<void(egads::RunConfig&)>& set) {
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/" + name;
  fs::remove_all(out);
  egads::RunConfig config = TinyRun();
  config.train.prefill_policy = "uniform";
  config.train.prefill_steps = prefill_steps;
  set(config);
  egads::Trainer(config, out, {.resume = false, .quiet = true}).Run();
  return ReadLines(out + "/metrics.jsonl");
}

// The lines of `kind` ("episode", "train", "eval") among metrics lines.
std::vector<nlohmann::json> LinesOfKind(const std::vector<nlohmann::json>& lines, const std::string& kind) {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json& l : lines)
    if (l["kind"] == kind) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("run config: every bundled config loads and round-trips through config.json") {
  for (const char* name : {"nfrl_sc", "nfrl_sc_labels", "nfrl", "dreamer", "smoke", "nfrl_sc_demo", "nfrl_demo",
                           "bc_demo", "paper/nfrl_sc", "paper/nfrl", "paper/dreamer"}) {
    INFO(name);
    egads::RunConfig c = egads::LoadRunConfig(Source(std::string("configs/") + name + ".json"), {});
    egads::RunConfig back = egads::RunConfigFromJson(c.ToJson());
    CHECK(back.ToJson() == c.ToJson());
  }
  CHECK(egads::LoadRunConfig(Source("configs/dreamer.json"), {}).agent.flow_steps == 0);
  CHECK(egads::LoadRunConfig(Source("configs/nfrl_sc.json"), {}).agent.flow_steps == 2);
  CHECK(egads::LoadRunConfig(Source("configs/paper/nfrl_sc.json"), {}).agent.flow_steps == 5);
  CHECK(egads::LoadRunConfig(Source("configs/paper/nfrl_sc.json"), {}).agent.belief == 200);
  CHECK(egads::LoadRunConfig(Source("configs/nfrl.json"), {}).train.reward == egads::RewardKind::kF1);
  CHECK(egads::LoadRunConfig(Source("configs/nfrl_sc.json"), {}).train.reward == egads::RewardKind::kF2);
  CHECK(egads::LoadRunConfig(Source("configs/nfrl_sc.json"), {}).agent.expert_bc_weight == 0.0);
  CHECK(egads::LoadRunConfig(Source("configs/nfrl_sc_labels.json"), {}).agent.expert_bc_weight > 0.0);
}

TEST_CASE("run config: --set overrides and bad keys or values are named") {
  const std::string smoke = Source("configs/smoke.json");
  CHECK(egads::LoadRunConfig(smoke, {"agent.batch=4", "env.mode=roundabout"}).agent.batch == 4);
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"agent.batchsize=4"}), Catch::Contains("agent.batchsize"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.reward=f3"}), Catch::Contains("train.reward") && Catch::Contains("f3"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.image_size=60"}), Catch::Contains("env.image_size") && Catch::Contains("60"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.total_steps=-5"}), Catch::Contains("train.total_steps"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"agent.image_size=64"}), Catch::Contains("agent.image_size"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.mode=loop"}), Catch::Contains("env.mode") && Catch::Contains("loop"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"nodot=1"}), Catch::Contains("--set"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.vehicles=\"many\""}), Catch::Contains("env.vehicles"));
  // No silent conversions: a fraction is not a step count, true is not a vehicle count, 1e10 does not fit.
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.total_steps=2.7"}),
                    Catch::Contains("train.total_steps") && Catch::Contains("2.7") && Catch::Contains("integer"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.vehicles=true"}), Catch::Contains("env.vehicles") && Catch::Contains("true"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.vehicles=10000000000"}),
                    Catch::Contains("env.vehicles") && Catch::Contains("10000000000"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"seed=-1"}), Catch::Contains("seed") && Catch::Contains("-1"));
  CHECK(egads::LoadRunConfig(smoke, {"seed=7"}).seed == 7u);
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"seed.x=1"}), Catch::Contains("seed.x=1"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.prefill_policy=wild"}), Catch::Contains("train.prefill_policy"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.obs=radar"}), Catch::Contains("env.obs") && Catch::Contains("radar"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.explore_noise=-0.5"}), Catch::Contains("train.explore_noise"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.explore_noise_time_s=0.01"}),
                    Catch::Contains("train.explore_noise_time_s") && Catch::Contains("0.01"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.lane_centre_weight=-1"}), Catch::Contains("train.lane_centre_weight"));
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"train.steer_cost_weight=-0.5"}),
                    Catch::Contains("train.steer_cost_weight") && Catch::Contains("-0.5"));
  CHECK(egads::LoadRunConfig(smoke, {"train.steer_cost_weight=0.25"}).train.steer_cost_weight == 0.25);
  CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {"env.max_lateral_offset_m=-2"}), Catch::Contains("env.max_lateral_offset_m"));
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  fs::create_directories(dir);
  std::ofstream(dir + "/broken_config.json") << "{ \"env\": { \"mode\": } }";
  CHECK_THROWS_WITH(egads::LoadRunConfig(dir + "/broken_config.json", {}), Catch::Contains("broken_config.json"));
  CHECK_THROWS_AS(egads::LoadRunConfig(dir + "/no_such_config.json", {}), egads::IoError);
}

TEST_CASE("run config: the training reward adds the lane terms and reweighs f1's steering terms") {
  egads::RewardTerms r;
  r.f1 = 2.0, r.f2 = 3.0, r.r_lane = -0.5, r.r_o = -1.0, r.steer_sq = 0.04, r.r_lat = -2.0;
  CHECK(egads::SteeringCost(r) == Approx(-5.0 * 0.04 + 0.2 * -2.0));
  egads::TrainSchedule t;  // f2 + 2 r_lane + 1 r_o, steering as in f2
  CHECK(egads::TrainingReward(r, t) == Approx(3.0 - 1.0 - 1.0));
  t.steer_cost_weight = 0.0;  // f2 without its steering terms
  CHECK(egads::TrainingReward(r, t) == Approx(3.0 - 1.0 - 1.0 + 0.6));
  t.steer_cost_weight = 3.0;
  CHECK(egads::TrainingReward(r, t) == Approx(3.0 - 1.0 - 1.0 - 1.2));
  t.reward = egads::RewardKind::kF1;
  CHECK(egads::TrainingReward(r, t) == Approx(2.0 - 1.0 - 1.0 - 1.2));
}

TEST_CASE("run config: a learning rate falls linearly to its train.*_lr_end fraction at total_steps") {
  egads::TrainSchedule t;
  t.total_steps = 20000;
  CHECK(egads::ScheduledLearningRate(3e-4, t.actor_lr_end, t, 10000) == Approx(3e-4));  // 1: constant
  CHECK(egads::ScheduledLearningRate(3e-4, 0.1, t, 0) == Approx(3e-4));
  CHECK(egads::ScheduledLearningRate(3e-4, 0.1, t, 10000) == Approx(3e-4 * 0.55));
  CHECK(egads::ScheduledLearningRate(3e-4, 0.1, t, 20000) == Approx(3e-5));
  CHECK(egads::ScheduledLearningRate(3e-4, 0.1, t, 30000) == Approx(3e-5));  // past the end it stays there
  const std::string smoke = std::string(EGADS_SOURCE_DIR) + "/configs/smoke.json";
  const auto loaded = egads::LoadRunConfig(smoke, {"train.actor_lr_end=0.25", "train.model_lr_end=0.5", "train.value_lr_end=0"});
  CHECK(loaded.train.actor_lr_end == 0.25);
  CHECK(loaded.train.model_lr_end == 0.5);
  CHECK(loaded.train.value_lr_end == 0);
  for (const char* key : {"train.actor_lr_end", "train.model_lr_end", "train.value_lr_end"})
    CHECK_THROWS_WITH(egads::LoadRunConfig(smoke, {std::string(key) + "=1.5"}),
                      Catch::Contains(key) && Catch::Contains("1.5"));
}

TEST_CASE("trainer: a short run logs every kind of line, checkpoints, and --resume continues the step count") {
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/tiny_run";
  fs::remove_all(out);
  egads::RunConfig config = TinyRun();
  config.train.actor_lr_end = 0.5;
  config.train.model_lr_end = 0.25;
  config.train.value_lr_end = 0.75;
  {
    egads::Trainer trainer(config, out, {.resume = false, .quiet = true});
    trainer.Run();
    CHECK(trainer.env_steps() == 300);  // on the step, not at the end of the episode
  }
  REQUIRE(fs::exists(out + "/config.json"));
  REQUIRE(fs::exists(out + "/checkpoint/state.json"));
  REQUIRE(fs::exists(out + "/checkpoint/agent"));
  CHECK_FALSE(fs::exists(out + "/checkpoint.tmp"));
  std::vector<nlohmann::json> lines = ReadLines(out + "/metrics.jsonl");
  std::map<std::string, int> kinds;
  int64_t last_steps = 0;
  for (const auto& l : lines) {
    kinds[l["kind"]]++;
    for (const char* key : {"env_steps", "episodes", "wall_s"}) CHECK(l.contains(key));
    CHECK(l["env_steps"].get<int64_t>() >= last_steps);
    last_steps = l["env_steps"];
    if (l["kind"] == "train")
      for (const char* key : {"loss_model", "loss_actor", "loss_value", "kl", "loss_cont", "reward_rmse",
                              "cont_acc_nonterminal", "action_edge_0", "action_edge_1", "action_hist_1",
                              "actor_std_0", "imag_return0", "imag_discount", "actor_lr"})
        CHECK(l.contains(key));
    if (l["kind"] == "train") {
      // The schedules at the step the line was written at, which is the step its updates ran at.
      const auto steps = l["env_steps"].get<int64_t>();
      const auto& a = config.agent;
      const auto& t = config.train;
      for (const auto& [key, lr, end] : {std::tuple{"model_lr", a.model_lr, t.model_lr_end},
                                         std::tuple{"actor_lr", a.actor_lr, t.actor_lr_end},
                                         std::tuple{"value_lr", a.value_lr, t.value_lr_end}}) {
        REQUIRE(l.contains(key));
        CHECK(l[key].get<double>() == Approx(egads::ScheduledLearningRate(lr, end, t, steps)));
        CHECK(l[key].get<double>() < lr);
      }
    }
    if (l["kind"] == "episode" || l["kind"] == "eval")
      for (const char* key : {"return_train", "return_f1", "return_f2", "reward_terms", "distance_m", "collided", "off_road"}) CHECK(l.contains(key));
  }
  CHECK(kinds["episode"] >= 1);
  CHECK(kinds["train"] >= 1);
  {
    // Every finished episode stored its final observation as an extra step,
    // marked terminal unless the step limit cut it.
    egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2);
    replay.Load(out + "/checkpoint/replay.bin");
    CHECK(replay.size() == last_steps + kinds["episode"]);
    std::mt19937_64 rng(3);
    egads::agent::SequenceBatch b = replay.Sample(1, static_cast<int>(replay.size()), rng);  // all of it, in order
    int terminal = 0, ended = 0;
    for (const auto& l : lines)
      if (l["kind"] == "episode") ended += l["termination"] != "max_steps" && l["termination"] != "none" ? 1 : 0;
    for (uint8_t t : b.terminal) terminal += t;
    CHECK(terminal == ended);
    for (size_t i = 0; i + 1 < b.terminal.size(); ++i)
      if (b.terminal[i]) CHECK(b.first[i + 1] == 1);  // a terminal state is followed by a new episode
    for (size_t i = 0; i < b.terminal.size(); ++i)
      if (b.terminal[i]) CHECK(b.rewards[i] == 0.0f);  // the final observation's own step carries no reward
  }
  CHECK(kinds["eval"] >= 1);

  // A second session must refuse to overwrite the run unless resuming.
  CHECK_THROWS_WITH(egads::Trainer(config, out, {.resume = false, .quiet = true}), Catch::Contains("--resume"));
  egads::RunConfig resumed = egads::LoadRunDirConfig(out);
  CHECK(resumed.env.net_file == config.env.net_file);
  resumed.train.total_steps = last_steps + 150;
  {
    egads::Trainer trainer(resumed, out, {.resume = true, .quiet = true});
    CHECK(trainer.env_steps() == last_steps);  // starts at the checkpoint's count
    trainer.Run();
    CHECK(trainer.env_steps() == last_steps + 150);
  }
  std::vector<nlohmann::json> after = ReadLines(out + "/metrics.jsonl");
  CHECK(after.size() > lines.size());
  CHECK(after.back()["env_steps"].get<int64_t>() >= last_steps + 150);
}

TEST_CASE("trainer: resume recovers from whatever a kill leaves, cuts metrics back, and the run dir is locked") {
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/crash_run";
  fs::remove_all(out);
  egads::RunConfig config = TinyRun();
  config.train.total_steps = 150;
  config.train.checkpoint_every = 100;
  int64_t saved_steps = 0;
  {
    egads::Trainer trainer(config, out, {.resume = false, .quiet = true});
    // A second trainer on the same directory is refused while the first holds it.
    CHECK_THROWS_WITH(egads::Trainer(config, out, {.resume = true, .quiet = true}),
                      Catch::Contains("--out") && Catch::Contains("no other egads train"));
    trainer.Run();
    saved_steps = trainer.env_steps();
  }
  REQUIRE(fs::is_symlink(out + "/checkpoint"));
  const std::string slot = fs::read_symlink(out + "/checkpoint").string();
  CHECK(slot.rfind("checkpoint-", 0) == 0);
  const std::vector<nlohmann::json> logged = ReadLines(out + "/metrics.jsonl");

  auto resume_and_check = [&](const std::string& what) {
    INFO(what);
    egads::RunConfig again = egads::LoadRunDirConfig(out);
    again.train.total_steps = saved_steps;  // nothing more to do: only the recovery is tested
    egads::Trainer trainer(again, out, {.resume = true, .quiet = true});
    CHECK(trainer.env_steps() == saved_steps);
    CHECK(fs::is_symlink(out + "/checkpoint"));
  };
  // (1) Killed after the new slot was renamed but before the link moved to it:
  //     here, the link is gone altogether.
  fs::remove(out + "/checkpoint");
  resume_and_check("no link");
  // (2) A half-written save is ignored and removed.
  fs::create_directories(out + "/checkpoint-999999999.tmp/agent");
  resume_and_check("half-written save");
  CHECK_FALSE(fs::exists(out + "/checkpoint-999999999.tmp"));
  // (3) The earlier layout, killed between its two renames: checkpoint.old/
  //     and checkpoint.tmp/ (both complete), no checkpoint/.
  {
    const std::string target = out + "/" + fs::read_symlink(out + "/checkpoint").string();
    fs::remove(out + "/checkpoint");
    fs::copy(target, out + "/checkpoint.old", fs::copy_options::recursive);
    fs::rename(target, out + "/checkpoint.tmp");
    resume_and_check("legacy pair");
    CHECK_FALSE(fs::exists(out + "/checkpoint.old"));
    CHECK_FALSE(fs::exists(out + "/checkpoint.tmp"));
  }
  // (4) Lines logged after the checkpoint are cut on resume: one history, no step twice.
  {
    std::ofstream(out + "/metrics.jsonl", std::ios::app) << "{\"kind\": \"episode\", \"env_steps\": 999999}\n";
    resume_and_check("extra metrics lines");
    const std::vector<nlohmann::json> after = ReadLines(out + "/metrics.jsonl");
    CHECK(after.size() == logged.size());
    CHECK(after.back()["env_steps"].get<int64_t>() <= saved_steps);
  }
  // A new run into a directory that holds only a recoverable checkpoint is still refused.
  fs::remove(out + "/checkpoint");
  CHECK_THROWS_WITH(egads::Trainer(config, out, {.resume = false, .quiet = true}), Catch::Contains("--resume"));
}

TEST_CASE("trainer: the best evaluation round's agent is kept as RUN/best, and resume returns to the one the checkpoint knows") {
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/best_run";
  fs::remove_all(out);
  egads::RunConfig config = TinyRun();
  config.train.total_steps = 400;
  config.train.eval_every = 100;
  config.train.checkpoint_every = 400;
  config.env.termination.max_steps = 40;  // rounds come after an episode: short ones, a round every 100 steps
  egads::Trainer(config, out, {.resume = false, .quiet = true}).Run();
  // The round with the highest score (the first of equals) is the one kept.
  double best_score = -1.0;
  int64_t best_step = -1;
  int rounds = 0;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl")) {
    if (l["kind"] != "eval" || !l.contains("summary")) continue;
    ++rounds;
    const double score = egads::SafeDrivingScore(egads::Summary::FromJson(l["summary"]));
    if (score > best_score) best_score = score, best_step = l["env_steps"].get<int64_t>();
  }
  REQUIRE(rounds >= 4);
  REQUIRE(fs::is_symlink(out + "/best"));
  const nlohmann::json state = egads::ReadJsonWithComments(out + "/best/state.json");
  CHECK(state["env_steps"].get<int64_t>() == best_step);
  CHECK(state["safe_driving_score"].get<double>() == Approx(best_score));
  auto best_slots = [&] {
    int slots = 0;
    for (const auto& e : fs::directory_iterator(out)) slots += e.path().filename().string().rfind("best-", 0) == 0 ? 1 : 0;
    return slots;
  };
  CHECK(best_slots() == 1);
  const egads::RunConfig loaded = egads::LoadRunDirConfig(out);
  CHECK(egads::LoadRunAgent(out, loaded, "best") != nullptr);
  CHECK_THAT(egads::DescribeBest(out), Catch::Contains("step " + std::to_string(best_step)));

  // A best written after the last checkpoint (a kill before the next one)
  // belongs to rounds the resumed run does again: resume drops it and points
  // RUN/best back at the one the checkpoint recorded.
  const std::string kept = fs::read_symlink(out + "/best").string();
  fs::copy(out + "/" + kept, out + "/best-000999999", fs::copy_options::recursive);
  fs::remove(out + "/best");
  fs::create_directory_symlink("best-000999999", out + "/best");
  {
    egads::RunConfig again = loaded;
    again.train.total_steps = 400;
    egads::Trainer trainer(again, out, {.resume = true, .quiet = true});
  }
  CHECK(fs::read_symlink(out + "/best").string() == kept);
  CHECK_FALSE(fs::exists(out + "/best-000999999"));

  // Later rounds replace it only when they score higher (here: a recorded
  // score above every possible one, then below every one).
  auto resume_with_best_score = [&](double score, int64_t steps) {
    nlohmann::json s = egads::ReadJsonWithComments(out + "/checkpoint/state.json");
    s["best_score"] = score;
    std::ofstream(out + "/checkpoint/state.json") << s.dump();
    egads::RunConfig again = loaded;
    again.train.total_steps = steps;
    egads::Trainer(again, out, {.resume = true, .quiet = true}).Run();
    return egads::ReadJsonWithComments(out + "/best/state.json")["env_steps"].get<int64_t>();
  };
  CHECK(resume_with_best_score(1e9, 500) == best_step);
  CHECK(resume_with_best_score(-1.0, 600) > 500);
  CHECK(best_slots() == 1);
  // A run without one says what is missing.
  CHECK_THROWS_WITH(egads::LoadRunAgent(out + "/nowhere", loaded, "best"), Catch::Contains("best checkpoint"));
}

TEST_CASE("trainer: a SUMO failure mid-episode ends that episode, SUMO restarts and the run goes on") {
  // The 150th SUMO step of this process fails once (see sim/sumo_session.h).
  setenv("EGADS_FAULT_SIM_STEP", "150", 1);
  const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/sim_error_run";
  fs::remove_all(out);
  egads::RunConfig config = TinyRun();
  config.train.eval_every = 1000;  // no evaluation: the fault is the training's
  egads::Trainer trainer(config, out, {.resume = false, .quiet = true});
  trainer.Run();
  CHECK(trainer.env_steps() == 300);
  int sim_errors = 0, episodes_after = 0;
  int64_t last_train_count = -1;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl")) {
    if (l["kind"] == "sim_error") {
      ++sim_errors;
      CHECK_THAT(l["error"].get<std::string>(), Catch::Contains("injected fault"));
      CHECK(l["during"] == "step");
    }
    if (l["kind"] == "episode" && sim_errors > 0) ++episodes_after;
    if (l["kind"] == "train") last_train_count = l["sim_errors"];
  }
  CHECK(sim_errors == 1);
  CHECK(episodes_after >= 1);  // episodes finish normally after the restart
  CHECK(last_train_count == 1);
  CHECK(egads::ReadJsonWithComments(out + "/checkpoint/state.json")["sim_errors"] == 1);
}

TEST_CASE("trainer: train.explore_noise holds the policy's training actions away from it for a while") {
  // The share of policy steps whose steer sits beyond 0.9, and how often the
  // steer's sign flips between steps, with and without the noise.
  auto steer_stats = [](double noise) {
    const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/explore_" + std::to_string(noise);
    fs::remove_all(out);
    egads::RunConfig config = TinyRun();
    config.train.total_steps = 250;
    config.train.prefill_steps = 50;
    config.train.train_iters = 1;
    config.train.checkpoint_every = 250;
    config.train.eval_every = 1000;
    config.train.explore_noise = noise;
    egads::Trainer(config, out, {.resume = false, .quiet = true}).Run();
    egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2);
    replay.Load(out + "/checkpoint/replay.bin");
    std::mt19937_64 rng(3);
    egads::agent::SequenceBatch b = replay.Sample(1, static_cast<int>(replay.size()), rng);  // all of it, in order
    int wide = 0, flips = 0, n = 0;
    for (int64_t t = 60; t + 1 < replay.size(); ++t) {
      const float s0 = b.actions[static_cast<size_t>(2 * t + 1)], s1 = b.actions[static_cast<size_t>(2 * t + 3)];
      wide += std::abs(s0) > 0.9f;
      flips += (s0 > 0) != (s1 > 0);
      ++n;
    }
    return std::pair<double, double>{static_cast<double>(wide) / n, static_cast<double>(flips) / n};
  };
  const auto [wide_quiet, flips_quiet] = steer_stats(0.0);
  const auto [wide_noisy, flips_noisy] = steer_stats(2.0);
  INFO("beyond 0.9: " << wide_quiet << " -> " << wide_noisy << "; sign flips per step: " << flips_quiet << " -> " << flips_noisy);
  CHECK(wide_noisy > wide_quiet + 0.1);
  CHECK(flips_noisy < flips_quiet);  // correlated over ~1 s: fewer flips, not more
}

TEST_CASE("trainer: with agent.action_repeat 2 the replay holds one step per decision") {
  auto replay_steps = [](int repeat) {
    const std::string out = std::string(EGADS_BINARY_DIR) + "/test_data/repeat_" + std::to_string(repeat);
    fs::remove_all(out);
    egads::RunConfig config = TinyRun();
    config.agent.action_repeat = repeat;
    config.train.total_steps = 200;
    config.train.prefill_steps = 100;
    config.train.train_iters = 1;
    config.train.checkpoint_every = 200;
    config.train.eval_every = 1000;
    egads::Trainer(config, out, {.resume = false, .quiet = true}).Run();
    egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2);
    replay.Load(out + "/checkpoint/replay.bin");
    return replay.size();
  };
  const int64_t every_step = replay_steps(1), held = replay_steps(2);
  INFO("replay steps: repeat 1 " << every_step << ", repeat 2 " << held);
  CHECK(every_step >= 200);  // 200 env steps plus one terminal row per ended episode
  CHECK(held >= 100);
  CHECK(held < every_step * 6 / 10);
}

TEST_CASE("trainer: train.train_out_of_lane_m lengthens the training episodes' leash") {
  auto first_episodes = [](double leash) {
    const std::vector<nlohmann::json> episodes = LinesOfKind(
        RunRandomActions("leash_" + std::to_string(static_cast<int>(leash)), 300,
                         [&](egads::RunConfig& config) {
                           config.train.eval_every = 1000;
                           config.env.termination.max_out_of_lane_distance_m = 1.0;  // random driving passes that soon
                           config.train.train_out_of_lane_m = leash;
                         }),
        "episode");
    REQUIRE(!episodes.empty());
    return episodes;
  };
  const std::vector<nlohmann::json> standard = first_episodes(0.0), leashed = first_episodes(100000.0);
  INFO(standard[0].dump() << "\n" << leashed[0].dump());
  REQUIRE(standard[0]["termination"] == "out_of_lane");
  CHECK(leashed[0]["steps"].get<int>() > standard[0]["steps"].get<int>());
  for (const nlohmann::json& e : leashed) CHECK(e["termination"] != "out_of_lane");
}

TEST_CASE("trainer: train.train_max_offset_m ends training episodes at an offset, not evaluation ones") {
  auto run = [](double max_offset) {
    return RunRandomActions("max_offset_" + std::to_string(static_cast<int>(max_offset * 10)), 300,
                            [&](egads::RunConfig& config) {
                              config.train.eval_every = 300;
                              config.train.eval_episodes = 1;
                              config.env.termination.max_out_of_lane_distance_m = 100000.0;  // the distance rule never ends them
                              config.train.train_max_offset_m = max_offset;
                            });
  };
  int out_of_lane = 0, episodes = 0;
  for (const nlohmann::json& l : run(2.5)) {
    if (l["kind"] == "episode") ++episodes, out_of_lane += l["termination"] == "out_of_lane";
    if (l["kind"] == "eval") CHECK(l["termination"] != "out_of_lane");  // evaluation keeps the env's rule
  }
  INFO(episodes << " training episodes, " << out_of_lane << " out of lane");
  CHECK(out_of_lane > 0);
  for (const nlohmann::json& l : run(0.0))
    if (l["kind"] == "episode") CHECK(l["termination"] != "out_of_lane");
}

TEST_CASE("trainer: with agent.route_points the replay holds the route ahead and train lines its error") {
  egads::RunConfig config = TinyRun();
  config.agent.route_points = 2;
  const std::string out = RunShort("route_head", &config);
  int train_lines = 0;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl"))
    if (l["kind"] == "train") {
      ++train_lines;
      REQUIRE(l.contains("route_rmse_m"));
      CHECK(std::isfinite(l["route_rmse_m"].get<double>()));
      CHECK(l["loss_route"].get<double>() > 0.0);
    }
  CHECK(train_lines > 0);
  egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2, /*route_dim=*/4);
  replay.Load(out + "/checkpoint/replay.bin");
  std::mt19937_64 rng(1);
  const egads::agent::SequenceBatch b = replay.Sample(8, 4, rng);
  // Point k lies k x 5 m along the route: the second is farther than the
  // first, and both within 5 k m plus the ego's distance from the route.
  for (size_t o = 0; o < b.route_valid.size(); ++o) {
    const double d1 = std::hypot(b.route[o * 4], b.route[o * 4 + 1]);
    const double d2 = std::hypot(b.route[o * 4 + 2], b.route[o * 4 + 3]);
    CHECK(d1 < 5.0 + 12.0);
    CHECK(d2 < 10.0 + 12.0);
    CHECK(std::abs(d2 - d1) <= 5.0 + 1e-3);  // consecutive points are 5 m apart along the route
  }
}

TEST_CASE("trainer: with agent.expert_bc_weight the replay holds the route follower's actions") {
  egads::RunConfig config = TinyRun();
  config.agent.expert_bc_weight = 1.0;
  const std::string out = RunShort("expert_bc", &config);
  int train_lines = 0;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl"))
    if (l["kind"] == "train") {
      ++train_lines;
      CHECK(l.contains("loss_expert_bc"));
    }
  CHECK(train_lines > 0);
  egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2, 0, /*expert_labels=*/true);
  replay.Load(out + "/checkpoint/replay.bin");
  std::mt19937_64 rng(1);
  const egads::agent::SequenceBatch b = replay.Sample(8, 4, rng);
  // The follower's labels are actions in the box, and not the random
  // prefill actions the batch was driven with.
  double differ = 0.0;
  for (size_t i = 0; i < b.expert_actions.size(); ++i) {
    CHECK(std::abs(b.expert_actions[i]) <= 1.0f);
    differ += std::abs(b.expert_actions[i] - b.actions[i]);
  }
  CHECK(differ > 0.1 * b.actions.size());
}

TEST_CASE("trainer: with train.follower_turns the route follower drives and the replay stores its actions") {
  egads::RunConfig config = TinyRun();
  config.agent.expert_bc_weight = 1.0;  // labels to compare the stored actions with
  config.train.follower_turns = 1.0;
  config.train.follower_turn_deg = 0.0;  // every step after the prefill: the follower drives
  config.train.prefill_steps = 0;        // an episode begun in the prefill keeps the policy
  const std::string out = RunShort("follower_turns", &config);
  int follower_steps = 0;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl"))
    if (l["kind"] == "episode") {
      REQUIRE(l.contains("follower_steps"));
      follower_steps += l["follower_steps"].get<int>();
    }
  CHECK(follower_steps > 0);
  CHECK(follower_steps <= 200);
  // Where the follower drove, the stored action is its label.
  egads::agent::ReplayBuffer replay(config.train.replay_capacity, 64, 64, 3, 2, 0, /*expert_labels=*/true);
  replay.Load(out + "/checkpoint/replay.bin");
  std::mt19937_64 rng(1);
  const egads::agent::SequenceBatch b = replay.Sample(16, 4, rng);
  int same = 0;
  for (size_t i = 0; i + 1 < b.actions.size(); i += 2)
    same += b.actions[i] == b.expert_actions[i] && b.actions[i + 1] == b.expert_actions[i + 1] ? 1 : 0;
  CHECK(same > 0);
  // Off by default: the episode lines carry no follower_steps.
  egads::RunConfig plain = TinyRun();
  for (const nlohmann::json& l : ReadLines(RunShort("follower_turns_off", &plain) + "/metrics.jsonl"))
    if (l["kind"] == "episode") CHECK_FALSE(l.contains("follower_steps"));
}

TEST_CASE("trainer: train.mirror_fraction trains on mirrored batches and is refused out of [0, 1]") {
  egads::RunConfig config = TinyRun();
  config.train.mirror_fraction = 1.0;
  config.env.obs.speed_gauge_mps = 16.0;
  const std::string out = RunShort("mirror", &config);
  int train_lines = 0;
  for (const nlohmann::json& l : ReadLines(out + "/metrics.jsonl"))
    if (l["kind"] == "train") {
      ++train_lines;
      CHECK(std::isfinite(l["loss_model"].get<double>()));
    }
  CHECK(train_lines > 0);
  nlohmann::json j = config.ToJson();
  j["train"]["mirror_fraction"] = 1.5;
  CHECK_THROWS_WITH(egads::RunConfigFromJson(j), Catch::Contains("train.mirror_fraction"));
}

TEST_CASE("trainer: train.out_of_lane_end_penalty costs the step that ends an episode out of lane, and only it") {
  // Random actions throughout (the prefill covers the run), so both runs
  // drive the same episodes and only the training reward differs.
  auto episodes = [](double penalty) {
    return LinesOfKind(RunRandomActions("end_penalty_" + std::to_string(static_cast<int>(penalty)), 400,
                                        [&](egads::RunConfig& config) {
                                          config.train.total_steps = 300;
                                          config.train.eval_every = 1000;
                                          config.train.out_of_lane_end_penalty = penalty;
                                          // random driving soon leaves the lane for good
                                          config.env.termination.max_out_of_lane_distance_m = 1.0;
                                        }),
                       "episode");
  };
  const std::vector<nlohmann::json> plain = episodes(0.0), costly = episodes(50.0);
  REQUIRE(plain.size() == costly.size());
  int out_of_lane = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    INFO(plain[i].dump());
    REQUIRE(plain[i]["termination"] == costly[i]["termination"]);
    const bool left = plain[i]["termination"] == "out_of_lane";
    out_of_lane += left;
    CHECK(costly[i]["return_train"].get<double>() ==
          Approx(plain[i]["return_train"].get<double>() - (left ? 50.0 : 0.0)).margin(1e-3));
    CHECK(costly[i]["return_f2"].get<double>() == Approx(plain[i]["return_f2"].get<double>()).margin(1e-6));
  }
  CHECK(out_of_lane > 0);
  nlohmann::json j = TinyRun().ToJson();
  j["train"]["out_of_lane_end_penalty"] = -1;
  CHECK_THROWS_WITH(egads::RunConfigFromJson(j), Catch::Contains("train.out_of_lane_end_penalty"));
}

TEST_CASE("Evaluation names networks uniquely: a shared file name gets its folder, a repeat its number") {
  using V = std::vector<std::string>;
  CHECK(egads::UniqueNetNames({"networks/town03/town03.net.xml", "networks/town04/town04.net.xml"}) == V{"town03", "town04"});
  CHECK(egads::UniqueNetNames({"/usr/share/sumo/tools/game/DRT/osm.net.xml", "networks/town05/town05.net.xml",
                        "/usr/share/sumo/tools/game/A10KW/osm.net.xml"}) == V{"DRT-osm", "town05", "A10KW-osm"});
  CHECK(egads::UniqueNetNames({"a/x.net.xml", "a/x.net.xml", "x.net.xml"}) == V{"a-x", "a-x-2", "x"});
}
