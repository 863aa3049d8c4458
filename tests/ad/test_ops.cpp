#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "egads/ad/gradcheck.h"
#include "egads/ad/ops.h"

using namespace egads::ad;

namespace {

Parameter RandParam(const Shape& s, Rng& rng, float lo = -1.0f, float hi = 1.0f) {
  Parameter p(s);
  p.value = Tensor::Uniform(s, rng, lo, hi);
  return p;
}

// One gradcheck, reported under the op's expression; CHECK (not REQUIRE), so
// a failing op does not hide the ones after it.
void Check(const char* op, const std::function<Var(Tape&)>& f, std::vector<Parameter*> ps, GradcheckOptions o = {}) {
  GradcheckResult r = Gradcheck(f, ps, o);
  INFO("op: " << op << "\n" << r.message);
  CHECK(r.ok);
  CHECK(r.checked > 0);
}

}  // namespace

TEST_CASE("unary ops pass gradcheck", "[ad][gradcheck]") {
  Rng rng(1);
  Parameter x = RandParam({3, 4}, rng);
  Parameter pos = RandParam({3, 4}, rng, 0.5f, 2.0f);
  Parameter away = RandParam({3, 4}, rng, 0.2f, 1.0f);  // away from kinks at 0
  for (int i = 0; i < away.value.numel(); i += 2) away.value[i] = -away.value[i];
  Check("Neg(t.Param(x))", [&](Tape& t) { return Neg(t.Param(x)); }, {&x});
  Check("Exp(t.Param(x))", [&](Tape& t) { return Exp(t.Param(x)); }, {&x});
  Check("Log(t.Param(pos))", [&](Tape& t) { return Log(t.Param(pos)); }, {&pos});
  Check("Tanh(t.Param(x))", [&](Tape& t) { return Tanh(t.Param(x)); }, {&x});
  Check("Sigmoid(t.Param(x))", [&](Tape& t) { return Sigmoid(t.Param(x)); }, {&x});
  Check("Softplus(t.Param(x) * 3.0f)", [&](Tape& t) { return Softplus(t.Param(x) * 3.0f); }, {&x});
  Check("Relu(t.Param(away))", [&](Tape& t) { return Relu(t.Param(away)); }, {&away});
  Check("Elu(t.Param(away))", [&](Tape& t) { return Elu(t.Param(away)); }, {&away});
  Check("Square(t.Param(x))", [&](Tape& t) { return Square(t.Param(x)); }, {&x});
  Check("Sqrt(t.Param(pos))", [&](Tape& t) { return Sqrt(t.Param(pos)); }, {&pos});
  Check("Abs(t.Param(away))", [&](Tape& t) { return Abs(t.Param(away)); }, {&away});
  Check("LogAbs(t.Param(away))", [&](Tape& t) { return LogAbs(t.Param(away)); }, {&away}, {.eps = 1e-3f});
  Check("Atanh(t.Param(x) * 0.7f)", [&](Tape& t) { return Atanh(t.Param(x) * 0.7f); }, {&x});
  Check("Clamp(t.Param(away), -0.5f, 0.5f)", [&](Tape& t) { return Clamp(t.Param(away), -0.5f, 0.5f); }, {&away}, {.eps = 1e-3f});
  Check("PowScalar(t.Param(pos), 1.5f)", [&](Tape& t) { return PowScalar(t.Param(pos), 1.5f); }, {&pos});
  Check("2.0f - t.Param(x) * 3.0f + 1.0f", [&](Tape& t) { return 2.0f - t.Param(x) * 3.0f + 1.0f; }, {&x});
}

