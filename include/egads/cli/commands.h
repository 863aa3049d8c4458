// The `egads` command line: each subcommand registers itself on the app.
//
//   CLI::App app{"egads"};
//   egads::cli::AddDriveCommand(app);
//   return egads::cli::Run(app, argc, argv);   // exit 2 on bad input
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "egads/common/list.h"

namespace egads {
struct EnvOptions;
}

namespace egads::cli {

void AddDriveCommand(CLI::App& app);
void AddRoutesCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddTrainCommands(CLI::App& app);  // train, eval, imagine
void AddReportCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddStudyCommand(CLI::App& app);
void AddDemoCommands(CLI::App& app);  // demo record, convert, info

// Option checks with a plain message: an integer >= 0 (seeds), >= 1 (counts,
// threads).
extern const CLI::Validator kNonNegativeInt;
extern const CLI::Validator kPositiveInt;

// The default config, configs/nfrl_sc.json: relative to the working
// directory when it is there, else beside the binary's source tree (the
// build directory's parent), so the default works from any directory.
std::string DefaultConfigPath();

using egads::SplitList;  // common/list.h

// A whole SUMO scenario on drive, render, train and eval: --sumocfg FILE
// (its network, its route files as SUMO demand beside the generated
// background traffic, its additional files) and --additional A[,B].
struct ScenarioFlags {
  std::string sumocfg, additional;
};
void AddScenarioFlags(CLI::App* command, ScenarioFlags* flags);
// Applies the flags to env. --sumocfg sets env->net_file; with a --net too
// (net_flag non-empty) that is a ConfigError naming both.
void ApplyScenarioFlags(const ScenarioFlags& flags, const std::string& net_flag, EnvOptions* env);

// Watching in sumo-gui on drive, render and eval: --gui and --delay MS.
struct GuiFlags {
  bool gui = false;
  int delay_ms = 50;
};
void AddGuiFlags(CLI::App* command, GuiFlags* flags);
void ApplyGuiFlags(const GuiFlags& flags, EnvOptions* env);

// Parses and runs; maps --help to 0, bad flags, bad files and bad config
// values to 2 (with the message on stderr), simulator failures to 1.
int Run(CLI::App& app, int argc, char** argv);

}  // namespace egads::cli
