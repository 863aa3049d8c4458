#include "egads/agent/config.h"

#include <string>
#include <vector>

#include "egads/common/config_table.h"
#include "egads/common/error.h"

namespace egads::agent {

namespace {

// Every key of the "agent" section: its member and its range.
const ConfigTable<AgentConfig>& Table() {
  using C = AgentConfig;
  static const ConfigTable<AgentConfig> table = [] {
    ConfigTable<AgentConfig> t("agent");
    t.Integer("image_size", &C::image_size, {64, 128}, {64, 128})
        .Integer("channels", &C::channels, {1, 16})
        .Integer("action_dim", &C::action_dim, {1, 16})
        .Integer("belief", &C::belief, {1, 4096})
        .Integer("stoch", &C::stoch, {2, 1024})
        .Integer("hidden", &C::hidden, {1, 4096})
        .Integer("cnn_depth", &C::cnn_depth, {2, 256})
        .Integer("flow_steps", &C::flow_steps, {0, 32})
        .Integer("flow_hidden", &C::flow_hidden, {1, 4096})
        .Number("free_nats", &C::free_nats, {0, 1e3})
        .Number("kl_balance", &C::kl_balance, {0, 1})
        .Number("kl_scale", &C::kl_scale, {0, 1e3})
        .Number("recon_scale", &C::recon_scale, {0, 1e3})
        .Number("reward_scale", &C::reward_scale, {0, 1e3})
        .Integer("reward_symlog", &C::reward_symlog, {0, 1})
        .Integer("reward_bins", &C::reward_bins, {0, 1023})
        .Check([](const C& c) {
          return c.reward_bins == 0 || c.reward_bins >= 3 ? "" : std::string("0 (off) or a number of bins >= 3");
        })
        .Integer("continuation", &C::continuation, {0, 1})
        .Number("cont_scale", &C::cont_scale, {0, 1e3})
        .Number("terminal_weight", &C::terminal_weight, {0, 1e4})
        .Integer("terminal_reward", &C::terminal_reward, {0, 2})
        .Check([](const C& c) {
          return c.terminal_reward == 0 || c.continuation ? "" : std::string("0 when agent.continuation = 0 (it needs p(continue))");
        })
        .Integer("reward_bound", &C::reward_bound, {0, 1})
        .Integer("open_loop_steps", &C::open_loop_steps, {0, 64})
        .Check([](const C& c) {
          return c.open_loop_steps < c.chunk ? "" : std::string("a number < agent.chunk (a chunk holds chunk - 1 steps ahead)");
        })
        .Number("open_loop_scale", &C::open_loop_scale, {0, 1e3})
        .Integer("route_points", &C::route_points, {0, 16})
        .Number("route_scale", &C::route_scale, {0, 1e3})
        .Integer("action_repeat", &C::action_repeat, {1, 8})
        .Integer("horizon", &C::horizon, {1, 1000})
        .Number("gamma", &C::gamma, {0, 1})
        .Number("lambda", &C::lambda, {0, 1})
        .Number("entropy_scale", &C::entropy_scale, {0, 1e3})
        .Integer("return_norm", &C::return_norm, {0, 1})
        .Number("actor_reinforce", &C::actor_reinforce, {0, 1})
        .Integer("actor_layers", &C::actor_layers, {0, 64})
        .Integer("actor_units", &C::actor_units, {1, 8192})
        .Integer("value_layers", &C::value_layers, {0, 64})
        .Integer("value_units", &C::value_units, {1, 8192})
        .Integer("reward_layers", &C::reward_layers, {0, 64})
        .Integer("reward_units", &C::reward_units, {1, 8192})
        .Number("actor_init_std", &C::actor_init_std, {0, 1e3, true})
        .Check([](const C& c) {
          return c.actor_init_std > c.actor_min_std ? "" : std::string("a number > agent.actor_min_std");
        })
        .Number("actor_min_std", &C::actor_min_std, {0, 1e3})
        .Number("expl_noise", &C::expl_noise, {0, 10})
        .Number("model_lr", &C::model_lr, {0, 1, true})
        .Number("actor_lr", &C::actor_lr, {0, 1, true})
        .Number("value_lr", &C::value_lr, {0, 1, true})
        .Number("slow_critic", &C::slow_critic, {0, 1})
        .Integer("critics", &C::critics, {1, 4})
        .Number("actor_ema", &C::actor_ema, {0, 1})
        .Number("replay_value_scale", &C::replay_value_scale, {0, 1e3})
        .Number("demo_value_scale", &C::demo_value_scale, {0, 1e3})
        .Number("return_value_scale", &C::return_value_scale, {0, 1e3})
        .Number("adam_eps", &C::adam_eps, {0, 1, true})
        .Number("grad_clip", &C::grad_clip, {0, 1e9})
        .Integer("batch", &C::batch, {1, 4096})
        .Integer("chunk", &C::chunk, {2, 4096})
        .Number("bc_weight", &C::bc_weight, {0, 1e6})
        .Number("expert_bc_weight", &C::expert_bc_weight, {0, 1e6})
        .Integer("threads", &C::threads, {1, 256});
    return t;
  }();
  return table;
}

}  // namespace

AgentConfig AgentConfig::FromJson(const nlohmann::json& j) {
  AgentConfig c;
  Table().Read(j, &c);
  return c;
}

nlohmann::json AgentConfig::ToJson() const { return Table().Write(*this); }

void AgentConfig::Validate() const { Table().Validate(*this); }

}  // namespace egads::agent
