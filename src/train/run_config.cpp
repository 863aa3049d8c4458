#include "egads/common/list.h"
#include "egads/train/run_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "egads/common/config_table.h"
#include "egads/common/error.h"
#include "egads/sense/observation.h"

namespace egads {
namespace {

// A comma-separated list of paths (the form --set and the CLI flags use).
std::vector<std::string> ReadList(const nlohmann::json& v, const std::string& key) {
  if (!v.is_string()) throw ConfigError(key, v.dump(), "a comma-separated list of files (a string)");
  return SplitList(v.get<std::string>());
}

// A length, speed or time that must be > 0 and finite.
constexpr ConfigRange kPositive{0, 1e6, true};

// env.front_ttc's names, both ways.
constexpr std::pair<const char*, FrontCorridor> kFrontCorridors[] = {
    {"straight", FrontCorridor::kStraight}, {"route", FrontCorridor::kRoute}, {"route_yield", FrontCorridor::kRouteYield},
    {"route_leader", FrontCorridor::kRouteLeader}};

// The "env" section: the environment, observation, termination and reward
// options, as the config file spells them.
const ConfigTable<RunConfig>& EnvTable() {
  using C = RunConfig;
  static const ConfigTable<RunConfig> table = [] {
    ConfigTable<RunConfig> t("env");
    t.String("net", [](C& c) -> std::string& { return c.env.net_file; })
        .String("routes", [](C& c) -> std::string& { return c.env.routes_file; })
        .Custom(
            "sumo_routes", [](const nlohmann::json& v, C* c) { c->env.sumo_route_files = ReadList(v, "env.sumo_routes"); },
            [](const C& c) { return nlohmann::json(JoinList(c.env.sumo_route_files)); })
        .Custom(
            "additional", [](const nlohmann::json& v, C* c) { c->env.additional_files = ReadList(v, "env.additional"); },
            [](const C& c) { return nlohmann::json(JoinList(c.env.additional_files)); })
        .Custom(
            "mode",
            [](const nlohmann::json& v, C* c) {
              if (!v.is_string()) throw ConfigError("env.mode", v.dump(), "one of: random, roundabout");
              c->env.mode = ParseRouteMode(v.get<std::string>(), "env.mode");
            },
            [](const C& c) { return nlohmann::json(ToString(c.env.mode)); })
        .Integer<int>("vehicles", [](C& c) -> int& { return c.env.traffic.vehicles; }, {0, 5000})
        .Number("min_route_m", [](C& c) -> double& { return c.env.min_route_m; }, {10, 1e6, true})
        .Check([](const C& c) {
          return c.env.min_route_m < c.env.max_route_m ? "" : std::string("a length below env.max_route_m");
        })
        .Number("max_route_m", [](C& c) -> double& { return c.env.max_route_m; }, kPositive)
        .Integer<int>("max_steps", [](C& c) -> int& { return c.env.termination.max_steps; }, {1, 1e9})
        .Number("lane_departure_m", [](C& c) -> double& { return c.env.termination.lane_departure_offset_m; }, kPositive)
        .Number("max_out_of_lane_m", [](C& c) -> double& { return c.env.termination.max_out_of_lane_distance_m; },
                kPositive)
        .Custom(
            "max_lateral_offset_m",
            [](const nlohmann::json& v, C* c) {
              if (!v.is_number() || !(v.get<double>() >= 0.0) || !std::isfinite(v.get<double>()))
                throw ConfigError("env.max_lateral_offset_m", v.dump(), "a length >= 0 (0 = off)");
              const double m = v.get<double>();
              c->env.termination.max_lateral_offset_m = m > 0.0 ? m : std::numeric_limits<double>::infinity();
            },
            [](const C& c) {
              const double m = c.env.termination.max_lateral_offset_m;
              return nlohmann::json(std::isfinite(m) ? m : 0.0);
            })
        .Custom(
            "front_ttc",
            [](const nlohmann::json& v, C* c) {
              for (const auto& [name, corridor] : kFrontCorridors)
                if (v.is_string() && v == name) {
                  c->env.ttc.front_corridor = corridor;
                  return;
                }
              throw ConfigError("env.front_ttc", v.dump(), "straight, route, route_yield or route_leader");
            },
            [](const C& c) {
              for (const auto& [name, corridor] : kFrontCorridors)
                if (c.env.ttc.front_corridor == corridor) return nlohmann::json(name);
              return nlohmann::json("straight");
            })
        .Number("desired_speed_mps", [](C& c) -> double& { return c.env.reward.desired_speed_mps; }, kPositive)
        .Number("max_steer_rad", [](C& c) -> double& { return c.env.ego.max_steer_rad; }, {0, 1.5, true})
        .Number("steer_rate_radps", [](C& c) -> double& { return c.env.ego.steer_rate_limit_radps; }, {0, 100, true})
        .Custom(
            "obs",
            [](const nlohmann::json& v, C* c) {
              if (!v.is_string()) throw ConfigError("env.obs", v.dump(), "an observation type (e.g. birdeye)");
              ObservationChannels(v.get<std::string>(), "env.obs");  // a bad type is named as the config spells it
              c->env.obs.types = {v.get<std::string>()};
            },
            [](const C& c) { return nlohmann::json(c.obs_type()); })
        .Integer<int>("image_size", [](C& c) -> int& { return c.env.obs.image_size_px; }, {64, 128}, {64, 128})
        .Number("obs_range_m", [](C& c) -> double& { return c.env.obs.range_m; }, kPositive)
        .Number("d_behind_m", [](C& c) -> double& { return c.env.obs.d_behind_m; }, {0, 1e6})
        .Check([](const C& c) {
          return c.env.obs.d_behind_m < c.env.obs.range_m ? "" : std::string("a length below env.obs_range_m");
        })
        .Integer<int>("history", [](C& c) -> int& { return c.env.obs.history; }, {1, 32})
        .Number("speed_gauge_mps", [](C& c) -> double& { return c.env.obs.speed_gauge_mps; }, {0, 1000})
        .Number("steer_gauge_rad", [](C& c) -> double& { return c.env.obs.steer_gauge_rad; }, {0, 10})
        .Number("route_gauge_m", [](C& c) -> double& { return c.env.obs.route_gauge_m; }, {0, 100})
        .Number("out_of_lane_gauge_m", [](C& c) -> double& { return c.env.obs.out_of_lane_gauge_m; }, {0, 1000})
        .Number("route_width_m", [](C& c) -> double& { return c.env.obs.route_width_m; }, {0, 10, true})
        .Integer<int>("traffic_lights", [](C& c) -> int& { return c.env.obs.traffic_lights; }, {0, 1});
    return t;
  }();
  return table;
}

// The "train" section: the training schedule.
const ConfigTable<RunConfig>& TrainTable() {
  using C = RunConfig;
  static const ConfigTable<RunConfig> table = [] {
    ConfigTable<RunConfig> t("train");
    constexpr ConfigRange kCount{1, 1e15}, kCountOrZero{0, 1e15};
    t.Custom(
         "reward",
         [](const nlohmann::json& v, C* c) {
           if (!v.is_string() || (v != "f1" && v != "f2")) throw ConfigError("train.reward", v.dump(), "f1 or f2");
           c->train.reward = v == "f1" ? RewardKind::kF1 : RewardKind::kF2;
         },
         [](const C& c) { return nlohmann::json(c.train.reward == RewardKind::kF1 ? "f1" : "f2"); })
        .Number("lane_centre_weight", [](C& c) -> double& { return c.train.lane_centre_weight; }, {0, 1e3})
        .Number("out_lane_weight", [](C& c) -> double& { return c.train.out_lane_weight; }, {0, 1e3})
        .Number("steer_cost_weight", [](C& c) -> double& { return c.train.steer_cost_weight; }, {0, 1e3})
        .Integer<int64_t>("total_steps", [](C& c) -> int64_t& { return c.train.total_steps; }, kCount)
        .Integer<int64_t>("prefill_steps", [](C& c) -> int64_t& { return c.train.prefill_steps; }, kCountOrZero)
        .String("prefill_policy", [](C& c) -> std::string& { return c.train.prefill_policy; },
                {"uniform", "smooth", "policy"})
        .Number("explore_noise", [](C& c) -> double& { return c.train.explore_noise; }, {0, 10})
        .Number("explore_noise_time_s", [](C& c) -> double& { return c.train.explore_noise_time_s; }, {0.1, 100})
        .Number("explore_turn_deg", [](C& c) -> double& { return c.train.explore_turn_deg; }, {0, 180})
        .Number("follower_turns", [](C& c) -> double& { return c.train.follower_turns; }, {0, 1})
        .Number("follower_turn_deg", [](C& c) -> double& { return c.train.follower_turn_deg; }, {0, 180})
        .Number("focus_turn_deg", [](C& c) -> double& { return c.train.focus_turn_deg; }, {0, 180})
        .Number("focus_fraction", [](C& c) -> double& { return c.train.focus_fraction; }, {0, 1})
        .Number("end_fraction", [](C& c) -> double& { return c.train.end_fraction; }, {0, 1})
        .Number("mirror_fraction", [](C& c) -> double& { return c.train.mirror_fraction; }, {0, 1})
        .Number("train_out_of_lane_m", [](C& c) -> double& { return c.train.train_out_of_lane_m; }, {0, 1e6})
        .Number("train_max_offset_m", [](C& c) -> double& { return c.train.train_max_offset_m; }, {0, 1e6})
        .Number("out_of_lane_end_penalty", [](C& c) -> double& { return c.train.out_of_lane_end_penalty; }, {0, 1e6})
        .Number("actor_lr_end", [](C& c) -> double& { return c.train.actor_lr_end; }, {0, 1})
        .Number("model_lr_end", [](C& c) -> double& { return c.train.model_lr_end; }, {0, 1})
        .Number("value_lr_end", [](C& c) -> double& { return c.train.value_lr_end; }, {0, 1})
        .Integer<int>("train_every", [](C& c) -> int& { return c.train.train_every; }, kCount)
        .Integer<int>("train_iters", [](C& c) -> int& { return c.train.train_iters; }, kCount)
        .Integer<int>("pretrain_updates", [](C& c) -> int& { return c.train.pretrain_updates; }, kCountOrZero)
        .Integer<int64_t>("replay_capacity", [](C& c) -> int64_t& { return c.train.replay_capacity; }, kCount)
        .Check([](const C& c) {
          return c.train.replay_capacity >= 2 * c.agent.chunk ? "" : std::string("at least 2 x agent.chunk steps");
        })
        .Integer<int64_t>("eval_every", [](C& c) -> int64_t& { return c.train.eval_every; }, kCount)
        .Integer<int>("eval_episodes", [](C& c) -> int& { return c.train.eval_episodes; }, kCount)
        .Integer<int64_t>("checkpoint_every", [](C& c) -> int64_t& { return c.train.checkpoint_every; }, kCount)
        .Integer<int64_t>("preview_every", [](C& c) -> int64_t& { return c.train.preview_every; }, kCount)
        .Number("log_every_s", [](C& c) -> double& { return c.train.log_every_s; }, kPositive)
        .Custom(
            "demos",
            [](const nlohmann::json& v, C* c) {
              if (v.is_string()) {
                c->train.demos = v.get<std::string>().empty() ? std::vector<std::string>{}
                                                              : std::vector<std::string>{v.get<std::string>()};
              } else if (v.is_array() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_string(); })) {
                c->train.demos = v.get<std::vector<std::string>>();
              } else {
                throw ConfigError("train.demos", v.dump(), "a list of demo dataset paths (.h5)");
              }
            },
            [](const C& c) { return nlohmann::json(c.train.demos); })
        .Number("demo_fraction", [](C& c) -> double& { return c.train.demo_fraction; }, {0, 1})
        .Check([](const C& c) { return c.train.demo_fraction < 1.0 ? "" : std::string("a share in [0, 1)"); })
        .Integer<int>("demo_model_updates", [](C& c) -> int& { return c.train.demo_model_updates; }, kCountOrZero)
        .Integer<int>("demo_bc_updates", [](C& c) -> int& { return c.train.demo_bc_updates; }, kCountOrZero)
        .Bool("bc_only", [](C& c) -> bool& { return c.train.bc_only; })
        .String("comment", [](C& c) -> std::string& { return c.train.comment; });
    return t;
  }();
  return table;
}

}  // namespace

