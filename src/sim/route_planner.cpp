#include "egads/sim/route_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "egads/common/error.h"

namespace egads {
namespace {

double PolylineLength(const std::vector<Eigen::Vector2d>& pts) {
  double len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

void AppendPoints(std::vector<Eigen::Vector2d>* poly, const std::vector<Eigen::Vector2d>& pts) {
  for (const auto& p : pts)
    if (poly->empty() || (p - poly->back()).norm() > 0.1) poly->push_back(p);
}

// Inserts points so that no two consecutive ones are more than max_gap_m
// apart: route waypoints are used as "the two nearest waypoints" for the
// route direction, as in gym-carla, so they must be dense.
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& pts, double max_gap_m) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i > 0) {
      const Eigen::Vector2d d = pts[i] - pts[i - 1];
      int pieces = static_cast<int>(std::ceil(d.norm() / max_gap_m));
      for (int k = 1; k < pieces; ++k) out.push_back(pts[i - 1] + d * (static_cast<double>(k) / pieces));
    }
    out.push_back(pts[i]);
  }
  return out;
}

}  // namespace

double RouteTurnAheadDeg(const std::vector<Eigen::Vector2d>& route, const Eigen::Vector2d& p, double ahead_m) {
  return std::abs(RouteTurnAheadSignedDeg(route, p, ahead_m));
}

double RouteTurnAheadSignedDeg(const std::vector<Eigen::Vector2d>& route, const Eigen::Vector2d& p, double ahead_m) {
  if (route.size() < 3) return 0.0;
  size_t k = 0;
  for (size_t i = 1; i < route.size(); ++i)
    if ((route[i] - p).squaredNorm() < (route[k] - p).squaredNorm()) k = i;
  k = std::min(k, route.size() - 2);
  const Eigen::Vector2d d0 = route[k + 1] - route[k];
  double heading = std::atan2(d0.y(), d0.x()), most = 0.0, turned = 0.0, s = 0.0;
  for (size_t i = k + 1; i + 1 < route.size() && s < ahead_m; ++i) {
    const Eigen::Vector2d d = route[i + 1] - route[i];
    const double h = std::atan2(d.y(), d.x());
    turned += std::remainder(h - heading, 2 * M_PI);
    heading = h;
    if (std::abs(turned) > std::abs(most)) most = turned;
    s += d.norm();
  }
  return most * 180.0 / M_PI;
}

