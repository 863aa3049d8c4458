#include "egads/sim/sumo_config.h"

#include <filesystem>
#include <sstream>

#include "egads/common/error.h"
#include "xml_load.h"

namespace egads {
namespace {

// "a.xml, b.xml" -> paths relative to `dir`.
std::vector<std::string> Files(const std::string& list, const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) continue;
    const std::filesystem::path p(item.substr(b, e - b + 1));
    out.push_back((p.is_absolute() ? p : dir / p).lexically_normal().string());
  }
  return out;
}

}  // namespace

SumoScenario ReadSumoConfig(const std::string& path) {
  const std::string what = "a SUMO configuration (.sumocfg)";
  pugi::xml_document doc;
  sim_detail::LoadXml(path, what, &doc);
  const pugi::xml_node root = sim_detail::RequireRoot(doc, path, what, "configuration");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const pugi::xml_node input = root.child("input");
  // SUMO accepts both spellings of each option.
  auto value = [&](const char* a, const char* b) {
    pugi::xml_node n = input.child(a);
    if (!n) n = input.child(b);
    return std::string(n.attribute("value").as_string());
  };
  SumoScenario s;
  const std::vector<std::string> nets = Files(value("net-file", "sumo-net-file"), dir);
  if (nets.size() != 1)
    throw ConfigError(path, "<input><net-file>", "a configuration naming one network (<net-file value=\"...\"/>)");
  s.net_file = nets[0];
  s.route_files = Files(value("route-files", "routes"), dir);
  s.additional_files = Files(value("additional-files", "additional"), dir);
  for (const auto* files : {&s.route_files, &s.additional_files})
    for (const std::string& f : *files)
      if (!std::filesystem::exists(f)) throw IoError(f, "a file that " + path + " names");
  if (!std::filesystem::exists(s.net_file)) throw IoError(s.net_file, "the network that " + path + " names");
  return s;
}

}  // namespace egads
