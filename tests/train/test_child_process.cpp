// RunInChild: what egads eval runs each network in, so that a simulator that
// aborts the process loses only that network.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "egads/ad/ops.h"
#include "egads/ad/tape.h"
#include "egads/common/child_process.h"
#include "egads/common/error.h"

TEST_CASE("RunInChild returns the child's result and keeps the parent's memory as it was") {
  int counter = 1;
  const std::string out = egads::RunInChild("counting", [&] {
    counter = 99;  // the child's copy
    return std::string("counted ") + std::to_string(counter) + std::string(100000, 'x');
  });
  CHECK(out.rfind("counted 99", 0) == 0);
  CHECK(out.size() == 10 + 100000);  // more than one pipe buffer
  CHECK(counter == 1);
}

TEST_CASE("RunInChild throws the child's error again with its type and message") {
  CHECK_THROWS_MATCHES(egads::RunInChild("x", []() -> std::string { throw egads::IoError("a.net.xml", "a net"); }),
                       egads::IoError, Catch::Message("a.net.xml: expected a net"));
  CHECK_THROWS_MATCHES(
      egads::RunInChild("x", []() -> std::string { throw egads::ConfigError("env.k", "3", "an integer < 2"); }),
      egads::ConfigError, Catch::Message("env.k = '3' is invalid: expected an integer < 2"));
  CHECK_THROWS_MATCHES(egads::RunInChild("x", []() -> std::string { throw egads::SimError("libsumo: no"); }),
                       egads::SimError, Catch::Message("libsumo: no"));
  CHECK_THROWS_AS(egads::RunInChild("x", []() -> std::string { throw std::logic_error("bug"); }), egads::Error);
}

TEST_CASE("RunInChild turns a child that aborts into an error naming the work and the signal") {
  try {
    egads::RunInChild("evaluating on broken.net.xml", []() -> std::string { std::abort(); });
    FAIL("no error");
  } catch (const egads::SimError& e) {
    CHECK_THAT(e.what(), Catch::Contains("evaluating on broken.net.xml") && Catch::Contains("SIGABRT"));
  }
  CHECK_THROWS_AS(egads::RunInChild("exiting", []() -> std::string { std::_Exit(5); }), egads::SimError);
  // The parent goes on: the next child works.
  CHECK(egads::RunInChild("again", [] { return std::string("ok"); }) == "ok");
}

TEST_CASE("RunInChild: the child may run multithreaded GEMMs when the parent has not") {
  egads::ad::SetNumThreads(2);
  const std::string out = egads::RunInChild("gemm", [] {
    egads::ad::Tape tape;
    const egads::ad::Var a = tape.Constant(egads::ad::Tensor::Full({256, 256}, 1.0f));
    const egads::ad::Var b = tape.Constant(egads::ad::Tensor::Full({256, 256}, 0.5f));
    const egads::ad::Var c = egads::ad::MatMul(a, b);
    return std::to_string(c.data()[0]) + " " + std::to_string(c.data()[256 * 256 - 1]);
  });
  CHECK(out == "128.000000 128.000000");
}