TEST_CASE("broadcasting binary ops pass gradcheck", "[ad][gradcheck]") {
  Rng rng(2);
  Parameter a = RandParam({2, 3, 4}, rng);
  Parameter b = RandParam({3, 1}, rng, 0.5f, 1.5f);
  Parameter c = RandParam({2, 1, 4}, rng, 0.5f, 1.5f);
  Parameter s = RandParam({}, rng, 0.5f, 1.5f);
  Check("t.Param(a) + t.Param(b)", [&](Tape& t) { return t.Param(a) + t.Param(b); }, {&a, &b});
  Check("t.Param(a) - t.Param(c)", [&](Tape& t) { return t.Param(a) - t.Param(c); }, {&a, &c});
  Check("t.Param(b) * t.Param(c)", [&](Tape& t) { return t.Param(b) * t.Param(c); }, {&b, &c});
  Check("t.Param(a) / t.Param(c)", [&](Tape& t) { return t.Param(a) / t.Param(c); }, {&a, &c});
  Check("t.Param(a) * t.Param(s)", [&](Tape& t) { return t.Param(a) * t.Param(s); }, {&a, &s});
  Check("Maximum(t.Param(a), t.Param(b) - 1.0f)", [&](Tape& t) { return Maximum(t.Param(a), t.Param(b) - 1.0f); }, {&a, &b}, {.eps = 1e-3f});
  Check("Minimum(t.Param(a), t.Param(c) - 1.0f)", [&](Tape& t) { return Minimum(t.Param(a), t.Param(c) - 1.0f); }, {&a, &c}, {.eps = 1e-3f});
  REQUIRE(BroadcastShape({2, 3, 4}, {3, 1}) == Shape({2, 3, 4}));
  REQUIRE_THROWS(BroadcastShape({2, 3}, {4}));
}

TEST_CASE("reductions and shape ops pass gradcheck", "[ad][gradcheck]") {
  Rng rng(3);
  Parameter x = RandParam({2, 3, 4}, rng);
  Parameter y = RandParam({2, 5, 4}, rng);
  Check("Sum(t.Param(x), 1)", [&](Tape& t) { return Sum(t.Param(x), 1); }, {&x});
  Check("Mean(t.Param(x), -1, true)", [&](Tape& t) { return Mean(t.Param(x), -1, true); }, {&x});
  Check("SumAll(t.Param(x))", [&](Tape& t) { return SumAll(t.Param(x)); }, {&x});
  Check("MeanAll(t.Param(x))", [&](Tape& t) { return MeanAll(t.Param(x)); }, {&x});
  Check("Reshape(t.Param(x), {4, -1}) * 2.0f", [&](Tape& t) { return Reshape(t.Param(x), {4, -1}) * 2.0f; }, {&x});
  Check("Slice(t.Param(x), 1, 1, 3)", [&](Tape& t) { return Slice(t.Param(x), 1, 1, 3); }, {&x});
  Check("Concat({t.Param(x), t.Param(y)}, 1)", [&](Tape& t) { return Concat({t.Param(x), t.Param(y)}, 1); }, {&x, &y});
  Check("Stack({t.Param(x), t.Param(x) * 2.0f}, 0)", [&](Tape& t) { return Stack({t.Param(x), t.Param(x) * 2.0f}, 0); }, {&x});
  Check("IndexSelect(t.Param(x), 2, {3, 0, 0, 1})", [&](Tape& t) { return IndexSelect(t.Param(x), 2, {3, 0, 0, 1}); }, {&x});
  Check("Permute(t.Param(x), {2, 0, 1})", [&](Tape& t) { return Permute(t.Param(x), {2, 0, 1}); }, {&x});
  Parameter m = RandParam({3, 5}, rng);
  Check("Transpose(t.Param(m))", [&](Tape& t) { return Transpose(t.Param(m)); }, {&m});
}

TEST_CASE("shape ops: closed form values and shape asserts", "[ad]") {
  Tape t;
  Var x = t.Constant(Tensor({2, 3}, {1, 2, 3, 4, 5, 6}));
  REQUIRE(Sum(x, 0).ToTensor().vec() == std::vector<float>{5, 7, 9});
  REQUIRE(Mean(x, 1).ToTensor().vec() == std::vector<float>{2, 5});
  REQUIRE(Transpose(x).ToTensor().vec() == std::vector<float>{1, 4, 2, 5, 3, 6});
  REQUIRE(Slice(x, 1, 1, 3).ToTensor().vec() == std::vector<float>{2, 3, 5, 6});
  REQUIRE(Concat({x, x}, 0).shape() == Shape({4, 3}));
  REQUIRE(Stack({x, x, x}, 1).shape() == Shape({2, 3, 3}));
  REQUIRE(IndexSelect(x, 1, {2, 0}).ToTensor().vec() == std::vector<float>{3, 1, 6, 4});
  REQUIRE_THROWS_AS(MatMul(x, x), std::logic_error);
  REQUIRE_THROWS_AS(Reshape(x, {4, 2}), std::logic_error);
  REQUIRE_THROWS_AS(Slice(x, 1, 2, 5), std::logic_error);
}

