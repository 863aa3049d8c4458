#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/sim/sumo_config.h"

namespace egads::cli {

void AddScenarioFlags(CLI::App* command, ScenarioFlags* flags) {
  command->add_option("--sumocfg", flags->sumocfg,
                      "A SUMO scenario (.sumocfg): its network, its route files as SUMO traffic (beside the "
                      "generated background vehicles) and its additional files");
  command->add_option("--additional", flags->additional,
                      "SUMO additional files (bus stops, vType distributions, ...), comma-separated");
}

void ApplyScenarioFlags(const ScenarioFlags& flags, const std::string& net_flag, EnvOptions* env) {
  if (!flags.sumocfg.empty()) {
    if (!net_flag.empty())
      throw ConfigError("--net / --sumocfg", net_flag + " / " + flags.sumocfg, "one of them: the scenario names its network");
    const SumoScenario s = ReadSumoConfig(flags.sumocfg);
    env->net_file = s.net_file;
    env->sumo_route_files = s.route_files;
    env->additional_files = s.additional_files;
  }
  for (const std::string& f : SplitList(flags.additional)) {
    if (!std::filesystem::is_regular_file(f)) throw IoError(f, "an existing SUMO additional file (--additional)");
    env->additional_files.push_back(f);
  }
}

void AddGuiFlags(CLI::App* command, GuiFlags* flags) {
  command->add_flag("--gui", flags->gui, "Watch in sumo-gui (through libtraci; needs a display, e.g. xvfb-run -a)");
  command->add_option("--delay", flags->delay_ms, "With --gui: sumo-gui's delay per step in ms")
      ->check(kNonNegativeInt)
      ->capture_default_str();
}

void ApplyGuiFlags(const GuiFlags& flags, EnvOptions* env) {
  env->gui = flags.gui;
  env->gui_delay_ms = flags.delay_ms;
}

namespace {

CLI::Validator IntAtLeast(long long min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        long long v = 0;
        size_t used = 0;
        try {
          v = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || v < min)
          return "'" + text + "' is invalid: expected an integer >= " + std::to_string(min);
        return "";
      },
      "INT>=" + std::to_string(min));
}

}  // namespace

std::string DefaultConfigPath() {
  const std::string relative = "configs/nfrl_sc.json";
  if (std::filesystem::exists(relative)) return relative;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path beside = exe.parent_path().parent_path() / relative;
    if (std::filesystem::exists(beside)) return beside.string();
  }
  return relative;
}

const CLI::Validator kNonNegativeInt = IntAtLeast(0);
const CLI::Validator kPositiveInt = IntAtLeast(1);

int Run(CLI::App& app, int argc, char** argv) {
  app.require_subcommand(1);
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      found |= sub->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::cerr << "egads: error: unknown command '" << argv[1] << "' (commands: " << known << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const IoError& e) {
    std::cerr << "egads: error: " << e.what() << "\n";
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "egads: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "egads: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace egads::cli
