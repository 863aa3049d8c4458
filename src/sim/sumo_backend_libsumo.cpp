// The in-process backend: libsumo runs the simulation inside this process.
#include <libsumo/libsumo.h>

#include "sumo_backend.h"

#define SUMO_API libsumo
#define BACKEND_NAME LibsumoBackend
#define BACKEND_HAS_GUI 0
#include "sumo_backend_impl.inc"

namespace egads::detail {
std::unique_ptr<SumoBackend> MakeLibsumoBackend() { return std::make_unique<LibsumoBackend>(); }
}  // namespace egads::detail
