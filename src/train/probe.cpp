#include "egads/train/probe.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "egads/common/error.h"
#include "egads/train/evaluate.h"
#include "egads/common/seed.h"
#include "egads/env/route_follower.h"

namespace egads {
namespace {

// p(continue | s_{k+1}) of an imagined rollout: its discounts are gamma times it.
double ContinueProbability(const agent::PlanRollout& rollout, size_t k, double gamma) {
  return rollout.discounts[k] / gamma;
}

// Ranks with ties averaged.
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j);
    i = j + 1;
  }
  return r;
}

// Pearson correlation; 0 when either series is constant.
double PearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  if (a.empty()) return 0.0;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double cov = 0, va = 0, vb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    cov += (a[i] - ma) * (b[i] - mb);
    va += (a[i] - ma) * (a[i] - ma);
    vb += (b[i] - mb) * (b[i] - mb);
  }
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  return PearsonCorrelation(Ranks(a), Ranks(b));
}

// The probes compare the model and SUMO step for step (0.1 s each).
void RequireStepPerAction(const agent::Agent& agent) {
  if (agent.config().action_repeat != 1)
    throw ConfigError("agent.action_repeat", std::to_string(agent.config().action_repeat),
                      "1 for egads probe (its plans are per 0.1 s step in SUMO and in the model)");
}

void RequirePositive(const char* flag, int value) {
  if (value < 1) throw ConfigError(flag, std::to_string(value), "an integer >= 1");
}

// Drives the episode that `obs` starts to its end (the policy's mode, or the
// route follower), filtering every observation into the posterior. Calls
// before_step(state, action, policy_action) with the posterior of o_t, the
// action a_t about to be taken and the policy's mode there (the same action
// unless the follower drives), then after_step(result) with what the step gave.
template <typename BeforeStep, typename AfterStep>
void DriveFiltered(DrivingEnv& env, agent::Agent& agent, const Observation* obs, bool follower_drives,
                   BeforeStep before_step, AfterStep after_step) {
  const std::string type = env.options().obs.types.at(0);
  const RouteFollower follower;
  agent::ActState state = agent.InitialState();
  for (bool done = false; !done;) {
    std::vector<float> a = agent.Act(ViewOf(obs->Get(type)), &state, false);
    const std::vector<float> policy_action = a;
    if (follower_drives) {
      const Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env.options().ego);
      a = {static_cast<float>(f.x()), static_cast<float>(f.y())};
      state.prev_action = a;  // the model is fed the action taken
    }
    before_step(state, a, policy_action);
    const StepResult& r = env.Step(a[0], a[1]);
    after_step(r);
    obs = r.obs;
    done = r.done;
  }
}

}  // namespace

std::vector<PlanProbe> StandardPlans() {
  return {{"straight", {0.3f, 0.0f}, {}, {}},
          {"left", {0.3f, 1.0f}, {}, {}},
          {"right", {0.3f, -1.0f}, {}, {}},
          {"brake", {-1.0f, 0.0f}, {}, {}},
          {"follower", {}, {}, {}},
          {"policy", {}, {}, {}}};
}