TEST_CASE("matmul, linear and inverse pass gradcheck", "[ad][gradcheck]") {
  Rng rng(4);
  Parameter a = RandParam({3, 5}, rng);
  Parameter b = RandParam({5, 2}, rng);
  Parameter w = RandParam({4, 5}, rng);
  Parameter bias = RandParam({4}, rng);
  Check("MatMul(t.Param(a), t.Param(b))", [&](Tape& t) { return MatMul(t.Param(a), t.Param(b)); }, {&a, &b});
  Check("Linear(t.Param(a), t.Param(w), t.Param(bias))", [&](Tape& t) { return Linear(t.Param(a), t.Param(w), t.Param(bias)); }, {&a, &w, &bias});
  Check("Linear(t.Param(a), t.Param(w))", [&](Tape& t) { return Linear(t.Param(a), t.Param(w)); }, {&a, &w});
  Parameter sq = RandParam({4, 4}, rng, -0.3f, 0.3f);
  for (int i = 0; i < 4; ++i) sq.value.at(i, i) += 2.0f;
  Check("Inverse(t.Param(sq))", [&](Tape& t) { return Inverse(t.Param(sq)); }, {&sq}, {.eps = 1e-3f});
  Tape t;
  Var m = MatMul(t.Constant(Tensor({2, 2}, {1, 2, 3, 4})), t.Constant(Tensor({2, 1}, {1, 1})));
  REQUIRE(m.ToTensor().vec() == std::vector<float>{3, 7});
}

TEST_CASE("conv2d and conv_transpose2d pass gradcheck with stride and padding", "[ad][gradcheck][conv]") {
  Rng rng(5);
  for (auto [k, s, p] : {std::tuple{3, 1, 1}, {4, 2, 0}, {3, 2, 1}, {2, 3, 1}}) {
    INFO("k=" << k << " s=" << s << " p=" << p);
    Parameter x = RandParam({2, 2, 7, 6}, rng);
    Parameter w = RandParam({3, 2, k, k}, rng);
    Parameter b = RandParam({3}, rng);
    Check("Conv2d(t.Param(x), t.Param(w), t.Param(b), s, p)", [&](Tape& t) { return Conv2d(t.Param(x), t.Param(w), t.Param(b), s, p); }, {&x, &w, &b});
    Parameter xt = RandParam({2, 3, 3, 4}, rng);
    Parameter wt = RandParam({3, 2, k, k}, rng);
    Parameter bt = RandParam({2}, rng);
    Check("ConvTranspose2d(t.Param(xt), t.Param(wt), t.Param(bt), s, p)", [&](Tape& t) { return ConvTranspose2d(t.Param(xt), t.Param(wt), t.Param(bt), s, p); }, {&xt, &wt, &bt});
  }
}

TEST_CASE("conv_transpose2d of a 1x1 input is the dense layer it stamps, with its gradients", "[ad][gradcheck][conv]") {
  // The decoder's first layer: (N, C, 1, 1) -> (N, O, k, k), taken as one GEMM.
  Rng rng(6);
  for (int s : {1, 2}) {
    INFO("stride " << s);
    Parameter x = RandParam({3, 4, 1, 1}, rng);
    Parameter w = RandParam({4, 2, 3, 3}, rng);
    Parameter b = RandParam({2}, rng);
    Check("ConvTranspose2d(1x1 input)", [&](Tape& t) { return ConvTranspose2d(t.Param(x), t.Param(w), t.Param(b), s, 0); }, {&x, &w, &b});
    Tape t;
    const Tensor y = ConvTranspose2d(t.Param(x), t.Param(w), t.Param(b), s, 0).ToTensor();
    REQUIRE(y.shape() == Shape({3, 2, 3, 3}));
    for (int64_t n = 0; n < 3; ++n)
      for (int64_t o = 0; o < 2; ++o)
        for (int64_t i = 0; i < 9; ++i) {
          float want = b.value.data()[o];
          for (int64_t c = 0; c < 4; ++c) want += x.value.data()[n * 4 + c] * w.value.data()[(c * 2 + o) * 9 + i];
          REQUIRE(y.data()[(n * 2 + o) * 9 + i] == Approx(want).margin(1e-5));
        }
  }
}

