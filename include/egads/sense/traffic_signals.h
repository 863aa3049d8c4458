// The stop lines of a network's signalised lanes, coloured by the lights'
// current state, for the observation images (birdeye and semantic draw a
// bar across the end of each lane whose signal is red or yellow).
//
//   egads::TrafficSignals signals(net_file);          // the net's <connection tl=...> links
//   std::vector<egads::SignalMark> marks;
//   signals.Marks(ego.center_m, 40.0, route.corridor_lane_ids,
//                 [&](const std::string& tls) { return sumo.TrafficLightState(tls); }, &marks);
//   raster.Render(ego, others, route.polyline_m, marks);
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <unordered_set>
#include <vector>

#include "egads/sim/net_file.h"

namespace egads {

enum class SignalColor : unsigned char { kGreen = 0, kYellow = 1, kRed = 2 };

// SUMO's signal characters: r and u (red-yellow) are red, y yellow; G, g,
// s, o and O let a car go. Throws SimError for any other character.
SignalColor SignalColorOf(char state);

// A bar across the end of one incoming lane.
struct SignalMark {
  Eigen::Vector2d stop_m = Eigen::Vector2d::Zero();    // centre of the lane's end
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit driving direction there
  double width_m = 3.2;
  SignalColor color = SignalColor::kGreen;
};

class TrafficSignals {
 public:
  explicit TrafficSignals(const NetFile& net);

  bool empty() const { return lanes_.empty(); }
  int lane_count() const { return static_cast<int>(lanes_.size()); }

  // Marks (red and yellow only) of the signalised lanes whose end lies within
  // radius_m of p. A lane's colour is that of its link the route takes (the
  // link's internal or target lane is in route_lanes), else that of its most
  // permissive link: may traffic come out of it. state_of(tls) is called
  // once per light per call; a state string too short for a link index is a
  // SimError naming the light.
  void Marks(const Eigen::Vector2d& p, double radius_m, const std::unordered_set<std::string>& route_lanes,
             const std::function<std::string(const std::string&)>& state_of, std::vector<SignalMark>* out) const;

 private:
  struct Link {
    int tls;  // index into tls_ids_
    int link_index;
    std::string via_lane, to_lane;
  };
  struct SignalLane {
    SignalMark mark;
    std::vector<Link> links;
  };
  std::vector<std::string> tls_ids_;
  std::vector<SignalLane> lanes_;
};

}  // namespace egads
