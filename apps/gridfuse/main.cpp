// gridfuse: command-line front end. Builds the subcommands, parses, dispatches, maps errors to
// exit codes; every subcommand is in its own file.

#include <algorithm>
#include <iostream>
#include <string_view>

#include "cli.hpp"
#include "gridfuse/config/config_node.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/session/allocator.hpp"
#include "gridfuse/version.hpp"
#include "output.hpp"

namespace {

// "unknown command 'rnu'; did you mean 'run'?" for a first word that names no subcommand.
bool unknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string_view word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == word) return false;
    names.push_back(sub->get_name());
  }
  const std::string best = gridfuse::closestName(word, names);
  std::cerr << "error: unknown command '" << word << "'";
  if (!best.empty()) std::cerr << "; did you mean '" << best << "'?";
  std::cerr << "\ncommands:";
  for (const std::string& n : names) std::cerr << " " << n;
  std::cerr << "\nRun with --help for more information.\n";
  return true;
}

// Arguments no option took: "unknown option '--otu' (did you mean '--out'?)" for each that looks
// like a flag of the deepest subcommand given, then CLI11's own message.
void unknownFlags(const CLI::App& app, const CLI::ExtrasError& e) {
  const CLI::App* at = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : at->get_subcommands()) {
      at = sub;
      deeper = true;
      break;
    }
  }
  std::vector<std::string> flags;
  for (const CLI::Option* o : at->get_options()) {
    for (const std::string& n : o->get_lnames()) flags.push_back("--" + n);
    for (const std::string& n : o->get_snames()) flags.push_back("-" + n);
  }
  for (const std::string& word : at->remaining()) {
    if (word.size() < 2 || word[0] != '-') continue;
    const std::string name = word.substr(0, word.find('='));
    const std::string best = gridfuse::closestName(name, flags);
    std::cerr << "error: unknown option '" << name << "'"
              << (best.empty() ? "" : " (did you mean '" + best + "'?)") << "\n";
  }
  std::cerr << "error: " << e.what() << "\nRun with --help for more information.\n";
}

// One "error: " line per error: a configuration with several errors reports them all.
void printError(std::string_view message) {
  while (true) {
    const std::size_t end = message.find('\n');
    std::cerr << "error: " << message.substr(0, end) << "\n";
    if (end == std::string_view::npos) return;
    message.remove_prefix(end + 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gridfuse::cli;
  gridfuse::keepFreedMapsInTheHeap();
  handleInterrupts();
  CLI::App app{"GridFuse: multi-sensor occupancy-grid mapping and fusion-algorithm evaluation"};
  app.set_version_flag("--version", std::string(gridfuse::version()));
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make : {makeRunCommand, makeValidateCommand, makePluginsCommand, makeEvaluateCommand,
                    makeTruthCommand, makeScoreCommand, makeStatsCommand, makeNewPluginCommand,
                    makeEvaluateTaskCommand}) {
    commands.push_back(make(app));
  }
  if (unknownCommand(app, argc, argv)) return kUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    unknownFlags(app, e);
    return kUsage;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
  try {
    for (const auto& c : commands) {
      if (c->app()->parsed()) return c->run();
    }
    return kUsage;
  } catch (const gridfuse::ConfigError& e) {
    printError(e.what());
    return kUsage;
  } catch (const gridfuse::PluginLoadError& e) {
    printError(e.what());
    return kPluginLoad;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kRuntime;
  }
}