std::vector<float> RouteAheadInEgoFrame(const std::vector<Eigen::Vector2d>& route, const Eigen::Vector2d& p,
                                        double yaw_rad, int count, double spacing_m) {
  EGADS_CHECK(route.size() >= 2, "a route needs a centre line of 2+ points");
  EGADS_CHECK(count >= 0 && spacing_m > 0.0, "route points: count " << count << ", spacing " << spacing_m << " m");
  // The nearest segment, and how far along it p projects.
  size_t seg = 0;
  double best = std::numeric_limits<double>::max(), along = 0.0;
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const Eigen::Vector2d ab = route[i + 1] - route[i];
    const double t = std::clamp((p - route[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (route[i] + t * ab - p).squaredNorm();
    if (d < best) best = d, seg = i, along = t * ab.norm();
  }
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::vector<float> out;
  out.reserve(static_cast<size_t>(2 * count));
  // Walk the polyline: `along` is the distance from route[seg] still to cover.
  double to_go = along;
  for (int k = 1; k <= count; ++k) {
    to_go += spacing_m;
    Eigen::Vector2d q = route.back();
    while (seg + 1 < route.size()) {
      const double len = (route[seg + 1] - route[seg]).norm();
      if (to_go <= len) {
        q = route[seg] + (route[seg + 1] - route[seg]) * (len > 0.0 ? to_go / len : 0.0);
        break;
      }
      to_go -= len;
      ++seg;
    }
    const Eigen::Vector2d d = q - p;
    out.push_back(static_cast<float>(c * d.x() + s * d.y()));   // forward
    out.push_back(static_cast<float>(-s * d.x() + c * d.y()));  // left
  }
  return out;
}


RoutePlanner::RoutePlanner(const NetFile& net) : net_(net), links_(net.edges.size()) {
  auto lane_ok = [&](const NetEdge& e, int lane) {
    return lane >= 0 && lane < static_cast<int>(e.lanes.size()) && net_.lane_passenger[e.lanes[lane]];
  };
  for (const NetConnection& c : net.connections) {
    if (net.edges[net.edge_index.at(c.from_edge)].internal && !c.via_lane.empty())
      internal_next_lane_[c.from_edge + "_" + std::to_string(c.from_lane)] = c.via_lane;
    int from = net.edge_index.at(c.from_edge), to = net.edge_index.at(c.to_edge);
    const NetEdge &fe = net.edges[from], &te = net.edges[to];
    if (fe.internal || te.internal || !lane_ok(fe, c.from_lane) || !lane_ok(te, c.to_lane)) continue;
    links_[from].push_back({to, c.from_lane, c.to_lane, c.via_lane});
  }
  for (size_t e = 0; e < net.edges.size(); ++e)
    if (!net.edges[e].internal && !links_[e].empty()) routable_.push_back(static_cast<int>(e));
  for (const auto& ring : net.roundabouts)
    for (const std::string& id : ring)
      if (auto it = net.edge_index.find(id); it != net.edge_index.end()) roundabout_edges_.insert(it->second);

  // Shortest driving distance from each edge's start to a roundabout edge:
  // Dijkstra on the reversed graph, seeded with the roundabout edges.
  const double inf = std::numeric_limits<double>::infinity();
  distance_to_roundabout_m_.assign(net.edges.size(), inf);
  std::vector<std::vector<int>> predecessors(net.edges.size());
  for (size_t e = 0; e < links_.size(); ++e)
    for (const Link& l : links_[e]) predecessors[l.to_edge].push_back(static_cast<int>(e));
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int e : roundabout_edges_) {
    distance_to_roundabout_m_[e] = 0.0;
    queue.push({0.0, e});
  }
  while (!queue.empty()) {
    auto [d, e] = queue.top();
    queue.pop();
    if (d > distance_to_roundabout_m_[e]) continue;
    for (int p : predecessors[e]) {
      double nd = d + net.edges[p].length_m;
      if (nd < distance_to_roundabout_m_[p]) {
        distance_to_roundabout_m_[p] = nd;
        queue.push({nd, p});
      }
    }
  }
}

bool RoutePlanner::IsTurnaround(int from_edge, int to_edge) const {
  const NetEdge &a = net_.edges[from_edge], &b = net_.edges[to_edge];
  return a.from_node == b.to_node && a.to_node == b.from_node;
}

std::vector<int> RoutePlanner::RandomWalk(std::mt19937_64& rng, int start, double min_length_m,
                                          double max_length_m, bool through_roundabout) const {
  std::vector<int> route{start};
  std::unordered_set<int> visited{start};
  double length = net_.edges[start].length_m;
  bool entered = roundabout_edges_.count(start) > 0;
  std::vector<int> candidates;
  for (;;) {
    int cur = route.back();
    candidates.clear();
    bool only_turnarounds = true;
    for (const Link& l : links_[cur]) {
      if (visited.count(l.to_edge)) continue;
      if (std::find(candidates.begin(), candidates.end(), l.to_edge) != candidates.end()) continue;
      // Before the roundabout, only edges that bring it closer.
      if (through_roundabout && !entered &&
          !(distance_to_roundabout_m_[l.to_edge] < distance_to_roundabout_m_[cur]))
        continue;
      if (!IsTurnaround(cur, l.to_edge)) only_turnarounds = false;
      candidates.push_back(l.to_edge);
    }
    if (!only_turnarounds)
      std::erase_if(candidates, [&](int e) { return IsTurnaround(cur, e); });
    if (candidates.empty()) return {};
    int next = candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
    route.push_back(next);
    visited.insert(next);
    length += net_.edges[next].length_m;
    bool in_ring = roundabout_edges_.count(next) > 0;
    entered |= in_ring;
    if (length > max_length_m) return {};
    if (length >= min_length_m && (!through_roundabout || (entered && !in_ring))) return route;
  }
}

std::optional<Route> RoutePlanner::RandomRoute(std::mt19937_64& rng, const RouteRequest& request) const {
  if (routable_.empty()) return std::nullopt;
  std::vector<int> starts;
  if (request.through_roundabout) {
    if (roundabout_edges_.empty()) return std::nullopt;
    for (int e : routable_) {
      double d = distance_to_roundabout_m_[e];
      if (d >= 20.0 && d <= 0.6 * request.max_length_m) starts.push_back(e);
    }
    if (starts.empty()) return std::nullopt;
  } else {
    starts = routable_;
  }
  std::uniform_int_distribution<size_t> pick(0, starts.size() - 1);
  for (int attempt = 0; attempt < request.max_tries; ++attempt) {
    std::vector<int> walk = RandomWalk(rng, starts[pick(rng)], request.min_length_m,
                                       request.max_length_m, request.through_roundabout);
    if (walk.size() < 2) continue;
    std::vector<std::string> ids;
    for (int e : walk) ids.push_back(net_.edges[e].id);
    Route route = MakeRoute(ids);
    if (route.length_m < request.min_length_m || route.length_m > request.max_length_m) continue;
    route.through_roundabout = request.through_roundabout;
    return route;
  }
  return std::nullopt;
}

Route RoutePlanner::MakeRoute(const std::vector<std::string>& edge_ids) const {
  if (edge_ids.empty()) throw ConfigError("route", "", "at least one edge");
  std::vector<int> edges;
  for (const std::string& id : edge_ids) {
    const NetEdge* e = net_.FindEdge(id);
    if (!e) throw ConfigError("route edge", id, "an edge of network " + net_.path);
    if (e->internal) throw ConfigError("route edge", id, "a normal (not junction-internal) edge");
    edges.push_back(net_.edge_index.at(id));
  }
  Route route;
  route.edges = edge_ids;
  auto lane_of = [&](int edge, int lane_index) -> const Lane& {
    return net_.lanes[net_.edges[edge].lanes[lane_index]];
  };
  // Pick, for every edge-to-edge step, the link that keeps the current lane
  // when it can, else the nearest lane; the centre line then changes lane
  // diagonally along the edge.
  int cur_lane = 0;
  if (edges.size() > 1) {
    int best = std::numeric_limits<int>::max();
    for (const Link& l : links_[edges[0]])
      if (l.to_edge == edges[1] && l.from_lane < best) best = l.from_lane;
    if (best != std::numeric_limits<int>::max()) cur_lane = best;
  }
  AppendPoints(&route.polyline_m, lane_of(edges[0], cur_lane).shape_m);
  for (int lane : net_.edges[edges[0]].lanes) route.corridor_lane_ids.insert(net_.lanes[lane].id);
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const Link* chosen = nullptr;
    for (const Link& l : links_[edges[i]]) {
      if (l.to_edge != edges[i + 1]) continue;
      if (!chosen || std::abs(l.from_lane - cur_lane) < std::abs(chosen->from_lane - cur_lane)) chosen = &l;
    }
    if (!chosen)
      throw ConfigError("route", edge_ids[i] + " -> " + edge_ids[i + 1],
                        "consecutive edges connected for passenger cars in " + net_.path);
    if (chosen->from_lane != cur_lane) {
      route.polyline_m.pop_back();
      route.polyline_m.push_back(lane_of(edges[i], chosen->from_lane).shape_m.back());
    }
    // Every junction lane between the two edges is "in lane" (a driver may
    // take any of them); the centre line follows the chosen link's internal
    // lanes (there may be several in a row).
    for (const Link& l : links_[edges[i]]) {
      if (l.to_edge != edges[i + 1]) continue;
      const bool is_chosen = &l == chosen;
      std::string via = l.via_lane;
      for (int guard = 0; !via.empty() && guard < 8; ++guard) {
        auto it = net_.lane_index.find(via);
        if (it == net_.lane_index.end()) break;
        const Lane& internal = net_.lanes[it->second];
        if (is_chosen) AppendPoints(&route.polyline_m, internal.shape_m);
        route.corridor_lane_ids.insert(internal.id);
        auto next = internal_next_lane_.find(internal.id);
        via = next == internal_next_lane_.end() ? "" : next->second;
      }
    }
    cur_lane = chosen->to_lane;
    AppendPoints(&route.polyline_m, lane_of(edges[i + 1], cur_lane).shape_m);
    for (int lane : net_.edges[edges[i + 1]].lanes) route.corridor_lane_ids.insert(net_.lanes[lane].id);
  }
  route.polyline_m = Densify(route.polyline_m, kWaypointSpacingM);
  route.length_m = PolylineLength(route.polyline_m);
  for (int e : edges) route.through_roundabout |= roundabout_edges_.count(e) > 0;
  return route;
}

}  // namespace egads
