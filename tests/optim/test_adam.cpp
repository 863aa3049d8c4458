#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "egads/ad/ops.h"
#include "egads/common/error.h"
#include "egads/nn/layers.h"
#include "egads/optim/adam.h"

using namespace egads;

TEST_CASE("Adam matches a hand-computed first step and clips the global norm", "[optim]") {
  ad::Rng rng(1);
  nn::Linear lin(2, 1, rng, /*bias=*/false);
  lin.weight().value = ad::Tensor({1, 2}, {1.0f, -1.0f});
  optim::Adam adam(lin.Parameters(), {.lr = 0.1f, .eps = 1e-8f, .clip_norm = 0.0f});
  lin.weight().grad = ad::Tensor({1, 2}, {3.0f, -4.0f});
  REQUIRE(adam.Step() == Approx(5.0f));
  // First step: m_hat = g, v_hat = g^2, update = lr * sign(g).
  REQUIRE(lin.weight().value[0] == Approx(0.9f));
  REQUIRE(lin.weight().value[1] == Approx(-0.9f));

  optim::Adam clipped(lin.Parameters(), {.lr = 0.1f, .eps = 1e-8f, .clip_norm = 1.0f});
  lin.weight().grad = ad::Tensor({1, 2}, {30.0f, -40.0f});
  REQUIRE(clipped.Step() == Approx(50.0f));  // norm before clipping
}

TEST_CASE("Adam minimises a quadratic", "[optim]") {
  ad::Rng rng(2);
  nn::Linear lin(3, 1, rng);
  optim::Adam adam(lin.Parameters(), {.lr = 0.05f, .clip_norm = 100.0f});
  ad::Tensor x = ad::Tensor::Randn({16, 3}, rng);
  ad::Tensor y({16, 1});
  for (int i = 0; i < 16; ++i) y[i] = 2.0f * x.at(i, 0) - x.at(i, 1) + 0.5f;
  ad::Tape tape;
  float loss = 0.0f;
  for (int step = 0; step < 400; ++step) {
    tape.Reset();
    adam.ZeroGrad();
    ad::Var l = ad::MeanAll(ad::Square(lin.Forward(tape.Constant(x)) - tape.Constant(y)));
    tape.Backward(l);
    adam.Step();
    loss = l.item();
  }
  REQUIRE(loss < 1e-3f);
}

TEST_CASE("checkpoints restore parameters and optimiser state", "[optim][io]") {
  ad::Rng rng(3);
  const std::string path = (std::filesystem::temp_directory_path() / "egads_test_ckpt.bin").string();
  nn::Mlp a(3, {4}, 2, nn::Activation::kElu, rng);
  optim::Adam adam_a(a.Parameters(), {.lr = 0.01f});
  for (auto& np : a.Parameters()) np.param->grad.Fill(0.5f);
  adam_a.Step();
  adam_a.Step();
  optim::SaveCheckpoint(path, a, adam_a);
  const std::vector<float> saved_w0 = a.Parameters()[0].param->value.vec();

  nn::Mlp b(3, {4}, 2, nn::Activation::kElu, rng);
  optim::Adam adam_b(b.Parameters(), {.lr = 0.01f});
  optim::LoadCheckpoint(path, b, &adam_b);
  REQUIRE(adam_b.step() == 2);
  // One more identical step on both gives identical parameters.
  for (auto* m : {&a, &b})
    for (auto& np : m->Parameters()) np.param->grad.Fill(-0.25f);
  adam_a.Step();
  adam_b.Step();
  auto pa = a.Parameters(), pb = b.Parameters();
  for (size_t i = 0; i < pa.size(); ++i) REQUIRE(pa[i].param->value.vec() == pb[i].param->value.vec());

  nn::Mlp c(3, {5}, 2, nn::Activation::kElu, rng);
  optim::Adam adam_c(c.Parameters(), {});
  REQUIRE_THROWS_AS(optim::LoadCheckpoint(path, c, &adam_c), IoError);
  nn::Mlp d(3, {4}, 2, nn::Activation::kElu, rng);
  optim::LoadCheckpoint(path, d, nullptr);
  REQUIRE(d.Parameters()[0].param->value.vec() == saved_w0);
  std::filesystem::remove(path);
}
