// Body of one SumoBackend, compiled once against libsumo and once against
// libtraci. The including file defines SUMO_API (the namespace) and
// BACKEND_NAME (the class name), BACKEND_HAS_GUI (0 or 1) and includes the matching SUMO header.

namespace egads::detail {
namespace {

class BACKEND_NAME final : public SumoBackend {
 public:
  void Start(const std::vector<std::string>& args) override {
#if BACKEND_HAS_GUI
    StdoutToStderr quiet_stdout;  // defined by the libtraci backend
#endif
    SUMO_API::Simulation::start(args);
  }
  void Load(const std::vector<std::string>& args) override {
    // Simulation::load wants the arguments without the binary name.
    SUMO_API::Simulation::load(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  void Close() override { SUMO_API::Simulation::close(); }
  void Step() override { SUMO_API::Simulation::step(); }
  double Time() override { return SUMO_API::Simulation::getTime(); }
  void AddRoute(const std::string& id, const std::vector<std::string>& edges) override {
    SUMO_API::Route::add(id, edges);
  }
  void CopyType(const std::string& from, const std::string& to) override {
    SUMO_API::VehicleType::copy(from, to);
  }
  void SetTypeShape(const std::string& type, double length_m, double width_m) override {
    SUMO_API::VehicleType::setLength(type, length_m);
    SUMO_API::VehicleType::setWidth(type, width_m);
  }
  void SetTypeMaxSpeed(const std::string& type, double speed_mps) override {
    SUMO_API::VehicleType::setMaxSpeed(type, speed_mps);
  }
  void SetTypeAccelLimits(const std::string& type, double accel_mps2, double decel_mps2) override {
    SUMO_API::VehicleType::setAccel(type, accel_mps2);
    SUMO_API::VehicleType::setDecel(type, decel_mps2);
    SUMO_API::VehicleType::setApparentDecel(type, decel_mps2);
    SUMO_API::VehicleType::setEmergencyDecel(type, decel_mps2);
  }
  void AddVehicle(const std::string& id, const std::string& route, const std::string& type,
                  const std::string& depart_lane, const std::string& depart_pos,
                  const std::string& depart_speed) override {
    SUMO_API::Vehicle::add(id, route, type, "now", depart_lane, depart_pos, depart_speed);
  }
  void RemoveVehicle(const std::string& id) override { SUMO_API::Vehicle::remove(id); }
  std::vector<std::string> VehicleIds() override { return SUMO_API::Vehicle::getIDList(); }
  std::string TrafficLightState(const std::string& tls_id) override {
    return SUMO_API::TrafficLight::getRedYellowGreenState(tls_id);
  }
  RawVehicle Vehicle(const std::string& id) override {
    libsumo::TraCIPosition p = SUMO_API::Vehicle::getPosition3D(id);
    return {p.x, p.y, p.z, SUMO_API::Vehicle::getAngle(id), SUMO_API::Vehicle::getSpeed(id)};
  }
  double VehicleLength(const std::string& id) override { return SUMO_API::Vehicle::getLength(id); }
  double VehicleWidth(const std::string& id) override { return SUMO_API::Vehicle::getWidth(id); }
  std::vector<std::string> VehicleRoute(const std::string& id) override {
    return SUMO_API::Vehicle::getRoute(id);
  }
  void MoveToXY(const std::string& id, double x, double y, double angle_deg, double match_radius_m) override {
    // keepRoute=2: place the vehicle anywhere, mapped to the nearest lane.
    SUMO_API::Vehicle::moveToXY(id, "", -1, x, y, angle_deg, 2, match_radius_m);
  }
  void SetSpeed(const std::string& id, double speed_mps) override {
    SUMO_API::Vehicle::setSpeed(id, speed_mps);
  }
  void SetExternalControl(const std::string& id) override {
    SUMO_API::Vehicle::setSpeedMode(id, 0);
    SUMO_API::Vehicle::setLaneChangeMode(id, 0);
  }
  int PendingCount() override {
    return static_cast<int>(SUMO_API::Simulation::getPendingVehicles().size());
  }
  void TrackInGui(const std::string& id) override {
#if BACKEND_HAS_GUI
    SUMO_API::GUI::trackVehicle("View #0", id);
    SUMO_API::GUI::setZoom("View #0", 800);
#else
    (void)id;  // in-process libsumo has no window to follow the vehicle in
#endif
  }
};

}  // namespace
}  // namespace egads::detail
