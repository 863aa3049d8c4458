#include "egads/ad/tape.h"

#include <omp.h>

#include <Eigen/Core>
#include <cstdlib>
#include <cstring>

#include "egads/common/error.h"

namespace egads::ad {

namespace {
thread_local bool g_grad_enabled = true;
constexpr int64_t kAlignFloats = 16;  // 64 bytes
}  // namespace

// Bump allocator over a list of 64-byte aligned blocks. Reset() rewinds to
// the first block and keeps them all: a step that makes the same sequence of
// allocations as the previous one lands in the same places, so steady-state
// steps allocate nothing and touch no fresh pages.
class Tape::Arena {
 public:
  ~Arena() {
    for (auto& b : blocks_) std::free(b.ptr);
  }

  float* Alloc(int64_t n) {
    n = (n + kAlignFloats - 1) / kAlignFloats * kAlignFloats;
    if (n == 0) n = kAlignFloats;
    while (current_ < blocks_.size() && used_ + n > blocks_[current_].size) {
      ++current_;  // skip blocks too small for this request
      used_ = 0;
    }
    if (current_ == blocks_.size()) {
      const int64_t size = std::max<int64_t>(n, std::max<int64_t>(int64_t{1} << 22, total_));
      auto* ptr = static_cast<float*>(std::aligned_alloc(64, static_cast<size_t>(size) * 4));
      EGADS_CHECK(ptr != nullptr, "arena out of memory allocating " << size * 4 << " bytes");
      blocks_.push_back({ptr, size});
      total_ += size;
      used_ = 0;
    }
    float* p = blocks_[current_].ptr + used_;
    used_ += n;
    return p;
  }

  void Reset() {
    current_ = 0;
    used_ = 0;
  }

  int64_t bytes() const { return total_ * 4; }

