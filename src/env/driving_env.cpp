#include "egads/env/driving_env.h"

#include <chrono>
#include <cmath>

#include "egads/common/error.h"
#include "egads/common/seed.h"

namespace egads {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr const char* kEgoType = "egads_ego";


}  // namespace

RouteMode ParseRouteMode(const std::string& value, const std::string& key) {
  if (value == "random") return RouteMode::kRandom;
  if (value == "roundabout") return RouteMode::kRoundabout;
  throw ConfigError(key, value, "one of: random, roundabout");
}

std::string ToString(RouteMode mode) { return mode == RouteMode::kRandom ? "random" : "roundabout"; }

void EnvOptions::Validate() const {
  if (net_file.empty()) throw ConfigError("env.net", "", "the path of a SUMO .net.xml file");
  if (!(min_route_m > 10.0 && min_route_m < max_route_m))
    throw ConfigError("env.min_route_m", FormatValue(min_route_m), "a length in (10, env.max_route_m)");
  if (!(destination_tolerance_m > 0.0 && destination_tolerance_m < min_route_m))
    throw ConfigError("env.destination_tolerance_m", FormatValue(destination_tolerance_m),
                      "a length in (0, env.min_route_m)");
  if (traffic_topup_interval < 1)
    throw ConfigError("env.traffic_topup_interval", std::to_string(traffic_topup_interval), "an integer >= 1");
  if (!(level_separation_m > 0.0))
    throw ConfigError("env.level_separation_m", FormatValue(level_separation_m), "a height > 0");
  if (!(neighbour_range_m >= obs.range_m))
    throw ConfigError("env.neighbour_range_m", FormatValue(neighbour_range_m), "a range >= obs.range_m");
  traffic.Validate();
  ego.Validate();
  reward.Validate();
  termination.Validate();
  ttc.Validate();
  obs.Validate();
  if (std::abs(termination.dt_s - ego.dt_s) > 1e-9)
    throw ConfigError("termination.dt_s", FormatValue(termination.dt_s), "the same step as ego.dt_s");
}

DrivingEnv::DrivingEnv(EnvOptions options)
    : options_(std::move(options)),
      net_((options_.Validate(), ReadNetFile(options_.net_file))),
      roads_(net_.DrivableLanes()),
      planner_(net_),
      ego_(options_.ego),
      scorer_(roads_, options_),
      rng_(options_.seed) {
  if (!options_.routes_file.empty()) routes_file_ = ReadRoutesFile(options_.routes_file, planner_);
  if (options_.mode == RouteMode::kRoundabout && !planner_.HasRoundabout() && routes_file_.ego_roundabout.empty())
    throw ConfigError("mode", "roundabout", "a network with a roundabout, and " + options_.net_file + " has none");
  sumo_options_.net_file = options_.net_file;
  // Additional files first: SUMO reads them before the routes, which may stop at their bus stops.
  sumo_options_.additional_files = options_.additional_files;
  if (routes_file_.has_vehicles) sumo_options_.route_files = {options_.routes_file};
  for (const std::string& f : options_.sumo_route_files) sumo_options_.route_files.push_back(f);
  sumo_options_.seed = options_.seed;
  sumo_options_.step_length_s = options_.ego.dt_s;
  sumo_options_.gui = options_.gui;
  sumo_options_.gui_delay_ms = options_.gui_delay_ms;
  sumo_ = std::make_unique<SumoSession>(sumo_options_);
  traffic_ = std::make_unique<TrafficManager>(*sumo_, planner_, options_.traffic, routes_file_.background,
                                              MixSeed(options_.seed));
  if (!options_.obs.types.empty()) raster_ = std::make_unique<Rasterizer>(roads_, options_.obs);
  if (raster_ && options_.obs.traffic_lights) {
    signals_ = std::make_unique<TrafficSignals>(net_);
    if (signals_->empty()) signals_.reset();  // a network without lights: nothing to draw
  }
}

void DrivingEnv::RestartSimulation() {
  traffic_.reset();
  sumo_.reset();  // libsumo allows one simulation per process: close the old one first
  sumo_ = std::make_unique<SumoSession>(sumo_options_);
  traffic_ = std::make_unique<TrafficManager>(*sumo_, planner_, options_.traffic, routes_file_.background,
                                              MixSeed(options_.seed));
  episodes_started_ = std::max(episodes_started_, 1);  // the next Reset reloads with its episode seed
}

DrivingEnv::~DrivingEnv() = default;

