#include "egads/ad/tensor.h"

#include <sstream>

#include "egads/common/error.h"

namespace egads::ad {

Shape::Shape(std::initializer_list<int64_t> dims) {
  EGADS_CHECK(dims.size() <= kMaxDims, "at most 4 dimensions, got " << dims.size());
  for (int64_t d : dims) dims_[ndim_++] = d;
}

Shape::Shape(const std::vector<int64_t>& dims) {
  EGADS_CHECK(dims.size() <= kMaxDims, "at most 4 dimensions, got " << dims.size());
  for (int64_t d : dims) dims_[ndim_++] = d;
}

int64_t Shape::numel() const {
  int64_t n = 1;
  for (int i = 0; i < ndim_; ++i) n *= dims_[i];
  return n;
}

std::string Shape::ToString() const {
  std::ostringstream os;
  os << "(";
  for (int i = 0; i < ndim_; ++i) os << (i ? ", " : "") << dims_[i];
  os << ")";
  return os.str();
}

bool Shape::operator==(const Shape& o) const {
  if (ndim_ != o.ndim_) return false;
  for (int i = 0; i < ndim_; ++i)
    if (dims_[i] != o.dims_[i]) return false;
  return true;
}

Tensor::Tensor(const Shape& shape, const std::vector<float>& data) : shape_(shape), data_(data.begin(), data.end()) {
  EGADS_CHECK(static_cast<int64_t>(data_.size()) == shape.numel(),
              "data size " << data_.size() << " does not match shape " << shape.ToString());
}

Tensor Tensor::Randn(const Shape& shape, Rng& rng, float stddev) {
  Tensor t(shape);
  for (auto& v : t.data_) v = stddev * rng.Normal();
  return t;
}

Tensor Tensor::Uniform(const Shape& shape, Rng& rng, float lo, float hi) {
  Tensor t(shape);
  for (auto& v : t.data_) v = rng.Uniform(lo, hi);
  return t;
}

void Tensor::Fill(float v) {
  for (auto& x : data_) x = v;
}

Tensor Tensor::Reshaped(const Shape& shape) const {
  EGADS_CHECK(shape.numel() == numel(), "cannot reshape " << shape_.ToString() << " to " << shape.ToString());
  Tensor t = *this;
  t.shape_ = shape;
  return t;
}

int64_t Tensor::Offset(std::initializer_list<int64_t> idx) const {
  EGADS_CHECK(static_cast<int>(idx.size()) == shape_.ndim(),
              "index of " << idx.size() << " dims into shape " << shape_.ToString());
  int64_t off = 0;
  int i = 0;
  for (int64_t v : idx) {
    EGADS_CHECK(v >= 0 && v < shape_[i], "index " << v << " out of range in dim " << i << " of " << shape_.ToString());
    off = off * shape_[i] + v;
    ++i;
  }
  return off;
}

}  // namespace egads::ad
