#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "egads/ad/gradcheck.h"
#include "egads/common/error.h"
#include "egads/nn/distributions.h"
#include "egads/nn/flows.h"
#include "egads/nn/layers.h"
#include "egads/nn/serialize.h"

using namespace egads;
using ad::Var;

namespace {

std::vector<ad::Parameter*> Ptrs(nn::Module& m, std::vector<ad::Parameter*> extra = {}) {
  for (auto& np : m.Parameters()) extra.push_back(np.param);
  return extra;
}

ad::Parameter RandParam(const ad::Shape& s, ad::Rng& rng, float lo = -1.0f, float hi = 1.0f) {
  ad::Parameter p(s);
  p.value = ad::Tensor::Uniform(s, rng, lo, hi);
  return p;
}

void Check(const std::function<Var(ad::Tape&)>& f, const std::vector<ad::Parameter*>& ps,
           ad::GradcheckOptions o = {}) {
  ad::GradcheckResult r = ad::Gradcheck(f, ps, o);
  INFO(r.message);
  REQUIRE(r.ok);
}

// [value, log_det] of a flow direction as one (B, D + 1) output.
Var Joined(const nn::FlowOutput& o) { return ad::Concat({o.value, ad::Reshape(o.log_det, {o.value.dim(0), 1})}, 1); }

// Checks a flow: inverse(forward(x)) == x, log-dets are opposite, the
// forward log-det equals log|det J| of a finite-difference Jacobian, and
// both directions pass gradcheck.
void CheckFlow(nn::Flow& flow, int64_t dim, int64_t ctx_dim, ad::Rng& rng) {
  const int64_t batch = 3;
  ad::Parameter x = RandParam({batch, dim}, rng);
  ad::Parameter ctx = RandParam({batch, std::max<int64_t>(ctx_dim, 1)}, rng);
  auto context = [&](ad::Tape& t) { return ctx_dim > 0 ? t.Param(ctx) : Var(); };
  {
    ad::Tape t;
    nn::FlowOutput f = flow.Forward(t.Param(x), context(t));
    nn::FlowOutput b = flow.Inverse(f.value, context(t));
    const ad::Tensor back = b.value.ToTensor();
    for (int64_t i = 0; i < x.value.numel(); ++i) REQUIRE(back[i] == Approx(x.value[i]).margin(1e-4));
    for (int64_t r = 0; r < batch; ++r) {
      REQUIRE(b.log_det.data()[r] == Approx(-f.log_det.data()[r]).margin(1e-4));
      // Finite-difference Jacobian of row r (rows are independent).
      Eigen::MatrixXd jac(dim, dim);
      const double eps = 1e-3;
      for (int64_t j = 0; j < dim; ++j) {
        ad::Tensor xp = x.value, xm = x.value;
        xp.at(r, j) += static_cast<float>(eps);
        xm.at(r, j) -= static_cast<float>(eps);
        ad::NoGradGuard ng;
        ad::Tape t2;
        const ad::Tensor yp = flow.Forward(t2.Constant(xp), context(t2)).value.ToTensor();
        const ad::Tensor ym = flow.Forward(t2.Constant(xm), context(t2)).value.ToTensor();
        for (int64_t i = 0; i < dim; ++i) jac(i, j) = (yp.at(r, i) - ym.at(r, i)) / (2.0 * eps);
      }
      REQUIRE(std::log(std::abs(jac.determinant())) == Approx(f.log_det.data()[r]).margin(2e-3));
    }
  }
  std::vector<ad::Parameter*> ps = Ptrs(flow, {&x});
  if (ctx_dim > 0) ps.push_back(&ctx);
  Check([&](ad::Tape& t) { return Joined(flow.Forward(t.Param(x), context(t))); }, ps);
}

}  // namespace

