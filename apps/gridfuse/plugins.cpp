// gridfuse plugins: every plugin found in the search path, with its parameters.

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "gridfuse/io/format.hpp"

namespace gridfuse::cli {

namespace {

void printParam(const ParamSpec& s) {
  std::cout << "    " << s.name << " (" << toString(s.type);
  if (!s.unit.empty()) std::cout << ", " << s.unit;
  std::cout << ")";
  if (!s.default_value.empty())
    std::cout << " = " << s.default_value;
  else
    std::cout << " [required]";
  if (s.min || s.max) {
    // Shortest form that reads back the same: 1, 0.5, 1e+30 (not 1.000000).
    const auto num = [](double v) { return formatNumber(v); };
    std::cout << " in [" << (s.min ? num(*s.min) : "-inf") << ", " << (s.max ? num(*s.max) : "inf")
              << "]";
  }
  if (!s.choices.empty()) {
    std::cout << " one of {";
    for (std::size_t i = 0; i < s.choices.size(); ++i) std::cout << (i ? ", " : "") << s.choices[i];
    std::cout << "}";
  }
  std::cout << ": " << s.description << "\n";
}

void printText(const PluginRegistry& reg) {
  for (const PluginKind kind :
       {PluginKind::kDriver, PluginKind::kLogicalSensor, PluginKind::kFusion, PluginKind::kSink}) {
    std::cout << toString(kind) << " plugins:\n";
    bool any = false;
    for (const auto& e : reg.plugins()) {
      if (e.info.kind != kind) continue;
      any = true;
      std::cout << "  " << e.info.name << " " << e.info.version << " — " << e.info.summary << "\n"
                << "    file: " << e.file.string() << "\n";
      for (const auto& s : e.info.params) printParam(s);
    }
    if (!any) std::cout << "  (none)\n";
  }
  for (const auto& r : reg.rejected())
    std::cout << "refused: " << r.file.string() << ": it " << r.detail << "\n";
  std::cout << "searched:";
  for (const auto& d : reg.searchPath()) std::cout << " " << d.string();
  std::cout << "\n";
}

class PluginsCommand final : public Command {
 public:
  explicit PluginsCommand(CLI::App& parent)
      : app_(parent.add_subcommand("plugins", "List every plugin found, with its parameters")) {
    app_->add_option("--plugin-path", plugin_paths_, "Extra plugin folder (repeatable)");
    app_->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const PluginRegistry reg(searchPath(plugin_paths_, nullptr).resolve());
    if (json_) {
      std::cout << registryJson(reg) << "\n";
    } else {
      printText(reg);
    }
    return kOk;
  }

 private:
  CLI::App* app_;
  std::vector<std::string> plugin_paths_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> makePluginsCommand(CLI::App& parent) {
  return std::make_unique<PluginsCommand>(parent);
}

}  // namespace gridfuse::cli