double TrainingReward(const RewardTerms& r, const TrainSchedule& t) {
  return (t.reward == RewardKind::kF1 ? r.f1 : r.f2) + t.lane_centre_weight * r.r_lane + t.out_lane_weight * r.r_o +
         (t.steer_cost_weight - 1.0) * SteeringCost(r);
}

double ScheduledLearningRate(double lr, double end_fraction, const TrainSchedule& t, int64_t env_steps) {
  const double progress = t.total_steps > 0 ? std::min(1.0, static_cast<double>(env_steps) / t.total_steps) : 1.0;
  return lr * (1.0 - (1.0 - end_fraction) * progress);
}

double TrainingReward(const StepResult& step, const TrainSchedule& t) {
  const bool left_lane = step.done && step.reason == TerminationReason::kOutOfLane;
  return TrainingReward(step.reward, t) - (left_lane ? t.out_of_lane_end_penalty : 0.0);
}

TerminationOptions TrainingTermination(const RunConfig& config) {
  TerminationOptions t = config.env.termination;
  if (config.train.train_out_of_lane_m > 0.0) t.max_out_of_lane_distance_m = config.train.train_out_of_lane_m;
  if (config.train.train_max_offset_m > 0.0) t.max_lateral_offset_m = config.train.train_max_offset_m;
  return t;
}

