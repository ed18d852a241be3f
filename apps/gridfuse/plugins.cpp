// gridfuse plugins: every plugin found in the search path, with its parameters.

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "gridfuse/io/format.hpp"

namespace gridfuse::cli {

namespace {

using Json = nlohmann::ordered_json;

Json paramJson(const ParamSpec& s) {
  Json q{{"name", s.name},
         {"type", toString(s.type)},
         {"unit", s.unit},
         {"default", s.default_value},
         {"description", s.description}};
  if (s.min) q["min"] = *s.min;
  if (s.max) q["max"] = *s.max;
  if (!s.choices.empty()) q["choices"] = s.choices;
  return q;
}

void printJson(const PluginRegistry& reg) {
  Json out;
  out["search_path"] = Json::array();
  for (const auto& d : reg.searchPath()) out["search_path"].push_back(d.string());
  out["plugins"] = Json::array();
  for (const auto& e : reg.plugins()) {
    Json p{{"name", e.info.name},
           {"kind", toString(e.info.kind)},
           {"version", e.info.version},
           {"summary", e.info.summary},
           {"file", e.file.string()}};
    p["params"] = Json::array();
    for (const auto& s : e.info.params) p["params"].push_back(paramJson(s));
    out["plugins"].push_back(p);
  }
  out["rejected"] = Json::array();
  for (const auto& r : reg.rejected())
    out["rejected"].push_back({{"file", r.file.string()}, {"reason", r.detail}});
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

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
       {PluginKind::kDriver, PluginKind::kLogicalSensor, PluginKind::kFusion}) {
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
      printJson(reg);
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
