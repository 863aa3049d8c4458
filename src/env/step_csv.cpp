#include "egads/env/step_csv.h"

#include <iomanip>
#include <optional>

#include "egads/common/error.h"
#include "egads/sim/route_planner.h"

namespace egads {
namespace {

std::string Optional(std::optional<double> v) { return v ? std::to_string(*v) : std::string(); }

}  // namespace

StepCsv::StepCsv(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw IoError(path, "a writable path for --steps-csv");
  out_ << "episode,step,x_m,y_m,speed_mps,accel_action,steer_action,steer_rad,lateral_offset_m,route_progress_m,turn_ahead_deg,"
          "front_ttc_s,front_vehicle,lateral_ttc_s,lateral_vehicle";
  for (const auto& [name, value] : RewardTerms{}.Named()) out_ << "," << name;
  out_ << ",termination\n" << std::setprecision(6);
}

void StepCsv::Write(int episode, int step, const DrivingEnv& env, const StepResult& r) {
  const VehicleState& ego = env.ego();
  out_ << episode << "," << step << "," << ego.center_m.x() << "," << ego.center_m.y() << "," << ego.speed_mps << ","
       << r.action.x() << "," << r.action.y() << "," << r.steer_rad << "," << r.lateral_offset_m << "," << r.route_progress_m << ","
       << RouteTurnAheadSignedDeg(env.route().polyline_m, ego.center_m, kCornerLookAheadM) << ","
       << Optional(r.safety.front_ttc_s) << "," << r.safety.front_vehicle_id << ","
       << Optional(r.safety.lateral_ttc_s) << "," << r.safety.lateral_vehicle_id;
  for (const auto& [name, value] : r.reward.Named()) out_ << "," << value;
  out_ << "," << (r.done ? ToString(r.reason) : std::string()) << "\n";
  if (!out_) throw IoError(path_, "room to write the step CSV (disk full?)");
}

}  // namespace egads