ProbeReport ProbePlans(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                       const ProbeOptions& o) {
  RequireStepPerAction(agent);
  RequirePositive("--states", o.states);
  RequirePositive("--horizon", o.horizon);
  if (o.prefix_min < 1 || o.prefix_max < o.prefix_min)
    throw ConfigError("--prefix-min/--prefix-max", std::to_string(o.prefix_min) + ".." + std::to_string(o.prefix_max),
                      "1 <= min <= max");
  const std::string type = env.options().obs.types.at(0);
  const double gamma = agent.config().gamma;
  ProbeReport report;
  report.plans = StandardPlans();
  report.horizon = o.horizon;
  std::mt19937_64 rng(MixSeed(o.seed));
  RouteFollower follower;
  int sign_match = 0, sign_total = 0;
  uint64_t attempt = 0;
  for (int i = 0; i < o.states; ++i) {
    // Drive to the probe point; an episode that ends first is replaced.
    uint64_t seed = 0;
    std::vector<std::vector<float>> prefix;
    agent::ActState state;
    for (;; ++attempt) {
      if (attempt > static_cast<uint64_t>(20 * o.states))
        throw SimError(o.at_corners ? "egads probe: the episodes keep ending before the route turns; try --prefix follower"
                                    : "egads probe: episodes keep ending within " + std::to_string(o.prefix_max) +
                                          " steps; try a smaller --prefix-max or --prefix follower");
      seed = MixSeed(o.seed * 7919ULL + attempt);
      const int k = o.at_corners ? 400 : std::uniform_int_distribution<int>(o.prefix_min, o.prefix_max)(rng);
      const Observation* obs = &env.Reset(seed);
      state = agent.InitialState();
      prefix.clear();
      bool ended = false, at_corner = false;
      for (int t = 0; t < k && !ended; ++t) {
        if (o.at_corners && t >= o.prefix_min &&
            RouteTurnAheadDeg(env.route().polyline_m, env.ego().center_m, o.corner_ahead_m) >= o.corner_turn_deg) {
          at_corner = true;
          break;
        }
        std::vector<float> a = agent.Act(ViewOf(obs->Get(type)), &state, false);
        if (o.follower_prefix) {
          Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env.options().ego);
          a = {static_cast<float>(f.x()), static_cast<float>(f.y())};
          state.prev_action = a;  // the model is fed the action taken
        }
        prefix.push_back(a);
        const StepResult& r = env.Step(a[0], a[1]);
        obs = r.obs;
        ended = r.done;
      }
      if (ended || (o.at_corners && !at_corner)) continue;
      agent.Act(ViewOf(obs->Get(type)), &state, false);  // the posterior of the probe state
      ++attempt;
      break;
    }
    std::vector<double> imagined, real;
    for (PlanProbe& plan : report.plans) {
      const bool follow = plan.name == "follower", policy = plan.action.empty() && !follow;
      // The same state again, then the plan in SUMO.
      const Observation* obs = &env.Reset(seed);
      agent::ActState replay_state = agent.InitialState();
      for (const auto& a : prefix) {
        if (policy) {
          agent.Act(ViewOf(obs->Get(type)), &replay_state, false);
          replay_state.prev_action = a;
        }
        obs = env.Step(a[0], a[1]).obs;
      }
      double ret = 0.0, discount = 1.0;
      bool ended = false;
      std::vector<std::vector<float>> driven;
      for (int t = 0; t < o.horizon; ++t) {
        std::vector<float> a = plan.action;
        if (policy) {
          a = agent.Act(ViewOf(obs->Get(type)), &replay_state, false);
        } else if (follow) {
          const Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env.options().ego);
          a = {static_cast<float>(f.x()), static_cast<float>(f.y())};
        }
        driven.push_back(a);
        const StepResult& r = env.Step(a[0], a[1]);
        ret += discount * TrainingReward(r, schedule);
        discount *= gamma;
        obs = r.obs;
        if (r.done) {
          ended = IsTerminal(r);
          break;
        }
      }
      // The follower's plan in the model is the actions it took (the model
      // cannot run pure pursuit); an episode that ended holds its last action.
      while (follow && static_cast<int>(driven.size()) < o.horizon) driven.push_back(driven.back());
      const agent::PlanRollout rollout =
          follow ? agent.ImagineActions(state, driven) : agent.ImaginePlan(state, plan.action, o.horizon);
      double driving = 1.0;
      for (size_t k = 0; k < rollout.discounts.size(); ++k) driving *= ContinueProbability(rollout, k, gamma);
      plan.imagined.push_back(rollout.ret);
      plan.imagined_driving.push_back(driving);
      plan.real.push_back(ret);
      plan.real_ended.push_back(ended ? 1 : 0);
      imagined.push_back(plan.imagined.back());
      real.push_back(ret);
      sign_match += (plan.imagined.back() >= 0) == (ret >= 0) ? 1 : 0;
      ++sign_total;
    }
    report.rank_correlation += Spearman(imagined, real) / o.states;
  }
  report.sign_agreement = static_cast<double>(sign_match) / std::max(1, sign_total);
  return report;
}

std::string ProbeReport::Table() const {
  std::ostringstream md;
  md << "Return over " << horizon << " steps from " << (plans.empty() ? 0 : plans[0].real.size())
     << " probe states (training reward, discounted), imagined by the world model vs driven in SUMO:\n\n";
  md << "| plan | imagined (mean) | real (mean) | imagined - real (RMS) | same sign | ended in SUMO | imagined p(driving at H) |\n"
        "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const PlanProbe& p : plans) {
    double mi = 0, mr = 0, se = 0, driving = 0;
    int same = 0, ended = 0;
    const size_t n = p.real.size();
    for (size_t i = 0; i < n; ++i) {
      mi += p.imagined[i] / n;
      mr += p.real[i] / n;
      se += (p.imagined[i] - p.real[i]) * (p.imagined[i] - p.real[i]) / n;
      same += (p.imagined[i] >= 0) == (p.real[i] >= 0) ? 1 : 0;
      ended += p.real_ended[i];
      driving += p.imagined_driving[i] / n;
    }
    md << "| " << p.name << " | " << FormatFixed(mi, 1) << " | " << FormatFixed(mr, 1) << " | " << FormatFixed(std::sqrt(se), 1) << " | "
       << same << "/" << n << " | " << ended << "/" << n << " | " << FormatFixed(driving, 2) << " |\n";
  }
  md << "\nSign agreement " << FormatFixed(sign_agreement, 2) << "; mean rank correlation of the plans (Spearman) "
     << FormatFixed(rank_correlation, 2) << ".\n";
  return md.str();
}

