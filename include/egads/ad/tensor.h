// Dense float32 tensors (row-major, contiguous, up to 4-D) and a seeded RNG.
//
//   egads::ad::Tensor x = egads::ad::Tensor::Zeros({2, 3});   // shape (2, 3)
//   x.at(1, 2) = 5.0f;                                         // row-major
//   egads::ad::Rng rng(42);
//   egads::ad::Tensor n = egads::ad::Tensor::Randn({4, 30}, rng);
//   egads::ad::Parameter p(egads::ad::Shape{200, 30});  // value + grad, for modules
//
// A Tensor owns its data. Graph values live on a Tape (tape.h) and are
// addressed through Var handles; a Tensor is what goes in and comes out.
#pragma once

#include <array>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <new>
#include <random>
#include <string>
#include <vector>

namespace egads::ad {

constexpr int kMaxDims = 4;

// A shape of 0..4 dimensions, e.g. (N, C, H, W). A 0-D shape is a scalar.
class Shape {
 public:
  Shape() = default;
  Shape(std::initializer_list<int64_t> dims);
  explicit Shape(const std::vector<int64_t>& dims);

  int ndim() const { return ndim_; }
  // Size of dimension i; negative i counts from the back (-1 = last).
  int64_t operator[](int i) const { return dims_[i < 0 ? i + ndim_ : i]; }
  int64_t& operator[](int i) { return dims_[i < 0 ? i + ndim_ : i]; }
  int64_t numel() const;
  std::vector<int64_t> ToVector() const { return {dims_.begin(), dims_.begin() + ndim_}; }
  std::string ToString() const;  // "(2, 3)"
  bool operator==(const Shape& o) const;
  bool operator!=(const Shape& o) const { return !(*this == o); }

 private:
  std::array<int64_t, kMaxDims> dims_{};
  int ndim_ = 0;
};

// Seeded random source: all randomness in egads flows through one of these.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}
  float Normal() { return normal_(engine_); }
  float Uniform(float lo, float hi) { return lo + (hi - lo) * uniform_(engine_); }
  uint64_t Next() { return engine_(); }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
  std::uniform_real_distribution<float> uniform_{0.0f, 1.0f};
};

// Allocates 64-byte aligned storage (as the tape's arena does). Eigen's
// vectorised kernels peel an operand's unaligned head, so the order of a
// sum depends on the operand's address; with malloc's 16-byte alignment a
// training run's numbers would depend on where the heap placed its
// parameters (the same seed gave different agents after different tests).
template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) {}
  T* allocate(size_t n) {
    const size_t bytes = (n * sizeof(T) + 63) / 64 * 64;
    void* p = std::aligned_alloc(64, bytes == 0 ? 64 : bytes);
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) { std::free(p); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const { return true; }
};

// Owning contiguous row-major float tensor.
class Tensor {
 public:
  Tensor() = default;
  explicit Tensor(const Shape& shape, float fill = 0.0f)
      : shape_(shape), data_(static_cast<size_t>(shape.numel()), fill) {}
  Tensor(const Shape& shape, const std::vector<float>& data);

  static Tensor Zeros(const Shape& shape) { return Tensor(shape, 0.0f); }
  static Tensor Full(const Shape& shape, float v) { return Tensor(shape, v); }
  static Tensor Randn(const Shape& shape, Rng& rng, float stddev = 1.0f);
  static Tensor Uniform(const Shape& shape, Rng& rng, float lo, float hi);

  const Shape& shape() const { return shape_; }
  int64_t numel() const { return static_cast<int64_t>(data_.size()); }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  std::vector<float> vec() const { return {data_.begin(), data_.end()}; }  // a copy
  float& operator[](int64_t i) { return data_[static_cast<size_t>(i)]; }
  float operator[](int64_t i) const { return data_[static_cast<size_t>(i)]; }
  // Element access by full index, e.g. at(n, c, h, w).
  template <class... I>
  float& at(I... idx) {
    return data_[static_cast<size_t>(Offset({static_cast<int64_t>(idx)...}))];
  }
  template <class... I>
  float at(I... idx) const {
    return data_[static_cast<size_t>(Offset({static_cast<int64_t>(idx)...}))];
  }
  void Fill(float v);
  // Same data, new shape of equal numel.
  Tensor Reshaped(const Shape& shape) const;

 private:
  int64_t Offset(std::initializer_list<int64_t> idx) const;
  Shape shape_;
  std::vector<float, CacheAlignedAllocator<float>> data_;
};

// A trainable tensor: its value and the gradient that backward passes add to.
struct Parameter {
  Parameter() = default;
  explicit Parameter(const Shape& shape) : value(shape), grad(shape) {}
  Tensor value;
  Tensor grad;
};

}  // namespace egads::ad
