#include "egads/sim/net_file.h"

#include <sstream>

#include "egads/common/error.h"
#include "xml_load.h"

namespace egads {
namespace {

using sim_detail::LoadXml;
using sim_detail::RequireRoot;

// An attribute's value, or nullptr when the element does not have it.
const char* Get(const pugi::xml_node& node, const char* key) {
  const pugi::xml_attribute a = node.attribute(key);
  return a ? a.value() : nullptr;
}

double ParseDouble(const std::string& s, const std::string& path, const std::string& what) {
  try {
    size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw IoError(path, "a number for " + what, "got '" + s + "'");
  }
}

std::vector<Eigen::Vector2d> ParseShape(const std::string& s, const std::string& path,
                                        const std::string& what) {
  std::vector<Eigen::Vector2d> pts;
  std::istringstream in(s);
  std::string point;
  while (in >> point) {
    size_t c1 = point.find(',');
    if (c1 == std::string::npos) throw IoError(path, "x,y points in the shape of " + what, point);
    size_t c2 = point.find(',', c1 + 1);
    double x = ParseDouble(point.substr(0, c1), path, what);
    double y = ParseDouble(point.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1),
                           path, what);
    pts.emplace_back(x, y);
  }
  return pts;
}

bool Contains(const std::string& list, const std::string& word) {
  std::istringstream in(list);
  std::string w;
  while (in >> w)
    if (w == word) return true;
  return false;
}

bool AllowsPassenger(const pugi::xml_node& lane) {
  if (const char* allow = Get(lane, "allow")) return Contains(allow, "passenger") || Contains(allow, "all");
  if (const char* disallow = Get(lane, "disallow")) return !Contains(disallow, "passenger") && !Contains(disallow, "all");
  return true;
}

}  // namespace

NetFile ReadNetFile(const std::string& path) {
  const std::string what = "a SUMO .net.xml file";
  pugi::xml_document doc;
  LoadXml(path, what, &doc);
  const pugi::xml_node root = RequireRoot(doc, path, "a SUMO network", "net");

  NetFile net;
  net.path = path;
  for (const pugi::xml_node& edge : root.children("edge")) {
    const char* id = Get(edge, "id");
    if (!id) throw IoError(path, "an id on every <edge>");
    NetEdge e;
    e.id = id;
    const char* fn = Get(edge, "function");
    e.internal = fn && std::string(fn) == "internal";
    if (const char* from = Get(edge, "from")) e.from_node = from;
    if (const char* to = Get(edge, "to")) e.to_node = to;
    for (const pugi::xml_node& tag : edge.children("lane")) {
      const char* lane_id = Get(tag, "id");
      const char* shape = Get(tag, "shape");
      if (!lane_id || !shape) throw IoError(path, "id and shape on every <lane> of edge " + e.id);
      Lane lane;
      lane.id = lane_id;
      lane.edge_id = e.id;
      lane.internal = e.internal;
      lane.shape_m = ParseShape(shape, path, "lane " + lane.id);
      if (lane.shape_m.size() < 2) throw IoError(path, "at least 2 shape points on lane " + lane.id);
      if (const char* w = Get(tag, "width")) lane.width_m = ParseDouble(w, path, "width of lane " + lane.id);
      if (const char* v = Get(tag, "speed")) lane.speed_limit_mps = ParseDouble(v, path, "speed of lane " + lane.id);
      if (e.lanes.empty())
        if (const char* len = Get(tag, "length")) e.length_m = ParseDouble(len, path, "length of lane " + lane.id);
      const int index = static_cast<int>(net.lanes.size());
      net.lane_index[lane.id] = index;
      e.lanes.push_back(index);
      net.lanes.push_back(std::move(lane));
      net.lane_passenger.push_back(AllowsPassenger(tag));
    }
    net.edge_index[e.id] = static_cast<int>(net.edges.size());
    net.edges.push_back(std::move(e));
  }
  for (const pugi::xml_node& tag : root.children("connection")) {
    NetConnection c;
    const char *from = Get(tag, "from"), *to = Get(tag, "to");
    const char *fl = Get(tag, "fromLane"), *tl = Get(tag, "toLane");
    if (!from || !to || !fl || !tl) throw IoError(path, "from, to, fromLane and toLane on every <connection>");
    c.from_edge = from;
    c.to_edge = to;
    c.from_lane = static_cast<int>(ParseDouble(fl, path, "fromLane"));
    c.to_lane = static_cast<int>(ParseDouble(tl, path, "toLane"));
    if (const char* via = Get(tag, "via")) c.via_lane = via;
    if (const char* tls = Get(tag, "tl")) {
      const char* index = Get(tag, "linkIndex");
      if (!index) throw IoError(path, "a linkIndex on every <connection> with a tl", std::string(from) + " -> " + to);
      c.tl = tls;
      c.link_index = static_cast<int>(ParseDouble(index, path, "linkIndex"));
    }
    net.connections.push_back(std::move(c));
  }
  for (const pugi::xml_node& tag : root.children("roundabout")) {
    if (const char* edges = Get(tag, "edges")) {
      std::vector<std::string> ids;
      std::istringstream es(edges);
      for (std::string id; es >> id;) ids.push_back(id);
      net.roundabouts.push_back(std::move(ids));
    }
  }
  bool any_drivable = false;
  for (size_t i = 0; i < net.lanes.size(); ++i) any_drivable |= net.lane_passenger[i] && !net.lanes[i].internal;
  if (!any_drivable) throw IoError(path, "a SUMO network with at least one lane passenger cars may use");
  for (const auto& c : net.connections) {
    if (!net.edge_index.count(c.from_edge) || !net.edge_index.count(c.to_edge))
      throw IoError(path, "connections between existing edges", c.from_edge + " -> " + c.to_edge);
  }
  return net;
}

std::vector<Lane> NetFile::DrivableLanes() const {
  std::vector<Lane> out;
  for (size_t i = 0; i < lanes.size(); ++i)
    if (lane_passenger[i]) out.push_back(lanes[i]);
  return out;
}

const NetEdge* NetFile::FindEdge(const std::string& id) const {
  auto it = edge_index.find(id);
  return it == edge_index.end() ? nullptr : &edges[it->second];
}

}  // namespace egads
