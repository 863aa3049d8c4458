#include "xml_load.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "egads/common/error.h"

namespace egads::sim_detail {

void LoadXml(const std::string& path, const std::string& what, pugi::xml_document* doc) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, what, "cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw IoError(path, what, "read failed");
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b)
    throw IoError(path, what + ", uncompressed", "the file is gzip-compressed; gunzip it first");
  // parse_default keeps comments out of the tree and decodes entities; the
  // document must be complete (an end tag for every start tag).
  const pugi::xml_parse_result result = doc->load_buffer(text.data(), text.size(), pugi::parse_default);
  if (!result) {
    const auto offset = static_cast<size_t>(std::max<std::ptrdiff_t>(0, result.offset));
    const size_t line = 1 + std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n');
    throw IoError(path, what + " (well-formed XML)", std::string(result.description()) + " at line " + std::to_string(line));
  }
}

pugi::xml_node RequireRoot(const pugi::xml_document& doc, const std::string& path, const std::string& what,
                           const char* root_name) {
  const pugi::xml_node root = doc.document_element();
  if (std::string(root.name()) != root_name)
    throw IoError(path, what + " with a <" + root_name + "> root element",
                  root ? std::string("the root is <") + root.name() + ">" : "no root element");
  return root;
}

}  // namespace egads::sim_detail