 private:
  struct Block {
    float* ptr;
    int64_t size;
  };
  std::vector<Block> blocks_;
  size_t current_ = 0;
  int64_t used_ = 0;
  int64_t total_ = 0;
};

// ---- Var ----

const Shape& Var::shape() const { return tape_->node(id_).shape; }
const float* Var::data() const { return tape_->node(id_).value; }
const float* Var::grad() const { return tape_->node(id_).grad; }
bool Var::requires_grad() const { return tape_->node(id_).requires_grad; }

float Var::item() const {
  EGADS_CHECK(numel() == 1, "item() needs one element, shape is " << shape().ToString());
  return data()[0];
}

Tensor Var::ToTensor() const {
  Tensor t(shape());
  std::memcpy(t.data(), data(), static_cast<size_t>(numel()) * 4);
  return t;
}

Tensor Var::GradTensor() const {
  Tensor t(shape());
  if (grad() != nullptr) std::memcpy(t.data(), grad(), static_cast<size_t>(numel()) * 4);
  return t;
}

// ---- Grad mode and threads ----

NoGradGuard::NoGradGuard() : previous_(g_grad_enabled) { g_grad_enabled = false; }
NoGradGuard::~NoGradGuard() { g_grad_enabled = previous_; }

void SetNumThreads(int n) {
  EGADS_CHECK(n >= 1, "thread count must be >= 1, got " << n);
  omp_set_num_threads(n);
  // Eigen's own GEMM threading syncs finely and suffers when a core is busy;
  // Gemm (gemm.cpp) splits the work coarsely over OpenMP threads instead.
  Eigen::setNbThreads(1);
}

int NumThreads() { return omp_get_max_threads(); }

// ---- Tape ----

void Tape::NodeList::push_back(const Node& n) {
  if ((size_ >> kBlockBits) == blocks_.size()) blocks_.push_back(std::make_unique<Node[]>(kBlockMask + 1));
  (*this)[size_++] = n;
}

Tape::Tape() : arena_(std::make_unique<Arena>()) {
  Eigen::setNbThreads(1);
  input_ids_.reserve(2048);
}

Tape::~Tape() = default;

bool Tape::GradEnabled() { return g_grad_enabled; }

float* Tape::AllocFloats(int64_t n) { return arena_->Alloc(n); }

int64_t* Tape::AllocInts(int64_t n) { return reinterpret_cast<int64_t*>(arena_->Alloc(2 * n)); }

int64_t Tape::arena_bytes() const { return arena_->bytes(); }

Var Tape::AddNode(const Shape& shape, std::initializer_list<Var> inputs, BackwardFn backward,
                  bool alias_value) {
  // An initializer list may hold empty Vars (optional inputs such as a
  // missing bias): they are skipped.
  return AppendNode(shape, inputs.begin(), inputs.end(), backward, alias_value, /*skip_empty=*/true);
}

Var Tape::AddNode(const Shape& shape, const std::vector<Var>& inputs, BackwardFn backward) {
  return AppendNode(shape, inputs.data(), inputs.data() + inputs.size(), backward, /*alias_value=*/false,
                    /*skip_empty=*/false);
}

Var Tape::AppendNode(const Shape& shape, const Var* begin, const Var* end, BackwardFn backward,
                     bool alias_value, bool skip_empty) {
  Node n;
  n.shape = shape;
  n.value = alias_value ? nullptr : arena_->Alloc(shape.numel());
  n.input_begin = static_cast<int>(input_ids_.size());
  bool any = false;
  for (const Var* v = begin; v != end; ++v) {
    if (skip_empty && !v->valid()) continue;
    EGADS_CHECK(v->valid() && v->tape() == this, "op input is empty or lives on another tape");
    input_ids_.push_back(v->id());
    any = any || nodes_[static_cast<size_t>(v->id())].requires_grad;
    ++n.num_inputs;
  }
  n.requires_grad = g_grad_enabled && backward != nullptr && any;
  n.backward = n.requires_grad ? backward : nullptr;
  nodes_.push_back(n);
  return Var(this, static_cast<int>(nodes_.size()) - 1);
}

float* Tape::InputGrad(const Node& n, int i) {
  Node& in = nodes_[static_cast<size_t>(input_ids_[n.input_begin + i])];
  if (!in.requires_grad) return nullptr;
  if (in.grad == nullptr) {
    in.grad = arena_->Alloc(in.shape.numel());
    std::memset(in.grad, 0, static_cast<size_t>(in.shape.numel()) * 4);
  }
  return in.grad;
}

bool Tape::ShareGradWithInput(const Node& n, int i) {
  Node& in = nodes_[static_cast<size_t>(input_ids_[n.input_begin + i])];
  if (!in.requires_grad || in.grad != nullptr || in.shape.numel() != n.shape.numel()) return false;
  in.grad = n.grad;
  return true;
}

Var Tape::Constant(const Shape& shape, const float* data) {
  Var v = AddNode(shape, {}, nullptr);
  std::memcpy(node(v.id()).value, data, static_cast<size_t>(shape.numel()) * 4);
  return v;
}

Var Tape::Constant(const Tensor& t) { return Constant(t.shape(), t.data()); }

Var Tape::Full(const Shape& shape, float v) {
  Var out = AddNode(shape, {}, nullptr);
  float* p = node(out.id()).value;
  for (int64_t i = 0; i < shape.numel(); ++i) p[i] = v;
  return out;
}

Var Tape::Randn(const Shape& shape, Rng& rng) {
  Var out = AddNode(shape, {}, nullptr);
  float* p = node(out.id()).value;
  for (int64_t i = 0; i < shape.numel(); ++i) p[i] = rng.Normal();
  return out;
}

Var Tape::Input(const Tensor& t) {
  Var v = Constant(t);
  node(v.id()).requires_grad = g_grad_enabled;
  return v;
}

Var Tape::Param(Parameter& p) {
  EGADS_CHECK(p.grad.shape() == p.value.shape(),
              "parameter grad " << p.grad.shape().ToString() << " != value " << p.value.shape().ToString());
  Node n;
  n.shape = p.value.shape();
  n.value = p.value.data();
  n.input_begin = static_cast<int>(input_ids_.size());
  n.requires_grad = g_grad_enabled;
  n.grad = g_grad_enabled ? p.grad.data() : nullptr;
  nodes_.push_back(n);
  return Var(this, static_cast<int>(nodes_.size()) - 1);
}

void Tape::Backward(Var loss) {
  EGADS_CHECK(loss.tape() == this, "loss lives on another tape");
  Node& l = node(loss.id());
  EGADS_CHECK(l.shape.numel() == 1, "Backward needs a 1-element loss, got " << l.shape.ToString());
  if (!l.requires_grad) return;
  if (l.grad == nullptr) {
    l.grad = arena_->Alloc(1);
    l.grad[0] = 0.0f;
  }
  l.grad[0] += 1.0f;
  for (int id = loss.id(); id >= 0; --id) {
    const Node& n = nodes_[static_cast<size_t>(id)];
    if (n.backward == nullptr || n.grad == nullptr) continue;
    n.backward(*this, n);
  }
}

void Tape::Reset() {
  nodes_.clear();
  input_ids_.clear();
  arena_->Reset();
}

}  // namespace egads::ad
