// Loads an XML file with pugixml, turning every parse failure into an
// IoError that names the file, the line and what the parser expected.
// Internal to the sim readers (net_file.cpp, traffic.cpp).
#pragma once

#include <pugixml.hpp>
#include <string>

namespace egads::sim_detail {

// Parses `path` into `doc`. `what` says what the file should be (e.g. "a
// SUMO .net.xml file"); it is part of every error. Throws IoError when the
// file cannot be read, is gzip-compressed, or is not well-formed XML
// (truncated, unterminated tags or comments, mismatched end tags).
void LoadXml(const std::string& path, const std::string& what, pugi::xml_document* doc);

// The root element, checked to be <root_name>.
pugi::xml_node RequireRoot(const pugi::xml_document& doc, const std::string& path, const std::string& what,
                           const char* root_name);

}  // namespace egads::sim_detail