nlohmann::json ProbeReport::ToJson() const {
  nlohmann::json plans_json = nlohmann::json::array();
  for (const PlanProbe& p : plans)
    plans_json.push_back({{"name", p.name},
                          {"action", p.action},
                          {"imagined", p.imagined},
                          {"real", p.real},
                          {"real_ended", p.real_ended},
                          {"imagined_driving", p.imagined_driving}});
  return {{"horizon", horizon},
          {"plans", plans_json},
          {"sign_agreement", sign_agreement},
          {"rank_correlation", rank_correlation}};
}

OpenLoopReport ProbeOpenLoop(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                             const OpenLoopOptions& o) {
  RequireStepPerAction(agent);
  RequirePositive("--episodes", o.episodes);
  RequirePositive("--horizon", o.horizon);
  const int H = o.horizon;
  OpenLoopReport report;
  report.horizon = H;
  report.driver = o.follower ? "follower" : "policy";
  for (OpenLoopGroup* g : {&report.corners, &report.elsewhere}) {
    g->abs_error.assign(H, 0.0);
    g->real.assign(H, 0.0);
    g->imagined.assign(H, 0.0);
  }
  for (int k = 1; k <= H; k = k < 5 ? k + 2 : k + 5) report.end_leads.push_back(k);
  if (report.end_leads.back() != H) report.end_leads.push_back(H);
  const int leads = static_cast<int>(report.end_leads.size());
  for (const char* reason : {"out_of_lane", "collision", "other"})
    report.ends.push_back({reason, 0, std::vector<double>(leads, 0.0), std::vector<double>(leads, 0.0)});
  const double gamma = agent.config().gamma;
  for (int e = 0; e < o.episodes; ++e) {
    std::vector<agent::ActState> states;  // posterior before each action
    std::vector<std::vector<float>> actions;
    std::vector<double> rewards;
    std::vector<bool> at_corner;
    TerminationReason end = TerminationReason::kNone;
    DriveFiltered(
        env, agent, &env.Reset(MixSeed(o.seed * 7919ULL + e)), o.follower,
        [&](const agent::ActState& state, const std::vector<float>& a, const std::vector<float>&) {
          states.push_back(state);
          actions.push_back(a);
          at_corner.push_back(RouteTurnAheadDeg(env.route().polyline_m, env.ego().center_m, o.corner_ahead_m) >=
                              o.corner_turn_deg);
        },
        [&](const StepResult& r) {
          rewards.push_back(TrainingReward(r, schedule));
          end = r.reason;
        });
    // states[t] is the posterior of o_t; imagining actions[t..t+H) from it
    // predicts rewards[t..t+H) (r_hat(s_{t+1}) is the reward of a_t).
    const int n = static_cast<int>(rewards.size());
    for (int t = 0; t + H <= n; t += 3) {
      const agent::PlanRollout ro = agent.ImagineActions(
          states[t], std::vector<std::vector<float>>(actions.begin() + t, actions.begin() + t + H));
      OpenLoopGroup& g = at_corner[t] ? report.corners : report.elsewhere;
      double sum_r = 0, sum_i = 0;
      for (int k = 0; k < H; ++k) {
        const double real = rewards[t + k], imagined = ro.rewards[k];
        g.abs_error[k] += std::abs(imagined - real);
        g.real[k] += real;
        g.imagined[k] += imagined;
        sum_r += real;
        sum_i += imagined;
      }
      g.sum_abs_error += std::abs(sum_i - sum_r);
      g.sum_real += sum_r;
      g.sum_imagined += sum_i;
      ++g.starts;
      // Imagined state k + 1 stands for real state t + k + 1; state n is the end.
      for (int k = 0; k < H; ++k) {
        if (t + k + 1 == n && IsTerminal(end)) continue;
        const double p = ContinueProbability(ro, static_cast<size_t>(k), gamma);
        report.other_mean_p += p;
        report.other_below_half += p < 0.5 ? 1.0 : 0.0;
        ++report.other_states;
      }
    }
    if (!IsTerminal(end)) continue;
    EndGroup& eg = report.ends[end == TerminationReason::kOutOfLane ? 0 : end == TerminationReason::kCollision ? 1 : 2];
    ++eg.ends;
    for (int j = 0; j < leads; ++j) {
      const int k = std::min(report.end_leads[j], n);  // episodes shorter than the lead: from the start
      const agent::PlanRollout ro =
          agent.ImagineActions(states[n - k], std::vector<std::vector<float>>(actions.end() - k, actions.end()));
      const double p = ContinueProbability(ro, static_cast<size_t>(k - 1), gamma);
      eg.mean_p[j] += p;
      eg.below_half[j] += p < 0.5 ? 1.0 : 0.0;
    }
  }
  for (EndGroup& eg : report.ends)
    for (int j = 0; j < leads && eg.ends > 0; ++j) {
      eg.mean_p[j] /= eg.ends;
      eg.below_half[j] /= eg.ends;
    }
  if (report.other_states > 0) {
    report.other_mean_p /= report.other_states;
    report.other_below_half /= report.other_states;
  }
  for (OpenLoopGroup* g : {&report.corners, &report.elsewhere}) {
    if (g->starts == 0) continue;
    for (int k = 0; k < H; ++k) {
      g->abs_error[k] /= g->starts;
      g->real[k] /= g->starts;
      g->imagined[k] /= g->starts;
    }
    g->sum_abs_error /= g->starts;
    g->sum_real /= g->starts;
    g->sum_imagined /= g->starts;
  }
  return report;
}

