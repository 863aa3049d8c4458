// Background traffic and route files.
//
// A routes file (routes/town03.rou.xml) is a SUMO routes file whose <route>
// elements form pools by id prefix: "bg_*" for background traffic,
// "ego_random_*" and "ego_roundabout_*" for the ego's two route modes. It
// may also hold ordinary <vehicle>/<flow>/<trip> elements, which SUMO then
// runs as they are. Without a routes file every pool is drawn at run time
// from the network graph with a seeded RNG.
//
//   egads::RoutesFile file = egads::ReadRoutesFile("routes/town03.rou.xml", planner);
//   egads::TrafficManager traffic(sumo, planner, {.vehicles = 150}, file.background);
//   traffic.Populate(rng, ego_start_m);        // after SumoSession::Reload
//   traffic.TopUp(rng, ego_position_m);        // every few steps
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "egads/sim/route_planner.h"
#include "egads/sim/sumo_session.h"

namespace egads {

struct NamedRoute {
  std::string id;
  std::vector<std::string> edges;
};

struct RoutesFile {
  std::string path;
  std::vector<NamedRoute> background;      // bg_*
  std::vector<NamedRoute> ego_random;      // ego_random_*
  std::vector<NamedRoute> ego_roundabout;  // ego_roundabout_*
  bool has_vehicles = false;               // <vehicle>, <flow> or <trip> elements for SUMO
};

// Reads and validates a routes file against the network: every route's
// edges must exist and connect (egads::ConfigError names route, edge, file).
RoutesFile ReadRoutesFile(const std::string& path, const RoutePlanner& planner);

// Writes pools as a routes file, atomically (temporary name, then rename).
void WriteRoutesFile(const std::string& path, const RoutesFile& routes, const std::string& comment);

struct TrafficOptions {
  int vehicles = 150;               // background vehicles kept in the network
  double min_route_m = 400.0;       // length of generated background routes
  double max_route_m = 3000.0;
  int route_pool = 300;             // routes generated when no file gives them
  double spawn_clearance_m = 60.0;  // top-ups depart at least this far from the ego
  void Validate() const;
};

class TrafficManager {
 public:
  TrafficManager(SumoSession& sumo, const RoutePlanner& planner, TrafficOptions options,
                 std::vector<NamedRoute> pool, uint64_t seed);

  // Registers the pool's routes with a freshly (re)loaded simulation and
  // inserts options.vehicles vehicles at random free positions.
  void Populate(std::mt19937_64& rng);
  // Adds vehicles at the start of their routes until the count is back at
  // the target, away from the ego.
  void TopUp(std::mt19937_64& rng, const Eigen::Vector2d& ego_position_m);
  const std::vector<NamedRoute>& pool() const { return pool_; }
  const TrafficOptions& options() const { return options_; }

 private:
  void Spawn(std::mt19937_64& rng, const std::string& depart_pos, const Eigen::Vector2d* avoid);

  SumoSession& sumo_;
  const RoutePlanner& planner_;
  TrafficOptions options_;
  std::vector<NamedRoute> pool_;
  std::vector<Eigen::Vector2d> pool_start_m_;  // first point of each pool route
  int next_id_ = 0;
};

// Background routes drawn from the network graph, `count` of them, ids bg_0...
std::vector<NamedRoute> GenerateBackgroundRoutes(const RoutePlanner& planner, int count,
                                                 double min_length_m, double max_length_m,
                                                 std::mt19937_64& rng);

}  // namespace egads
