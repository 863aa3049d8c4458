#include "egads/common/list.h"
#include "egads/train/run_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "egads/common/error.h"
#include "egads/sense/observation.h"

namespace egads {
namespace {

std::string KeyList(const nlohmann::json& allowed) {
  std::string out;
  for (auto it = allowed.begin(); it != allowed.end(); ++it) out += (out.empty() ? "" : ", ") + it.key();
  return out;
}

// Reads j[key] into *out when present, naming "<section>.<key>" on a wrong type.
template <typename T>
void Read(const nlohmann::json& section, const std::string& prefix, const char* key, T* out) {
  auto it = section.find(key);
  if (it == section.end()) return;
  const std::string name = prefix + "." + key;
  // No silent conversions: 2.7 is not an integer, true is not a number.
  if constexpr (std::is_same_v<T, std::string>) {
    if (!it->is_string()) throw ConfigError(name, it->dump(), "a string");
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) throw ConfigError(name, it->dump(), "true or false");
  } else if constexpr (std::is_integral_v<T>) {
    if (!it->is_number_integer()) throw ConfigError(name, it->dump(), "an integer");
    bool fits;
    if (it->is_number_unsigned()) {
      fits = it->template get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max());
    } else {
      const int64_t v = it->template get<int64_t>();
      fits = v >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
             (v < 0 || static_cast<uint64_t>(v) <= static_cast<uint64_t>(std::numeric_limits<T>::max()));
    }
    if (!fits)
      throw ConfigError(name, it->dump(), "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                                              std::to_string(std::numeric_limits<T>::max()) + "]");
  } else {
    if (!it->is_number()) throw ConfigError(name, it->dump(), "a number");
  }
  *out = it->template get<T>();
}

void RejectUnknown(const nlohmann::json& section, const std::string& prefix, const nlohmann::json& known) {
  if (!section.is_object()) throw ConfigError(prefix, section.dump(), "a JSON object");
  for (auto it = section.begin(); it != section.end(); ++it)
    if (!known.contains(it.key()))
      throw ConfigError(prefix + "." + it.key(), it.value().dump(), "a known key (" + KeyList(known) + ")");
}

nlohmann::json EnvToJson(const RunConfig& c) {
  return {{"net", c.env.net_file},
          {"routes", c.env.routes_file},
          {"sumo_routes", JoinList(c.env.sumo_route_files)},
          {"additional", JoinList(c.env.additional_files)},
          {"mode", ToString(c.env.mode)},
          {"vehicles", c.env.traffic.vehicles},
          {"min_route_m", c.env.min_route_m},
          {"max_route_m", c.env.max_route_m},
          {"max_steps", c.env.termination.max_steps},
          {"lane_departure_m", c.env.termination.lane_departure_offset_m},
          {"max_out_of_lane_m", c.env.termination.max_out_of_lane_distance_m},
          {"max_lateral_offset_m", std::isfinite(c.env.termination.max_lateral_offset_m)
                                       ? c.env.termination.max_lateral_offset_m
                                       : 0.0},
          {"desired_speed_mps", c.env.reward.desired_speed_mps},
          {"obs", c.obs_type},
          {"image_size", c.env.obs.image_size_px},
          {"obs_range_m", c.env.obs.range_m},
          {"d_behind_m", c.env.obs.d_behind_m},
          {"history", c.env.obs.history},
          {"speed_gauge_mps", c.env.obs.speed_gauge_mps}};
}

nlohmann::json TrainToJson(const TrainSchedule& t) {
  return {{"reward", t.reward == RewardKind::kF1 ? "f1" : "f2"},
          {"lane_centre_weight", t.lane_centre_weight},
          {"out_lane_weight", t.out_lane_weight},
          {"total_steps", t.total_steps},
          {"prefill_steps", t.prefill_steps},
          {"prefill_policy", t.prefill_policy},
          {"explore_noise", t.explore_noise},
          {"explore_noise_time_s", t.explore_noise_time_s},
          {"train_every", t.train_every},
          {"train_iters", t.train_iters},
          {"pretrain_updates", t.pretrain_updates},
          {"replay_capacity", t.replay_capacity},
          {"eval_every", t.eval_every},
          {"eval_episodes", t.eval_episodes},
          {"checkpoint_every", t.checkpoint_every},
          {"preview_every", t.preview_every},
          {"log_every_s", t.log_every_s},
          {"demos", t.demos},
          {"demo_fraction", t.demo_fraction},
          {"demo_model_updates", t.demo_model_updates},
          {"demo_bc_updates", t.demo_bc_updates},
          {"bc_only", t.bc_only},
          {"comment", t.comment}};
}

}  // namespace

