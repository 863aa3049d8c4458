// The driving environment: one ego car on a route through SUMO traffic,
// stepped at dt = 0.1 s, returning images, the reward terms of f1/f2, the
// safety figures and a termination reason.
//
//   egads::EnvOptions opts;
//   opts.net_file = "networks/town03/town03.net.xml";
//   opts.obs.types = {"birdeye"};
//   egads::DrivingEnv env(opts);
//   env.Reset();
//   for (;;) {
//     const egads::StepResult& r = env.Step(/*accel=*/0.3, /*steer=*/0.0);   // actions in [-1, 1]
//     if (r.done) break;
//   }
//   egads::EpisodeRecord m = env.episode();    // distance, returns, route completion, ...
//
// Control: with EgoControl::kAgent the ego's own kinematic bicycle
// (EgoVehicle) moves it and SUMO only receives the pose (moveToXY,
// keepRoute=2), so traffic reacts to it. With EgoControl::kSumoExpert SUMO's
// driver model drives the ego along its route, capped at the desired speed
// (the expert of `egads drive --policy sumo` and of demonstrations); Step's
// actions are then ignored and the actions the expert took are reported,
// recovered from its motion.
//
// "In lane" means near the centre line of any lane of the route's edges or
// of the junction lanes between them, so lane changes along the route are
// allowed; the lateral offset is the distance to the nearest such lane.
// Off-road means outside every drivable lane of the network.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "egads/env/metrics.h"
#include "egads/env/reward.h"
#include "egads/env/step_scorer.h"
#include "egads/env/termination.h"
#include "egads/sense/observation.h"
#include "egads/sense/rasterizer.h"
#include "egads/sense/safety.h"
#include "egads/sim/ego_vehicle.h"
#include "egads/sim/net_file.h"
#include "egads/sim/road_network.h"
#include "egads/sim/route_planner.h"
#include "egads/sim/sumo_session.h"
#include "egads/sim/traffic.h"

namespace egads {

enum class RouteMode { kRandom, kRoundabout };
enum class EgoControl { kAgent, kSumoExpert };

// "random" / "roundabout"; anything else is a ConfigError naming `key`.
RouteMode ParseRouteMode(const std::string& value, const std::string& key = "mode");
std::string ToString(RouteMode mode);

struct EnvOptions {
  std::string net_file;
  std::string routes_file;              // optional: route pools and/or SUMO traffic
  // A whole scenario's other files (egads --sumocfg, --additional): more SUMO
  // demand, run beside the generated background traffic, and additional
  // files (bus stops, vType distributions, ...) SUMO loads with them.
  std::vector<std::string> sumo_route_files;
  std::vector<std::string> additional_files;
  RouteMode mode = RouteMode::kRandom;
  EgoControl control = EgoControl::kAgent;
  uint64_t seed = 1;
  bool gui = false;        // sumo-gui through libtraci, following the ego (needs a display)
  int gui_delay_ms = 50;   // sumo-gui's delay per 0.1 s step (100 = real time)
  // Generated ego routes: at the desired 8 m/s the longest takes 35 s, which
  // leaves time for a red light within the 50 s of a 500-step episode.
  double min_route_m = 150.0;
  double max_route_m = 280.0;
  double destination_tolerance_m = 5.0; // reached when this close to the route's end
  int traffic_topup_interval = 10;      // steps between traffic top-ups
  double neighbour_range_m = 50.0;      // vehicles farther from the ego are not passed on
  double level_separation_m = 3.0;      // vehicles this much higher or lower are on another level
  TrafficOptions traffic;
  EgoOptions ego;
  RewardOptions reward;
  TerminationOptions termination;
  TtcOptions ttc;
  ObservationOptions obs;

  // Throws ConfigError naming the key ("env.max_route_m", ...).
  void Validate() const;
};


class DrivingEnv {
 public:
  explicit DrivingEnv(EnvOptions options);
  ~DrivingEnv();

  // Starts a new episode (a fresh simulation seeded from the options' seed
  // and the episode count, or from `seed`), returning the first images.
  const Observation& Reset(std::optional<uint64_t> seed = std::nullopt);
  // One step of 0.1 s. Actions in [-1, 1] (accel, steer); ignored under
  // EgoControl::kSumoExpert. Calling Step after done is a programmer error.
  const StepResult& Step(double accel_action, double steer_action);

  // The termination rule from the next Reset on (e.g. a more lenient one
  // for training episodes than for evaluation). Call between episodes.
  void SetTermination(const TerminationOptions& termination);

  // Replaces a simulation that failed (a SimError from Reset or Step) with a
  // new one on the same options; the next Reset starts a clean episode. The
  // rasterizer's history and every other piece of state outside SUMO stay.
  void RestartSimulation();

  // The episode so far; final once a step returned done.
  EpisodeRecord episode() const;
  const Route& route() const { return route_; }
  const VehicleState& ego() const { return ego_state_; }
  const std::vector<VehicleState>& neighbours() const { return neighbours_; }
  const RoadNetwork& roads() const { return roads_; }
  const NetFile& net() const { return net_; }
  const EnvOptions& options() const { return options_; }
  SumoSession& sumo() { return *sumo_; }
  int episodes_started() const { return episodes_started_; }

  // Seconds spent in each part of Step since construction (for benchmarks).
  struct Timing {
    double sim_s = 0, query_s = 0, raster_s = 0, safety_s = 0;
    int steps = 0;
  };
  const Timing& timing() const { return timing_; }

 private:
  Route PickRoute(std::mt19937_64& rng) const;
  VehicleState StartPose() const;
  void Observe();
  void SelectNeighbours();
  void SpawnEgo();
  void PlaceEgo();  // our ego's pose into SUMO

  EnvOptions options_;
  NetFile net_;
  RoadNetwork roads_;
  RoutePlanner planner_;
  RoutesFile routes_file_;
  SumoOptions sumo_options_;
  std::unique_ptr<SumoSession> sumo_;
  std::unique_ptr<TrafficManager> traffic_;
  std::unique_ptr<Rasterizer> raster_;
  std::unique_ptr<TrafficSignals> signals_;  // when obs.traffic_lights and the net has lights
  std::vector<SignalMark> signal_marks_;
  EgoVehicle ego_;
  StepScorer scorer_;
  std::mt19937_64 rng_;

  Route route_;
  std::string ego_id_;
  int ego_respawns_ = 0;
  bool ego_in_sumo_ = false;
  bool ego_was_in_sumo_ = false;
  VehicleState ego_state_;
  std::vector<VehicleState> all_vehicles_, neighbours_;
  int episodes_started_ = 0;
  StepResult result_;
  double observed_steer_rad_ = 0.0;  // the wheel angle the steer gauge shows: the last step's actual one
  Observation empty_obs_;
  Timing timing_;
};

}  // namespace egads