nlohmann::json ReadJsonWithComments(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "a readable JSON config file", "cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  try {
    return nlohmann::json::parse(buf.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw IoError(path, "valid JSON (comments allowed)", e.what());
  }
}

RunConfig WithEnvOverrides(const RunConfig& config, const std::vector<std::string>& assignments) {
  if (assignments.empty()) return config;
  nlohmann::json j = config.ToJson();
  for (const std::string& a : assignments) {
    if (a.rfind("env.", 0) != 0)
      throw ConfigError("--set", a, "an env.<key>=value override (the agent and schedule are the run's)");
    ApplyOverride(&j, a);
  }
  RunConfig out = RunConfigFromJson(j);
  out.agent = config.agent;  // derived fields (image size, channels) stay the checkpoint's
  if (out.obs_type() != config.obs_type() || out.env.obs.image_size_px != config.env.obs.image_size_px)
    throw ConfigError("--set", "env.obs / env.image_size", "the run's own (the policy was trained on them)");
  return out;
}

void ApplyEnvOverrides(const std::vector<std::string>& assignments, EnvOptions* env) {
  if (assignments.empty()) return;
  nlohmann::json j = nlohmann::json::object();
  for (const std::string& a : assignments) {
    if (a.rfind("env.", 0) != 0) throw ConfigError("--set", a, "an env.<key>=value override");
    if (a.rfind("env.obs=", 0) == 0 || a.rfind("env.image_size=", 0) == 0)
      throw ConfigError("--set", a, "another env key: the observation is set by --obs and --image-size");
    ApplyOverride(&j, a);
  }
  RunConfig c;
  c.env = *env;
  EnvTable().Read(j["env"], &c);
  c.env.obs.types = env->obs.types;  // the command's types, possibly several
  *env = c.env;  // the table checked each key; the DrivingEnv validates the whole when it is built
}

