// gridfuse run: a session from its file to maps, measures, summary and manifest.

#include <algorithm>
#include <cctype>
#include <iostream>
#include <optional>

#include <cstdio>

#include "cli.hpp"
#include "gridfuse/io/format.hpp"
#include "gridfuse/report/session_report.hpp"
#include "gridfuse/session/outputs.hpp"
#include "gridfuse/session/session.hpp"
#include "output.hpp"

namespace gridfuse::cli {

namespace {

namespace fs = std::filesystem;

// `--live [HOST:]PORT`: a foxglove sink named `live`, as if the session file listed it (so
// `--set sinks[live].params.…` reaches it).
YAML::Node liveSink(const std::string& address) {
  const auto colon = address.rfind(':');
  std::string host = colon == std::string::npos ? "127.0.0.1" : address.substr(0, colon);
  const std::string port = colon == std::string::npos ? address : address.substr(colon + 1);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  const bool digits = !port.empty() && port.size() <= 5 &&
                      port.find_first_not_of("0123456789") == std::string::npos;
  const bool address_chars =
      !host.empty() && std::all_of(host.begin(), host.end(), [](unsigned char c) {
        return std::isalnum(c) != 0 || c == '.' || c == ':' || c == '-';
      });
  if (!digits || std::stoi(port) > 65535 || !address_chars) {
    throw ConfigError("--live " + address + ": expected [HOST:]PORT, e.g. 8765 or 127.0.0.1:8765");
  }
  YAML::Node entry;
  entry["name"] = "live";
  entry["plugin"] = "foxglove";
  entry["params"]["host"] = host;
  entry["params"]["port"] = std::stoi(port);
  return entry;
}

class RunCommand final : public Command {
 public:
  explicit RunCommand(CLI::App& parent)
      : app_(
            parent.add_subcommand("run", "Run a session and write maps, measures and a manifest")) {
    app_->add_option("session", session_file_, "Session file (YAML)")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("-o,--out", out_dir_, "Output folder (default: out/<session name>)");
    app_->add_option("--seed", seed_, "Override session.seed");
    app_->add_option("--plugin-path", plugin_paths_,
                     "Extra plugin folder (searched first; repeatable)");
    app_->add_option("-s,--set", overrides_,
                     "Override a value: key.path=value (repeatable), e.g. session.end.cycles=5");
    app_->add_flag("--strict", strict_,
                   "Turn recoverable input problems (bad log lines) into errors");
    app_->add_flag("--save-cycles", save_cycles_,
                   "Also write every local and fused grid of every cycle");
    app_->add_flag("--realtime", realtime_,
                   "Pace the run by its own clock (a replay at the log's speed); default: as fast "
                   "as possible");
    app_->add_option("--live", live_,
                     "Serve a live view for Foxglove on [HOST:]PORT (a 'foxglove' sink named "
                     "'live'; HOST defaults to 127.0.0.1, PORT 0 picks a free one)");
    app_->add_option(
            "--threads", threads_,
            "Threads for the cycle's independent parts (the logical sensors' updates, each "
            "input's shift to the current pose, each fusion algorithm, each map's paste and "
            "growth, the measures, bands of the paste plan and of the observed mask) and for "
            "writing the outputs; 0 = one per core this process may use. The results are the "
            "same for any number")
        ->default_val(0)
        ->check(CLI::NonNegativeNumber);
    app_->add_flag("--json", json_, "Print the result as JSON (progress and errors on stderr)");
    app_->add_flag("--force", force_,
                   "Replace the output folder even if it is not empty and holds no GridFuse run");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    std::vector<std::pair<YAML::Node, std::string>> sinks;
    if (live_) sinks.emplace_back(liveSink(*live_), "--live " + *live_);
    SessionConfig cfg = loadSession(session_file_, overrides_, sinks);
    if (seed_) cfg.seed = *seed_;
    PluginRegistry registry(searchPath(plugin_paths_, &cfg).resolve());
    Session session(cfg, registry, strict_);
    const fs::path out = out_dir_.empty() ? fs::path("out") / cfg.name : fs::path(out_dir_);
    const auto dir = openOutput(out, "run", force_);
    if (save_cycles_) session.addObserver(cycleWriter(dir->staging(), session.sensorNames()));
    RunOptions options;
    options.progress = !json_;
    options.realtime = realtime_;
    options.threads = threads_;
    RunResult r = session.run(options);
    report::writeSessionOutputs(session, r, dir->staging(), threads_);
    dir->commit();
    for (const std::string& why : session.sinkFailures()) std::cerr << "warning: " << why << "\n";
    if (json_) {
      return emit({{"session", cfg.name},
                   {"status", "ok"},
                   {"cycles", r.cycles},
                   {"distance_cm", r.distance_cm},
                   {"end_reason", r.end_reason},
                   {"wall_s", r.wall_s + r.output_s},
                   {"skipped_lines", r.skipped_lines},
                   {"out", out.string()},
                   {"manifest", (out / "manifest.json").string()}},
                  true);
    }
    std::cout << "session " << cfg.name << ": " << r.cycles << " cycles, "
              << formatDistance(r.distance_cm) << ", ended by " << r.end_reason << ", "
              << formatDuration(r.wall_s + r.output_s) << "\n"
              << "maps:     " << (out / "global").string() << "/\n"
              << "sensors:  " << (out / "ls").string() << "/\n"
              << "measures: " << (out / "measures").string() << "/\n"
              << "summary:  " << (out / "summary.md").string() << "\n"
              << "manifest: " << (out / "manifest.json").string() << "\n";
    if (r.skipped_lines) std::cout << "skipped input lines: " << r.skipped_lines << "\n";
    return kOk;
  }

 private:
  CLI::App* app_;
  std::string session_file_, out_dir_;
  std::vector<std::string> plugin_paths_, overrides_;
  std::optional<std::uint64_t> seed_;
  std::optional<std::string> live_;
  int threads_ = 0;
  bool strict_ = false, save_cycles_ = false, realtime_ = false, force_ = false, json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeRunCommand(CLI::App& parent) {
  return std::make_unique<RunCommand>(parent);
}

}  // namespace gridfuse::cli
