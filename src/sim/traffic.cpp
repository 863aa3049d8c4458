#include "egads/sim/traffic.h"

#include <sstream>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "xml_load.h"

namespace egads {
namespace {

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

// XML forbids "--" inside a comment (and a comment ending in "-").
std::string SafeXmlComment(std::string text) {
  for (size_t i; (i = text.find("--")) != std::string::npos;) text.replace(i, 2, "- -");
  if (!text.empty() && text.back() == '-') text += ' ';
  return text;
}

// An attribute value with the characters XML reserves escaped.
std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

RoutesFile ReadRoutesFile(const std::string& path, const RoutePlanner& planner) {
  pugi::xml_document doc;
  sim_detail::LoadXml(path, "a SUMO routes file (.rou.xml)", &doc);
  const pugi::xml_node root = sim_detail::RequireRoot(doc, path, "a SUMO routes file", "routes");
  RoutesFile file;
  file.path = path;
  // Named routes are children of <routes>; a vehicle's own nested <route>
  // belongs to that vehicle (it makes the file one with vehicles).
  for (const pugi::xml_node& tag : root.children("route")) {
    const pugi::xml_attribute edges = tag.attribute("edges");
    NamedRoute r;
    r.id = tag.attribute("id").value();
    if (!edges) throw IoError(path, "edges on every <route>", r.id.empty() ? "a <route> without id" : "route '" + r.id + "'");
    r.edges = Split(edges.value());
    try {
      planner.MakeRoute(r.edges);
    } catch (const ConfigError& e) {
      throw ConfigError("route '" + r.id + "' in " + path, Join(r.edges), std::string("a drivable route: ") + e.what());
    }
    if (StartsWith(r.id, "bg_")) file.background.push_back(std::move(r));
    else if (StartsWith(r.id, "ego_random_")) file.ego_random.push_back(std::move(r));
    else if (StartsWith(r.id, "ego_roundabout_")) file.ego_roundabout.push_back(std::move(r));
  }
  for (const char* kind : {"vehicle", "flow", "trip"}) file.has_vehicles |= static_cast<bool>(root.child(kind));
  return file;
}

void WriteRoutesFile(const std::string& path, const RoutesFile& routes, const std::string& comment) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- " << SafeXmlComment(comment) << " -->\n<routes>\n";
  for (const auto* pool : {&routes.background, &routes.ego_random, &routes.ego_roundabout})
    for (const NamedRoute& r : *pool)
      out << "    <route id=\"" << XmlEscape(r.id) << "\" edges=\"" << XmlEscape(Join(r.edges)) << "\"/>\n";
  out << "</routes>\n";
  WriteFileAtomically(path, out.str());
}

void TrafficOptions::Validate() const {
  if (vehicles < 0 || vehicles > 5000) throw ConfigError("traffic.vehicles", std::to_string(vehicles), "an integer in [0, 5000]");
  if (!(min_route_m > 0 && min_route_m < max_route_m))
    throw ConfigError("traffic.min_route_m", FormatValue(min_route_m), "a length in (0, traffic.max_route_m)");
  if (route_pool < 1) throw ConfigError("traffic.route_pool", std::to_string(route_pool), "an integer >= 1");
}

std::vector<NamedRoute> GenerateBackgroundRoutes(const RoutePlanner& planner, int count, double min_length_m,
                                                 double max_length_m, std::mt19937_64& rng) {
  std::vector<NamedRoute> out;
  RouteRequest request{.min_length_m = min_length_m, .max_length_m = max_length_m, .max_tries = 200};
  for (int attempt = 0; attempt < 4 * count && static_cast<int>(out.size()) < count; ++attempt) {
    std::optional<Route> r = planner.RandomRoute(rng, request);
    if (!r) {
      // Small networks may have no route that long: relax towards shorter ones.
      request.min_length_m = std::max(30.0, 0.7 * request.min_length_m);
      continue;
    }
    out.push_back({"bg_" + std::to_string(out.size()), r->edges});
  }
  return out;
}

TrafficManager::TrafficManager(SumoSession& sumo, const RoutePlanner& planner, TrafficOptions options,
                               std::vector<NamedRoute> pool, uint64_t seed)
    : sumo_(sumo), planner_(planner), options_(options), pool_(std::move(pool)) {
  options_.Validate();
  if (pool_.empty() && options_.vehicles > 0) {
    std::mt19937_64 rng(seed);
    pool_ = GenerateBackgroundRoutes(planner, options_.route_pool, options_.min_route_m, options_.max_route_m, rng);
    if (pool_.empty())
      throw ConfigError("traffic", sumo.options().net_file, "a network on which background routes can be found");
  }
  for (const NamedRoute& r : pool_) pool_start_m_.push_back(planner.MakeRoute(r.edges).polyline_m.front());
}

void TrafficManager::Spawn(std::mt19937_64& rng, const std::string& depart_pos, const Eigen::Vector2d* avoid) {
  std::uniform_int_distribution<size_t> pick(0, pool_.size() - 1);
  size_t route = pick(rng);
  for (int tries = 0; avoid && tries < 10; ++tries) {
    if ((pool_start_m_[route] - *avoid).norm() >= options_.spawn_clearance_m) break;
    route = pick(rng);
  }
  VehicleSpawn spawn{.depart_lane = "best", .depart_pos = depart_pos, .depart_speed = "max"};
  sumo_.AddVehicle("bg" + std::to_string(next_id_++), pool_[route].id, spawn);
}

void TrafficManager::Populate(std::mt19937_64& rng) {
  next_id_ = 0;
  for (const NamedRoute& r : pool_) sumo_.AddRoute(r.id, r.edges);
  for (int i = 0; i < options_.vehicles; ++i) Spawn(rng, "random_free", nullptr);
}

void TrafficManager::TopUp(std::mt19937_64& rng, const Eigen::Vector2d& ego_position_m) {
  if (pool_.empty()) return;
  // The ego is one of the vehicles SUMO counts.
  int missing = options_.vehicles - (sumo_.VehicleCount() - 1 + sumo_.PendingCount());
  for (int i = 0; i < missing; ++i) Spawn(rng, "base", &ego_position_m);
}

}  // namespace egads
