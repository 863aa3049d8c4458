// The remote backend: libtraci starts sumo-gui and talks to it over TraCI,
// so that a user can watch the ego drive (--gui).
#include <libsumo/libtraci.h>

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "sumo_backend.h"

namespace egads::detail {
namespace {
// While it lives, the process's stdout (fd 1) is its stderr. libtraci prints
// its connection retries on std::cout, and the sumo-gui it starts inherits
// fd 1: both would break `--json` output on stdout.
class StdoutToStderr {
 public:
  StdoutToStderr() : saved_(dup(1)) {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) dup2(2, 1);
  }
  ~StdoutToStderr() {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) {
      dup2(saved_, 1);
      close(saved_);
    }
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  int saved_;
};
}  // namespace
}  // namespace egads::detail

#define SUMO_API libtraci
#define BACKEND_NAME LibtraciBackend
#define BACKEND_HAS_GUI 1
#include "sumo_backend_impl.inc"

namespace egads::detail {
std::unique_ptr<SumoBackend> MakeLibtraciBackend() { return std::make_unique<LibtraciBackend>(); }
}  // namespace egads::detail
