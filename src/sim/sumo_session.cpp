#include "egads/sim/sumo_session.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>

#include "egads/common/error.h"
#include "egads/common/list.h"
#include "sumo_backend.h"

namespace egads {
namespace {

// Runs one backend call, turning SUMO's exceptions into ours with context.
template <typename F>
auto Guarded(const std::string& what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw SimError("SUMO " + what + " failed: " + e.what());
  }
}

bool g_session_alive = false;

}  // namespace

void EnsureSumoHome() {
  if (std::getenv("SUMO_HOME") == nullptr) setenv("SUMO_HOME", "/usr/share/sumo", 0);
}

SumoSession::SumoSession(SumoOptions options) : options_(std::move(options)) {
  EGADS_CHECK(!g_session_alive, "only one SumoSession may exist per process (libsumo is global)");
  if (!std::filesystem::is_regular_file(options_.net_file))
    throw IoError(options_.net_file, "an existing SUMO .net.xml file", "no such file");
  for (const std::string& f : options_.route_files)
    if (!std::filesystem::is_regular_file(f)) throw IoError(f, "an existing SUMO routes file", "no such file");
  for (const std::string& f : options_.additional_files)
    if (!std::filesystem::is_regular_file(f)) throw IoError(f, "an existing SUMO additional file", "no such file");
  if (!(options_.step_length_s > 0.0 && options_.step_length_s <= 1.0))
    throw ConfigError("sim.step_length_s", FormatValue(options_.step_length_s), "a value in (0, 1]");
  EnsureSumoHome();
  backend_ = options_.gui ? detail::MakeLibtraciBackend() : detail::MakeLibsumoBackend();
  try {
    Guarded("start of " + options_.net_file, [&] { backend_->Start(CommandLine(options_.seed)); });
  } catch (const SimError& e) {
    // Our readers accepted the network, so what SUMO refuses at its start is
    // the input: the routes and additional files (trips to missing edges,
    // unknown vTypes or bus stops) or a network SUMO itself cannot load.
    std::vector<std::string> inputs = options_.additional_files;
    inputs.insert(inputs.end(), options_.route_files.begin(), options_.route_files.end());
    if (!inputs.empty())
      throw IoError(JoinList(inputs), "routes and additional files SUMO can load (with " + options_.net_file + ")",
                    e.what());
    throw IoError(options_.net_file, "a network SUMO can load", e.what());
  }
  g_session_alive = true;
}

SumoSession::~SumoSession() {
  try {
    backend_->Close();
  } catch (...) {
    // Closing a simulation that failed half-way may throw again; nothing to do.
  }
  g_session_alive = false;
}

std::vector<std::string> SumoSession::CommandLine(uint64_t seed) const {
  std::vector<std::string> args = {options_.gui ? "sumo-gui" : "sumo",
                                   "--net-file", options_.net_file,
                                   "--step-length", FormatValue(options_.step_length_s),
                                   "--seed", std::to_string(seed % 2147483647),
                                   // The ego is teleported every step and its collisions are ours
                                   // to detect; SUMO must not remove or teleport anyone for them.
                                   "--collision.action", "none",
                                   "--collision.check-junctions", "false",
                                   "--time-to-teleport", "120",
                                   "--ignore-route-errors", "true",
                                   "--no-step-log", "true", "--no-warnings", "true",
                                   "--xml-validation", "never",
                                   "--duration-log.disable", "true"};
  if (!options_.route_files.empty()) args.insert(args.end(), {"--route-files", JoinList(options_.route_files)});
  if (!options_.additional_files.empty())
    args.insert(args.end(), {"--additional-files", JoinList(options_.additional_files)});
  if (options_.gui) args.insert(args.end(), {"--start", "true", "--quit-on-end", "true", "--delay", std::to_string(options_.gui_delay_ms)});
  args.insert(args.end(), options_.extra_args.begin(), options_.extra_args.end());
  return args;
}

void SumoSession::Reload(uint64_t seed) {
  shapes_.clear();
  Guarded("reload of " + options_.net_file, [&] { backend_->Load(CommandLine(seed)); });
}

