#include "egads/agent/config.h"

#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "egads/common/error.h"

namespace egads::agent {

namespace {

// One entry per field: how to read, write and range-check it.
struct Field {
  const char* name;
  int AgentConfig::*int_member = nullptr;
  double AgentConfig::*double_member = nullptr;
  double lo, hi;  // inclusive range
  bool lo_open = false;  // (lo, hi] instead of [lo, hi]
};

const std::vector<Field>& Fields() {
  using C = AgentConfig;
  static const std::vector<Field> fields = {
      {"image_size", &C::image_size, nullptr, 64, 128},
      {"channels", &C::channels, nullptr, 1, 16},
      {"action_dim", &C::action_dim, nullptr, 1, 16},
      {"belief", &C::belief, nullptr, 1, 4096},
      {"stoch", &C::stoch, nullptr, 2, 1024},
      {"hidden", &C::hidden, nullptr, 1, 4096},
      {"cnn_depth", &C::cnn_depth, nullptr, 2, 256},
      {"flow_steps", &C::flow_steps, nullptr, 0, 32},
      {"flow_hidden", &C::flow_hidden, nullptr, 1, 4096},
      {"free_nats", nullptr, &C::free_nats, 0, 1e3},
      {"kl_scale", nullptr, &C::kl_scale, 0, 1e3},
      {"recon_scale", nullptr, &C::recon_scale, 0, 1e3},
      {"reward_scale", nullptr, &C::reward_scale, 0, 1e3},
      {"reward_symlog", &C::reward_symlog, nullptr, 0, 1},
      {"continuation", &C::continuation, nullptr, 0, 1},
      {"cont_scale", nullptr, &C::cont_scale, 0, 1e3},
      {"terminal_weight", nullptr, &C::terminal_weight, 0, 1e4},
      {"horizon", &C::horizon, nullptr, 1, 1000},
      {"gamma", nullptr, &C::gamma, 0, 1},
      {"lambda", nullptr, &C::lambda, 0, 1},
      {"entropy_scale", nullptr, &C::entropy_scale, 0, 1e3},
      {"return_norm", &C::return_norm, nullptr, 0, 1},
      {"actor_layers", &C::actor_layers, nullptr, 0, 64},
      {"actor_units", &C::actor_units, nullptr, 1, 8192},
      {"value_layers", &C::value_layers, nullptr, 0, 64},
      {"value_units", &C::value_units, nullptr, 1, 8192},
      {"reward_layers", &C::reward_layers, nullptr, 0, 64},
      {"reward_units", &C::reward_units, nullptr, 1, 8192},
      {"actor_init_std", nullptr, &C::actor_init_std, 0, 1e3, true},
      {"actor_min_std", nullptr, &C::actor_min_std, 0, 1e3},
      {"expl_noise", nullptr, &C::expl_noise, 0, 10},
      {"model_lr", nullptr, &C::model_lr, 0, 1, true},
      {"actor_lr", nullptr, &C::actor_lr, 0, 1, true},
      {"value_lr", nullptr, &C::value_lr, 0, 1, true},
      {"adam_eps", nullptr, &C::adam_eps, 0, 1, true},
      {"grad_clip", nullptr, &C::grad_clip, 0, 1e9},
      {"batch", &C::batch, nullptr, 1, 4096},
      {"chunk", &C::chunk, nullptr, 2, 4096},
      {"bc_weight", nullptr, &C::bc_weight, 0, 1e6},
      {"threads", &C::threads, nullptr, 1, 256},
  };
  return fields;
}

std::string Key(const Field& f) { return std::string("agent.") + f.name; }

std::string Range(const Field& f) {
  std::ostringstream os;
  os << (f.int_member ? "an integer in " : "a number in ") << (f.lo_open ? "(" : "[") << f.lo << ", " << f.hi << "]";
  return os.str();
}

}  // namespace

AgentConfig AgentConfig::FromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw ConfigError("agent", j.dump(), "a JSON object of agent settings");
  AgentConfig c;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Field* field = nullptr;
    for (const Field& f : Fields())
      if (it.key() == f.name) field = &f;
    if (field == nullptr) throw ConfigError("agent." + it.key(), it.value().dump(), "a known agent setting");
    const nlohmann::json& v = it.value();
    if (field->int_member) {
      if (!v.is_number_integer()) throw ConfigError(Key(*field), v.dump(), Range(*field));
      const int64_t x = v.get<int64_t>();
      if (x < static_cast<int64_t>(field->lo) || x > static_cast<int64_t>(field->hi))
        throw ConfigError(Key(*field), v.dump(), Range(*field));
      c.*(field->int_member) = static_cast<int>(x);
    } else {
      if (!v.is_number()) throw ConfigError(Key(*field), v.dump(), Range(*field));
      c.*(field->double_member) = v.get<double>();
    }
  }
  c.Validate();
  return c;
}

nlohmann::json AgentConfig::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : Fields()) {
    if (f.int_member)
      j[f.name] = this->*(f.int_member);
    else
      j[f.name] = this->*(f.double_member);
  }
  return j;
}

void AgentConfig::Validate() const {
  for (const Field& f : Fields()) {
    const double v = f.int_member ? static_cast<double>(this->*(f.int_member)) : this->*(f.double_member);
    const bool below = f.lo_open ? !(v > f.lo) : !(v >= f.lo);
    if (below || !(v <= f.hi)) {
      std::ostringstream os;
      os << v;
      throw ConfigError(Key(f), os.str(), Range(f));
    }
  }
  if (!(actor_init_std > actor_min_std))
    throw ConfigError("agent.actor_init_std", FormatValue(actor_init_std), "a number > agent.actor_min_std");
  if (image_size != 64 && image_size != 128)
    throw ConfigError("agent.image_size", std::to_string(image_size), "64 or 128");
}

}  // namespace egads::agent
