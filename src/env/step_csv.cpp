#include "egads/env/step_csv.h"

#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "egads/common/error.h"
#include "egads/sim/route_planner.h"

namespace egads {
namespace {

std::string Optional(std::optional<double> v) { return v ? std::to_string(*v) : std::string(); }

// The collision columns: the vehicle hit, its bearing from the ego's heading
// (degrees, + = left, +-180 = straight behind) and its speed; empty without
// a collision. The bearing tells a car that drove into another from one
// that was hit standing.
std::string CollisionCells(const DrivingEnv& env, const StepResult& r) {
  if (!r.collided_with) return ",,";
  const VehicleState& ego = env.ego();
  for (const VehicleState& v : env.neighbours())
    if (v.id == *r.collided_with) {
      const Eigen::Vector2d d = v.center_m - ego.center_m;
      const double bearing = std::remainder(std::atan2(d.y(), d.x()) - ego.yaw_rad, 2 * M_PI);
      std::ostringstream os;
      os << std::setprecision(6) << v.id << "," << bearing * 180.0 / M_PI << "," << v.speed_mps;
      return os.str();
    }
  return *r.collided_with + ",,";
}

}  // namespace

StepCsv::StepCsv(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw IoError(path, "a writable path for --steps-csv");
  out_ << "episode,step,x_m,y_m,speed_mps,accel_action,steer_action,steer_rad,lateral_offset_m,route_progress_m,turn_ahead_deg,"
          "front_ttc_s,front_vehicle,lateral_ttc_s,lateral_vehicle,collision_vehicle,collision_bearing_deg,"
          "collision_speed_mps";
  for (const auto& [name, value] : RewardTerms{}.Named()) out_ << "," << name;
  out_ << ",termination\n" << std::setprecision(6);
}

void StepCsv::Write(int episode, int step, const DrivingEnv& env, const StepResult& r) {
  const VehicleState& ego = env.ego();
  out_ << episode << "," << step << "," << ego.center_m.x() << "," << ego.center_m.y() << "," << ego.speed_mps << ","
       << r.action.x() << "," << r.action.y() << "," << r.steer_rad << "," << r.lateral_offset_m << "," << r.route_progress_m << ","
       << RouteTurnAheadSignedDeg(env.route().polyline_m, ego.center_m, kCornerLookAheadM) << ","
       << Optional(r.safety.front_ttc_s) << "," << r.safety.front_vehicle_id << ","
       << Optional(r.safety.lateral_ttc_s) << "," << r.safety.lateral_vehicle_id << "," << CollisionCells(env, r);
  for (const auto& [name, value] : r.reward.Named()) out_ << "," << value;
  out_ << "," << (r.done ? ToString(r.reason) : std::string()) << "\n";
  if (!out_) throw IoError(path_, "room to write the step CSV (disk full?)");
}

}  // namespace egads
