// The remote backend: libtraci starts sumo-gui and talks to it over TraCI,
// so that a user can watch the ego drive (--gui).
#include <libsumo/libtraci.h>

#include "sumo_backend.h"

#define SUMO_API libtraci
#define BACKEND_NAME LibtraciBackend
#define BACKEND_HAS_GUI 1
#include "sumo_backend_impl.inc"

namespace egads::detail {
std::unique_ptr<SumoBackend> MakeLibtraciBackend() { return std::make_unique<LibtraciBackend>(); }
}  // namespace egads::detail
