#include "egads/nn/module.h"

#include "egads/common/error.h"
#include "egads/nn/serialize.h"

namespace egads::nn {

std::vector<NamedParameter> Module::Parameters() {
  std::vector<NamedParameter> out;
  Collect("", &out);
  return out;
}

int64_t Module::NumParameters() {
  int64_t n = 0;
  for (auto& np : Parameters()) n += np.param->value.numel();
  return n;
}

void Module::ZeroGrad() {
  for (auto& np : Parameters()) np.param->grad.Fill(0.0f);
}

void Module::Collect(const std::string& prefix, std::vector<NamedParameter>* out) {
  for (auto& [name, p] : params_) out->push_back({prefix + name, p.get()});
  for (auto& [name, child] : children_) child->Collect(prefix + name + ".", out);
}

ad::Parameter& Module::AddParameter(const std::string& name, const ad::Shape& shape) {
  for (auto& [n, p] : params_) EGADS_CHECK(n != name, "parameter '" << name << "' registered twice");
  params_.emplace_back(name, std::make_unique<ad::Parameter>(shape));
  return *params_.back().second;
}

void Module::RegisterModule(const std::string& name, Module& child) {
  for (auto& [n, c] : children_) EGADS_CHECK(n != name, "module '" << name << "' registered twice");
  children_.emplace_back(name, &child);
}

void Module::Save(const std::string& path) {
  std::vector<NamedTensor> ts;
  for (auto& np : Parameters()) ts.push_back({np.name, &np.param->value});
  SaveTensors(path, ts);
}

void Module::Load(const std::string& path) {
  std::vector<NamedTensor> ts;
  for (auto& np : Parameters()) ts.push_back({np.name, &np.param->value});
  LoadTensors(path, ts);
}

}  // namespace egads::nn