double TrainingReward(const RewardTerms& r, const TrainSchedule& t) {
  return (t.reward == RewardKind::kF1 ? r.f1 : r.f2) + t.lane_centre_weight * r.r_lane + t.out_lane_weight * r.r_o;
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
  if (out.obs_type != config.obs_type || out.env.obs.image_size_px != config.env.obs.image_size_px)
    throw ConfigError("--set", "env.obs / env.image_size", "the run's own (the policy was trained on them)");
  return out;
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
  return {{"seed", seed}, {"env", EnvToJson(*this)}, {"agent", agent_json}, {"train", TrainToJson(train)}};
}

void RunConfig::Validate() const {
  const TrainSchedule& t = train;
  auto positive = [](const char* key, int64_t v) {
    if (v < 1) throw ConfigError(std::string("train.") + key, std::to_string(v), "an integer >= 1");
  };
  positive("total_steps", t.total_steps);
  positive("train_every", t.train_every);
  positive("train_iters", t.train_iters);
  positive("eval_every", t.eval_every);
  positive("eval_episodes", t.eval_episodes);
  positive("checkpoint_every", t.checkpoint_every);
  positive("preview_every", t.preview_every);
  if (t.pretrain_updates < 0)
    throw ConfigError("train.pretrain_updates", std::to_string(t.pretrain_updates), "an integer >= 0");
  if (t.prefill_steps < 0) throw ConfigError("train.prefill_steps", std::to_string(t.prefill_steps), "an integer >= 0");
  if (t.replay_capacity < agent.chunk * 2)
    throw ConfigError("train.replay_capacity", std::to_string(t.replay_capacity), "at least 2 x agent.chunk steps");
  if (!(t.log_every_s > 0)) throw ConfigError("train.log_every_s", FormatValue(t.log_every_s), "a period > 0");
  if (!(t.demo_fraction >= 0.0 && t.demo_fraction < 1.0))
    throw ConfigError("train.demo_fraction", FormatValue(t.demo_fraction), "a share in [0, 1)");
  if (t.demo_model_updates < 0)
    throw ConfigError("train.demo_model_updates", std::to_string(t.demo_model_updates), "an integer >= 0");
  if (t.demo_bc_updates < 0)
    throw ConfigError("train.demo_bc_updates", std::to_string(t.demo_bc_updates), "an integer >= 0");
  agent.Validate();
  if (agent.image_size != env.obs.image_size_px)
    throw ConfigError("env.image_size", std::to_string(env.obs.image_size_px), "the agent's image size");
}

