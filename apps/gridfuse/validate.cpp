// gridfuse validate: everything `run` checks before the first cycle, without running.

#include <iostream>

#include "cli.hpp"
#include "gridfuse/session/session.hpp"

namespace gridfuse::cli {

namespace {

class ValidateCommand final : public Command {
 public:
  explicit ValidateCommand(CLI::App& parent)
      : app_(parent.add_subcommand("validate", "Check a session file fully without running it")) {
    app_->add_option("session", session_file_, "Session file (YAML)")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("--plugin-path", plugin_paths_, "Extra plugin folder (repeatable)");
    app_->add_option("-s,--set", overrides_, "Override a value: key.path=value (repeatable)");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const SessionConfig cfg = loadSession(session_file_, overrides_);
    PluginRegistry registry(searchPath(plugin_paths_, &cfg).resolve());
    const Session session(cfg, registry);
    std::cout << session_file_ << ": ok (" << cfg.drivers.size() << " drivers, "
              << cfg.logical_sensors.size() << " logical sensors, " << cfg.fusion.size()
              << " fusion algorithms; pose from " << session.poseChannel() << ")\n";
    return kOk;
  }

 private:
  CLI::App* app_;
  std::string session_file_;
  std::vector<std::string> plugin_paths_, overrides_;
};

}  // namespace

std::unique_ptr<Command> makeValidateCommand(CLI::App& parent) {
  return std::make_unique<ValidateCommand>(parent);
}

}  // namespace gridfuse::cli
