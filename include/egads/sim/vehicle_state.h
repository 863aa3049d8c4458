// The kinematic state of one vehicle in world coordinates, as every
// subsystem downstream of the simulator sees it.
//
//   egads::VehicleState v{.id = "car7", .center_m = {10, 5}, .yaw_rad = M_PI / 2,
//                         .speed_mps = 8.0};
//   Eigen::Vector2d vel = v.Velocity();          // (0, 8): heading north
//   double sumo_deg = egads::SumoAngleFromYaw(v.yaw_rad);   // 0: north
//
// Conventions (all of egads): x east, y north, metres (SUMO's network frame);
// yaw in radians, counter-clockwise from +x. SUMO's own angle is degrees
// clockwise from north, and SUMO's vehicle position is the front bumper
// centre; SumoSession converts both at the boundary so that nothing else
// has to.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace egads {

struct VehicleState {
  std::string id;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  // centre of the bounding box
  double yaw_rad = 0.0;                                // CCW from +x (east)
  double speed_mps = 0.0;                              // along the heading, >= 0
  double z_m = 0.0;                                    // height: tunnels and bridges cross in plan view
  double length_m = 4.8;
  double width_m = 1.9;

  Eigen::Vector2d Heading() const { return {std::cos(yaw_rad), std::sin(yaw_rad)}; }
  Eigen::Vector2d Velocity() const { return speed_mps * Heading(); }
  Eigen::Vector2d Front() const { return center_m + 0.5 * length_m * Heading(); }
};

// SUMO angle (degrees, clockwise from north) -> yaw (radians, CCW from east).
inline double YawFromSumoAngle(double angle_deg) {
  return std::remainder(M_PI / 2.0 - angle_deg * M_PI / 180.0, 2.0 * M_PI);
}

// yaw (radians, CCW from east) -> SUMO angle in [0, 360) degrees.
inline double SumoAngleFromYaw(double yaw_rad) {
  double deg = 90.0 - yaw_rad * 180.0 / M_PI;
  deg = std::fmod(deg, 360.0);
  return deg < 0 ? deg + 360.0 : deg;
}

}  // namespace egads
