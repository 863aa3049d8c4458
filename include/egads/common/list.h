// Comma-separated lists, as flags (--nets a,b) and config values
// ("env.additional": "a.xml,b.xml") spell them.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace egads {

// "a,b,,c" -> {"a", "b", "c"}.
inline std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// {"a", "b"} -> "a,b".
inline std::string JoinList(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ",") + i;
  return out;
}

}  // namespace egads
