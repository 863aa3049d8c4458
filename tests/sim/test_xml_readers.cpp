// The net and routes readers parse real XML: comments are not content,
// truncated files are refused with the file and line named, huge tags are
// fine, and every routes file the project ships or writes is valid XML for
// SUMO itself and for Python's parser.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "egads/common/error.h"
#include "egads/sim/net_file.h"
#include "egads/sim/route_planner.h"
#include "egads/sim/traffic.h"
#include "test_support.h"

namespace {

std::string TestDir() {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/xml";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = TestDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const egads::NetFile& Town03() {
  static const egads::NetFile net = egads::ReadNetFile(egads::testing::TownNet("town03"));
  return net;
}

// A drivable route of town03 as space-separated edge ids.
std::string SomeRoute() {
  static const std::string edges = [] {
    egads::RoutePlanner planner(Town03());
    std::mt19937_64 rng(4);
    const std::optional<egads::Route> route = planner.RandomRoute(rng, {});
    REQUIRE(route);
    std::string out;
    for (const std::string& e : route->edges) out += (out.empty() ? "" : " ") + e;
    return out;
  }();
  return edges;
}

}  // namespace

TEST_CASE("routes reader: a commented-out route is not read, a routes file cut mid-tag is refused with its line") {
  egads::RoutePlanner planner(Town03());
  const std::string ok = Write("commented.rou.xml", "<?xml version=\"1.0\"?>\n<routes>\n"
                                                    "  <!-- <route id=\"ego_random_9\" edges=\"ghost\"/> -->\n"
                                                    "  <route id=\"ego_random_0\" edges=\"" + SomeRoute() + "\"/>\n"
                                                    "</routes>\n");
  egads::RoutesFile file = egads::ReadRoutesFile(ok, planner);
  REQUIRE(file.ego_random.size() == 1);
  CHECK(file.ego_random[0].id == "ego_random_0");

  const std::string text = Slurp(ok);
  const std::string cut = Write("cut.rou.xml", text.substr(0, text.rfind("edges=") + 12));
  CHECK_THROWS_WITH(egads::ReadRoutesFile(cut, planner), Catch::Contains("cut.rou.xml") && Catch::Contains("line 4"));
  const std::string no_end = Write("no_end.rou.xml", text.substr(0, text.rfind("</routes>")));
  CHECK_THROWS_AS(egads::ReadRoutesFile(no_end, planner), egads::IoError);
}

TEST_CASE("routes reader: a 48 KB <route> tag is read (no recursion on its length)") {
  egads::RoutePlanner planner(Town03());
  const std::string route = SomeRoute();
  // A 48 KB edge list of edges the network does not have: the reader must
  // get through it and reject the route by name, not crash.
  std::string long_edges;
  for (int i = 0; long_edges.size() < 48 * 1024; ++i) long_edges += "ghost_" + std::to_string(i) + " ";
  const std::string path = Write("long.rou.xml", "<routes>\n<route id=\"bg_0\" note=\"" + std::string(48 * 1024, 'x') +
                                                     "\" edges=\"" + route + "\"/>\n<route id=\"bg_1\" edges=\"" +
                                                     long_edges + "\"/>\n</routes>\n");
  CHECK_THROWS_WITH(egads::ReadRoutesFile(path, planner), Catch::Contains("bg_1") && Catch::Contains("long.rou.xml"));
  const std::string fine = Write("long_ok.rou.xml", "<routes>\n<route id=\"bg_0\" note=\"" +
                                                        std::string(48 * 1024, 'x') + "\" edges=\"" + route +
                                                        "\"/>\n</routes>\n");
  CHECK(egads::ReadRoutesFile(fine, planner).background.size() == 1);
}

TEST_CASE("routes reader: vehicles, flows and trips make a file one with vehicles, nested routes are theirs") {
  egads::RoutePlanner planner(Town03());
  const std::string path =
      Write("vehicles.rou.xml", "<routes>\n<vehicle id=\"v\" depart=\"0\">\n<route edges=\"" + SomeRoute() +
                                    "\"/>\n</vehicle>\n</routes>\n");
  egads::RoutesFile file = egads::ReadRoutesFile(path, planner);
  CHECK(file.has_vehicles);
  CHECK(file.background.empty());
}

TEST_CASE("net reader: comments are not content, truncation names the line, a gzip file is named as such") {
  const std::string text = Slurp(egads::testing::TownNet("town03"));
  // A commented-out edge must not appear.
  std::string with_comment = text;
  with_comment.insert(with_comment.find("<edge "), "<!-- <edge id=\"ghost\"><lane id=\"ghost_0\" shape=\"0,0 1,1\"/></edge> -->\n");
  const egads::NetFile net = egads::ReadNetFile(Write("commented.net.xml", with_comment));
  CHECK(net.FindEdge("ghost") == nullptr);
  CHECK(net.edges.size() == Town03().edges.size());
  CHECK(net.lanes.size() == Town03().lanes.size());

  for (double at : {0.1, 0.5, 0.9}) {
    const std::string cut = Write("cut.net.xml", text.substr(0, static_cast<size_t>(at * text.size())));
    CHECK_THROWS_WITH(egads::ReadNetFile(cut), Catch::Contains("cut.net.xml") && Catch::Contains("line"));
  }
  CHECK_THROWS_WITH(egads::ReadNetFile(Write("packed.net.xml", std::string("\x1f\x8b\x08\x00rest", 8))),
                    Catch::Contains("gzip"));
}

TEST_CASE("routes files: every shipped and every written routes file loads in sumo and in Python's XML parser") {
  std::vector<std::pair<std::string, std::string>> files;  // (net, routes)
  for (const char* town : {"town03", "town04", "town05", "town06"})
    files.push_back({egads::testing::TownNet(town), std::string(EGADS_SOURCE_DIR) + "/routes/" + town + ".rou.xml"});
  // A file written now, with a comment that has the "--" XML forbids there.
  egads::RoutesFile routes;
  routes.ego_random.push_back({"ego_random_0", {}});
  std::istringstream edges(SomeRoute());
  for (std::string e; edges >> e;) routes.ego_random[0].edges.push_back(e);
  const std::string written = TestDir() + "/written.rou.xml";
  egads::WriteRoutesFile(written, routes, "made by `egads routes --seed 3` & <friends> -");
  files.push_back({egads::testing::TownNet("town03"), written});

  for (const auto& [net, rou] : files) {
    INFO(rou);
    const std::string sumo = "sumo --no-step-log --no-warnings -n " + net + " -r " + rou + " --end 1 > " +
                             TestDir() + "/sumo.log 2>&1";
    CHECK(std::system(sumo.c_str()) == 0);
    const std::string python = "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])\" " + rou;
    CHECK(std::system(python.c_str()) == 0);
  }
}