std::string OpenLoopReport::Table() const {
  std::ostringstream md;
  md << "Open-loop reward prediction under the " << driver << "'s actions (training reward per step; "
     << corners.starts << " starts before a turn, " << elsewhere.starts << " elsewhere):\n\n";
  md << "| steps ahead | corners: mean abs error | real | imagined | elsewhere: mean abs error | real | imagined |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|\n";
  auto cell = [](const OpenLoopGroup& g, const std::vector<double>& v, int k) {
    return g.starts ? FormatFixed(v[k], 2) : std::string("—");
  };
  for (int k = 0; k < horizon; ++k) {
    if (k != 0 && k != horizon - 1 && (k + 1) % 5 != 0 && k != 2) continue;  // 1, 3, 5, 10, ..., H
    md << "| " << k + 1 << " | " << cell(corners, corners.abs_error, k) << " | " << cell(corners, corners.real, k)
       << " | " << cell(corners, corners.imagined, k) << " | " << cell(elsewhere, elsewhere.abs_error, k) << " | "
       << cell(elsewhere, elsewhere.real, k) << " | " << cell(elsewhere, elsewhere.imagined, k) << " |\n";
  }
  auto sums = [](const OpenLoopGroup& g) {
    return g.starts ? FormatFixed(g.sum_abs_error, 1) + " | " + FormatFixed(g.sum_real, 1) + " | " +
                          FormatFixed(g.sum_imagined, 1)
                    : std::string("— | — | —");
  };
  md << "| sum of " << horizon << " | " << sums(corners) << " | " << sums(elsewhere) << " |\n";
  md << "\nContinuation imagined for the state each episode ended in, from k steps before (mean p(continue); share "
        "below 0.5):\n\n| k |";
  for (const EndGroup& eg : ends) md << " " << eg.reason << " (" << eg.ends << " ends) |";
  md << "\n|---:|";
  for (size_t g = 0; g < ends.size(); ++g) md << "---:|";
  md << "\n";
  for (size_t j = 0; j < end_leads.size(); ++j) {
    md << "| " << end_leads[j] << " |";
    for (const EndGroup& eg : ends)
      md << " " << (eg.ends ? FormatFixed(eg.mean_p[j], 2) + "; " + FormatFixed(eg.below_half[j], 2) : std::string("—"))
         << " |";
    md << "\n";
  }
  md << "\nEvery other imagined state (" << other_states << "): mean p(continue) " << FormatFixed(other_mean_p, 3)
     << ", below 0.5 on " << FormatFixed(other_below_half, 3) << ".\n";
  return md.str();
}

nlohmann::json OpenLoopReport::ToJson() const {
  auto group = [](const OpenLoopGroup& g) {
    return nlohmann::json{{"starts", g.starts},          {"abs_error", g.abs_error},
                          {"real", g.real},              {"imagined", g.imagined},
                          {"sum_abs_error", g.sum_abs_error}, {"sum_real", g.sum_real},
                          {"sum_imagined", g.sum_imagined}};
  };
  nlohmann::json ends_json = nlohmann::json::object();
  for (const EndGroup& eg : ends)
    ends_json[eg.reason] = {{"ends", eg.ends}, {"mean_p", eg.mean_p}, {"below_half", eg.below_half}};
  return {{"horizon", horizon},
          {"driver", driver},
          {"corners", group(corners)},
          {"elsewhere", group(elsewhere)},
          {"end_leads", end_leads},
          {"ends", ends_json},
          {"other_states", other_states},
          {"other_mean_p", other_mean_p},
          {"other_below_half", other_below_half}};
}