TEST_CASE("layers pass gradcheck", "[nn][gradcheck]") {
  ad::Rng rng(1);
  nn::Linear lin(5, 3, rng);
  ad::Parameter x = RandParam({4, 5}, rng);
  Check([&](ad::Tape& t) { return lin.Forward(t.Param(x)); }, Ptrs(lin, {&x}));

  nn::Conv2d conv(2, 3, 3, 2, 1, rng);
  ad::Parameter img = RandParam({2, 2, 6, 5}, rng);
  Check([&](ad::Tape& t) { return conv.Forward(t.Param(img)); }, Ptrs(conv, {&img}));

  nn::ConvTranspose2d deconv(2, 3, 4, 2, 1, rng);
  ad::Parameter small = RandParam({2, 2, 3, 3}, rng);
  Check([&](ad::Tape& t) { return deconv.Forward(t.Param(small)); }, Ptrs(deconv, {&small}));

  nn::GRUCell gru(4, 3, rng);
  ad::Parameter gx = RandParam({2, 4}, rng), gh = RandParam({2, 3}, rng);
  Check([&](ad::Tape& t) { return gru.Forward(t.Param(gx), t.Param(gh)); }, Ptrs(gru, {&gx, &gh}));

  nn::LayerNorm ln(6);
  for (auto& np : ln.Parameters()) np.param->value = ad::Tensor::Uniform(np.param->value.shape(), rng, 0.5f, 1.5f);
  ad::Parameter lx = RandParam({3, 6}, rng);
  Check([&](ad::Tape& t) { return ln.Forward(t.Param(lx)); }, Ptrs(ln, {&lx}));

  nn::Mlp mlp(4, {6, 5}, 2, nn::Activation::kElu, rng);
  ad::Parameter mx = RandParam({3, 4}, rng);
  Check([&](ad::Tape& t) { return mlp.Forward(t.Param(mx)); }, Ptrs(mlp, {&mx}));
  REQUIRE(mlp.Parameters()[0].name == "layers.0.weight");
}

TEST_CASE("GRUCell matches its formula on a closed-form case", "[nn]") {
  ad::Rng rng(2);
  nn::GRUCell gru(1, 1, rng);
  for (auto& np : gru.Parameters()) np.param->value.Fill(0.0f);
  // All weights zero: r = z = 0.5, n = tanh(0) = 0, h' = 0.5 h.
  ad::Tape t;
  Var h = gru.Forward(t.Constant(ad::Tensor({1, 1}, {3.0f})), t.Constant(ad::Tensor({1, 1}, {0.8f})));
  REQUIRE(h.item() == Approx(0.4f));
}

TEST_CASE("distributions: closed forms and gradcheck", "[nn][gradcheck]") {
  ad::Rng rng(3);
  ad::Parameter mean = RandParam({2, 3}, rng), std = RandParam({2, 3}, rng, 0.5f, 1.5f);
  ad::Parameter mean2 = RandParam({2, 3}, rng), std2 = RandParam({2, 3}, rng, 0.5f, 1.5f);
  ad::Parameter x = RandParam({2, 3}, rng);
  {
    ad::Tape t;
    nn::Normal n{t.Constant(ad::Tensor({1, 1}, {1.0f})), t.Constant(ad::Tensor({1, 1}, {2.0f}))};
    Var lp = n.LogProb(t.Constant(ad::Tensor({1, 1}, {3.0f})));
    REQUIRE(lp.item() == Approx(-0.5 - std::log(2.0) - 0.5 * std::log(2 * M_PI)));
    REQUIRE(n.Entropy().item() == Approx(0.5 + 0.5 * std::log(2 * M_PI) + std::log(2.0)));
    nn::Normal p{t.Constant(ad::Tensor({1, 1}, {0.0f})), t.Constant(ad::Tensor({1, 1}, {1.0f}))};
    REQUIRE(nn::KlDivergence(n, p).item() == Approx(std::log(0.5) + (4.0 + 1.0) / 2.0 - 0.5));
    REQUIRE(nn::KlDivergence(n, n).item() == Approx(0.0).margin(1e-6));
  }
  auto q = [&](ad::Tape& t) { return nn::Normal{t.Param(mean), t.Param(std)}; };
  auto p = [&](ad::Tape& t) { return nn::Normal{t.Param(mean2), t.Param(std2)}; };
  Check([&](ad::Tape& t) { return q(t).LogProb(t.Param(x)); }, {&mean, &std, &x});
  Check([&](ad::Tape& t) { return q(t).Entropy(); }, {&std});
  Check([&](ad::Tape& t) { return nn::KlDivergence(q(t), p(t)); }, {&mean, &std, &mean2, &std2});
  Check([&](ad::Tape& t) { return q(t).SampleWith(t.Param(x)); }, {&mean, &std, &x});
  // Tanh-Normal: log-prob with the tanh correction, against the change of variables.
  Check([&](ad::Tape& t) { return nn::TanhNormal{t.Param(mean), t.Param(std)}.LogProbPreTanh(t.Param(x)); },
        {&mean, &std, &x});
  ad::Parameter act = RandParam({2, 3}, rng, -0.9f, 0.9f);
  Check([&](ad::Tape& t) { return nn::TanhNormal{t.Param(mean), t.Param(std)}.LogProb(t.Param(act)); },
        {&mean, &std, &act}, {.eps = 1e-3f});
  ad::Tape t;
  nn::TanhNormal pi{t.Param(mean), t.Param(std)};
  Var u = t.Param(x);
  const ad::Tensor lp = pi.LogProbPreTanh(u).ToTensor();
  const ad::Tensor lpa = pi.LogProb(ad::Tanh(u)).ToTensor();
  const ad::Tensor base = nn::Normal{pi.mean, pi.std}.LogProb(u).ToTensor();
  for (int r = 0; r < 2; ++r) {
    double corr = 0.0;
    for (int j = 0; j < 3; ++j) corr += std::log(1.0 - std::pow(std::tanh(x.value.at(r, j)), 2));
    REQUIRE(lp[r] == Approx(base[r] - corr).epsilon(1e-4));
    REQUIRE(lpa[r] == Approx(lp[r]).epsilon(1e-3));
  }
  ad::Rng srng(5);
  nn::TanhNormal::Draw d = pi.Sample(srng);
  for (int64_t i = 0; i < d.action.numel(); ++i) REQUIRE(std::abs(d.action.data()[i]) < 1.0f);
}

