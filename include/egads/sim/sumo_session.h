// The one owner of the SUMO simulation: starts it (libsumo in-process, or
// sumo-gui through libtraci with options.gui), reloads it between episodes,
// steps it, and converts between SUMO's conventions and ours (VehicleState:
// box centre, yaw CCW from east). libsumo holds one simulation per process,
// so at most one SumoSession may be alive at a time.
//
//   egads::SumoSession sumo({.net_file = "networks/town03/town03.net.xml", .seed = 1});
//   sumo.AddRoute("r0", {"E1", "E2"});
//   sumo.AddVehicle("car0", "r0", {});
//   sumo.Step();
//   std::vector<egads::VehicleState> cars;
//   sumo.QueryVehicles(&cars);
//
// Every libsumo failure surfaces as egads::SimError naming the call and the
// object (vehicle, route) involved. For fault-injection tests, the
// environment variable EGADS_FAULT_SIM_STEP=N makes the N-th Step() of the
// process throw SimError once.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "egads/sim/road_network.h"
#include "egads/sim/vehicle_state.h"

namespace egads {
namespace detail {
class SumoBackend;
}

struct SumoOptions {
  std::string net_file;
  std::vector<std::string> route_files;  // passed to SUMO with -r (vehicles, flows, routes)
  std::vector<std::string> additional_files;  // --additional-files (bus stops, vType distributions, ...)
  uint64_t seed = 1;
  double step_length_s = 0.1;
  bool gui = false;                      // sumo-gui through libtraci
  int gui_delay_ms = 50;                 // sumo-gui's delay per simulation step
  std::vector<std::string> extra_args;   // appended to SUMO's command line
};

struct VehicleSpawn {
  std::string type = "DEFAULT_VEHTYPE";
  std::string depart_lane = "best";
  std::string depart_pos = "base";
  std::string depart_speed = "0";
};

inline constexpr double kMoveToXYRadiusM = 15.0;

// The match radius for SumoSession::PlaceVehicle at point p:
// kMoveToXYRadiusM (SUMO's default of 100 m makes every call scan many
// lanes) or, where no lane of roads is that close, a radius that reaches
// the nearest one. With no lane within its radius, moveToXY (SUMO 1.15)
// asserts on a lane position it never set and aborts the process: a
// policy that drove far off the road killed a training run, and again on
// every restart from its checkpoint.
double MoveToXYMatchRadius(const RoadNetwork& roads, const Eigen::Vector2d& p);

// Where PlaceVehicle asks moveToXY to put a vehicle's front, and the match
// radius it gives it.
struct MoveToXYTarget {
  Eigen::Vector2d front_m = Eigen::Vector2d::Zero();
  double match_radius_m = kMoveToXYRadiusM;
};
// The target for a vehicle whose front is at p: p itself, with
// MoveToXYMatchRadius, wherever some lane of roads within that radius has p
// beside it (its nearest point on the lane's centre line is not one of the
// line's two ends with p beyond it). SUMO 1.15's moveToXY (keepRoute 2)
// calls every other lane an ambiguous match, and with none left it asserts
// on the lane position it never set, as past a dead end: there the target
// is the nearest lane's nearest point, kept 0.5 m inside its ends.
MoveToXYTarget MoveToXYTargetFor(const RoadNetwork& roads, const Eigen::Vector2d& p);

class SumoSession {
 public:
  explicit SumoSession(SumoOptions options);
  ~SumoSession();
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;

  // A fresh simulation of the same network and files with a new seed.
  void Reload(uint64_t seed);
  void Step();
  double time_s() const;
  const SumoOptions& options() const { return options_; }
  // SUMO arguments appended from the next Reload on (e.g. an FCD output
  // file per episode).
  void set_extra_args(std::vector<std::string> args) { options_.extra_args = std::move(args); }

  void AddRoute(const std::string& route_id, const std::vector<std::string>& edges);
  // A vehicle type copied from SUMO's default passenger car, with its own
  // size and speed cap, and when accel_limit_mps2 > 0 its driver model's
  // acceleration and every deceleration (normal, apparent, emergency) capped
  // at that.
  void AddVehicleType(const std::string& type_id, double length_m, double width_m,
                      double max_speed_mps, double accel_limit_mps2 = 0.0);
  void AddVehicle(const std::string& vehicle_id, const std::string& route_id, const VehicleSpawn& spawn);
  void RemoveVehicle(const std::string& vehicle_id);

  // The vehicle's state, or nullopt when it is not in the network (not yet
  // inserted, arrived, or teleporting).
  std::optional<VehicleState> Vehicle(const std::string& vehicle_id);
  // States of all vehicles in the network except `exclude_id`, into *out
  // (cleared first; its capacity is reused between steps). Returns whether
  // `exclude_id` is in the network, and then its state in *excluded_state
  // when that is given.
  bool QueryVehicles(std::vector<VehicleState>* out, const std::string& exclude_id = "",
                     VehicleState* excluded_state = nullptr);
  int VehicleCount();
  int PendingCount();
  // The signal of each link the traffic light controls, by link index
  // (SUMO's r, y, g, G, s, u, o, O).
  std::string TrafficLightState(const std::string& tls_id);

  // Places a vehicle at a pose of ours (moveToXY, keepRoute=2), with the
  // speed it has there; SUMO's traffic reacts to it. SUMO maps the vehicle's
  // front, the pose's own or target.front_m, onto a lane within the match
  // radius (see MoveToXYTargetFor: there must be one beside it).
  void PlaceVehicle(const std::string& vehicle_id, const VehicleState& pose);
  void PlaceVehicle(const std::string& vehicle_id, const VehicleState& pose, const MoveToXYTarget& target);
  // Turns off SUMO's own speed and lane-change control of a vehicle.
  void SetExternalControl(const std::string& vehicle_id);
  void TrackInGui(const std::string& vehicle_id);

 private:
  std::vector<std::string> CommandLine(uint64_t seed) const;
  const std::pair<double, double>& Shape(const std::string& vehicle_id);

  SumoOptions options_;
  std::unique_ptr<detail::SumoBackend> backend_;
  std::unordered_map<std::string, std::pair<double, double>> shapes_;  // id -> (length, width)
  std::vector<std::string> ids_;
};

// Sets SUMO_HOME to /usr/share/sumo when it is unset, so that SUMO validates
// XML against its local schemas instead of fetching them from the web.
void EnsureSumoHome();

}  // namespace egads