FeatureProbeReport ProbeFeatures(DrivingEnv& env, agent::Agent& agent, const FeatureProbeOptions& o) {
  if (o.episodes < 3) throw ConfigError("--episodes", std::to_string(o.episodes), "an integer >= 3 (fit on 2/3, test on 1/3)");
  const int fit_episodes = o.episodes * 2 / 3;
  std::vector<std::vector<float>> features;
  constexpr int kTargets = 4;
  std::vector<std::array<double, kTargets>> targets;  // turn ahead, lateral offset, speed, follower's steer
  std::vector<bool> held_out;
  // Where the route turns >= corner_turn_deg: the follower's steer action
  // against the policy's mode on the same posterior state.
  double turn_abs_follower = 0.0, turn_abs_policy = 0.0, turn_abs_error = 0.0, turn_toward = 0.0;
  std::vector<double> turn_policy_steer, turn_follower_steer;
  int turn_steps = 0;
  for (int e = 0; e < o.episodes; ++e) {
    double turn = 0.0, speed = 0.0, steer = 0.0;
    DriveFiltered(
        env, agent, &env.Reset(MixSeed(o.seed * 104729ULL + e)), /*follower_drives=*/true,
        [&](const agent::ActState& state, const std::vector<float>& taken, const std::vector<float>& policy) {
          std::vector<float> x = state.belief;
          x.insert(x.end(), state.stoch.begin(), state.stoch.end());
          features.push_back(std::move(x));
          turn = RouteTurnAheadSignedDeg(env.route().polyline_m, env.ego().center_m, o.turn_ahead_m);
          speed = env.ego().speed_mps;
          steer = taken[1];
          if (std::abs(turn) >= o.corner_turn_deg) {
            turn_abs_follower += std::abs(taken[1]);
            turn_abs_policy += std::abs(policy[1]);
            turn_abs_error += std::abs(policy[1] - taken[1]);
            turn_toward += taken[1] > 0.0f ? policy[1] : (taken[1] < 0.0f ? -policy[1] : 0.0f);
            turn_policy_steer.push_back(policy[1]);
            turn_follower_steer.push_back(taken[1]);
            ++turn_steps;
          }
        },
        [&](const StepResult& r) {
          targets.push_back({turn, r.lateral_offset_m, speed, steer});
          held_out.push_back(e >= fit_episodes);
        });
  }
  const int n = static_cast<int>(features.size()), d = static_cast<int>(features[0].size()) + 1;
  auto row = [&](int i) {
    Eigen::VectorXd x(d);
    for (int k = 0; k + 1 < d; ++k) x[k] = features[static_cast<size_t>(i)][static_cast<size_t>(k)];
    x[d - 1] = 1.0;  // intercept
    return x;
  };
  Eigen::MatrixXd gram = 1e-2 * Eigen::MatrixXd::Identity(d, d);  // ridge
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(d, kTargets);
  int fit_steps = 0;
  for (int i = 0; i < n; ++i) {
    if (held_out[static_cast<size_t>(i)]) continue;
    const Eigen::VectorXd x = row(i);
    gram.noalias() += x * x.transpose();
    for (int t = 0; t < kTargets; ++t) rhs.col(t) += x * targets[static_cast<size_t>(i)][static_cast<size_t>(t)];
    ++fit_steps;
  }
  const Eigen::MatrixXd w = gram.ldlt().solve(rhs);
  const char* names[kTargets] = {"route turn ahead (deg, + = left)", "lateral offset (m, + = left)", "speed (m/s)",
                                 "the follower's steer action (+ = left)"};
  FeatureProbeReport report;
  report.turn_steps = turn_steps;
  if (turn_steps > 0) {
    report.turn_follower_abs_steer = turn_abs_follower / turn_steps;
    report.turn_policy_abs_steer = turn_abs_policy / turn_steps;
    report.turn_abs_steer_error = turn_abs_error / turn_steps;
    report.turn_policy_toward = turn_toward / turn_steps;
    report.turn_steer_correlation = PearsonCorrelation(turn_policy_steer, turn_follower_steer);
  }
  report.corner_turn_deg = o.corner_turn_deg;
  for (int t = 0; t < kTargets; ++t) {
    double mean = 0.0, se = 0.0, sv = 0.0;
    int m = 0;
    for (int i = 0; i < n; ++i)
      if (held_out[static_cast<size_t>(i)]) mean += targets[static_cast<size_t>(i)][static_cast<size_t>(t)], ++m;
    mean /= std::max(1, m);
    for (int i = 0; i < n; ++i) {
      if (!held_out[static_cast<size_t>(i)]) continue;
      const double y = targets[static_cast<size_t>(i)][static_cast<size_t>(t)], p = row(i).dot(w.col(t));
      se += (p - y) * (p - y);
      sv += (y - mean) * (y - mean);
    }
    report.rows.push_back({names[t], sv > 0 ? 1.0 - se / sv : 0.0, std::sqrt(se / std::max(1, m)), fit_steps, m});
  }
  return report;
}