TEST_CASE("flows: inverse, log-det against the Jacobian, gradcheck", "[nn][flows][gradcheck]") {
  ad::Rng rng(4);
  SECTION("permutation") {
    nn::Permutation f(4, rng);
    CheckFlow(f, 4, 0, rng);
  }
  SECTION("lu linear") {
    nn::LuLinear f(4, rng);
    CheckFlow(f, 4, 0, rng);
  }
  SECTION("affine coupling with context, both parities") {
    for (int parity : {0, 1}) {
      nn::AffineCoupling f(4, 3, 8, parity, rng);
      CheckFlow(f, 4, 3, rng);
    }
  }
  SECTION("planar") {
    nn::Planar f(4, rng);
    CheckFlow(f, 4, 0, rng);
  }
  SECTION("flow stack") {
    nn::FlowStack f(4, 3, 2, 8, rng);
    REQUIRE(f.num_layers() == 6);
    REQUIRE(f.Parameters()[0].name == "steps.0.lu.lower");
    CheckFlow(f, 4, 3, rng);
  }
}

TEST_CASE("flow inverses pass gradcheck", "[nn][flows][gradcheck]") {
  ad::Rng rng(6);
  ad::Parameter y = RandParam({3, 4}, rng), ctx = RandParam({3, 3}, rng);
  nn::LuLinear lu(4, rng);
  Check([&](ad::Tape& t) { return Joined(lu.Inverse(t.Param(y), Var())); }, Ptrs(lu, {&y}), {.eps = 1e-3f});
  nn::AffineCoupling ac(4, 3, 8, 1, rng);
  Check([&](ad::Tape& t) { return Joined(ac.Inverse(t.Param(y), t.Param(ctx))); }, Ptrs(ac, {&y, &ctx}));
  nn::FlowStack fs(4, 3, 2, 8, rng);
  Check([&](ad::Tape& t) { return Joined(fs.Inverse(t.Param(y), t.Param(ctx))); }, Ptrs(fs, {&y, &ctx}),
        {.eps = 1e-3f});
}

TEST_CASE("parameters save and load, mismatches raise IoError", "[nn][io]") {
  ad::Rng rng(7);
  const std::string path = (std::filesystem::temp_directory_path() / "egads_test_params.bin").string();
  nn::Mlp a(3, {4}, 2, nn::Activation::kRelu, rng);
  a.Save(path);
  REQUIRE(!std::filesystem::exists(path + ".tmp"));
  nn::Mlp b(3, {4}, 2, nn::Activation::kRelu, rng);
  b.Load(path);
  auto pa = a.Parameters(), pb = b.Parameters();
  for (size_t i = 0; i < pa.size(); ++i) REQUIRE(pa[i].param->value.vec() == pb[i].param->value.vec());
  nn::Mlp wrong_shape(3, {5}, 2, nn::Activation::kRelu, rng);
  try {
    wrong_shape.Load(path);
    FAIL("expected IoError");
  } catch (const IoError& e) {
    REQUIRE(std::string(e.what()).find("layers.0.weight") != std::string::npos);
  }
  nn::Mlp wrong_names(3, {4, 4}, 2, nn::Activation::kRelu, rng);
  REQUIRE_THROWS_AS(wrong_names.Load(path), IoError);
  REQUIRE_THROWS_AS(b.Load(path + ".missing"), IoError);
  std::filesystem::remove(path);
}
