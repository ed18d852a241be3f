// gridfuse: command-line front end. Builds the subcommands, parses, dispatches, maps errors to
// exit codes; every subcommand is in its own file.

#include <algorithm>
#include <iostream>
#include <string_view>

#include "cli.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/version.hpp"
#include "output.hpp"

namespace {

// Edit distance (insertions, deletions, substitutions, adjacent swaps) between two short words.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// "unknown command 'rnu'; did you mean 'run'?" for a first word that names no subcommand.
bool unknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string_view word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == word) return false;
    names.push_back(sub->get_name());
  }
  std::string best;
  std::size_t best_d = 3;  // suggest only close words
  for (const std::string& n : names) {
    const std::size_t d = n.starts_with(word) ? 1 : editDistance(word, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  std::cerr << "error: unknown command '" << word << "'";
  if (!best.empty()) std::cerr << "; did you mean '" << best << "'?";
  std::cerr << "\ncommands:";
  for (const std::string& n : names) std::cerr << " " << n;
  std::cerr << "\nRun with --help for more information.\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gridfuse::cli;
  handleInterrupts();
  CLI::App app{"GridFuse: multi-sensor occupancy-grid mapping and fusion-algorithm evaluation"};
  app.set_version_flag("--version", std::string(gridfuse::version()));
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> commands;
  for (auto make : {makeRunCommand, makeValidateCommand, makePluginsCommand, makeEvaluateCommand,
                    makeTruthCommand, makeScoreCommand, makeStatsCommand, makeNewPluginCommand}) {
    commands.push_back(make(app));
  }
  if (unknownCommand(app, argc, argv)) return kUsage;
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
