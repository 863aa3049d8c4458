#include <iostream>

#include "egads/cli/commands.h"
#include "egads/common/error.h"

namespace egads::cli {

int Run(CLI::App& app, int argc, char** argv) {
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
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
