// gridfuse: command-line front end. Builds the subcommands, parses, dispatches, maps errors to
// exit codes; every subcommand is in its own file.

#include <iostream>

#include "cli.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/version.hpp"

int main(int argc, char** argv) {
  using namespace gridfuse::cli;
  CLI::App app{"GridFuse: multi-sensor occupancy-grid mapping and fusion-algorithm evaluation"};
  app.set_version_flag("--version", std::string(gridfuse::version()));
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make : {makeRunCommand, makeValidateCommand, makePluginsCommand, makeEvaluateCommand,
                    makeTruthCommand, makeScoreCommand, makeStatsCommand, makeNewPluginCommand}) {
    commands.push_back(make(app));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  try {
    for (const auto& c : commands) {
      if (c->app()->parsed()) return c->run();
    }
    return kUsage;
  } catch (const gridfuse::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kUsage;
  } catch (const gridfuse::PluginLoadError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kPluginLoad;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kRuntime;
  }
}
