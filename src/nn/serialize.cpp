#include "egads/nn/serialize.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "egads/common/error.h"

namespace egads::nn {

namespace {
constexpr char kMagic[9] = "EGADSTN1";
constexpr const char* kExpected = "an egads tensor file (EGADSTN1)";
}  // namespace

void SaveTensors(const std::string& path, const std::vector<NamedTensor>& tensors, const nlohmann::json& meta) {
  nlohmann::json header;
  header["tensors"] = nlohmann::json::array();
  int64_t offset = 0;
  for (const auto& t : tensors) {
    header["tensors"].push_back({{"name", t.name}, {"shape", t.tensor->shape().ToVector()}, {"offset", offset}});
    offset += t.tensor->numel();
  }
  header["meta"] = meta;
  const std::string text = header.dump();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp, "a writable file");
    const uint64_t n = text.size();
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(&n), 8);
    out.write(text.data(), static_cast<std::streamsize>(n));
    for (const auto& t : tensors)
      out.write(reinterpret_cast<const char*>(t.tensor->data()), static_cast<std::streamsize>(t.tensor->numel() * 4));
    out.flush();
    if (!out) throw IoError(tmp, "a writable file", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path, "a writable file", "rename from " + tmp + " failed: " + ec.message());
}

nlohmann::json LoadTensors(const std::string& path, const std::vector<NamedTensor>& tensors) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, kExpected, "cannot open");
  char magic[8];
  uint64_t n = 0;
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&n), 8);
  if (!in || std::memcmp(magic, kMagic, 8) != 0 || n > (uint64_t{1} << 30)) throw IoError(path, kExpected, "bad magic");
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, kExpected, std::string("bad JSON header: ") + e.what());
  }
  const auto& stored = header.at("tensors");
  if (stored.size() != tensors.size())
    throw IoError(path, std::to_string(tensors.size()) + " tensors", "file holds " + std::to_string(stored.size()));
  const std::streamoff data_start = 16 + static_cast<std::streamoff>(n);
  for (size_t i = 0; i < tensors.size(); ++i) {
    const auto& s = stored[i];
    const std::string name = s.at("name").get<std::string>();
    if (name != tensors[i].name)
      throw IoError(path, "tensor " + std::to_string(i) + " named '" + tensors[i].name + "'", "found '" + name + "'");
    const ad::Shape shape(s.at("shape").get<std::vector<int64_t>>());
    if (shape != tensors[i].tensor->shape())
      throw IoError(path, "'" + name + "' of shape " + tensors[i].tensor->shape().ToString(),
                    "found shape " + shape.ToString());
  }
  for (size_t i = 0; i < tensors.size(); ++i) {
    const int64_t offset = stored[i].at("offset").get<int64_t>();
    in.seekg(data_start + offset * 4);
    in.read(reinterpret_cast<char*>(tensors[i].tensor->data()), tensors[i].tensor->numel() * 4);
    if (!in) throw IoError(path, kExpected, "truncated data for '" + tensors[i].name + "'");
  }
  return header.value("meta", nlohmann::json::object());
}

}  // namespace egads::nn
