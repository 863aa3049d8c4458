// Reader for SUMO's .net.xml: the lanes, edges, connections and roundabouts
// egads needs, read straight from the file so that geometry and the road
// graph are available without a running simulation.
//
//   egads::NetFile net = egads::ReadNetFile("networks/town03/town03.net.xml");
//   egads::RoadNetwork roads(net.DrivableLanes());
//   for (const auto& c : net.connections) { ... c.from_edge, c.to_edge, c.via_lane ... }
//
// Throws egads::IoError naming the path when the file is missing, is not a
// SUMO network, or has no drivable lanes.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "egads/sim/road_network.h"

namespace egads {

struct NetEdge {
  std::string id;
  std::string from_node, to_node;  // empty for internal edges
  bool internal = false;
  std::vector<int> lanes;          // indices into NetFile::lanes, by lane index (0 = rightmost)
  double length_m = 0.0;           // length of lane 0
};

struct NetConnection {
  std::string from_edge, to_edge;
  int from_lane = 0, to_lane = 0;
  std::string via_lane;  // internal lane id, empty when the connection has none
  std::string tl;        // traffic light (tlLogic id) that controls it, empty when none
  int link_index = -1;   // its index in that light's state string
};

struct NetFile {
  std::string path;
  std::vector<Lane> lanes;                  // every lane, internal ones included
  std::vector<bool> lane_passenger;         // lanes[i] allows passenger cars
  std::vector<NetEdge> edges;
  std::vector<NetConnection> connections;
  std::vector<std::vector<std::string>> roundabouts;  // edge ids of each roundabout ring
  std::unordered_map<std::string, int> edge_index;   // edge id -> index into edges
  std::unordered_map<std::string, int> lane_index;   // lane id -> index into lanes

  // Lanes a passenger car may drive on (sidewalks, rail and bike lanes dropped).
  std::vector<Lane> DrivableLanes() const;
  const NetEdge* FindEdge(const std::string& id) const;
};

NetFile ReadNetFile(const std::string& path);

}  // namespace egads
