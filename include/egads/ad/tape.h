// Reverse-mode autodiff over a tape of tensor-level nodes.
//
//   egads::ad::Tape tape;
//   egads::ad::Parameter w(egads::ad::Shape{3, 2});         // trainable (out=3, in=2)
//   egads::ad::Tensor x_data = egads::ad::Tensor::Full({4, 2}, 1.0f);
//   for (int step = 0; step < 100; ++step) {
//     tape.Reset();                                          // reuse nodes and buffers
//     egads::ad::Var x = tape.Constant(x_data);              // (4, 2), no gradient
//     egads::ad::Var y = egads::ad::Linear(x, tape.Param(w));  // (4, 3)
//     egads::ad::Var loss = egads::ad::MeanAll(egads::ad::Square(y));
//     w.grad.Fill(0.0f);                                     // explicit zero
//     tape.Backward(loss);                                   // w.grad += dloss/dw
//   }
//   {
//     egads::ad::NoGradGuard no_grad;                        // acting / evaluation
//     ...                                                    // nodes record no backward
//   }
//
// Nodes are appended in execution order, so the node list is a topological
// order; Backward walks it once from the loss down to the first node. Every
// value and gradient buffer comes from an arena owned by the tape; Reset()
// rewinds the arena (after the first step it is a single block), so a
// training step of fixed shape allocates nothing new.
//
// Gradients accumulate (+=): parameter gradients land directly in
// Parameter::grad and must be zeroed by the caller (or the optimiser).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <vector>

#include "egads/ad/tensor.h"

namespace egads::ad {

class Tape;
struct Node;

// Backward function of an op: reads node.grad (dL/dy) and adds to the
// gradients of the node's inputs that need one.
using BackwardFn = void (*)(Tape& tape, const Node& node);

// One tensor-level value on the tape.
struct Node {
  Shape shape;
  float* value = nullptr;
  float* grad = nullptr;  // allocated (zeroed) on first use in Backward
  bool requires_grad = false;
  BackwardFn backward = nullptr;
  int input_begin = 0;  // inputs are tape.input_ids_[input_begin, +num_inputs)
  int num_inputs = 0;
  // Op-specific saved state (sizes, strides, flags, scalars, scratch).
  std::array<int64_t, 8> iarg{};
  std::array<float, 4> farg{};
  const int64_t* index = nullptr;  // arena index array (gather ops)
};

// Handle to a node on a tape. Cheap to copy; valid until tape.Reset().
class Var {
 public:
  Var() = default;
  Var(Tape* tape, int id) : tape_(tape), id_(id) {}

  bool valid() const { return tape_ != nullptr; }
  Tape* tape() const { return tape_; }
  int id() const { return id_; }
  const Shape& shape() const;
  int64_t numel() const { return shape().numel(); }
  int64_t dim(int i) const { return shape()[i]; }
  const float* data() const;
  // Gradient after Backward, or nullptr when none reached this node.
  const float* grad() const;
  bool requires_grad() const;
  float item() const;  // the value of a 1-element Var
  Tensor ToTensor() const;
  Tensor GradTensor() const;  // zeros when no gradient reached it

 private:
  Tape* tape_ = nullptr;
  int id_ = -1;
};

// While alive, new nodes record no backward (acting, evaluation, targets).
class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

// Number of threads for GEMM (Eigen) and our parallel loops (OpenMP).
// Results are identical run to run for a fixed thread count.
void SetNumThreads(int n);
int NumThreads();

// The shape of one GEMM call, as recorded by GemmRecorder.
struct GemmCall {
  bool ta = false, tb = false;
  int64_t m = 0, n = 0, k = 0;
  bool in_parallel = false;  // called from inside a parallel loop (the convolutions' per-chunk GEMMs)
};
// While alive, every GEMM the ops run appends its shape to *log (one
// recorder at a time). Benchmarks replay the calls with TimeGemms: the time
// a step's GEMMs take alone is the step's GEMM limit.
class GemmRecorder {
 public:
  explicit GemmRecorder(std::vector<GemmCall>* log);
  ~GemmRecorder();
  GemmRecorder(const GemmRecorder&) = delete;
  GemmRecorder& operator=(const GemmRecorder&) = delete;
};
// Runs the calls once on scratch buffers, in order, as they ran: a run of
// consecutive in_parallel calls is spread over the threads as the
// convolutions spread them. Returns the wall seconds.
double TimeGemms(const std::vector<GemmCall>& calls);

class Tape {
 public:
  Tape();
  ~Tape();
  Tape(const Tape&) = delete;
  Tape& operator=(const Tape&) = delete;

