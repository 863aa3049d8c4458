// egads: train, evaluate and inspect end-to-end driving agents in SUMO.
#include "egads/cli/commands.h"

int main(int argc, char** argv) {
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