Route DrivingEnv::PickRoute(std::mt19937_64& rng) const {
  const bool roundabout = options_.mode == RouteMode::kRoundabout;
  const auto& pool = roundabout ? routes_file_.ego_roundabout : routes_file_.ego_random;
  if (!pool.empty())
    return planner_.MakeRoute(pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)].edges);
  RouteRequest request{.min_length_m = options_.min_route_m, .max_length_m = options_.max_route_m,
                       .through_roundabout = roundabout};
  std::optional<Route> route = planner_.RandomRoute(rng, request);
  if (!route)
    throw ConfigError("env.min_route_m/max_route_m",
                      FormatValue(options_.min_route_m) + ".." + FormatValue(options_.max_route_m),
                      "a length range for which " + options_.net_file + " has " +
                          (roundabout ? "roundabout " : "") +
                          "routes (for shorter ones: --set env.min_route_m=50 --set env.max_route_m=150, or those keys "
                          "of a config)");
  return *route;
}

VehicleState DrivingEnv::StartPose() const {
  // Box centre a little way along the route, heading along it.
  const auto& pts = route_.polyline_m;
  const double s_target = 0.5 * options_.ego.length_m + 1.0;
  double s = 0.0;
  size_t k = 1;
  while (k + 1 < pts.size() && s + (pts[k] - pts[k - 1]).norm() < s_target) s += (pts[k] - pts[k - 1]).norm(), ++k;
  Eigen::Vector2d dir = (pts[k] - pts[k - 1]).normalized();
  VehicleState pose;
  pose.id = ego_id_;
  pose.center_m = pts[k - 1] + std::min(s_target - s, (pts[k] - pts[k - 1]).norm()) * dir;
  pose.yaw_rad = std::atan2(dir.y(), dir.x());
  pose.length_m = options_.ego.length_m;
  pose.width_m = options_.ego.width_m;
  return pose;
}

void DrivingEnv::PlaceEgo() {
  const VehicleState pose = ego_.State();
  sumo_->PlaceVehicle(ego_id_, pose, MoveToXYTargetFor(roads_, pose.Front()));
}

void DrivingEnv::SpawnEgo() {
  ego_id_ = ego_respawns_ == 0 ? options_.ego.id : options_.ego.id + "#" + std::to_string(ego_respawns_);
  if (options_.control == EgoControl::kAgent) {
    sumo_->AddVehicle(ego_id_, "egads_ego_route", {.type = kEgoType});
    PlaceEgo();
    sumo_->SetExternalControl(ego_id_);
  } else {
    sumo_->AddVehicle(ego_id_, "egads_ego_route", {.type = kEgoType, .depart_lane = "best", .depart_pos = "base"});
  }
}

const Observation& DrivingEnv::Reset(std::optional<uint64_t> seed) {
  const uint64_t episode_seed = seed ? *seed : MixSeed(options_.seed + 1000003ULL * episodes_started_);
  ++episodes_started_;
  std::mt19937_64 rng(episode_seed);
  if (episodes_started_ > 1 || seed) sumo_->Reload(episode_seed);
  route_ = PickRoute(rng);
  ego_respawns_ = 0;
  ego_id_ = options_.ego.id;
  // The expert drives within the bicycle's acceleration limit, so that what
  // it does is something the agent's actions can do too.
  sumo_->AddVehicleType(kEgoType, options_.ego.length_m, options_.ego.width_m, options_.reward.desired_speed_mps,
                        options_.control == EgoControl::kSumoExpert ? options_.ego.max_accel_mps2 : 0.0);
  sumo_->AddRoute("egads_ego_route", route_.edges);
  ego_.Reset(StartPose());
  SpawnEgo();
  // The ego goes in first, so that background cars placed at random free
  // positions find it in their way.
  sumo_->Step();
  traffic_->Populate(rng);
  sumo_->Step();
  if (options_.gui) sumo_->TrackInGui(ego_id_);
  rng_.seed(MixSeed(episode_seed));
  if (raster_) raster_->Reset();

  VehicleState sumo_ego;
  ego_in_sumo_ = sumo_->QueryVehicles(&all_vehicles_, ego_id_, &sumo_ego);
  ego_state_ = options_.control == EgoControl::kSumoExpert && ego_in_sumo_ ? sumo_ego : ego_.State();
  if (ego_in_sumo_) ego_state_.z_m = sumo_ego.z_m;
  if (options_.control == EgoControl::kSumoExpert) ego_.Reset(ego_state_);
  ego_was_in_sumo_ = ego_in_sumo_;
  SelectNeighbours();
  scorer_.Reset(route_, ego_state_);
  result_ = StepResult{};
  observed_steer_rad_ = 0.0;
  Observe();
  return *result_.obs;
}

