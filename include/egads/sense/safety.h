// Safety checks around the ego: collision by oriented-box overlap, and the
// front / lateral time-to-collision (TTC) with the graded penalties that the
// f2 reward's safety constraint uses (r_ft, r_lt).
//
//   std::vector<egads::VehicleState> others = ...;   // nearby traffic
//   if (auto hit = egads::FindCollision(ego, others)) log("collided with " + *hit);
//
//   egads::TtcOptions opt;                            // paper defaults, c = 7
//   egads::SafetyResult r = egads::ComputeTtc(ego, others, route_m, opt);
//   double r_ft = r.front_penalty;                    // 0, -0.4, -0.8 or -1.0
//   double r_lt = r.lateral_penalty;                  // 0, -0.4, -0.8 or -1.5
//   if (r.front_ttc_s) log(r.front_vehicle_id + " ahead, TTC " + std::to_string(*r.front_ttc_s));
//
// What is computed, and why (the paper's formulas cannot be used literally:
// its route vector w_p = [(w_{t+1} - w_t)/2 - w_t] mixes a difference with a
// position, and its δ is defined as a cosine and then used inside sin()):
//
// Route frame. From the route polyline (waypoints in world coordinates) we
// take the waypoint nearest to the ego and the nearer of its two neighbours;
// the segment between them gives the unit tangent t (in route order) and the
// normal n = t rotated +90° (to the left). This is the intended reading of
// w_p = w_{t+1} - w_t. With no usable route (fewer than two distinct points)
// the ego heading is used instead.
//
// For every other vehicle within range_m: d = p_other - p_ego (box centres),
// v_rel = v_other - v_ego, and their components along t and n. Boxes are
// treated as aligned with the route frame, extents L/2 along t and W/2
// along n (summed over the two vehicles: h_t, h_n).
//
// Front TTC. Vehicles ahead (d·t > 0) inside the ego's corridor
// (|d·n| <= h_n + front_corridor_margin_m): gap = max(0, d·t - h_t),
// closing = -(v_rel·t); TTC = gap / closing when closing > 0, otherwise none.
// The smallest TTC wins. Penalty (EGADS code): -1.0 / -0.8 / -0.4 for
// TTC <= 1.2 / 2 / 3 s (front_thresholds_s, front_penalties).
//
// With front_corridor = kRoute the corridor follows the route instead of
// the straight line along t: each vehicle is projected on the route ahead of
// the ego (up to range_m of arc length); it is in the corridor when its
// offset from the route differs from the ego's by at most h_n + margin;
// gap = max(0, s_other - s_ego - h_t) along the route, closing = v_ego·t_ego -
// v_other·t_other with each tangent taken where that vehicle projects. So at
// a turn a car on the street straight ahead, which the route leaves, is not
// "in front", and a car on the road the route turns into is. Vehicles
// outside that corridor go to the lateral test below, in the frame t, n.
//
// kRouteYield is that corridor with closing = v_ego·t_ego - max(0,
// v_other·t_other): a vehicle moving against the route where it stands
// (oncoming traffic crossing the path of a left turn) counts as standing
// still. Under kRoute such a car closes in on an ego that waits for it,
// so yielding before a left turn costs as much as driving into it; here
// waiting costs nothing and driving toward the crossing point still does.
//
// kRouteLeader is the route corridor for leaders only: a vehicle counts as
// "in front" when, besides lying in the corridor, it heads along the route
// where it projects (within leader_max_angle_deg of the route's tangent),
// so it is a car the ego follows: a queue ahead, a slower car on the road
// the route turns into. Traffic that crosses the route's path or comes
// toward it (at a left turn: the oncoming lanes) is no leader and goes to
// the lateral test, which prices it only when it is about to be beside the
// ego. Under the other route corridors such a car is "in front" for as long
// as it sits anywhere on the path ahead, so a left turn through oncoming
// traffic costs the front-TTC penalty on most of its steps however it is
// driven (docs/learning.md: 37 a step for the route follower under kRoute,
// 12.9 under kRouteYield, 0 here).
//
// Lateral TTC. Vehicles outside the corridor, with lateral gap
// g_n = |d·n| - h_n <= max_lateral_gap_m (1.2 m, the EGADS condition) and
// beside or nearly so (|d·t| - h_t <= lateral_window_m). Per axis we solve
// exactly when the constant-velocity relative motion makes the two extents
// overlap: ν_g = entry time along t (0 when already side by side), μ_a =
// entry time along n (the lateral TTC proper; none when not approaching
// laterally). The combined TTC z is the first time both overlap at once,
// max(ν_g, μ_a), if that comes before either overlap ends; otherwise none.
// Then the paper's interval rule with constant c (lateral_c_s, in [5, 7]),
// applied with the most severe interval that holds (they are nested):
//   ν_g <= c - 3.5 and μ_a <= c - 3.0  ->  L = min(z, c - 3.0)
//   ν_g <= c - 3.0 and μ_a <= c - 2.0  ->  L = min(z, c - 1.8)
//   ν_g <= c - 1.5 and μ_a <= c - 0.5  ->  L = min(z, c + 1.0)
//   otherwise                           ->  L = z
// so a near miss whose two component TTCs are both short still counts as a
// threat although the straight-line prediction just misses. The smallest L
// wins. Penalty (EGADS code): -1.5 / -0.8 / -0.4 for L < 2 / 3.5 / 7 s
// (lateral_thresholds_s, lateral_penalties); c = 7 is the default because the
// top tier's cap c + 1 then lies just above the 7 s threshold, as in EGADS.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "egads/sim/vehicle_state.h"