TEST_CASE("a ReLU fused into a convolution gives Relu(conv)'s values and gradients bit for bit", "[ad][conv]") {
  // Shapes of several tiles (so the masked bias sums cross a tile and a thread),
  // the decoder's 1x1-input layer, with and without bias, 1 and 2 threads.
  Rng rng(12);
  const int threads_before = NumThreads();
  struct Case {
    const char* name;
    bool transposed;
    Shape x, w;
    int stride, pad;
  };
  const Case cases[] = {{"conv2d, several tiles", false, {6, 64, 40, 40}, {4, 64, 4, 4}, 1, 0},
                        {"conv2d, stride 2, pad 1", false, {3, 2, 9, 8}, {5, 2, 3, 3}, 2, 1},
                        {"conv_transpose2d, several tiles", true, {6, 4, 37, 37}, {4, 64, 4, 4}, 1, 0},
                        {"conv_transpose2d, stride 2", true, {3, 3, 5, 4}, {3, 2, 4, 4}, 2, 1},
                        {"conv_transpose2d, 1x1 input", true, {5, 6, 1, 1}, {6, 3, 5, 5}, 2, 0}};
  for (const Case& c : cases)
    for (bool with_bias : {true, false})
      for (int threads : {1, 2}) {
        INFO(c.name << ", bias " << with_bias << ", " << threads << " threads");
        SetNumThreads(threads);
        Parameter x = RandParam(c.x, rng), w = RandParam(c.w, rng), b = RandParam({c.w[c.transposed ? 1 : 0]}, rng);
        auto run = [&](bool fused) {
          for (Parameter* p : {&x, &w, &b}) p->grad.Fill(0.0f);
          Tape t;
          const Var bias = with_bias ? t.Param(b) : Var();
          const ConvActivation a = fused ? ConvActivation::kRelu : ConvActivation::kNone;
          Var y = c.transposed ? ConvTranspose2d(t.Param(x), t.Param(w), bias, c.stride, c.pad, a)
                               : Conv2d(t.Param(x), t.Param(w), bias, c.stride, c.pad, a);
          if (!fused) y = Relu(y);
          Rng weights(7);  // the same loss weights for both
          t.Backward(SumAll(Mul(y, t.Constant(Tensor::Uniform(y.shape(), weights, -1.0f, 1.0f)))));
          return std::vector<std::vector<float>>{y.ToTensor().vec(), x.grad.vec(), w.grad.vec(), b.grad.vec()};
        };
        const auto separate = run(false), fused = run(true);
        REQUIRE(std::count(separate[0].begin(), separate[0].end(), 0.0f) > 0);  // the ReLU cuts somewhere
        CHECK(fused[0] == separate[0]);
        CHECK(fused[1] == separate[1]);
        CHECK(fused[2] == separate[2]);
        CHECK(fused[3] == separate[3]);
      }
  SetNumThreads(threads_before);
}

TEST_CASE("a node's shape stays where it is while the tape grows", "[ad]") {
  // Ops hold Var::shape() and Node& references across AddNode; the list must
  // not move its nodes when it grows past any block or capacity boundary.
  Tape t;
  Var first = t.Constant(Tensor::Full({3, 2}, 1.0f));
  const Shape* shape = &first.shape();
  const Node* node = &t.node(first.id());
  for (int i = 0; i < 5000; ++i) t.Constant(Tensor::Full({1}, 0.0f));
  CHECK(&first.shape() == shape);
  CHECK(&t.node(first.id()) == node);
  CHECK(*shape == Shape({3, 2}));
  t.Reset();
  Var again = t.Constant(Tensor::Full({4}, 2.0f));
  CHECK(again.id() == 0);
  CHECK(again.shape() == Shape({4}));
  CHECK(t.num_nodes() == 1);
}