void DrivingEnv::SelectNeighbours() {
  SelectNearby(all_vehicles_, ego_state_, options_.neighbour_range_m, options_.level_separation_m, &neighbours_);
}

void DrivingEnv::Observe() {
  if (!raster_) {
    result_.obs = &empty_obs_;
    return;
  }
  auto t0 = Clock::now();
  signal_marks_.clear();
  if (signals_) {
    // Every lane end the view can hold: its far corners lie within range_m of the ego.
    signals_->Marks(ego_state_.center_m, options_.obs.range_m, route_.corridor_lane_ids,
                    [&](const std::string& tls) { return sumo_->TrafficLightState(tls); }, &signal_marks_);
  }
  result_.obs = &raster_->Render(ego_state_, neighbours_, route_.polyline_m, signal_marks_,
                                 {.steer_rad = observed_steer_rad_, .out_of_lane_m = scorer_.out_of_lane_distance_m()});
  timing_.raster_s += SecondsSince(t0);
}

const StepResult& DrivingEnv::Step(double accel_action, double steer_action) {
  EGADS_CHECK(scorer_.started(), "call Reset() before Step()");
  EGADS_CHECK(!scorer_.done(), "episode already ended (" << ToString(scorer_.reason())
                                                              << "); call Reset()");
  const VehicleState before = ego_state_;
  const bool expert = options_.control == EgoControl::kSumoExpert;
  StepResult& r = result_;
  r = StepResult{};

  auto t0 = Clock::now();
  if (!expert) {
    ego_.Step(accel_action, steer_action);
    if (!ego_in_sumo_) {
      // SUMO took the ego out (it drove past the end of its route, or far
      // off every lane): put it back under a fresh id.
      ++ego_respawns_;
      SpawnEgo();
    }
    PlaceEgo();
  }
  sumo_->Step();
  if (sumo_->time_s() > 0 && (scorer_.steps() + 1) % options_.traffic_topup_interval == 0)
    traffic_->TopUp(rng_, before.center_m);
  timing_.sim_s += SecondsSince(t0);

  auto t1 = Clock::now();
  VehicleState sumo_ego;
  ego_in_sumo_ = sumo_->QueryVehicles(&all_vehicles_, ego_id_, &sumo_ego);
  // SUMO removing the expert ego means it arrived at the end of its route.
  const bool ego_arrived = expert && !ego_in_sumo_ && ego_was_in_sumo_;
  ego_was_in_sumo_ |= ego_in_sumo_;
  if (expert && ego_in_sumo_) {
    ego_state_ = sumo_ego;
  } else if (!expert) {
    ego_state_ = ego_.State();
    if (ego_in_sumo_) ego_state_.z_m = sumo_ego.z_m;  // the level SUMO mapped the ego to
  }
  SelectNeighbours();
  timing_.query_s += SecondsSince(t1);

  auto t2 = Clock::now();
  Actuation actuation;
  if (expert) {
    actuation = ActuationFromMotion(before, ego_state_, options_.ego);
  } else {
    PhysicalAction a = ego_.ToPhysical(accel_action, steer_action);
    actuation = {.accel_mps2 = ego_.accel_mps2(),
                 .steer_rad = ego_.actual_steer_rad(),
                 .commanded_steer_rad = ego_.commanded_steer_rad(),
                 .action = {a.accel_mps2 / options_.ego.max_accel_mps2, a.steer_rad / options_.ego.max_steer_rad}};
  }
  scorer_.Score(before, ego_state_, neighbours_, actuation, ego_arrived, &r);
  observed_steer_rad_ = actuation.steer_rad;
  timing_.safety_s += SecondsSince(t2);
  ++timing_.steps;

  Observe();
  return r;
}

void DrivingEnv::SetTermination(const TerminationOptions& termination) {
  termination.Validate();
  if (std::abs(termination.dt_s - options_.ego.dt_s) > 1e-9)
    throw ConfigError("termination.dt_s", FormatValue(termination.dt_s), "the same step as ego.dt_s");
  options_.termination = termination;
  scorer_.SetTermination(termination);
}

EpisodeRecord DrivingEnv::episode() const {
  return scorer_.episode();
}

}  // namespace egads