void SumoSession::Step() {
  // Fault injection for tests: EGADS_FAULT_SIM_STEP=N makes the N-th Step of
  // the process fail once, as a libsumo error would.
  static const long fault_at = [] {
    const char* v = std::getenv("EGADS_FAULT_SIM_STEP");
    return v ? std::atol(v) : 0L;
  }();
  static long steps = 0;
  if (fault_at > 0 && ++steps == fault_at)
    throw SimError("SUMO step failed: injected fault (EGADS_FAULT_SIM_STEP=" + std::to_string(fault_at) + ")");
  Guarded("step", [&] { backend_->Step(); });
}

double SumoSession::time_s() const { return backend_->Time(); }

void SumoSession::AddRoute(const std::string& route_id, const std::vector<std::string>& edges) {
  Guarded("Route::add(" + route_id + ")", [&] { backend_->AddRoute(route_id, edges); });
}

void SumoSession::AddVehicleType(const std::string& type_id, double length_m, double width_m,
                                 double max_speed_mps, double accel_limit_mps2) {
  Guarded("VehicleType setup of " + type_id, [&] {
    backend_->CopyType("DEFAULT_VEHTYPE", type_id);
    backend_->SetTypeShape(type_id, length_m, width_m);
    backend_->SetTypeMaxSpeed(type_id, max_speed_mps);
    if (accel_limit_mps2 > 0.0) backend_->SetTypeAccelLimits(type_id, accel_limit_mps2, accel_limit_mps2);
  });
}

void SumoSession::AddVehicle(const std::string& vehicle_id, const std::string& route_id,
                             const VehicleSpawn& spawn) {
  Guarded("Vehicle::add(" + vehicle_id + ", route " + route_id + ")", [&] {
    backend_->AddVehicle(vehicle_id, route_id, spawn.type, spawn.depart_lane, spawn.depart_pos,
                         spawn.depart_speed);
  });
}

void SumoSession::RemoveVehicle(const std::string& vehicle_id) {
  Guarded("Vehicle::remove(" + vehicle_id + ")", [&] { backend_->RemoveVehicle(vehicle_id); });
  shapes_.erase(vehicle_id);
}

const std::pair<double, double>& SumoSession::Shape(const std::string& vehicle_id) {
  auto it = shapes_.find(vehicle_id);
  if (it != shapes_.end()) return it->second;
  return shapes_[vehicle_id] = {backend_->VehicleLength(vehicle_id), backend_->VehicleWidth(vehicle_id)};
}

namespace {
VehicleState ToState(const std::string& id, const detail::RawVehicle& raw,
                     const std::pair<double, double>& shape) {
  VehicleState s;
  s.id = id;
  s.yaw_rad = YawFromSumoAngle(raw.angle_deg);
  s.length_m = shape.first;
  s.width_m = shape.second;
  s.speed_mps = std::max(0.0, raw.speed_mps);
  s.z_m = raw.z;
  s.center_m = Eigen::Vector2d(raw.front_x, raw.front_y) - 0.5 * s.length_m * s.Heading();
  return s;
}
}  // namespace

std::optional<VehicleState> SumoSession::Vehicle(const std::string& vehicle_id) {
  return Guarded("state of vehicle " + vehicle_id, [&]() -> std::optional<VehicleState> {
    ids_ = backend_->VehicleIds();
    if (std::find(ids_.begin(), ids_.end(), vehicle_id) == ids_.end()) return std::nullopt;
    return ToState(vehicle_id, backend_->Vehicle(vehicle_id), Shape(vehicle_id));
  });
}

bool SumoSession::QueryVehicles(std::vector<VehicleState>* out, const std::string& exclude_id,
                                VehicleState* excluded_state) {
  return Guarded("vehicle query", [&] {
    ids_ = backend_->VehicleIds();
    out->resize(ids_.size());
    size_t n = 0;
    bool excluded_present = false;
    for (const std::string& id : ids_) {
      if (id == exclude_id) {
        excluded_present = true;
        if (excluded_state) *excluded_state = ToState(id, backend_->Vehicle(id), Shape(id));
        continue;
      }
      (*out)[n++] = ToState(id, backend_->Vehicle(id), Shape(id));
    }
    out->resize(n);
    return excluded_present;
  });
}

int SumoSession::VehicleCount() {
  return Guarded("vehicle count", [&] { return static_cast<int>(backend_->VehicleIds().size()); });
}

int SumoSession::PendingCount() {
  return Guarded("pending vehicles", [&] { return backend_->PendingCount(); });
}

