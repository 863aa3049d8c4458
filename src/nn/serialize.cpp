#include "egads/nn/serialize.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "egads/common/error.h"

namespace egads::nn {

namespace {
constexpr char kMagic[9] = "EGADSTN1";
constexpr const char* kExpected = "an egads tensor file (EGADSTN1)";

// FNV-1a over the float data, as a hex string in the header.
std::string Checksum(const std::vector<const float*>& data, const std::vector<int64_t>& counts) {
  uint64_t h = 1469598103934665603ull;
  for (size_t t = 0; t < data.size(); ++t) {
    const auto* p = reinterpret_cast<const uint8_t*>(data[t]);
    for (int64_t i = 0; i < counts[t] * 4; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}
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
  std::vector<const float*> data;
  std::vector<int64_t> counts;
  for (const auto& t : tensors) data.push_back(t.tensor->data()), counts.push_back(t.tensor->numel());
  header["checksum"] = Checksum(data, counts);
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
  try {
    const auto& stored = header.at("tensors");
    if (stored.size() != tensors.size())
      throw IoError(path, std::to_string(tensors.size()) + " tensors", "file holds " + std::to_string(stored.size()));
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
    // Everything is read and checked before any tensor is overwritten.
    const std::streamoff data_start = 16 + static_cast<std::streamoff>(n);
    std::vector<std::vector<float>> values(tensors.size());
    std::vector<const float*> data;
    std::vector<int64_t> counts;
    for (size_t i = 0; i < tensors.size(); ++i) {
      const int64_t offset = stored[i].at("offset").get<int64_t>();
      values[i].resize(static_cast<size_t>(tensors[i].tensor->numel()));
      in.seekg(data_start + offset * 4);
      in.read(reinterpret_cast<char*>(values[i].data()), static_cast<std::streamsize>(values[i].size() * 4));
      if (!in) throw IoError(path, kExpected, "truncated data for '" + tensors[i].name + "'");
      for (float v : values[i])
        if (!std::isfinite(v)) throw IoError(path, "finite weights", "'" + tensors[i].name + "' holds NaN or inf");
      data.push_back(values[i].data());
      counts.push_back(static_cast<int64_t>(values[i].size()));
    }
    // Files of earlier versions carry no checksum.
    if (header.contains("checksum") && header["checksum"].get<std::string>() != Checksum(data, counts))
      throw IoError(path, kExpected, "checksum mismatch: the data is corrupt");
    for (size_t i = 0; i < tensors.size(); ++i)
      std::memcpy(tensors[i].tensor->data(), values[i].data(), values[i].size() * 4);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, kExpected, std::string("bad header: ") + e.what());
  }
  return header.value("meta", nlohmann::json::object());
}

}  // namespace egads::nn
