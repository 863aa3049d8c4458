// Training with demonstrations: the demo replay, the pretraining on it, the
// BC-augmented actor loss and the BC-only mode, on a demo set recorded and
// converted from a real SUMO expert drive.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "egads/common/error.h"
#include "egads/demo/convert.h"
#include "egads/demo/record.h"
#include "egads/train/demo_replay.h"
#include "egads/train/trainer.h"

namespace fs = std::filesystem;

namespace {

std::string Source(const std::string& rel) { return std::string(EGADS_SOURCE_DIR) + "/" + rel; }

egads::RunConfig TinyDemoRun(const std::string& demos) {
  nlohmann::json j = egads::ReadJsonWithComments(Source("configs/smoke.json"));
  j["env"]["vehicles"] = 30;
  j["agent"] = {{"belief", 16},      {"stoch", 4},         {"hidden", 16},       {"cnn_depth", 4},
                {"flow_steps", 1},   {"flow_hidden", 8},   {"horizon", 3},       {"actor_layers", 1},
                {"actor_units", 16}, {"value_layers", 1},  {"value_units", 16},  {"reward_layers", 1},
                {"reward_units", 16}, {"batch", 4},        {"chunk", 4},         {"bc_weight", 1.5}};
  j["train"] = {{"total_steps", 200}, {"prefill_steps", 100}, {"train_every", 50},  {"train_iters", 2},
                {"replay_capacity", 2000}, {"eval_every", 200}, {"eval_episodes", 1}, {"checkpoint_every", 200},
                {"preview_every", 1000},  {"demos", {demos}},  {"demo_model_updates", 3}, {"demo_bc_updates", 4},
                {"demo_fraction", 0.5}};
  egads::RunConfig c = egads::RunConfigFromJson(j);
  c.env.net_file = Source("networks/town05/town05.net.xml");
  return c;
}

// One expert episode of town05, converted for the run's observation.
std::string MakeDemos(const std::string& dir, const egads::RunConfig& run) {
  egads::demo::RecordOptions r;
  r.env = run.env;
  r.episodes = 1;
  r.out_dir = dir + "/rec";
  egads::demo::RecordDemos(r);
  egads::demo::ConvertOptions c;
  c.env = run.env;
  c.sources = egads::demo::SourcesFromRecordDir(r.out_dir);
  c.out = dir + "/demos.h5";
  egads::demo::ConvertFcd(c);
  return c.out;
}

std::vector<nlohmann::json> Lines(const std::string& path, const std::string& kind) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (j.value("kind", "") == kind) out.push_back(j);
  }
  return out;
}