namespace egads {

// True when the oriented boxes of a and b overlap (separating axis test),
// with a's box grown by margin_m on every side. Touching is not overlap.
bool BoxesOverlap(const VehicleState& a, const VehicleState& b, double margin_m = 0.0);

// Id of the first vehicle in others whose box overlaps ego's (grown by
// margin_m); vehicles with ego's own id are skipped.
std::optional<std::string> FindCollision(const VehicleState& ego,
                                         const std::vector<VehicleState>& others,
                                         double margin_m = 0.0);

// Route direction near a point.
struct RouteFrame {
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();  // unit, in route order
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();   // tangent rotated +90° (left)
  int segment = -1;                                    // route_m[segment] -> route_m[segment + 1]
};

// Frame from the waypoint nearest to p and the nearer of its neighbours;
// nullopt when the route has fewer than two points or that segment has zero
// length.
std::optional<RouteFrame> RouteFrameAt(const std::vector<Eigen::Vector2d>& route_m,
                                       const Eigen::Vector2d& p);

// Where "in front of the ego" is looked for (see above).
enum class FrontCorridor {
  kStraight,  // along the route's tangent at the ego, a straight line (the paper's two-waypoint direction)
  kRoute,     // along the route's path ahead
  kRouteYield,  // kRoute, with vehicles moving against the route counted as standing
  kRouteLeader,  // kRoute, only vehicles heading along the route: crossing and oncoming ones go to the lateral test
};

struct TtcOptions {
  double range_m = 50.0;                 // vehicles farther (centre to centre) are ignored
  FrontCorridor front_corridor = FrontCorridor::kStraight;
  double front_corridor_margin_m = 0.3;  // added to the half-width sum for the corridor
  double leader_max_angle_deg = 45.0;    // kRouteLeader: heading within this of the route's tangent
  double max_lateral_gap_m = 1.2;        // lateral TTC only for side gaps up to this
  double lateral_window_m = 5.0;         // longitudinal gap up to which a car is "beside"
  double lateral_c_s = 7.0;              // the paper's c, in [5, 7]
  // Tiers from mild to severe; thresholds strictly decreasing, penalties <= 0.
  std::array<double, 3> front_thresholds_s = {3.0, 2.0, 1.2};  // TTC <= threshold
  std::array<double, 3> front_penalties = {-0.4, -0.8, -1.0};
  std::array<double, 3> lateral_thresholds_s = {7.0, 3.5, 2.0};  // TTC < threshold
  std::array<double, 3> lateral_penalties = {-0.4, -0.8, -1.5};

  // Throws ConfigError naming "safety.<field>".
  void Validate() const;
};

struct SafetyResult {
  std::optional<double> front_ttc_s;    // none: nobody ahead in the corridor closing in
  std::string front_vehicle_id;         // empty when front_ttc_s is none
  double front_penalty = 0.0;           // r_ft, <= 0
  std::optional<double> lateral_ttc_s;  // L after the interval rule
  std::string lateral_vehicle_id;
  double lateral_penalty = 0.0;  // r_lt, <= 0
};

// Graded penalties for a TTC (0 when none).
double FrontTtcPenalty(std::optional<double> ttc_s, const TtcOptions& options = {});
double LateralTtcPenalty(std::optional<double> ttc_s, const TtcOptions& options = {});

// Front and lateral TTC of ego against others (ego's own id skipped), in the
// frame of route_m near the ego. Options are validated.
SafetyResult ComputeTtc(const VehicleState& ego, const std::vector<VehicleState>& others,
                        const std::vector<Eigen::Vector2d>& route_m,
                        const TtcOptions& options = {});

}  // namespace egads