TEST_CASE("convolutions read their sizes before the tape's node list grows", "[ad][conv]") {
  // The op's node is the one that starts a new block of the tape's node list
  // (1024, 2048): the inputs' shapes are read through references taken
  // before AddNode.
  Rng rng(13);
  Parameter x = RandParam({2, 3, 4, 4}, rng), w = RandParam({3, 2, 3, 3}, rng);  // w: (C, O, k, k) or (O, C, k, k)
  Parameter w_conv = RandParam({2, 3, 3, 3}, rng);
  Tensor want_t, want;
  {
    Tape t;
    want_t = ConvTranspose2d(t.Param(x), t.Param(w), Var(), 2, 0).ToTensor();
    want = Conv2d(t.Param(x), t.Param(w_conv), Var(), 1, 1).ToTensor();
  }
  for (int op_id : {1024, 2048}) {
    INFO("op node " << op_id);
    for (bool transposed : {true, false}) {
      Tape t;
      Var xv = t.Param(x), wv = t.Param(transposed ? w : w_conv);
      while (t.Constant(Tensor::Full({1}, 0.0f)).id() < op_id - 1) {
      }
      Var y = transposed ? ConvTranspose2d(xv, wv, Var(), 2, 0) : Conv2d(xv, wv, Var(), 1, 1);
      REQUIRE(y.id() == op_id);
      CHECK(y.ToTensor().vec() == (transposed ? want_t : want).vec());
    }
  }
}

TEST_CASE("conv2d matches a hand-computed output", "[ad][conv]") {
  // x: (1, 1, 3, 3) = 1..9, w: (1, 1, 2, 2) = [[1, 0], [0, -1]], stride 1, no pad:
  // y[i, j] = x[i, j] - x[i+1, j+1] = -4 everywhere, plus bias 0.5.
  Tape t;
  Var x = t.Constant(Tensor({1, 1, 3, 3}, {1, 2, 3, 4, 5, 6, 7, 8, 9}));
  Var w = t.Constant(Tensor({1, 1, 2, 2}, {1, 0, 0, -1}));
  Var b = t.Constant(Tensor({1}, {0.5f}));
  Var y = Conv2d(x, w, b, 1, 0);
  REQUIRE(y.shape() == Shape({1, 1, 2, 2}));
  REQUIRE(y.ToTensor().vec() == std::vector<float>{-3.5f, -3.5f, -3.5f, -3.5f});
  // Stride 2, pad 1 with a 3x3 box filter of ones: corners see 2x2 windows.
  Var w3 = t.Full({1, 1, 3, 3}, 1.0f);
  Var y2 = Conv2d(x, w3, Var(), 2, 1);
  REQUIRE(y2.ToTensor().vec() == std::vector<float>{12, 16, 24, 28});
  // Transposed conv of a single 1 with stride 2 stamps the kernel.
  Var one = t.Constant(Tensor({1, 1, 1, 1}, {1}));
  Var k = t.Constant(Tensor({1, 1, 2, 2}, {1, 2, 3, 4}));
  REQUIRE(ConvTranspose2d(one, k, Var(), 2, 0).ToTensor().vec() == std::vector<float>{1, 2, 3, 4});
  REQUIRE_THROWS_AS(Conv2d(x, t.Full({1, 2, 2, 2}, 1.0f), Var(), 1, 0), std::logic_error);
}