std::string FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("egads_demo_train_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace

TEST_CASE("train --demos: pretraining, demo rows in the batches and the BC term reach the agent") {
  const std::string dir = FreshDir("nfrl");
  const std::string demos = MakeDemos(dir, TinyDemoRun(""));
  egads::RunConfig run = TinyDemoRun(demos);

  egads::DemoReplay replay = egads::LoadDemoReplay({demos}, run);
  // One recorded drive; the converter splits it where the expert changed
  // lanes in one step.
  CHECK(replay.episodes >= 1);
  CHECK(replay.buffer->size() == replay.steps + replay.episodes);  // N steps and the final observation, per episode
  // The demo replay tracks returns to go: G_k = r_k + gamma G_{k+1} along
  // each terminated episode, 0 past its end; none on final observations.
  REQUIRE(replay.buffer->tracks_returns());
  {
    std::mt19937_64 rng(3);
    const int64_t n = replay.buffer->size();
    const egads::agent::SequenceBatch all = replay.buffer->Sample(1, static_cast<int>(n), rng);  // the whole set
    int valid = 0;
    for (int64_t k = 0; k < n; ++k) {
      const size_t i = static_cast<size_t>(k);
      if (!all.return_valid[i]) continue;
      ++valid;
      CHECK_FALSE((k + 1 == n || all.first[i + 1]));  // the next row is this episode's (its final observation at the end)
      const double next = all.return_valid[i + 1] ? all.returns_to_go[i + 1] : 0.0;
      CHECK(all.returns_to_go[i] == Approx(all.rewards[i] + run.agent.gamma * next).margin(1e-3));
    }
    CHECK(valid > 0);  // the expert reached its destination
  }
  run.agent.demo_value_scale = 1.0;    // the critic also learns the expert's returns ...
  run.agent.return_value_scale = 1.0;  // ... and those of every batch row whose episode ended

  {
    egads::Trainer trainer(run, dir + "/run", {.quiet = true});
    trainer.Run();
  }
  auto pre = Lines(dir + "/run/metrics.jsonl", "demo_pretrain");
  REQUIRE(pre.size() == 1);
  CHECK(pre[0]["model_updates"] == 3);
  CHECK(pre[0]["bc_updates"] == 4);
  CHECK(pre[0]["bc"].contains("loss_bc"));
  auto train = Lines(dir + "/run/metrics.jsonl", "train");
  REQUIRE_FALSE(train.empty());
  CHECK(train.back().contains("loss_bc"));
  CHECK(train.back().contains("imag_return"));
  CHECK(train.back().contains("loss_value_demo"));
  CHECK(train.back().contains("loss_value_return"));

  // Resuming does not pretrain again.
  run.train.total_steps = 300;
  {
    egads::Trainer trainer(run, dir + "/run", {.resume = true, .quiet = true});
    trainer.Run();
  }
  CHECK(Lines(dir + "/run/metrics.jsonl", "demo_pretrain").size() == 1);
  fs::remove_all(dir);
}

TEST_CASE("train --demos with train.bc_only: the actor learns by cloning alone") {
  const std::string dir = FreshDir("bc");
  egads::RunConfig run = TinyDemoRun(MakeDemos(dir, TinyDemoRun("")));
  run.agent.bc_weight = 0.0;
  run.train.bc_only = true;
  {
    egads::Trainer trainer(run, dir + "/run", {.quiet = true});
    trainer.Run();
  }
  auto train = Lines(dir + "/run/metrics.jsonl", "train");
  REQUIRE_FALSE(train.empty());
  CHECK(train.back().contains("loss_bc"));
  CHECK_FALSE(train.back().contains("imag_return"));  // no imagination
  CHECK(Lines(dir + "/run/metrics.jsonl", "eval").size() >= 1);
  fs::remove_all(dir);
}

TEST_CASE("train: demo settings without demos, and demos of another observation, are errors") {
  const std::string dir = FreshDir("errors");
  egads::RunConfig run = TinyDemoRun("");
  run.train.demos.clear();
  CHECK_THROWS_WITH(egads::Trainer(run, dir + "/a", {.quiet = true}),
                    Catch::Contains("agent.bc_weight") && Catch::Contains("--demos"));
  run.agent.bc_weight = 0.0;
  run.train.bc_only = true;
  CHECK_THROWS_WITH(egads::Trainer(run, dir + "/b", {.quiet = true}), Catch::Contains("train.bc_only"));
  run.train.bc_only = false;
  run.agent.demo_value_scale = 1.0;
  CHECK_THROWS_WITH(egads::Trainer(run, dir + "/c", {.quiet = true}),
                    Catch::Contains("agent.demo_value_scale") && Catch::Contains("--demos"));
  CHECK_FALSE(fs::exists(dir + "/a"));

  // A dataset rendered as lidar cannot feed a birdeye agent.
  egads::RunConfig lidar_run = TinyDemoRun("");
  lidar_run.env.obs.types = {"lidar"};
  const std::string lidar = MakeDemos(dir, lidar_run);
  egads::RunConfig birdeye = TinyDemoRun(lidar);
  CHECK_THROWS_WITH(egads::LoadDemoReplay({lidar}, birdeye),
                    Catch::Contains(lidar) && Catch::Contains("'birdeye'") && Catch::Contains("lidar"));
  // Nor one drawn with another route width; and FCD recordings hold no
  // traffic light states, so a run that draws the lights takes no demos.
  egads::RunConfig wide = TinyDemoRun(lidar);
  wide.env.obs.types = {"lidar"};
  wide.env.obs.route_width_m = 2.5;
  CHECK_THROWS_WITH(egads::LoadDemoReplay({lidar}, wide), Catch::Contains("env.route_width_m"));
  wide.env.obs.route_width_m = lidar_run.env.obs.route_width_m;
  wide.env.obs.traffic_lights = 1;
  CHECK_THROWS_WITH(egads::LoadDemoReplay({lidar}, wide), Catch::Contains("env.traffic_lights"));
  fs::remove_all(dir);
}
