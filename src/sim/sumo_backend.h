// The slice of the SUMO API that SumoSession uses, behind one interface so
// that libsumo (in-process, fast) and libtraci (a sumo-gui process, for
// --gui) are interchangeable. Their headers cannot meet in one translation
// unit, so each implementation lives in its own .cpp, both compiled from
// sumo_backend_impl.inc.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace egads::detail {

struct RawVehicle {
  double front_x, front_y, z;  // SUMO position: front bumper centre
  double angle_deg;         // SUMO angle: clockwise from north
  double speed_mps;
};

class SumoBackend {
 public:
  virtual ~SumoBackend() = default;
  virtual void Start(const std::vector<std::string>& args) = 0;
  virtual void Load(const std::vector<std::string>& args) = 0;
  virtual void Close() = 0;
  virtual void Step() = 0;
  virtual double Time() = 0;
  virtual void AddRoute(const std::string& id, const std::vector<std::string>& edges) = 0;
  virtual void CopyType(const std::string& from, const std::string& to) = 0;
  virtual void SetTypeShape(const std::string& type, double length_m, double width_m) = 0;
  virtual void SetTypeMaxSpeed(const std::string& type, double speed_mps) = 0;
  // accel, decel and emergency decel of SUMO's driver model, m/s^2.
  virtual void SetTypeAccelLimits(const std::string& type, double accel_mps2, double decel_mps2) = 0;
  virtual void AddVehicle(const std::string& id, const std::string& route, const std::string& type,
                          const std::string& depart_lane, const std::string& depart_pos,
                          const std::string& depart_speed) = 0;
  virtual void RemoveVehicle(const std::string& id) = 0;
  virtual std::vector<std::string> VehicleIds() = 0;
  virtual RawVehicle Vehicle(const std::string& id) = 0;
  virtual double VehicleLength(const std::string& id) = 0;
  virtual double VehicleWidth(const std::string& id) = 0;
  virtual std::vector<std::string> VehicleRoute(const std::string& id) = 0;
  // match_radius_m: how far from (x, y) SUMO looks for a lane to map the vehicle onto.
  virtual void MoveToXY(const std::string& id, double x, double y, double angle_deg, double match_radius_m) = 0;
  virtual void SetSpeed(const std::string& id, double speed_mps) = 0;
  virtual void SetExternalControl(const std::string& id) = 0;
  virtual int PendingCount() = 0;
  virtual void TrackInGui(const std::string& id) = 0;
  // One character per controlled link (r, y, g, G, s, u, o, O), by link index.
  virtual std::string TrafficLightState(const std::string& tls_id) = 0;
};

std::unique_ptr<SumoBackend> MakeLibsumoBackend();
std::unique_ptr<SumoBackend> MakeLibtraciBackend();

}  // namespace egads::detail
