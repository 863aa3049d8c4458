// egads routes: write a routes file of route pools for a network, the way
// routes/town03..06.rou.xml are made (tools/make_routes.sh).
#include <iostream>
#include <memory>
#include <random>

#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/sim/net_file.h"
#include "egads/sim/route_planner.h"
#include "egads/sim/traffic.h"

namespace egads::cli {
namespace {

struct RoutesArgs {
  std::string net, out;
  uint64_t seed = 1;
  int background = 300, ego = 100;
  double min_ego_m = 150.0, max_ego_m = 280.0;
};

std::vector<NamedRoute> EgoPool(const RoutePlanner& planner, const RoutesArgs& a, bool roundabout,
                                std::mt19937_64& rng) {
  std::vector<NamedRoute> pool;
  const std::string prefix = roundabout ? "ego_roundabout_" : "ego_random_";
  RouteRequest request{.min_length_m = a.min_ego_m, .max_length_m = a.max_ego_m, .through_roundabout = roundabout};
  for (int i = 0; i < a.ego; ++i) {
    std::optional<Route> r = planner.RandomRoute(rng, request);
    if (!r) break;
    pool.push_back({prefix + std::to_string(i), r->edges});
  }
  return pool;
}

void RunRoutes(const RoutesArgs& a) {
  if (a.background < 0) throw egads::ConfigError("--background", std::to_string(a.background), "an integer >= 0");
  if (a.ego < 1) throw egads::ConfigError("--ego", std::to_string(a.ego), "an integer >= 1");
  if (!(a.min_ego_m > 10 && a.min_ego_m < a.max_ego_m))
    throw egads::ConfigError("--min-ego-m", std::to_string(a.min_ego_m), "a length in (10, --max-ego-m)");
  NetFile net = ReadNetFile(a.net);
  RoutePlanner planner(net);
  std::mt19937_64 rng(a.seed);
  RoutesFile file;
  file.background = GenerateBackgroundRoutes(planner, a.background, TrafficOptions{}.min_route_m,
                                             TrafficOptions{}.max_route_m, rng);
  file.ego_random = EgoPool(planner, a, false, rng);
  if (file.ego_random.empty())
    throw egads::ConfigError("--min-ego-m/--max-ego-m", std::to_string(a.min_ego_m) + ".." + std::to_string(a.max_ego_m),
                             "a length range with routes on " + a.net);
  if (planner.HasRoundabout()) file.ego_roundabout = EgoPool(planner, a, true, rng);
  WriteRoutesFile(a.out, file,
                  "route pools for " + net.path + ", made by egads routes (seed " + std::to_string(a.seed) + ")");
  std::cerr << a.out << ": " << file.background.size() << " background, " << file.ego_random.size()
            << " random-mode and " << file.ego_roundabout.size() << " roundabout-mode ego routes\n";
}

}  // namespace

void AddRoutesCommand(CLI::App& app) {
  auto args = std::make_shared<RoutesArgs>();
  CLI::App* cmd = app.add_subcommand("routes", "Write route pools (background, ego random, ego roundabout) for a network");
  cmd->add_option("--net", args->net, "SUMO network (.net.xml)")->required();
  cmd->add_option("--out", args->out, "Routes file to write (.rou.xml)")->required();
  cmd->add_option("--seed", args->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  cmd->add_option("--background", args->background, "Background routes in the pool")->capture_default_str();
  cmd->add_option("--ego", args->ego, "Ego routes per mode")->capture_default_str();
  cmd->add_option("--min-ego-m", args->min_ego_m, "Shortest ego route (m)")->capture_default_str();
  cmd->add_option("--max-ego-m", args->max_ego_m, "Longest ego route (m)")->capture_default_str();
  cmd->callback([args] { RunRoutes(*args); });
}

}  // namespace egads::cli