  // --- Leaves -------------------------------------------------------------
  // Copies `t` onto the tape; a constant (no gradient).
  Var Constant(const Tensor& t);
  Var Constant(const Shape& shape, const float* data);
  Var Full(const Shape& shape, float v);
  Var Zeros(const Shape& shape) { return Full(shape, 0.0f); }
  // Standard normal noise written straight into the arena (no gradient).
  Var Randn(const Shape& shape, Rng& rng);
  // A leaf whose gradient is wanted (e.g. an input under gradcheck); read it
  // with Var::grad() after Backward.
  Var Input(const Tensor& t);
  // A trainable parameter: no copy; Backward adds into p.grad.
  Var Param(Parameter& p);

  // --- Backward -----------------------------------------------------------
  // loss must hold one element; seeds dloss/dloss = 1 and walks back. Call
  // it once per recorded graph (sum several losses first, or Reset and
  // record again): intermediate gradients are not cleared between calls.
  void Backward(Var loss);
  // Forget all nodes; keep (and consolidate) the memory for the next step.
  void Reset();

  // --- For op implementations ---------------------------------------------
  static bool GradEnabled();
  // Appends a node with a fresh value buffer (uninitialised). It requires a
  // gradient when grad mode is on, `backward` is set and an input needs one.
  // With alias_value, the node's value is left unset for the op to point at
  // an existing buffer (views such as Reshape).
  Var AddNode(const Shape& shape, std::initializer_list<Var> inputs, BackwardFn backward,
              bool alias_value = false);
  Var AddNode(const Shape& shape, const std::vector<Var>& inputs, BackwardFn backward);
  Node& node(int id) { return nodes_[static_cast<size_t>(id)]; }
  const Node& node(int id) const { return nodes_[static_cast<size_t>(id)]; }
  const Node& input(const Node& n, int i) const { return nodes_[input_ids_[n.input_begin + i]]; }
  int input_id(const Node& n, int i) const { return input_ids_[n.input_begin + i]; }
  // Gradient buffer of input i (zeroed on first use), or nullptr when that
  // input needs no gradient — ops skip such inputs.
  float* InputGrad(const Node& n, int i);
  // For views (same numel): when input i needs a gradient and has none yet,
  // let it share n's gradient buffer (n's gradient is final once its
  // backward runs) and return true; otherwise return false.
  bool ShareGradWithInput(const Node& n, int i);
  // Arena memory valid until Reset (uninitialised).
  float* AllocFloats(int64_t n);
  int64_t* AllocInts(int64_t n);
  int num_nodes() const { return static_cast<int>(nodes_.size()); }

  // GEMM/conv floating-point operations counted since the last ResetFlops.
  double flops() const { return flops_; }
  void AddFlops(double f) { flops_ += f; }
  void ResetFlops() { flops_ = 0.0; }
  // Bytes the arena currently holds.
  int64_t arena_bytes() const;

 private:
  // Both AddNode overloads: one node over the inputs [begin, end).
  Var AppendNode(const Shape& shape, const Var* begin, const Var* end, BackwardFn backward, bool alias_value,
                 bool skip_empty);
  // Nodes in fixed-size blocks that never move: a Node& or Var::shape()
  // taken before an op appends its node stays valid (a std::vector would
  // move every node when it grows). Reset keeps the blocks.
  class NodeList {
   public:
    Node& operator[](size_t i) { return blocks_[i >> kBlockBits][i & kBlockMask]; }
    const Node& operator[](size_t i) const { return blocks_[i >> kBlockBits][i & kBlockMask]; }
    size_t size() const { return size_; }
    void push_back(const Node& n);
    void clear() { size_ = 0; }

   private:
    static constexpr size_t kBlockBits = 10;
    static constexpr size_t kBlockMask = (size_t{1} << kBlockBits) - 1;
    std::vector<std::unique_ptr<Node[]>> blocks_;
    size_t size_ = 0;
  };
  class Arena;
  NodeList nodes_;
  std::vector<int> input_ids_;
  std::unique_ptr<Arena> arena_;
  double flops_ = 0.0;
};

}  // namespace egads::ad
