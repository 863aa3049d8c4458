#include <catch2/catch.hpp>
#include <cmath>

#include "egads/common/error.h"
#include "egads/train/probe.h"
#include "egads/train/run_config.h"

namespace {

std::string Source(const std::string& rel) { return std::string(EGADS_SOURCE_DIR) + "/" + rel; }

// The smoke config on town05 with light traffic and a tiny, untrained agent:
// the probes' mechanics, not what a trained model knows.
egads::RunConfig TinyAgentOnTown05() {
  egads::RunConfig config = egads::LoadRunConfig(Source("configs/smoke.json"), {"env.vehicles=30"});
  config.env.net_file = Source("networks/town05/town05.net.xml");
  config.agent.belief = 16;
  config.agent.stoch = 4;
  config.agent.hidden = 16;
  config.agent.cnn_depth = 4;
  config.agent.threads = 1;
  return config;
}

}  // namespace

TEST_CASE("probe: every plan imagined and driven from the same states, reproducibly") {
  const egads::RunConfig config = TinyAgentOnTown05();
  egads::agent::Agent agent(config.agent, 3);
  egads::DrivingEnv env(config.env);
  const egads::ProbeOptions options{.states = 2, .prefix_min = 5, .prefix_max = 10, .horizon = 6, .seed = 4,
                                    .follower_prefix = true};
  egads::ProbeReport a = egads::ProbePlans(env, agent, config.train, options);
  REQUIRE(a.plans.size() == 6);
  for (const auto& p : a.plans) {
    INFO(p.name);
    REQUIRE(p.imagined.size() == 2);
    REQUIRE(p.real.size() == 2);
    for (double v : p.imagined) CHECK(std::isfinite(v));
    for (double v : p.real) CHECK(std::isfinite(v));
  }
  // Braking from a moving start earns less than driving on, in SUMO.
  CHECK(a.plans[3].real[0] + a.plans[3].real[1] < a.plans[0].real[0] + a.plans[0].real[1]);
  CHECK(a.sign_agreement >= 0.0);
  CHECK(a.sign_agreement <= 1.0);
  CHECK(std::abs(a.rank_correlation) <= 1.0 + 1e-9);
  // Same options, same states, same real returns: the replayed prefix reaches the same state.
  egads::ProbeReport b = egads::ProbePlans(env, agent, config.train, options);
  for (size_t i = 0; i < a.plans.size(); ++i) CHECK(a.plans[i].real == b.plans[i].real);
  CHECK_THAT(a.Table(), Catch::Contains("| straight |") && Catch::Contains("Sign agreement"));
  CHECK(a.ToJson()["plans"][4]["name"] == "follower");
  CHECK(a.ToJson()["plans"][5]["name"] == "policy");
  // The route follower keeps to the route: in SUMO it earns more than full steering either way.
  CHECK(a.plans[4].real[0] + a.plans[4].real[1] > a.plans[1].real[0] + a.plans[1].real[1]);
  CHECK(a.plans[4].real[0] + a.plans[4].real[1] > a.plans[2].real[0] + a.plans[2].real[1]);
  // At corners: each probe state sits just before the route turns.
  egads::ProbeOptions corners = options;
  corners.at_corners = true;
  egads::ProbeReport c = egads::ProbePlans(env, agent, config.train, corners);
  CHECK(c.plans[4].real.size() == 2);
  CHECK_THROWS_AS(egads::ProbePlans(env, agent, config.train, {.states = 0}), egads::ConfigError);
}

TEST_CASE("probe: SUMO drives the plans under the training rule when set, and the table says which ended") {
  egads::RunConfig config = TinyAgentOnTown05();
  config.train.train_out_of_lane_m = 0.5;  // a short leash, as the default config's 3 m
  config.train.out_of_lane_end_penalty = 100.0;
  const egads::TerminationOptions train_rule = egads::TrainingTermination(config);
  CHECK(train_rule.max_out_of_lane_distance_m == 0.5);
  CHECK(config.env.termination.max_out_of_lane_distance_m == 10.0);  // evaluation keeps the standard rule
  egads::agent::Agent agent(config.agent, 3);
  egads::DrivingEnv env(config.env);
  const egads::ProbeOptions options{.states = 2, .prefix_min = 40, .prefix_max = 50, .horizon = 20, .seed = 4,
                                    .follower_prefix = true};
  const egads::ProbeReport eval_rule = egads::ProbePlans(env, agent, config.train, options);
  env.SetTermination(train_rule);
  const egads::ProbeReport trained = egads::ProbePlans(env, agent, config.train, options);
  INFO(eval_rule.Table() << trained.Table());
  // Full left for 2 s leaves the lane: under the 0.5 m leash every such drive
  // ends, under the 10 m rule not every one has yet, and where it has not,
  // SUMO's return differs (the penalty, and no steps after the end).
  const egads::PlanProbe& left_eval = eval_rule.plans[1];
  const egads::PlanProbe& left_train = trained.plans[1];
  REQUIRE(left_train.name == "left");
  CHECK(left_train.real_ended == std::vector<int>{1, 1});
  REQUIRE(left_eval.real_ended.size() == 2);
  for (int i = 0; i < 2; ++i)
    if (left_eval.real_ended[i] == 0) CHECK(left_train.real[i] != left_eval.real[i]);
  CHECK(left_eval.real_ended[0] + left_eval.real_ended[1] < 2);
  // The same states either way: braking in lane ends nothing, and its return is the same.
  CHECK(trained.plans[3].real == eval_rule.plans[3].real);
  for (const auto& p : trained.plans) {
    INFO(p.name);
    REQUIRE(p.imagined_driving.size() == 2);
    for (double d : p.imagined_driving) CHECK((d >= 0.0 && d <= 1.0));
  }
  CHECK_THAT(trained.Table(), Catch::Contains("| ended in SUMO |") && Catch::Contains("| left |"));
  CHECK(trained.ToJson()["plans"][1]["real_ended"][0].get<int>() == 1);
}