RunConfig RunConfigFromJson(const nlohmann::json& j) {
  RunConfig c;
  RejectUnknown(j, "config", {{"seed", 0}, {"env", 0}, {"agent", 0}, {"train", 0}, {"comment", 0}});
  Read(j, "config", "seed", &c.seed);

  const nlohmann::json env = j.value("env", nlohmann::json::object());
  RunConfig defaults;
  RejectUnknown(env, "env", EnvToJson(defaults));
  Read(env, "env", "net", &c.env.net_file);
  Read(env, "env", "routes", &c.env.routes_file);
  std::string sumo_routes, additional;
  Read(env, "env", "sumo_routes", &sumo_routes);
  Read(env, "env", "additional", &additional);
  c.env.sumo_route_files = SplitList(sumo_routes);
  c.env.additional_files = SplitList(additional);
  std::string mode = ToString(c.env.mode);
  Read(env, "env", "mode", &mode);
  c.env.mode = ParseRouteMode(mode, "env.mode");
  Read(env, "env", "vehicles", &c.env.traffic.vehicles);
  Read(env, "env", "min_route_m", &c.env.min_route_m);
  Read(env, "env", "max_route_m", &c.env.max_route_m);
  Read(env, "env", "max_steps", &c.env.termination.max_steps);
  Read(env, "env", "lane_departure_m", &c.env.termination.lane_departure_offset_m);
  Read(env, "env", "max_out_of_lane_m", &c.env.termination.max_out_of_lane_distance_m);
  double max_lateral = 0.0;
  Read(env, "env", "max_lateral_offset_m", &max_lateral);
  if (max_lateral < 0.0)
    throw ConfigError("env.max_lateral_offset_m", FormatValue(max_lateral), "a length >= 0 (0 = off)");
  c.env.termination.max_lateral_offset_m = max_lateral > 0.0 ? max_lateral : std::numeric_limits<double>::infinity();
  Read(env, "env", "desired_speed_mps", &c.env.reward.desired_speed_mps);
  Read(env, "env", "obs", &c.obs_type);
  ObservationChannels(c.obs_type, "env.obs");  // a bad type is named as the config spells it
  Read(env, "env", "image_size", &c.env.obs.image_size_px);
  Read(env, "env", "obs_range_m", &c.env.obs.range_m);
  Read(env, "env", "d_behind_m", &c.env.obs.d_behind_m);
  Read(env, "env", "history", &c.env.obs.history);
  Read(env, "env", "speed_gauge_mps", &c.env.obs.speed_gauge_mps);
  c.env.obs.types = {c.obs_type};
  c.env.obs.Validate();
  c.env.traffic.Validate();
  c.env.termination.Validate();
  c.env.reward.Validate();

  nlohmann::json agent = j.value("agent", nlohmann::json::object());
  for (const char* derived : {"image_size", "channels", "action_dim"})
    if (agent.contains(derived))
      throw ConfigError(std::string("agent.") + derived, agent[derived].dump(),
                        "no value here: it follows from env.image_size, env.obs and the action space");
  agent["image_size"] = c.env.obs.image_size_px;
  agent["channels"] = ObservationChannels(c.obs_type, "env.obs");
  agent["action_dim"] = 2;
  c.agent = agent::AgentConfig::FromJson(agent);

  const nlohmann::json train = j.value("train", nlohmann::json::object());
  RejectUnknown(train, "train", TrainToJson(defaults.train));
  std::string reward = "f2";
  Read(train, "train", "reward", &reward);
  if (reward != "f1" && reward != "f2") throw ConfigError("train.reward", reward, "f1 or f2");
  c.train.reward = reward == "f1" ? RewardKind::kF1 : RewardKind::kF2;
  Read(train, "train", "lane_centre_weight", &c.train.lane_centre_weight);
  Read(train, "train", "out_lane_weight", &c.train.out_lane_weight);
  if (!(c.train.lane_centre_weight >= 0.0 && c.train.lane_centre_weight <= 1e3))
    throw ConfigError("train.lane_centre_weight", FormatValue(c.train.lane_centre_weight), "a number in [0, 1000]");
  if (!(c.train.out_lane_weight >= 0.0 && c.train.out_lane_weight <= 1e3))
    throw ConfigError("train.out_lane_weight", FormatValue(c.train.out_lane_weight), "a number in [0, 1000]");
  Read(train, "train", "total_steps", &c.train.total_steps);
  Read(train, "train", "prefill_steps", &c.train.prefill_steps);
  Read(train, "train", "prefill_policy", &c.train.prefill_policy);
  if (c.train.prefill_policy != "uniform" && c.train.prefill_policy != "smooth" && c.train.prefill_policy != "policy")
    throw ConfigError("train.prefill_policy", c.train.prefill_policy, "uniform, smooth or policy");
  Read(train, "train", "explore_noise", &c.train.explore_noise);
  if (!(c.train.explore_noise >= 0.0 && c.train.explore_noise <= 10.0))
    throw ConfigError("train.explore_noise", FormatValue(c.train.explore_noise), "a std in [0, 10]");
  Read(train, "train", "explore_noise_time_s", &c.train.explore_noise_time_s);
  if (!(c.train.explore_noise_time_s >= 0.1 && c.train.explore_noise_time_s <= 100.0))
    throw ConfigError("train.explore_noise_time_s", FormatValue(c.train.explore_noise_time_s),
                      "a correlation time in [0.1, 100] s (at least one 0.1 s step)");
  Read(train, "train", "train_every", &c.train.train_every);
  Read(train, "train", "train_iters", &c.train.train_iters);
  Read(train, "train", "pretrain_updates", &c.train.pretrain_updates);
  Read(train, "train", "replay_capacity", &c.train.replay_capacity);
  Read(train, "train", "eval_every", &c.train.eval_every);
  Read(train, "train", "eval_episodes", &c.train.eval_episodes);
  Read(train, "train", "checkpoint_every", &c.train.checkpoint_every);
  Read(train, "train", "preview_every", &c.train.preview_every);
  Read(train, "train", "log_every_s", &c.train.log_every_s);
  Read(train, "train", "comment", &c.train.comment);
  if (auto it = train.find("demos"); it != train.end()) {
    if (it->is_string()) {
      c.train.demos = it->get<std::string>().empty() ? std::vector<std::string>{} : std::vector<std::string>{*it};
    } else if (it->is_array() && std::all_of(it->begin(), it->end(), [](const auto& v) { return v.is_string(); })) {
      c.train.demos = it->get<std::vector<std::string>>();
    } else {
      throw ConfigError("train.demos", it->dump(), "a list of demo dataset paths (.h5)");
    }
  }
  Read(train, "train", "demo_fraction", &c.train.demo_fraction);
  Read(train, "train", "demo_model_updates", &c.train.demo_model_updates);
  Read(train, "train", "demo_bc_updates", &c.train.demo_bc_updates);
  Read(train, "train", "bc_only", &c.train.bc_only);
  c.Validate();
  return c;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  nlohmann::json j = path.empty() ? nlohmann::json::object() : ReadJsonWithComments(path);
  for (const std::string& o : overrides) ApplyOverride(&j, o);
  return RunConfigFromJson(j);
}

}  // namespace egads
