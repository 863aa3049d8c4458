// The config grammar: every options struct's defaults are valid, every
// shipped config round-trips, and an error names the key as the file spells
// it (env.d_behind_m, not obs.d_behind_m).
#include <catch2/catch.hpp>
#include <filesystem>

#include "egads/common/config_table.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/sense/safety.h"
#include "egads/train/run_config.h"

namespace {

std::string Source(const std::string& rel) { return std::string(EGADS_SOURCE_DIR) + "/" + rel; }

nlohmann::json Minimal() { return nlohmann::json::object(); }

}  // namespace

TEST_CASE("defaults validate: every options struct") {
  CHECK_NOTHROW(egads::agent::AgentConfig{}.Validate());
  CHECK_NOTHROW(egads::ObservationOptions{}.Validate());
  CHECK_NOTHROW(egads::TtcOptions{}.Validate());
  CHECK_NOTHROW(egads::TerminationOptions{}.Validate());
  CHECK_NOTHROW(egads::RewardOptions{}.Validate());
  CHECK_NOTHROW(egads::TrafficOptions{}.Validate());
  CHECK_NOTHROW(egads::EgoOptions{}.Validate());
  egads::EnvOptions env;
  env.net_file = "x.net.xml";  // the one key without a default
  CHECK_NOTHROW(env.Validate());
  CHECK_NOTHROW(egads::RunConfig{}.Validate());
  // An empty config is the defaults, and the defaults round-trip.
  const egads::RunConfig parsed = egads::RunConfigFromJson(Minimal());
  CHECK(parsed.ToJson() == egads::RunConfig{}.ToJson());
  CHECK(egads::RunConfigFromJson(parsed.ToJson()).ToJson() == parsed.ToJson());
}

TEST_CASE("every shipped config loads and round-trips") {
  int configs = 0;
  for (const auto& dir : {Source("configs"), Source("configs/paper")})
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".json") continue;
      INFO(entry.path().string());
      const egads::RunConfig c = egads::LoadRunConfig(entry.path().string(), {});
      CHECK(egads::RunConfigFromJson(c.ToJson()).ToJson() == c.ToJson());
      ++configs;
    }
  CHECK(configs >= 4);

  for (const char* corridor : {"straight", "route", "route_yield", "route_leader"}) {
    const egads::RunConfig c = egads::LoadRunConfig("", {std::string("env.front_ttc=") + corridor});
    CHECK(c.ToJson()["env"]["front_ttc"] == corridor);
    CHECK(egads::RunConfigFromJson(c.ToJson()).ToJson() == c.ToJson());
  }
}

TEST_CASE("config errors name the key as written, the value and what was expected") {
  using Catch::Contains;
  auto load = [](std::vector<std::string> sets) { return egads::LoadRunConfig("", sets); };
  CHECK_THROWS_WITH(load({"env.image_size=60"}), Contains("env.image_size") && Contains("60") && Contains("64 or 128"));
  CHECK_THROWS_WITH(load({"env.d_behind_m=40"}), Contains("env.d_behind_m") && Contains("env.obs_range_m"));
  CHECK_THROWS_WITH(load({"env.min_route_m=300", "env.max_route_m=200"}), Contains("env.min_route_m"));
  CHECK_THROWS_WITH(load({"env.history=0"}), Contains("env.history") && Contains("[1, 32]"));
  CHECK_THROWS_WITH(load({"env.max_lateral_offset_m=-1"}), Contains("env.max_lateral_offset_m"));
  CHECK_THROWS_WITH(load({"env.mode=ring"}), Contains("env.mode") && Contains("roundabout"));
  CHECK_THROWS_WITH(load({"env.obs=radar"}), Contains("env.obs") && Contains("radar"));
  CHECK_THROWS_WITH(load({"env.vehicles=2.5"}), Contains("env.vehicles") && Contains("an integer"));
  CHECK_THROWS_WITH(load({"env.colour=1"}), Contains("env.colour") && Contains("a known key"));
  CHECK_THROWS_WITH(load({"train.prefill_policy=greedy"}), Contains("train.prefill_policy") && Contains("smooth"));
  CHECK_THROWS_WITH(load({"train.total_steps=0"}), Contains("train.total_steps"));
  CHECK_THROWS_WITH(load({"train.demo_fraction=1"}), Contains("train.demo_fraction") && Contains("[0, 1)"));
  CHECK_THROWS_WITH(load({"train.replay_capacity=10"}), Contains("train.replay_capacity") && Contains("agent.chunk"));
  CHECK_THROWS_WITH(load({"agent.batch=0"}), Contains("agent.batch") && Contains("[1, 4096]"));
  CHECK_THROWS_WITH(load({"agent.action_repeat=9"}), Contains("agent.action_repeat") && Contains("[1, 8]"));
  CHECK_THROWS_WITH(load({"agent.actor_reinforce=1.5"}), Contains("agent.actor_reinforce") && Contains("1.5") && Contains("[0, 1]"));
  CHECK_THROWS_WITH(load({"agent.return_value_scale=-1"}), Contains("agent.return_value_scale") && Contains("-1"));
  CHECK_THROWS_WITH(load({"train.explore_turn_deg=200"}), Contains("train.explore_turn_deg") && Contains("[0, 180]"));
  CHECK_THROWS_WITH(load({"agent.action_repeat=2", "train.demos=\"d.h5\""}),
                    Contains("agent.action_repeat") && Contains("train.demos"));
  CHECK_THROWS_WITH(load({"agent.actor_init_std=0.05"}), Contains("agent.actor_init_std") && Contains("actor_min_std"));
}

TEST_CASE("ConfigTable reads, writes and checks one section") {
  struct S {
    int n = 3;
    double x = 0.5;
    std::string name = "a";
  };
  egads::ConfigTable<S> t("demo");
  t.Integer("n", &S::n, {1, 10}).Number("x", &S::x, {0, 1, true}).String(
      "name", [](S& s) -> std::string& { return s.name; }, {"a", "b"});
  S s;
  CHECK_NOTHROW(t.Validate(s));
  t.Read({{"n", 7}, {"name", "b"}}, &s);
  CHECK(s.n == 7);
  CHECK(s.x == 0.5);
  CHECK(s.name == "b");
  CHECK(t.Write(s) == nlohmann::json{{"n", 7}, {"x", 0.5}, {"name", "b"}});
  CHECK_THROWS_WITH(t.Read({{"n", 11}}, &s), Catch::Contains("demo.n") && Catch::Contains("[1, 10]"));
  CHECK_THROWS_WITH(t.Read({{"x", 0}}, &s), Catch::Contains("demo.x") && Catch::Contains("(0, 1]"));
  CHECK_THROWS_WITH(t.Read({{"x", "1"}}, &s), Catch::Contains("demo.x"));
  CHECK_THROWS_WITH(t.Read({{"name", "c"}}, &s), Catch::Contains("demo.name") && Catch::Contains("a or b"));
  CHECK_THROWS_WITH(t.Read({{"m", 1}}, &s), Catch::Contains("demo.m") && Catch::Contains("n, x, name"));
  s.n = 0;
  CHECK_THROWS_WITH(t.Validate(s), Catch::Contains("demo.n"));
}
