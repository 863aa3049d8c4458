#include "egads/sense/traffic_signals.h"

#include <algorithm>
#include <unordered_map>

#include "egads/common/error.h"

namespace egads {

SignalColor SignalColorOf(char state) {
  switch (state) {
    case 'r':
    case 'u':
      return SignalColor::kRed;
    case 'y':
      return SignalColor::kYellow;
    case 'G':
    case 'g':
    case 's':
    case 'o':
    case 'O':
      return SignalColor::kGreen;
  }
  throw SimError(std::string("a traffic light signal is '") + state + "', expected one of r, u, y, G, g, s, o, O");
}

TrafficSignals::TrafficSignals(const NetFile& net) {
  std::unordered_map<std::string, int> tls_index, lane_slot;
  for (const NetConnection& c : net.connections) {
    if (c.tl.empty() || c.link_index < 0) continue;
    const NetEdge* from = net.FindEdge(c.from_edge);
    if (from == nullptr || c.from_lane < 0 || c.from_lane >= static_cast<int>(from->lanes.size())) continue;
    const Lane& lane = net.lanes[static_cast<size_t>(from->lanes[static_cast<size_t>(c.from_lane)])];
    auto [t, new_tls] = tls_index.emplace(c.tl, static_cast<int>(tls_ids_.size()));
    if (new_tls) tls_ids_.push_back(c.tl);
    auto [slot, new_lane] = lane_slot.emplace(lane.id, static_cast<int>(lanes_.size()));
    if (new_lane) {
      SignalLane s;
      const Eigen::Vector2d& end = lane.shape_m.back();
      const Eigen::Vector2d d = end - lane.shape_m[lane.shape_m.size() - 2];
      s.mark.stop_m = end;
      s.mark.direction = d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::UnitX();
      s.mark.width_m = lane.width_m;
      lanes_.push_back(std::move(s));
    }
    lanes_[static_cast<size_t>(slot->second)].links.push_back(
        {t->second, c.link_index, c.via_lane, c.to_edge + "_" + std::to_string(c.to_lane)});
  }
}

void TrafficSignals::Marks(const Eigen::Vector2d& p, double radius_m, const std::unordered_set<std::string>& route_lanes,
                           const std::function<std::string(const std::string&)>& state_of,
                           std::vector<SignalMark>* out) const {
  out->clear();
  std::vector<std::string> states(tls_ids_.size());
  std::vector<char> fetched(tls_ids_.size(), 0);
  auto color_of = [&](const Link& l) {
    const size_t t = static_cast<size_t>(l.tls);
    if (!fetched[t]) states[t] = state_of(tls_ids_[t]), fetched[t] = 1;
    if (l.link_index >= static_cast<int>(states[t].size()))
      throw SimError("traffic light " + tls_ids_[t] + " has a state of " + std::to_string(states[t].size()) +
                     " signals, and the network has a link with index " + std::to_string(l.link_index));
    return SignalColorOf(states[t][static_cast<size_t>(l.link_index)]);
  };
  for (const SignalLane& lane : lanes_) {
    if ((lane.mark.stop_m - p).squaredNorm() > radius_m * radius_m) continue;
    const Link* on_route = nullptr;
    for (const Link& l : lane.links)
      if (route_lanes.count(l.to_lane) || (!l.via_lane.empty() && route_lanes.count(l.via_lane))) on_route = &l;
    SignalColor color = SignalColor::kRed;
    if (on_route != nullptr) {
      color = color_of(*on_route);
    } else {
      for (const Link& l : lane.links) color = std::min(color, color_of(l));
    }
    if (color == SignalColor::kGreen) continue;
    SignalMark m = lane.mark;
    m.color = color;
    out->push_back(m);
  }
}

}  // namespace egads