void ApplyOverride(nlohmann::json* j, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", assignment, "key=value with a dotted key, e.g. agent.batch=16");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // a bare word is a string
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(assignment.substr(0, eq), text, "a number within the range of a double");
  }
  nlohmann::json* node = j;
  std::stringstream parts(key);
  std::vector<std::string> path;
  for (std::string p; std::getline(parts, p, '.');) path.push_back(p);
  if (path.size() == 1 && path[0] == "seed") {
    (*node)["seed"] = value;
    return;
  }
  if (path.size() != 2 || path[0].empty() || path[1].empty())
    throw ConfigError("--set", assignment, "a key of the form section.key (env., agent. or train.), or seed");
  if (node->contains(path[0]) && !(*node)[path[0]].is_object())
    throw ConfigError("--set", assignment, "a key inside a section (env., agent. or train.); " + path[0] + " is a value");
  (*node)[path[0]][path[1]] = value;
}

nlohmann::json RunConfig::ToJson() const {
  nlohmann::json agent_json = agent.ToJson();
  agent_json.erase("image_size");
  agent_json.erase("channels");
  agent_json.erase("action_dim");
  return {{"seed", seed}, {"env", EnvTable().Write(*this)}, {"agent", agent_json}, {"train", TrainTable().Write(*this)}};
}

