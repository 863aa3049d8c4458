// Tensor files: a JSON header (names, shapes, offsets) then raw float32 data.
//
//   std::vector<egads::nn::NamedTensor> ts = {{"encoder.conv1.weight", &w}};
//   egads::nn::SaveTensors("ckpt.bin", ts, {{"step", 1200}});
//   nlohmann::json meta = egads::nn::LoadTensors("ckpt.bin", ts);  // fills w
//
// Layout: 8 bytes magic "EGADSTN1", 8 bytes little-endian header length n,
// n bytes JSON {"tensors": [{"name", "shape", "offset"}...], "meta": {...},
// "checksum": FNV-1a of the data}, then the float32 data (little endian) at
// the given float offsets. Loading refuses a checksum mismatch and non-finite
// values before it overwrites any tensor.
// Writes go to "<path>.tmp" and are renamed into place, so a reader never sees
// a half-written file. Loading checks the stored names and shapes against the
// expected list, in order, and throws egads::IoError naming the first mismatch.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egads/ad/tensor.h"

namespace egads::nn {

struct NamedTensor {
  std::string name;
  ad::Tensor* tensor;
};

void SaveTensors(const std::string& path, const std::vector<NamedTensor>& tensors,
                 const nlohmann::json& meta = nlohmann::json::object());
// Returns the file's "meta" object.
nlohmann::json LoadTensors(const std::string& path, const std::vector<NamedTensor>& tensors);

}  // namespace egads::nn
