#include <catch2/catch.hpp>

#include "egads/agent/config.h"
#include "egads/common/error.h"

using egads::agent::AgentConfig;

namespace {
std::string ErrorOf(const nlohmann::json& j) {
  try {
    AgentConfig::FromJson(j);
  } catch (const egads::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("AgentConfig defaults are the EGADS hyperparameters and validate", "[agent][config]") {
  AgentConfig c;
  REQUIRE_NOTHROW(c.Validate());
  CHECK(c.belief == 200);
  CHECK(c.stoch == 30);
  CHECK(c.flow_steps == 5);
  CHECK(c.horizon == 15);
  CHECK(c.adam_eps == Approx(1e-7));
}

TEST_CASE("AgentConfig round-trips through JSON", "[agent][config]") {
  AgentConfig c;
  c.flow_steps = 0;
  c.bc_weight = 1.5;
  c.image_size = 128;
  AgentConfig d = AgentConfig::FromJson(c.ToJson());
  CHECK(d.ToJson() == c.ToJson());
  AgentConfig e = AgentConfig::FromJson({{"horizon", 7}});
  CHECK(e.horizon == 7);
  CHECK(e.belief == 200);
}

TEST_CASE("AgentConfig errors name the key, the value and the range", "[agent][config]") {
  std::string m = ErrorOf({{"no_such_key", 1}});
  CHECK(m.find("agent.no_such_key") != std::string::npos);
  m = ErrorOf({{"horizon", "15"}});
  CHECK(m.find("agent.horizon") != std::string::npos);
  m = ErrorOf({{"horizon", 1.5}});
  CHECK(m.find("agent.horizon") != std::string::npos);
  m = ErrorOf({{"gamma", 1.5}});
  CHECK(m.find("agent.gamma") != std::string::npos);
  CHECK(m.find("1.5") != std::string::npos);
  CHECK(m.find("[0, 1]") != std::string::npos);
  m = ErrorOf({{"image_size", 96}});
  CHECK(m.find("agent.image_size") != std::string::npos);
  m = ErrorOf({{"model_lr", 0.0}});
  CHECK(m.find("agent.model_lr") != std::string::npos);
  m = ErrorOf({{"batch", -2}});
  CHECK(m.find("agent.batch") != std::string::npos);
  m = ErrorOf({{"chunk", 16}, {"open_loop_steps", 16}});
  CHECK(m.find("agent.open_loop_steps") != std::string::npos);
  CHECK(m.find("agent.chunk") != std::string::npos);
  CHECK(ErrorOf({{"chunk", 16}, {"open_loop_steps", 15}}).empty());
  CHECK(ErrorOf({{"reward_bins", 2}}).find("agent.reward_bins") != std::string::npos);
  CHECK(ErrorOf({{"reward_bins", 41}}).empty());
  AgentConfig c;
  c.flow_steps = -1;
  CHECK_THROWS_WITH(c.Validate(), Catch::Contains("agent.flow_steps"));
  CHECK_THROWS_AS(AgentConfig::FromJson(nlohmann::json::array()), egads::ConfigError);
}