std::string FeatureProbeReport::Table() const {
  std::ostringstream md;
  md << "Linear read-out of the latent state [h, s] (ridge regression; fitted on "
     << (rows.empty() ? 0 : rows[0].train_steps) << " steps, scored on " << (rows.empty() ? 0 : rows[0].test_steps)
     << " held-out steps of the route follower's episodes):\n\n| quantity | held-out R² | RMSE |\n|---|---:|---:|\n";
  for (const FeatureProbeRow& r : rows) md << "| " << r.target << " | " << FormatFixed(r.r2, 2) << " | " << FormatFixed(r.rmse, 2) << " |\n";
  md << "\nWhere the route turns >= " << FormatFixed(corner_turn_deg, 0) << " deg within the look-ahead (" << turn_steps
     << " steps), steer action in [-1, 1]: the follower's mean |steer| " << FormatFixed(turn_follower_abs_steer, 3)
     << ", the policy's mode on the same states " << FormatFixed(turn_policy_abs_steer, 3) << ", mean |policy - follower| "
     << FormatFixed(turn_abs_steer_error, 3) << ", the policy's mean steer toward the follower's side "
     << FormatFixed(turn_policy_toward, 3) << " (< 0: it steers the other way), correlation of the two "
     << FormatFixed(turn_steer_correlation, 2) << "\n";
  return md.str();
}

nlohmann::json FeatureProbeReport::ToJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const FeatureProbeRow& r : rows)
    out.push_back({{"target", r.target}, {"r2", r.r2}, {"rmse", r.rmse}, {"train_steps", r.train_steps}, {"test_steps", r.test_steps}});
  return {{"features", out},
          {"turns", {{"turn_deg", corner_turn_deg}, {"steps", turn_steps}, {"follower_abs_steer", turn_follower_abs_steer},
                     {"policy_abs_steer", turn_policy_abs_steer}, {"abs_steer_error", turn_abs_steer_error},
                     {"policy_toward", turn_policy_toward}, {"steer_correlation", turn_steer_correlation}}}};
}