TEST_CASE("probe --turns: left and right turns apart, and in SUMO the follower's way beats its mirror and steers into the turn") {
  const egads::RunConfig config = TinyAgentOnTown05();
  egads::agent::Agent agent(config.agent, 3);
  egads::DrivingEnv env(config.env);
  const egads::TurnProbeOptions options{.states = 2, .horizon = 30, .seed = 2};
  const egads::TurnProbeReport r = egads::ProbeTurns(env, agent, config.train, options);
  INFO(r.Table());
  for (const egads::TurnGroup* g : {&r.left, &r.right}) {
    CHECK(g->states == 2);
    for (double v : g->objective) CHECK(std::isfinite(v));
    // The follower takes the turn; steering the same amount the other way leaves the lane.
    CHECK(g->real_prefers_follower == 1.0);
    CHECK(g->real[0] > g->real[1]);
    CHECK(g->follower_toward > 0.0);  // the groups are named by the side the follower turns to
    CHECK(std::abs(g->policy_toward) <= 1.0);
    // The critic where SUMO goes: the follower's way is still driving after H steps.
    for (double v : g->real_value) CHECK(std::isfinite(v));
    CHECK(g->real_value[0] != 0.0);
  }
  CHECK(r.imagined_horizon == config.agent.horizon);
  // Reproducible: the same states and real returns again.
  const egads::TurnProbeReport again = egads::ProbeTurns(env, agent, config.train, options);
  CHECK(again.left.real == r.left.real);
  CHECK(again.right.real == r.right.real);
  CHECK(again.left.real_value == r.left.real_value);
  CHECK_THAT(r.Table(), Catch::Contains("| left | 2 |") && Catch::Contains("| right | 2 |"));
  CHECK(r.ToJson()["right"]["real"]["mirror"].get<double>() == r.right.real[1]);
  CHECK(r.ToJson()["left"]["real_value"]["follower"].get<double>() == r.left.real_value[0]);
  CHECK_THAT(r.Table(), Catch::Contains("value where SUMO goes"));
  CHECK_THROWS_AS(egads::ProbeTurns(env, agent, config.train, {.states = 0}), egads::ConfigError);
}

TEST_CASE("probe --open-loop: the continuation imagined for the state each episode ended in, by how it ended") {
  const egads::RunConfig config = TinyAgentOnTown05();
  egads::agent::Agent agent(config.agent, 3);
  egads::DrivingEnv env(config.env);
  const egads::OpenLoopReport r =
      egads::ProbeOpenLoop(env, agent, config.train, {.episodes = 3, .horizon = 6, .seed = 2});
  CHECK(r.end_leads == std::vector<int>{1, 3, 5, 6});
  REQUIRE(r.ends.size() == 3);
  CHECK(r.ends[0].reason == "out_of_lane");
  CHECK(r.ends[1].reason == "collision");
  int ends = 0;
  for (const egads::EndGroup& g : r.ends) {
    INFO(g.reason);
    ends += g.ends;
    REQUIRE(g.mean_p.size() == 4);
    for (size_t j = 0; j < 4 && g.ends > 0; ++j) {
      CHECK(g.mean_p[j] >= 0.0);
      CHECK(g.mean_p[j] <= 1.0);
      CHECK(g.below_half[j] >= 0.0);
      CHECK(g.below_half[j] <= 1.0);
    }
  }
  // The untrained policy leaves its lane or hits something (or stands at
  // the step limit, which is no end here).
  CHECK(ends >= 1);
  CHECK(ends <= 3);
  CHECK(r.other_states > 0);
  CHECK(r.other_mean_p > 0.0);
  CHECK(r.other_mean_p <= 1.0);
  CHECK_THAT(r.Table(), Catch::Contains("Continuation imagined") && Catch::Contains("out_of_lane (" ));
  CHECK(r.ToJson()["ends"]["out_of_lane"]["mean_p"].size() == 4);
}
