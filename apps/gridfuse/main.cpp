// gridfuse: command-line front end. Parses arguments and calls the core; no logic of its own.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "gridfuse/error.hpp"
#include "gridfuse/registry/registry.hpp"
#include "gridfuse/session/session.hpp"

namespace {

namespace fs = std::filesystem;
using gridfuse::PluginKind;

enum Exit { kOk = 0, kUsage = 2, kPluginLoad = 3, kRuntime = 4 };

struct Common {
  std::vector<std::string> plugin_paths;
};

gridfuse::SearchPath searchPath(const Common& c, const gridfuse::SessionConfig* cfg) {
  gridfuse::SearchPath sp;
  for (const auto& p : c.plugin_paths) sp.cli.emplace_back(p);
  if (cfg) sp.session = cfg->plugin_paths;
  return sp;
}

const char* typeName(gridfuse::ParamType t) { return gridfuse::toString(t); }

int listPlugins(const Common& common, bool json) {
  gridfuse::PluginRegistry reg(searchPath(common, nullptr).resolve());
  if (json) {
    nlohmann::ordered_json out;
    out["search_path"] = nlohmann::ordered_json::array();
    for (const auto& d : reg.searchPath()) out["search_path"].push_back(d.string());
    out["plugins"] = nlohmann::ordered_json::array();
    for (const auto& e : reg.plugins()) {
      nlohmann::ordered_json p{{"name", e.info.name},
                               {"kind", gridfuse::toString(e.info.kind)},
                               {"version", e.info.version},
                               {"summary", e.info.summary},
                               {"file", e.file.string()}};
      p["params"] = nlohmann::ordered_json::array();
      for (const auto& s : e.info.params) {
        nlohmann::ordered_json q{{"name", s.name},
                                 {"type", typeName(s.type)},
                                 {"unit", s.unit},
                                 {"default", s.default_value},
                                 {"description", s.description}};
        if (s.min) q["min"] = *s.min;
        if (s.max) q["max"] = *s.max;
        if (!s.choices.empty()) q["choices"] = s.choices;
        p["params"].push_back(q);
      }
      out["plugins"].push_back(p);
    }
    out["rejected"] = nlohmann::ordered_json::array();
    for (const auto& r : reg.rejected()) {
      out["rejected"].push_back({{"file", r.file.string()}, {"reason", r.reason}});
    }
    std::cout << out.dump(2) << "\n";
    return kOk;
  }
  for (const PluginKind kind :
       {PluginKind::kDriver, PluginKind::kLogicalSensor, PluginKind::kFusion}) {
    std::cout << gridfuse::toString(kind) << " plugins:\n";
    bool any = false;
    for (const auto& e : reg.plugins()) {
      if (e.info.kind != kind) continue;
      any = true;
      std::cout << "  " << e.info.name << " " << e.info.version << " — " << e.info.summary << "\n"
                << "    file: " << e.file.string() << "\n";
      for (const auto& s : e.info.params) {
        std::cout << "    " << s.name << " (" << typeName(s.type);
        if (!s.unit.empty()) std::cout << ", " << s.unit;
        std::cout << ")";
        if (!s.default_value.empty())
          std::cout << " = " << s.default_value;
        else
          std::cout << " [required]";
        if (s.min || s.max) {
          std::cout << " in [" << (s.min ? std::to_string(*s.min) : "-inf") << ", "
                    << (s.max ? std::to_string(*s.max) : "inf") << "]";
        }
        if (!s.choices.empty()) {
          std::cout << " one of {";
          for (std::size_t i = 0; i < s.choices.size(); ++i)
            std::cout << (i ? ", " : "") << s.choices[i];
          std::cout << "}";
        }
        std::cout << ": " << s.description << "\n";
      }
    }
    if (!any) std::cout << "  (none)\n";
  }
  for (const auto& r : reg.rejected()) {
    std::cout << "refused: " << r.file.string() << ": it " << r.reason << "\n";
  }
  std::cout << "searched:";
  for (const auto& d : reg.searchPath()) std::cout << " " << d.string();
  std::cout << "\n";
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"GridFuse: multi-sensor occupancy-grid mapping and fusion-algorithm evaluation"};
  app.set_version_flag("--version", std::string(gridfuse::version()));
  app.require_subcommand(1);

  Common common;
  std::string session_file;
  std::string out_dir;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  bool strict = false, save_cycles = false, realtime = false, json = false;

  auto* run = app.add_subcommand("run", "Run a session and write maps, measures and a manifest");
  run->add_option("session", session_file, "Session file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output folder (default: out/<session name>)");
  run->add_option("--seed", seed, "Override session.seed");
  run->add_option("--plugin-path", common.plugin_paths,
                  "Extra plugin folder (searched first; repeatable)");
  run->add_option("--set", overrides,
                  "Override a value: key.path=value (repeatable), e.g. session.end.cycles=5");
  run->add_flag("--strict", strict, "Turn recoverable input problems (bad log lines) into errors");
  run->add_flag("--save-cycles", save_cycles,
                "Also write every local and fused grid of every cycle");
  run->add_flag("--realtime", realtime, "Pace simulated time with the wall clock");

  auto* validate = app.add_subcommand("validate", "Check a session file fully without running it");
  validate->add_option("session", session_file, "Session file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  validate->add_option("--plugin-path", common.plugin_paths, "Extra plugin folder (repeatable)");
  validate->add_option("--set", overrides, "Override a value: key.path=value (repeatable)");

  auto* plugins = app.add_subcommand("plugins", "List every plugin found, with its parameters");
  plugins->add_option("--plugin-path", common.plugin_paths, "Extra plugin folder (repeatable)");
  plugins->add_flag("--json", json, "Machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }

  try {
    if (plugins->parsed()) return listPlugins(common, json);

    gridfuse::SessionConfig cfg = gridfuse::loadSession(session_file, overrides);
    if (seed) cfg.seed = *seed;
    gridfuse::PluginRegistry registry(searchPath(common, &cfg).resolve());
    gridfuse::Session session(cfg, registry, strict);
    if (validate->parsed()) {
      std::cout << session_file << ": ok (" << cfg.drivers.size() << " drivers, "
                << cfg.logical_sensors.size() << " logical sensors, " << cfg.fusion.size()
                << " fusion algorithms; pose from " << session.poseChannel() << ")\n";
      return kOk;
    }
    gridfuse::RunOptions opts;
    opts.out_dir = out_dir.empty() ? fs::path("out") / cfg.name : fs::path(out_dir);
    opts.save_cycles = save_cycles;
    opts.realtime = realtime;
    opts.progress = true;
    const gridfuse::RunResult r = session.run(opts);
    std::cout << "session " << cfg.name << ": " << r.cycles << " cycles, " << r.distance_cm
              << " cm, ended by " << r.end_reason << ", " << r.wall_s << " s\n"
              << "maps:     " << (opts.out_dir / "global").string() << "/\n"
              << "sensors:  " << (opts.out_dir / "ls").string() << "/\n"
              << "measures: " << (opts.out_dir / "measures").string() << "/\n"
              << "summary:  " << (opts.out_dir / "summary.md").string() << "\n"
              << "manifest: " << (opts.out_dir / "manifest.json").string() << "\n";
    if (r.skipped_lines) std::cout << "skipped input lines: " << r.skipped_lines << "\n";
    return kOk;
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
