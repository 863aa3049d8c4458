// Module base: owns named parameters and child modules; save/load.
//
//   class Head : public egads::nn::Module {
//    public:
//     explicit Head(egads::ad::Rng& rng) : fc_(230, 1, rng) { RegisterModule("fc", fc_); }
//     egads::ad::Var Forward(egads::ad::Var x) { return fc_.Forward(x); }  // x: (B, 230) -> (B, 1)
//    private:
//     egads::nn::Linear fc_;
//   };
//   Head head(rng);
//   for (auto& [name, p] : head.Parameters()) ...   // "fc.weight", "fc.bias"
//   head.Save("run/head.bin");                       // atomic: temp file + rename
//   head.Load("run/head.bin");                       // IoError on name/shape mismatch
//
// Modules are neither copyable nor movable (children are registered by
// address); hold them by value inside their parent or in unique_ptrs.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "egads/ad/tape.h"

namespace egads::nn {

struct NamedParameter {
  std::string name;         // hierarchical, e.g. "encoder.conv1.weight"
  ad::Parameter* param;
};

class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // All parameters of this module and its children, depth first, in
  // registration order, named "<child>.<...>.<param>".
  std::vector<NamedParameter> Parameters();
  int64_t NumParameters();
  void ZeroGrad();
  // Writes all parameters (see serialize.h for the format).
  void Save(const std::string& path);
  // Reads parameters saved from a module of identical structure.
  void Load(const std::string& path);

 protected:
  // Creates a parameter (zero-filled value and grad) owned by this module.
  ad::Parameter& AddParameter(const std::string& name, const ad::Shape& shape);
  // Registers a child module (owned elsewhere, usually a member).
  void RegisterModule(const std::string& name, Module& child);

 private:
  void Collect(const std::string& prefix, std::vector<NamedParameter>* out);
  std::vector<std::pair<std::string, std::unique_ptr<ad::Parameter>>> params_;
  std::vector<std::pair<std::string, Module*>> children_;
};

}  // namespace egads::nn