TEST_CASE("narrow and wide convolutions match direct sums in values and gradients", "[ad][conv]") {
  // Outputs 8 pixels wide or narrower (without padding) take the index-table
  // path, wider ones the phase-split path; tiles of several images, one
  // thread and two. (Padded convolutions take the row path: the gradcheck
  // and tile tests.)
  const int threads_before = NumThreads();
  Rng rng(31);
  struct Case { int64_t n, c, h, o, k, s; };
  // Narrow: 6, 2 and 7 (stride 1) pixels a row; wide: strides 2 and 3 over
  // even and odd image widths (rows split into their stride phases).
  for (const Case& cs : {Case{7, 5, 14, 6, 4, 2}, Case{9, 4, 6, 3, 4, 2}, Case{5, 2, 9, 3, 3, 1}, Case{3, 3, 40, 4, 4, 2},
                         Case{2, 3, 31, 4, 5, 2}, Case{2, 2, 30, 3, 6, 2}, Case{2, 2, 50, 3, 5, 3}}) {
    const int64_t ho = (cs.h - cs.k) / cs.s + 1;
    INFO("n " << cs.n << " c " << cs.c << " h " << cs.h << " k " << cs.k << " s " << cs.s << " -> " << ho);
    for (bool transposed : {false, true}) {
      INFO((transposed ? "conv_transpose2d" : "conv2d"));
      // The conv maps image (c, h, h) to output (o, ho, ho); the transposed
      // conv maps that output space back: x (n, o, ho, ho) -> y (n, c, h, h).
      Parameter x = RandParam(transposed ? Shape{cs.n, cs.o, ho, ho} : Shape{cs.n, cs.c, cs.h, cs.h}, rng);
      Parameter w = RandParam({cs.o, cs.c, cs.k, cs.k}, rng);  // conv (O, C, k, k); transposed (its C = o, its O = c)
      const Shape ys = transposed ? Shape{cs.n, cs.c, cs.h, cs.h} : Shape{cs.n, cs.o, ho, ho};
      Rng weights(4);
      const Tensor r = Tensor::Uniform(ys, weights, -1.0f, 1.0f);
      // Direct sums: each (image, out channel, in channel, tap, output pixel)
      // term of the conv, in the double precision.
      std::vector<double> y(static_cast<size_t>(ys.numel()), 0.0), dx(static_cast<size_t>(x.value.numel()), 0.0),
          dw(static_cast<size_t>(w.value.numel()), 0.0);
      for (int64_t n = 0; n < cs.n; ++n)
        for (int64_t o = 0; o < cs.o; ++o)
          for (int64_t c = 0; c < cs.c; ++c)
            for (int64_t ki = 0; ki < cs.k; ++ki)
              for (int64_t kj = 0; kj < cs.k; ++kj)
                for (int64_t oh = 0; oh < ho; ++oh)
                  for (int64_t ow = 0; ow < ho; ++ow) {
                    const int64_t image = ((n * cs.c + c) * cs.h + oh * cs.s + ki) * cs.h + ow * cs.s + kj;
                    const int64_t out = ((n * cs.o + o) * ho + oh) * ho + ow;
                    const int64_t tap = ((o * cs.c + c) * cs.k + ki) * cs.k + kj;
                    const int64_t xi = transposed ? out : image, yi = transposed ? image : out;
                    y[yi] += static_cast<double>(x.value.data()[xi]) * w.value.data()[tap];
                    dx[xi] += static_cast<double>(r.data()[yi]) * w.value.data()[tap];
                    dw[tap] += static_cast<double>(r.data()[yi]) * x.value.data()[xi];
                  }
      for (int threads : {1, 2}) {
        INFO(threads << " threads");
        SetNumThreads(threads);
        x.grad.Fill(0.0f);
        w.grad.Fill(0.0f);
        Tape t;
        Var out = transposed ? ConvTranspose2d(t.Param(x), t.Param(w), Var(), static_cast<int>(cs.s), 0)
                             : Conv2d(t.Param(x), t.Param(w), Var(), static_cast<int>(cs.s), 0);
        REQUIRE(out.shape() == ys);
        t.Backward(SumAll(Mul(out, t.Constant(r))));
        auto near = [](const std::vector<double>& want, const float* got) {
          double worst = 0.0;
          for (size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(want[i] - got[i]) / (1.0 + std::abs(want[i])));
          return worst;
        };
        CHECK(near(y, out.data()) < 1e-5);
        CHECK(near(dx, x.grad.data()) < 1e-5);
        CHECK(near(dw, w.grad.data()) < 1e-5);
      }
    }
  }
  SetNumThreads(threads_before);
}

TEST_CASE("tape: accumulation, skipping, no-grad and reuse", "[ad][tape]") {
  Parameter w({2, 2});
  w.value = Tensor({2, 2}, {1, 2, 3, 4});
  Tape tape;
  Tensor xin({1, 2}, {1, 1});
  int64_t bytes_after_first = 0;
  for (int step = 0; step < 3; ++step) {
    tape.Reset();
    w.grad.Fill(0.0f);
    Var x = tape.Constant(xin);
    Var loss = SumAll(Linear(x, tape.Param(w)));
    REQUIRE(!x.requires_grad());
    tape.Backward(loss);
    REQUIRE(x.grad() == nullptr);  // constants are skipped
    REQUIRE(w.grad.vec() == std::vector<float>{1, 1, 1, 1});
    if (step == 0) bytes_after_first = tape.arena_bytes();
    REQUIRE(tape.arena_bytes() == bytes_after_first);  // buffers are reused
  }
  // Without zeroing, gradients accumulate.
  tape.Reset();
  tape.Backward(SumAll(Linear(tape.Constant(xin), tape.Param(w))));
  REQUIRE(w.grad.vec() == std::vector<float>{2, 2, 2, 2});
  {
    NoGradGuard no_grad;
    tape.Reset();
    Var y = Linear(tape.Constant(xin), tape.Param(w));
    REQUIRE(!y.requires_grad());
    REQUIRE(y.ToTensor().vec() == std::vector<float>{3, 7});
  }
  // Detach stops the gradient.
  tape.Reset();
  w.grad.Fill(0.0f);
  Var wp = tape.Param(w);
  tape.Backward(SumAll(wp * Detach(wp)));
  REQUIRE(w.grad.vec() == std::vector<float>{1, 2, 3, 4});
}

