// egads: train, evaluate and inspect end-to-end driving agents in SUMO.
#include <malloc.h>

#include "egads/cli/commands.h"

int main(int argc, char** argv) {
  // Keep freed memory in the process. By default glibc serves large blocks
  // (Eigen's GEMM packing buffers, per-step vectors) with mmap and returns
  // freed heap tops to the kernel, so every training step faults ~11 000
  // fresh pages in again, each zeroed by the kernel. A fixed mmap threshold
  // (32 MB, glibc's maximum) and a 1 GB trim threshold leave no page faults
  // in a steady-state step (docs/benchmarks.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"egads: end-to-end driving agents in SUMO traffic (NFRL world model, safety-constrained reward)"};
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  app.set_version_flag("--version", std::string("egads ") + EGADS_VERSION);
  egads::cli::AddTrainCommands(app);
  egads::cli::AddReportCommand(app);
  egads::cli::AddStudyCommand(app);
  egads::cli::AddDriveCommand(app);
  egads::cli::AddDemoCommands(app);
  egads::cli::AddRoutesCommand(app);
  egads::cli::AddRenderCommand(app);
  egads::cli::AddBenchCommand(app);
  return egads::cli::Run(app, argc, argv);
}
