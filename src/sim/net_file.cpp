#include "egads/sim/net_file.h"

#include <fstream>
#include <sstream>

#include "egads/common/error.h"

namespace egads {
namespace {

// One start tag: name and attributes, entities decoded.
struct Tag {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attrs;
  const std::string* Get(const std::string& key) const {
    for (const auto& [k, v] : attrs)
      if (k == key) return &v;
    return nullptr;
  }
};

std::string DecodeEntities(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    size_t end = s.find(';', i);
    std::string_view ent = s.substr(i + 1, end == std::string_view::npos ? 0 : end - i - 1);
    if (ent == "amp") out += '&';
    else if (ent == "lt") out += '<';
    else if (ent == "gt") out += '>';
    else if (ent == "quot") out += '"';
    else if (ent == "apos") out += '\'';
    else { out += '&'; continue; }
    i = end;
  }
  return out;
}

// Calls on_tag for every start (or empty-element) tag of the document. Net
// files are flat enough that nesting only matters for lanes inside edges,
// which the caller tracks through the order of tags.
template <typename F>
void ScanTags(const std::string& text, const std::string& path, F on_tag) {
  size_t i = 0;
  Tag tag;
  while ((i = text.find('<', i)) != std::string::npos) {
    if (text.compare(i, 4, "<!--") == 0) {
      size_t end = text.find("-->", i);
      if (end == std::string::npos) throw IoError(path, "well-formed XML", "unterminated comment");
      i = end + 3;
      continue;
    }
    if (text[i + 1] == '?' || text[i + 1] == '!' || text[i + 1] == '/') {
      i = text.find('>', i);
      if (i == std::string::npos) throw IoError(path, "well-formed XML", "unterminated tag");
      continue;
    }
    size_t j = i + 1;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != '>' &&
           text[j] != '/')
      ++j;
    tag.name.assign(text, i + 1, j - i - 1);
    tag.attrs.clear();
    for (;;) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      if (j >= text.size()) throw IoError(path, "well-formed XML", "unterminated <" + tag.name + ">");
      if (text[j] == '>' || text[j] == '/') break;
      size_t eq = text.find('=', j);
      if (eq == std::string::npos || eq + 1 >= text.size())
        throw IoError(path, "well-formed XML", "bad attribute in <" + tag.name + ">");
      std::string key = text.substr(j, eq - j);
      while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
      size_t q = eq + 1;
      while (q < text.size() && std::isspace(static_cast<unsigned char>(text[q]))) ++q;
      char quote = q < text.size() ? text[q] : 0;
      if (quote != '"' && quote != '\'')
        throw IoError(path, "well-formed XML", "unquoted attribute " + key + " in <" + tag.name + ">");
      size_t close = text.find(quote, q + 1);
      if (close == std::string::npos)
        throw IoError(path, "well-formed XML", "unterminated attribute " + key);
      tag.attrs.emplace_back(std::move(key),
                             DecodeEntities(std::string_view(text).substr(q + 1, close - q - 1)));
      j = close + 1;
    }
    on_tag(tag);
    i = j;
  }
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

bool AllowsPassenger(const Tag& lane) {
  if (const std::string* allow = lane.Get("allow"))
    return Contains(*allow, "passenger") || Contains(*allow, "all");
  if (const std::string* disallow = lane.Get("disallow"))
    return !Contains(*disallow, "passenger") && !Contains(*disallow, "all");
  return true;
}

}  // namespace

NetFile ReadNetFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "a readable SUMO .net.xml file", "cannot open");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f &&
      static_cast<unsigned char>(text[1]) == 0x8b)
    throw IoError(path, "an uncompressed .net.xml", "the file is gzip-compressed; gunzip it first");

  NetFile net;
  net.path = path;
  bool saw_net = false;
  int current_edge = -1;
  ScanTags(text, path, [&](const Tag& tag) {
    if (tag.name == "net") {
      saw_net = true;
    } else if (tag.name == "edge") {
      const std::string* id = tag.Get("id");
      if (!id) throw IoError(path, "an id on every <edge>");
      NetEdge e;
      e.id = *id;
      const std::string* fn = tag.Get("function");
      e.internal = fn && *fn == "internal";
      if (const std::string* from = tag.Get("from")) e.from_node = *from;
      if (const std::string* to = tag.Get("to")) e.to_node = *to;
      current_edge = static_cast<int>(net.edges.size());
      net.edge_index[e.id] = current_edge;
      net.edges.push_back(std::move(e));
    } else if (tag.name == "lane") {
      if (current_edge < 0) throw IoError(path, "<lane> inside an <edge>");
      NetEdge& e = net.edges[current_edge];
      const std::string* id = tag.Get("id");
      const std::string* shape = tag.Get("shape");
      if (!id || !shape) throw IoError(path, "id and shape on every <lane> of edge " + e.id);
      Lane lane;
      lane.id = *id;
      lane.edge_id = e.id;
      lane.internal = e.internal;
      lane.shape_m = ParseShape(*shape, path, "lane " + *id);
      if (lane.shape_m.size() < 2) throw IoError(path, "at least 2 shape points on lane " + *id);
      if (const std::string* w = tag.Get("width")) lane.width_m = ParseDouble(*w, path, "width of lane " + *id);
      if (const std::string* v = tag.Get("speed")) lane.speed_limit_mps = ParseDouble(*v, path, "speed of lane " + *id);
      if (e.lanes.empty()) {
        if (const std::string* len = tag.Get("length")) e.length_m = ParseDouble(*len, path, "length of lane " + *id);
      }
      int index = static_cast<int>(net.lanes.size());
      net.lane_index[lane.id] = index;
      e.lanes.push_back(index);
      net.lanes.push_back(std::move(lane));
      net.lane_passenger.push_back(AllowsPassenger(tag));
    } else if (tag.name == "connection") {
      current_edge = -1;
      NetConnection c;
      const std::string *from = tag.Get("from"), *to = tag.Get("to");
      const std::string *fl = tag.Get("fromLane"), *tl = tag.Get("toLane");
      if (!from || !to || !fl || !tl) throw IoError(path, "from, to, fromLane and toLane on every <connection>");
      c.from_edge = *from;
      c.to_edge = *to;
      c.from_lane = static_cast<int>(ParseDouble(*fl, path, "fromLane"));
      c.to_lane = static_cast<int>(ParseDouble(*tl, path, "toLane"));
      if (const std::string* via = tag.Get("via")) c.via_lane = *via;
      net.connections.push_back(std::move(c));
    } else if (tag.name == "roundabout") {
      if (const std::string* edges = tag.Get("edges")) {
        std::vector<std::string> ids;
        std::istringstream es(*edges);
        for (std::string id; es >> id;) ids.push_back(id);
        net.roundabouts.push_back(std::move(ids));
      }
    } else if (tag.name == "junction" || tag.name == "tlLogic" || tag.name == "type") {
      current_edge = -1;  // lanes only follow their <edge>
    }
  });
  if (!saw_net) throw IoError(path, "a SUMO network (<net> root element)");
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
