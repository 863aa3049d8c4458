// Helpers shared by the sim tests: paths to bundled networks and a foreign
// network generated on the fly with netgenerate.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace egads::testing {

inline std::string TownNet(const std::string& town) {
  return std::string(EGADS_SOURCE_DIR) + "/networks/" + town + "/" + town + ".net.xml";
}

// A random network the project has never seen (netgenerate --rand), made
// once per build directory and reused.
inline std::string ForeignNet() {
  const std::string path = std::string(EGADS_BINARY_DIR) + "/test_data/foreign_rand.net.xml";
  if (!std::filesystem::exists(path)) {
    std::filesystem::create_directories(std::string(EGADS_BINARY_DIR) + "/test_data");
    const std::string tmp = path + ".tmp.net.xml";
    const std::string cmd = "netgenerate --rand --rand.iterations 80 --seed 11 --default.lanenumber 2 "
                            "--no-turnarounds false --output-file " + tmp + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return "";
    std::filesystem::rename(tmp, path);
  }
  return path;
}

}  // namespace egads::testing