std::string SumoSession::TrafficLightState(const std::string& tls_id) {
  return Guarded("trafficlight.getRedYellowGreenState(" + tls_id + ")",
                 [&] { return backend_->TrafficLightState(tls_id); });
}

double MoveToXYMatchRadius(const RoadNetwork& roads, const Eigen::Vector2d& p) {
  if (roads.lanes().empty() || roads.NearestLane(p, kMoveToXYRadiusM - 1.0)) return kMoveToXYRadiusM;
  // Past the network's box plus its diagonal every lane is within reach.
  const Eigen::Vector2d lo = roads.min_corner(), hi = roads.max_corner();
  const double outside = (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
  const double reach_all = outside + (hi - lo).norm() + 1.0;
  for (double r = 2.0 * kMoveToXYRadiusM; r < 2.0 * reach_all; r *= 2.0)
    if (roads.NearestLane(p, r)) return r + 1.0;
  return reach_all + 1.0;
}

namespace {

// The distance from p to the lane's centre line, or nullopt where the
// nearest point is one of the line's two ends with p beyond it (or the line
// has no length): the lanes moveToXY's mapping keeps (Helper::moveToXYMap,
// SUMO 1.15, drops a lane whose nearest point is no perpendicular foot).
std::optional<double> DistanceBeside(const Lane& lane, const Eigen::Vector2d& p) {
  const std::vector<Eigen::Vector2d>& pts = lane.shape_m;
  auto has_length = [&](size_t k) { return (pts[k + 1] - pts[k]).squaredNorm() >= 1e-12; };
  size_t first = 0, last = pts.size() - 2;  // the first and last segments with a length
  while (first < last && !has_length(first)) ++first;
  while (last > first && !has_length(last)) --last;
  double best = std::numeric_limits<double>::max();
  bool beyond_end = true;
  for (size_t k = first; k <= last; ++k) {
    if (!has_length(k)) continue;
    const Eigen::Vector2d ab = pts[k + 1] - pts[k];
    const double t = (p - pts[k]).dot(ab) / ab.squaredNorm();
    const double d = (p - (pts[k] + std::clamp(t, 0.0, 1.0) * ab)).norm();
    if (d < best) {
      best = d;
      beyond_end = (k == first && t < 0.0) || (k == last && t > 1.0);
    }
  }
  if (beyond_end) return std::nullopt;
  return best;
}

}  // namespace

MoveToXYTarget MoveToXYTargetFor(const RoadNetwork& roads, const Eigen::Vector2d& p) {
  const double radius = MoveToXYMatchRadius(roads, p);
  const Eigen::Vector2d reach = Eigen::Vector2d::Constant(radius);
  for (int i : roads.LanesInBox(p - reach, p + reach))
    if (std::optional<double> d = DistanceBeside(roads.lane(i), p); d && *d < radius - 0.5) return {p, radius};
  const std::optional<LaneHit> hit = roads.NearestLane(p, radius);
  if (!hit) return {p, radius};  // no lanes at all
  const double length = roads.LaneLength(hit->lane), inset = std::min(0.5, 0.5 * length);
  return {roads.PointOnLane(hit->lane, std::clamp(hit->s_m, inset, length - inset)), kMoveToXYRadiusM};
}

void SumoSession::PlaceVehicle(const std::string& vehicle_id, const VehicleState& pose) {
  PlaceVehicle(vehicle_id, pose, {pose.Front(), kMoveToXYRadiusM});
}

void SumoSession::PlaceVehicle(const std::string& vehicle_id, const VehicleState& pose, const MoveToXYTarget& target) {
  Guarded("moveToXY(" + vehicle_id + ")", [&] {
    backend_->MoveToXY(vehicle_id, target.front_m.x(), target.front_m.y(), SumoAngleFromYaw(pose.yaw_rad),
                       target.match_radius_m);
    backend_->SetSpeed(vehicle_id, pose.speed_mps);
  });
}

void SumoSession::SetExternalControl(const std::string& vehicle_id) {
  Guarded("external control of " + vehicle_id, [&] { backend_->SetExternalControl(vehicle_id); });
}

void SumoSession::TrackInGui(const std::string& vehicle_id) {
  Guarded("GUI tracking of " + vehicle_id, [&] { backend_->TrackInGui(vehicle_id); });
}

}  // namespace egads