void RunConfig::Validate() const {
  EnvTable().Validate(*this);
  TrainTable().Validate(*this);
  agent.Validate();
  if (agent.action_repeat > 1 && !train.demos.empty())
    throw ConfigError("agent.action_repeat", std::to_string(agent.action_repeat),
                      "1 with train.demos (demonstrations are recorded per 0.1 s step)");
  env.obs.Validate();
  env.traffic.Validate();
  env.termination.Validate();
  env.reward.Validate();
  if (agent.image_size != env.obs.image_size_px)
    throw ConfigError("env.image_size", std::to_string(env.obs.image_size_px), "the agent's image size");
}

RunConfig RunConfigFromJson(const nlohmann::json& j) {
  RunConfig c;
  if (!j.is_object()) throw ConfigError("config", j.dump(), "a JSON object with env, agent and train sections");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "seed" && it.key() != "env" && it.key() != "agent" && it.key() != "train" && it.key() != "comment")
      throw ConfigError(it.key(), it.value().dump(), "a known key (seed, env, agent, train, comment)");
  if (auto it = j.find("seed"); it != j.end()) {
    if (!it->is_number_unsigned()) throw ConfigError("seed", it->dump(), "an integer >= 0");
    c.seed = it->get<uint64_t>();
  }
  if (auto it = j.find("comment"); it != j.end() && !it->is_string())
    throw ConfigError("comment", it->dump(), "a string");
  EnvTable().Read(j.value("env", nlohmann::json::object()), &c);

  nlohmann::json agent = j.value("agent", nlohmann::json::object());
  if (!agent.is_object()) throw ConfigError("agent", agent.dump(), "a JSON object");
  for (const char* derived : {"image_size", "channels", "action_dim"})
    if (agent.contains(derived))
      throw ConfigError(std::string("agent.") + derived, agent[derived].dump(),
                        "no value here: it follows from env.image_size, env.obs and the action space");
  agent["image_size"] = c.env.obs.image_size_px;
  agent["channels"] = ObservationChannels(c.obs_type(), "env.obs");
  agent["action_dim"] = 2;
  c.agent = agent::AgentConfig::FromJson(agent);

  TrainTable().Read(j.value("train", nlohmann::json::object()), &c);
  c.Validate();
  return c;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  nlohmann::json j = path.empty() ? nlohmann::json::object() : ReadJsonWithComments(path);
  for (const std::string& o : overrides) ApplyOverride(&j, o);
  return RunConfigFromJson(j);
}

}  // namespace egads