TurnProbeReport ProbeTurns(DrivingEnv& env, agent::Agent& agent, const TrainSchedule& schedule,
                           const TurnProbeOptions& o) {
  RequireStepPerAction(agent);
  RequirePositive("--states", o.states);
  RequirePositive("--horizon", o.horizon);
  const std::string type = env.options().obs.types.at(0);
  const double gamma = agent.config().gamma;
  const int imagined = agent.config().horizon;
  const RouteFollower follower;
  TurnProbeReport report;
  report.horizon = o.horizon;
  report.imagined_horizon = imagined;
  report.corner_turn_deg = o.corner_turn_deg;
  report.min_steer = o.min_steer;
  constexpr int kMinPrefix = 10;  // a few frames for the posterior before the probe state
  constexpr int kSteerSteps = 20;  // the steer toward the turn is averaged over the first 2 s
  // A plan driven in SUMO from the probe state (its episode replayed from
  // the seed), the observations filtered into the posterior from `start`:
  // the discounted return over the first `return_steps` actions, and
  // gamma^H times the critic's value at the posterior H = imagined steps in
  // (0 when the episode ended before), beside the objective's w_H v(s_H).
  struct Driven {
    double ret = 0.0, value = 0.0;
  };
  auto drive = [&](uint64_t seed, const std::vector<std::vector<float>>& prefix, const agent::ActState& start,
                   const std::vector<std::vector<float>>& plan, int return_steps) {
    env.Reset(seed);
    for (const auto& a : prefix) env.Step(a[0], a[1]);
    Driven out;
    agent::ActState filtered = start;
    double discount = 1.0;
    for (int t = 0; t < static_cast<int>(plan.size()) && t < std::max(return_steps, imagined); ++t) {
      const std::vector<float>& a = plan[static_cast<size_t>(t)];
      filtered.prev_action = a;  // the model is fed the action taken
      const StepResult& r = env.Step(a[0], a[1]);
      if (t < return_steps) out.ret += discount * TrainingReward(r, schedule);
      discount *= gamma;
      if (r.done) break;
      if (t < imagined) {
        agent.Act(ViewOf(r.obs->Get(type)), &filtered, false);
        if (t + 1 == imagined) out.value = discount * agent.StateValue(filtered);
      }
    }
    return out;
  };
  for (uint64_t attempt = 0; report.left.states < o.states || report.right.states < o.states; ++attempt) {
    if (attempt > static_cast<uint64_t>(40 * o.states))
      throw SimError("egads probe --turns: found " + std::to_string(report.left.states) + " left and " +
                     std::to_string(report.right.states) + " right turns of >= " + FormatFixed(o.corner_turn_deg, 0) +
                     " deg in " + std::to_string(attempt) + " episodes; ask for fewer --states");
    // The follower drives to where it steers into a turn (filtered into the posterior).
    const uint64_t seed = MixSeed(o.seed * 6151ULL + attempt);
    const Observation* obs = &env.Reset(seed);
    agent::ActState state = agent.InitialState();
    std::vector<std::vector<float>> prefix;
    double turn = 0.0;
    bool ended = false;
    for (int t = 0; t < 400 && !ended; ++t) {
      turn = RouteTurnAheadSignedDeg(env.route().polyline_m, env.ego().center_m, o.corner_ahead_m);
      const Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env.options().ego);
      if (t >= kMinPrefix && std::abs(turn) >= o.corner_turn_deg && (turn > 0 ? f.y() : -f.y()) >= o.min_steer) break;
      agent.Act(ViewOf(obs->Get(type)), &state, false);
      std::vector<float> a = {static_cast<float>(f.x()), static_cast<float>(f.y())};
      state.prev_action = a;  // the model is fed the action taken
      prefix.push_back(a);
      const StepResult& r = env.Step(a[0], a[1]);
      obs = r.obs;
      ended = r.done;
    }
    if (ended || std::abs(turn) < o.corner_turn_deg || prefix.size() >= 400) continue;
    TurnGroup& g = turn > 0 ? report.left : report.right;
    if (g.states >= o.states) continue;
    const float side = turn > 0 ? 1.0f : -1.0f;
    const float policy_steer = agent.Act(ViewOf(obs->Get(type)), &state, false)[1];  // the posterior of the probe state
    // The follower's way on from here, closed loop: its actions are the
    // plan. Along its first kSteerSteps steps, the policy's mode on the same
    // states (filtered with the follower's actions) is set beside its steer;
    // filtered on to step H = imagined, they also give the value where the
    // follower's way leads (as `drive` does for the other plans).
    std::vector<std::vector<float>> plans[3];
    double real[3] = {0.0, 0.0, 0.0};
    std::optional<double> follower_value;  // unset when the way is driven fewer than H steps
    {
      agent::ActState along = state;
      double discount = 1.0, policy_toward = 0.0, follower_toward = 0.0;
      int steer_steps = 0;
      for (int t = 0; t < o.horizon; ++t) {
        const float steer = t == 0 ? policy_steer
                            : t < std::max(kSteerSteps, imagined + 1) ? agent.Act(ViewOf(obs->Get(type)), &along, false)[1]
                                                                      : 0.0f;
        if (t < kSteerSteps) {
          policy_toward += side * steer;
          ++steer_steps;
        }
        if (t == imagined) follower_value = discount * agent.StateValue(along);
        const Eigen::Vector2d f = follower.Action(env.ego(), env.route().polyline_m, env.options().ego);
        plans[0].push_back({static_cast<float>(f.x()), static_cast<float>(f.y())});
        along.prev_action = plans[0].back();
        if (t < kSteerSteps) follower_toward += side * plans[0].back()[1];
        const StepResult& r = env.Step(plans[0].back()[0], plans[0].back()[1]);
        real[0] += discount * TrainingReward(r, schedule);
        discount *= gamma;
        obs = r.obs;
        if (r.done) {
          if (t < imagined) follower_value = 0.0;  // ended before step H
          break;
        }
      }
      g.policy_toward += (policy_toward / steer_steps - g.policy_toward) / (g.states + 1);
      g.follower_toward += (follower_toward / steer_steps - g.follower_toward) / (g.states + 1);
      // An episode that ended holds its last action (the model needs H of them).
      while (static_cast<int>(plans[0].size()) < std::max(o.horizon, imagined)) plans[0].push_back(plans[0].back());
    }
    for (const auto& a : plans[0]) {
      plans[1].push_back({a[0], -a[1]});
      plans[2].push_back({a[0], 0.0f});
    }
    std::array<double, 3> objective{}, imagined_return{}, real_value{};
    for (int p = 0; p < 3; ++p) {
      if (p > 0 || !follower_value) {
        // The follower's way is driven again only when its first pass stopped short of step H.
        const Driven d = drive(seed, prefix, state, plans[p], o.horizon);
        if (p > 0) real[p] = d.ret;
        real_value[static_cast<size_t>(p)] = d.value;
      } else {
        real_value[0] = *follower_value;
      }
      const agent::PlanRollout ro = agent.ImagineActions(state, {plans[p].begin(), plans[p].begin() + imagined});
      objective[static_cast<size_t>(p)] = ro.ret + ro.bootstrap;
      imagined_return[static_cast<size_t>(p)] = ro.ret;
    }
    const double n = ++g.states;
    for (size_t p = 0; p < 3; ++p) {
      g.objective[p] += (objective[p] - g.objective[p]) / n;
      g.imagined[p] += (imagined_return[p] - g.imagined[p]) / n;
      g.real[p] += (real[p] - g.real[p]) / n;
      g.real_value[p] += (real_value[p] - g.real_value[p]) / n;
    }
    g.objective_prefers_follower += ((objective[0] > objective[1] ? 1.0 : 0.0) - g.objective_prefers_follower) / n;
    g.real_prefers_follower += ((real[0] > real[1] ? 1.0 : 0.0) - g.real_prefers_follower) / n;
  }
  return report;
}

