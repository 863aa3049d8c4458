// A whole SUMO scenario from its .sumocfg: the network, the demand (route
// files) and the additional files (bus stops, detectors, vType
// distributions, POIs) SUMO loads with them.
//
//   egads::SumoScenario s = egads::ReadSumoConfig("game/DRT.sumocfg");
//   env_options.net_file = s.net_file;                  // "game/DRT/osm.net.xml"
//   env_options.sumo_route_files = s.route_files;       // SUMO's own traffic
//   env_options.additional_files = s.additional_files;  // bus stops etc.
//
// Paths in the file are relative to its directory, as SUMO reads them; the
// result holds them resolved. Only <input> is read: the scenario's step
// length, end time and outputs are the environment's business.
#pragma once

#include <string>
#include <vector>

namespace egads {

struct SumoScenario {
  std::string net_file;
  std::vector<std::string> route_files;
  std::vector<std::string> additional_files;
};

// IoError when the file is missing or not XML; ConfigError naming the file
// when it has no <input><net-file value=...>.
SumoScenario ReadSumoConfig(const std::string& path);

}  // namespace egads