TEST_CASE("a reused tape starts every gradient buffer from zero", "[ad][tape][threads]") {
  // After Reset the arena still holds the last step's gradients (5 MB of
  // them here); any part of a buffer not cleared would add them in again.
  const int threads_before = NumThreads();
  SetNumThreads(2);
  Rng rng(17);
  Parameter x = RandParam({1300001}, rng);
  Tape tape;
  for (int step = 0; step < 3; ++step) {
    x.grad.Fill(0.0f);
    tape.Reset();
    Var y = MulScalar(tape.Param(x), 2.0f);  // its gradient lives in the arena
    tape.Backward(SumAll(Square(y)));         // dL/dx = 2 * 2 y = 8 x
    int64_t wrong = 0;
    for (int64_t i = 0; i < x.value.numel(); ++i) wrong += x.grad.data()[i] != 8.0f * x.value.data()[i];
    INFO("step " << step);
    REQUIRE(wrong == 0);
  }
  SetNumThreads(threads_before);
}

TEST_CASE("results are identical run to run with two threads", "[ad][threads]") {
  SetNumThreads(2);
  Rng rng(9);
  Parameter x = RandParam({8, 3, 20, 20}, rng);
  Parameter w = RandParam({16, 3, 4, 4}, rng);
  auto run = [&]() {
    Tape t;
    x.grad.Fill(0.0f);
    w.grad.Fill(0.0f);
    Var y = Elu(Conv2d(t.Param(x), t.Param(w), Var(), 2, 1));
    Var loss = MeanAll(Square(y));
    t.Backward(loss);
    return std::make_pair(loss.item(), w.grad.vec());
  };
  auto a = run();
  auto b = run();
  REQUIRE(a.first == b.first);
  REQUIRE(a.second == b.second);
}

TEST_CASE("convolutions split over tiles and two threads match one thread", "[ad][threads][conv]") {
  // Each thread runs its own tiles and keeps its own weight-gradient sum;
  // the sums must add up to the one-thread gradient.
  const int threads_before = NumThreads();
  Rng rng(21);
  for (bool transposed : {false, true}) {
    INFO((transposed ? "conv_transpose2d" : "conv2d"));
    const Shape xs = transposed ? Shape{13, 32, 14, 14} : Shape{13, 16, 30, 30};
    const Shape ws = transposed ? Shape{32, 16, 4, 4} : Shape{32, 16, 4, 4};
    Parameter x = RandParam(xs, rng), w = RandParam(ws, rng), b = RandParam({ws[transposed ? 1 : 0]}, rng);
    auto run = [&](int threads) {
      SetNumThreads(threads);
      for (Parameter* p : {&x, &w, &b}) p->grad.Fill(0.0f);
      Tape t;
      Var y = transposed ? ConvTranspose2d(t.Param(x), t.Param(w), t.Param(b), 2, 1, ConvActivation::kRelu)
                         : Conv2d(t.Param(x), t.Param(w), t.Param(b), 2, 1, ConvActivation::kRelu);
      Rng weights(3);
      t.Backward(SumAll(Mul(y, t.Constant(Tensor::Uniform(y.shape(), weights, -1.0f, 1.0f)))));
      return std::vector<std::vector<float>>{y.ToTensor().vec(), x.grad.vec(), w.grad.vec(), b.grad.vec()};
    };
    const auto one = run(1), two = run(2), again = run(2);
    for (size_t part = 0; part < one.size(); ++part) {
      INFO("part " << part << " (y, dx, dw, db)");
      CHECK(two[part] == again[part]);  // run to run
      REQUIRE(two[part].size() == one[part].size());
      double worst = 0.0, scale = 0.0;
      for (size_t i = 0; i < one[part].size(); ++i) {
        worst = std::max(worst, static_cast<double>(std::abs(two[part][i] - one[part][i])));
        scale = std::max(scale, static_cast<double>(std::abs(one[part][i])));
      }
      CHECK(worst <= 1e-5 * std::max(1.0, scale));
    }
  }
  SetNumThreads(threads_before);
}

