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
    app_->add_flag("--json", json_, "Machine-readable output (errors stay on stderr)");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const SessionConfig cfg = loadSession(session_file_, overrides_);
    PluginRegistry registry(searchPath(plugin_paths_, &cfg).resolve());
    const Session session(cfg, registry);
    if (json_) {
      const auto names = [](const std::vector<InstanceConfig>& v) {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (const InstanceConfig& i : v) a.push_back({{"name", i.name}, {"plugin", i.plugin}});
        return a;
      };
      return emit({{"file", session_file_},
                   {"status", "ok"},
                   {"session", cfg.name},
                   {"drivers", names(cfg.drivers)},
                   {"logical_sensors", names(cfg.logical_sensors)},
                   {"fusion", names(cfg.fusion)},
                   {"pose_channel", session.poseChannel()}},
                  true);
    }
    std::cout << session_file_ << ": ok (" << cfg.drivers.size() << " drivers, "
              << cfg.logical_sensors.size() << " logical sensors, " << cfg.fusion.size()
              << " fusion algorithms; pose from " << session.poseChannel() << ")\n";
    return kOk;
  }

 private:
  CLI::App* app_;
  std::string session_file_;
  std::vector<std::string> plugin_paths_, overrides_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeValidateCommand(CLI::App& parent) {
  return std::make_unique<ValidateCommand>(parent);
}

}  // namespace gridfuse::cli
