// Routes on a SUMO network's edge graph: seeded random origin-destination
// routes for the ego (across junctions, optionally through a roundabout),
// long random routes for background traffic, and the geometry of a route
// (the centre line the ego should follow and the lanes that count as "in
// lane").
//
//   egads::NetFile net = egads::ReadNetFile(path);
//   egads::RoutePlanner planner(net);
//   std::mt19937_64 rng(7);
//   egads::RouteRequest req{.min_length_m = 200, .max_length_m = 350};
//   std::optional<egads::Route> r = planner.RandomRoute(rng, req);
//   egads::Route given = planner.MakeRoute({"E1", "E2", "E7"});   // throws if not connected
#pragma once

#include <Eigen/Core>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "egads/sim/net_file.h"

namespace egads {

// Route centre lines carry a waypoint at least every this many metres.
inline constexpr double kWaypointSpacingM = 2.0;

struct Route {
  std::vector<std::string> edges;
  std::vector<Eigen::Vector2d> polyline_m;  // centre line, waypoints <= kWaypointSpacingM apart
  std::unordered_set<std::string> corridor_lane_ids;  // all lanes of route edges and their junction links
  double length_m = 0.0;                   // length of polyline_m
  bool through_roundabout = false;
};

// How far ahead along the route a "corner" is looked for: the probe's corner
// states, turn-aimed exploration and focus, and the step CSV's turn column.
inline constexpr double kCornerLookAheadM = 20.0;

// How far the route turns (degrees, unsigned; the largest heading change
// accumulated) within ahead_m along it from the waypoint nearest to p.
// Used to find corners: the probe's corner states and turn-aimed exploration.
double RouteTurnAheadDeg(const std::vector<Eigen::Vector2d>& route_m, const Eigen::Vector2d& p, double ahead_m);
// The same turn with its sign: + = to the left (counter-clockwise).
double RouteTurnAheadSignedDeg(const std::vector<Eigen::Vector2d>& route_m, const Eigen::Vector2d& p, double ahead_m);
// Where the route goes next, as the ego sees it: the points count x spacing_m
// ahead along the route from the projection of p onto its nearest segment
// (k = 1 .. count), each as (forward, left) in the frame of a car at p
// heading yaw_rad, in metres; past the route's end, its last point.
// 2 x count values, forward then left for each point.
std::vector<float> RouteAheadInEgoFrame(const std::vector<Eigen::Vector2d>& route_m, const Eigen::Vector2d& p,
                                        double yaw_rad, int count, double spacing_m);

struct RouteRequest {
  double min_length_m = 200.0;
  double max_length_m = 350.0;
  bool through_roundabout = false;
  int max_tries = 4000;
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const NetFile& net);

  // A random route whose centre-line length is within the request's range;
  // nullopt when none was found in max_tries attempts.
  std::optional<Route> RandomRoute(std::mt19937_64& rng, const RouteRequest& request) const;

  // Geometry of a given edge sequence. Throws egads::ConfigError naming the
  // first edge that does not exist or does not connect to the next one.
  Route MakeRoute(const std::vector<std::string>& edges) const;

  bool HasRoundabout() const { return !roundabout_edges_.empty(); }
  int NumRoutableEdges() const { return static_cast<int>(routable_.size()); }

 private:
  struct Link {
    int to_edge;
    int from_lane, to_lane;  // lane indices within their edges
    std::string via_lane;
  };
  std::vector<int> RandomWalk(std::mt19937_64& rng, int start, double min_length_m,
                              double max_length_m, bool through_roundabout) const;
  bool IsTurnaround(int from_edge, int to_edge) const;

  const NetFile& net_;
  std::vector<std::vector<Link>> links_;     // per edge index
  std::vector<int> routable_;                // normal edges with a passenger lane and a successor
  std::unordered_set<int> roundabout_edges_;
  std::vector<double> distance_to_roundabout_m_;
  std::unordered_map<std::string, std::string> internal_next_lane_;  // internal lane -> next internal lane  // shortest driving distance to a roundabout edge
};

}  // namespace egads