TEST_CASE("threaded GEMM paths match a naive product", "[ad][threads]") {
  SetNumThreads(2);
  Rng rng(11);
  // Shapes that take the column split, the row split and the inner split.
  for (auto [m, k, n] : {std::tuple<int64_t, int64_t, int64_t>{64, 256, 1024}, {1024, 256, 64}, {16, 60000, 16}}) {
    INFO("m=" << m << " k=" << k << " n=" << n);
    Parameter a = RandParam({m, k}, rng), b = RandParam({k, n}, rng);
    Tensor r = Tensor::Randn({m, n}, rng);
    a.grad.Fill(0.0f);
    b.grad.Fill(0.0f);
    Tape t;
    Var y = MatMul(t.Param(a), t.Param(b));
    t.Backward(SumAll(y * t.Constant(r)));
    double max_err = 0.0;
    for (int64_t i = 0; i < m; i += 7)
      for (int64_t j = 0; j < n; j += 5) {
        double s = 0.0;
        for (int64_t q = 0; q < k; ++q) s += static_cast<double>(a.value.at(i, q)) * b.value.at(q, j);
        max_err = std::max(max_err, std::abs(s - y.data()[i * n + j]) / (1.0 + std::abs(s)));
      }
    REQUIRE(max_err < 1e-4);
    // da = r b^T, db = a^T r at sampled entries.
    for (int64_t i = 0; i < m; i += 13)
      for (int64_t q = 0; q < k; q += 997) {
        double s = 0.0;
        for (int64_t j = 0; j < n; ++j) s += static_cast<double>(r.at(i, j)) * b.value.at(q, j);
        REQUIRE(a.grad.at(i, q) == Approx(s).margin(1e-3 * (1.0 + std::abs(s))));
      }
    for (int64_t q = 0; q < k; q += 997)
      for (int64_t j = 0; j < n; j += 11) {
        double s = 0.0;
        for (int64_t i = 0; i < m; ++i) s += static_cast<double>(a.value.at(i, q)) * r.at(i, j);
        REQUIRE(b.grad.at(q, j) == Approx(s).margin(1e-3 * (1.0 + std::abs(s))));
      }
  }
}

TEST_CASE("GemmRecorder logs the shape of every GEMM of a step, and TimeGemms replays them", "[ad][gemm]") {
  Rng rng(4);
  Parameter a(Shape{3, 5}), b(Shape{5, 7});
  a.value = Tensor::Uniform({3, 5}, rng, -1.0f, 1.0f);
  b.value = Tensor::Uniform({5, 7}, rng, -1.0f, 1.0f);
  std::vector<GemmCall> calls;
  {
    GemmRecorder recorder(&calls);
    CHECK_THROWS(GemmRecorder(&calls));  // one at a time
    Tape tape;
    tape.Backward(SumAll(MatMul(tape.Param(a), tape.Param(b))));
  }
  // Forward C = A B, backward dA = dC B^T and dB = A^T dC.
  REQUIRE(calls.size() == 3);
  CHECK((calls[0].m == 3 && calls[0].n == 7 && calls[0].k == 5 && !calls[0].ta && !calls[0].tb));
  CHECK((calls[1].m == 3 && calls[1].n == 5 && calls[1].k == 7 && calls[1].tb));
  CHECK((calls[2].m == 5 && calls[2].n == 7 && calls[2].k == 3 && calls[2].ta));
  CHECK_FALSE(calls[0].in_parallel);
  // Recording ended with the recorder.
  Tape tape;
  MatMul(tape.Param(a), tape.Param(b));
  CHECK(calls.size() == 3);
  calls.push_back({false, false, 256, 256, 256, true});
  calls.push_back({false, false, 256, 256, 256, true});
  CHECK(TimeGemms(calls) > 0.0);
}