std::string TurnProbeReport::Table() const {
  std::ostringstream md;
  md << "States where the route turns >= " << FormatFixed(corner_turn_deg, 0)
     << " deg within 20 m and the route follower, which drives there, steers toward the turn by >= "
     << FormatFixed(min_steer, 2) << ". Plans: the follower's next actions, their mirror (steer "
        "negated) and straight on (steer 0). Objective = the imagined return over "
     << imagined_horizon << " steps plus the critic's value there (what the actor climbs); real = SUMO over " << horizon
     << " steps (training reward, discounted):\n\n";
  md << "| turn | states | objective: follower | mirror | straight | real: follower | mirror | straight | follower > "
        "mirror: objective | real | steer toward the turn: policy | follower |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const char* name, const TurnGroup& g) {
    md << "| " << name << " | " << g.states;
    for (double v : g.objective) md << " | " << FormatFixed(v, 1);
    for (double v : g.real) md << " | " << FormatFixed(v, 1);
    md << " | " << FormatFixed(g.objective_prefers_follower, 2) << " | " << FormatFixed(g.real_prefers_follower, 2)
       << " | " << FormatFixed(g.policy_toward, 3) << " | " << FormatFixed(g.follower_toward, 3) << " |\n";
  };
  row("left", left);
  row("right", right);
  md << "\nSteer actions in [-1, 1], mean over the first 2 s of the follower's way (the policy's mode on the same states); toward the turn > 0.\n";
  md << "\nThe objective's two parts, imagined return over " << imagined_horizon
     << " steps + the critic's value there, by plan (follower | mirror | straight), and the same critic on the "
        "state SUMO reaches after those steps (filtered from the real images, discounted alike; 0 where the episode "
        "ended):\n\n| turn | imagined return | value | value where SUMO goes |\n|---|---|---|---|\n";
  for (const auto& [name, g] : {std::pair<const char*, const TurnGroup&>{"left", left}, {"right", right}}) {
    md << "| " << name << " |";
    for (size_t p = 0; p < 3; ++p) md << (p ? " / " : " ") << FormatFixed(g.imagined[p], 1);
    md << " |";
    for (size_t p = 0; p < 3; ++p) md << (p ? " / " : " ") << FormatFixed(g.objective[p] - g.imagined[p], 1);
    md << " |";
    for (size_t p = 0; p < 3; ++p) md << (p ? " / " : " ") << FormatFixed(g.real_value[p], 1);
    md << " |\n";
  }
  return md.str();
}

nlohmann::json TurnProbeReport::ToJson() const {
  auto group = [](const TurnGroup& g) {
    return nlohmann::json{{"states", g.states},
                          {"objective", {{"follower", g.objective[0]}, {"mirror", g.objective[1]}, {"straight", g.objective[2]}}},
                          {"imagined_return", {{"follower", g.imagined[0]}, {"mirror", g.imagined[1]}, {"straight", g.imagined[2]}}},
                          {"real", {{"follower", g.real[0]}, {"mirror", g.real[1]}, {"straight", g.real[2]}}},
                          {"real_value", {{"follower", g.real_value[0]}, {"mirror", g.real_value[1]}, {"straight", g.real_value[2]}}},
                          {"objective_prefers_follower", g.objective_prefers_follower},
                          {"real_prefers_follower", g.real_prefers_follower},
                          {"policy_toward", g.policy_toward},
                          {"follower_toward", g.follower_toward}};
  };
  return {{"horizon", horizon}, {"imagined_horizon", imagined_horizon}, {"turn_deg", corner_turn_deg}, {"min_steer", min_steer},
          {"left", group(left)}, {"right", group(right)}};
}

}  // namespace egads
