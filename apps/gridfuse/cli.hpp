#pragma once

// What the subcommands of `gridfuse` share. Each subcommand lives in its own file and only parses
// arguments and calls the core and the report library.

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gridfuse/registry/registry.hpp"
#include "gridfuse/session/session_config.hpp"

namespace gridfuse::cli {

/// Exit codes (documented in the README and `--help`).
enum Exit { kOk = 0, kUsage = 2, kPluginLoad = 3, kRuntime = 4 };

/// One subcommand: its CLI11 sub-app (options bound to the command's members) and what it does.
class Command {
 public:
  virtual ~Command() = default;
  [[nodiscard]] virtual CLI::App* app() const = 0;
  /// Runs the parsed command; exceptions are mapped to exit codes by `main`.
  virtual int run() = 0;
};

std::unique_ptr<Command> makeRunCommand(CLI::App& parent);
std::unique_ptr<Command> makeValidateCommand(CLI::App& parent);
std::unique_ptr<Command> makePluginsCommand(CLI::App& parent);
std::unique_ptr<Command> makeEvaluateCommand(CLI::App& parent);
std::unique_ptr<Command> makeTruthCommand(CLI::App& parent);
std::unique_ptr<Command> makeScoreCommand(CLI::App& parent);
std::unique_ptr<Command> makeStatsCommand(CLI::App& parent);
std::unique_ptr<Command> makeNewPluginCommand(CLI::App& parent);
std::unique_ptr<Command> makeEvaluateTaskCommand(CLI::App& parent);

/// The plugin search path: `--plugin-path` folders, the environment, the session's folders
/// (if any), the default folder.
[[nodiscard]] SearchPath searchPath(const std::vector<std::string>& plugin_paths,
                                    const SessionConfig* session);

/// Prints `fields` as JSON or as "name: value" lines. Returns kOk.
int emit(const nlohmann::ordered_json& fields, bool json);

}  // namespace gridfuse::cli
