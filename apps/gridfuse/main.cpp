// gridfuse: command-line front end. Parses arguments and calls the core; no logic of its own.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fstream>

#include "gridfuse/error.hpp"
#include "gridfuse/eval/evaluate.hpp"
#include "gridfuse/eval/stats.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/io/image_io.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/registry/registry.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/world/world.hpp"
#include "new_plugin.hpp"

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

// Prints `fields` as JSON or as "name: value" lines.
int emit(const nlohmann::ordered_json& fields, bool json) {
  if (json) {
    std::cout << fields.dump(2) << "\n";
  } else {
    for (const auto& [k, v] : fields.items())
      std::cout << k << ": " << (v.is_string() ? v.get<std::string>() : v.dump()) << "\n";
  }
  return kOk;
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    if (!f.empty() && f.back() == '\r') f.pop_back();
    out.push_back(f);
  }
  return out;
}

// SCORES.csv: a header of treatment names, then one row of numbers per block.
int friedmanCommand(const std::string& file, bool lower, bool json) {
  std::ifstream in(file);
  if (!in) throw gridfuse::DataError(file + ": cannot open file");
  std::string line;
  if (!std::getline(in, line))
    throw gridfuse::DataError(file + ":1: empty file (expected a header of algorithm names)");
  const std::vector<std::string> names = splitCsvLine(line);
  std::vector<std::vector<double>> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    for (const std::string& f : splitCsvLine(line)) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(f, &used));
        if (used != f.size()) throw std::invalid_argument(f);
      } catch (const std::exception&) {
        throw gridfuse::DataError(file + ":" + std::to_string(n) + ": '" + f + "' is not a number");
      }
    }
    if (row.size() != names.size()) {
      throw gridfuse::DataError(file + ":" + std::to_string(n) + ": expected " +
                                std::to_string(names.size()) + " scores like the header, found " +
                                std::to_string(row.size()));
    }
    rows.push_back(row);
  }
  const gridfuse::FriedmanResult r = gridfuse::friedman(rows, lower);
  nlohmann::ordered_json sums = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < names.size(); ++i) sums[names[i]] = r.rank_sums[i];
  return emit({{"statistic", r.statistic},
               {"p_value", r.p_value},
               {"blocks", r.blocks},
               {"rank_sums", sums}},
              json);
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

  std::string design_file, world_file, map_file, truth_file, scores_file, experiments;
  int jobs = 0, reps = 0, k = 0, n = 0;
  double alpha = 0.05, exp_min = 0, exp_max = 0, rep_min = 0, rep_max = 0;
  long wins = 0, losses = 0;
  bool lower = false, check = false;
  auto* evaluate = app.add_subcommand(
      "evaluate", "Run an experiment design and rank the fusion algorithms (SPEC 7-9)");
  evaluate->add_option("design", design_file, "Design file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--out", out_dir, "Output folder (default: out/<design name>)");
  evaluate->add_option("--jobs", jobs,
                       "Parallel sessions (default: all cores); results do not depend on it");
  evaluate->add_option("--experiments", experiments,
                       "Comma-separated experiment names to run (default: all)");
  evaluate->add_option("--repetitions", reps, "Override the design's repetitions");
  evaluate->add_option("--plugin-path", common.plugin_paths, "Extra plugin folder (repeatable)");
  evaluate->add_flag("--check", check,
                     "Load and validate the design and its base session, run nothing");

  auto* truth = app.add_subcommand("truth", "Rasterise a world's truth map (SPEC 7)");
  truth->add_option("world", world_file, "World file (YAML)")->required()->check(CLI::ExistingFile);
  truth->add_option("--out", out_dir, "Write the truth map as CSV here");
  truth->add_flag("--json", json, "Machine-readable output");

  auto* score =
      app.add_subcommand("score", "Score a map against a truth map (SPEC 8: OO, EE, OE, EO)");
  score->add_option("map", map_file, "Map CSV (any integers; > 0 is occupied)")
      ->required()
      ->check(CLI::ExistingFile);
  score->add_option("--truth", truth_file, "Truth map CSV")->required()->check(CLI::ExistingFile);
  score->add_flag("--json", json, "Machine-readable output");

  auto* stats =
      app.add_subcommand("stats", "Statistics of the evaluation method on your own data (SPEC 9)");
  stats->require_subcommand(1);
  auto* fr =
      stats->add_subcommand("friedman", "Friedman test: rows = blocks, header = treatment names");
  fr->add_option("scores", scores_file, "Scores CSV")->required()->check(CLI::ExistingFile);
  fr->add_flag("--lower-is-better", lower, "Smaller scores rank higher");
  fr->add_flag("--json", json, "Machine-readable output");
  auto* cv = stats->add_subcommand("critical-value",
                                   "Critical rank-sum difference for multiple comparisons");
  cv->add_option("--k", k, "Treatments")->required()->check(CLI::Range(2, 1000));
  cv->add_option("--n", n, "Blocks")->required()->check(CLI::Range(1, 100000));
  cv->add_option("--alpha", alpha, "Significance level")->check(CLI::Range(1e-9, 0.999999));
  cv->add_flag("--json", json, "Machine-readable output");
  auto* st = stats->add_subcommand("sign-test", "Exact two-sided sign test");
  st->add_option("--wins", wins, "Wins")->required()->check(CLI::NonNegativeNumber);
  st->add_option("--losses", losses, "Losses")->required()->check(CLI::NonNegativeNumber);
  st->add_flag("--json", json, "Machine-readable output");
  auto* vo = stats->add_subcommand("volr", "Volume of overlap region (SPEC 9.2)");
  vo->add_option("--exp-min", exp_min, "Smallest non-zero between-experiment difference")
      ->required();
  vo->add_option("--exp-max", exp_max, "Largest between-experiment difference")->required();
  vo->add_option("--rep-min", rep_min, "Smallest non-zero within-experiment difference")
      ->required();
  vo->add_option("--rep-max", rep_max, "Largest within-experiment difference")->required();
  vo->add_flag("--json", json, "Machine-readable output");

  std::string kind, plugin_name, plugin_dir = ".";
  auto* newp = app.add_subcommand(
      "new-plugin", "Write a buildable plugin skeleton (interface, options, test, README, CMake)");
  newp->add_option("--kind", kind, "fusion, logical-sensor or driver")->required();
  newp->add_option("name", plugin_name, "Plugin name: a lower-case C identifier")->required();
  newp->add_option("--dir", plugin_dir, "Parent folder of the new plugin folder (default: .)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }

  try {
    if (plugins->parsed()) return listPlugins(common, json);
    if (newp->parsed()) {
      const fs::path root = gridfuse::app::writePluginSkeleton(kind, plugin_name, plugin_dir);
      std::cout << "wrote " << root.string() << "/ (CMakeLists.txt, src/, test/, README.md)\n"
                << "build: cmake -S " << root.string() << " -B " << (root / "build").string()
                << " -DCMAKE_PREFIX_PATH=<GridFuse install prefix> && cmake --build "
                << (root / "build").string() << "\n";
      return kOk;
    }
    if (truth->parsed()) {
      const gridfuse::Grid t = gridfuse::truthMap(gridfuse::loadWorld(world_file));
      if (!out_dir.empty()) {
        std::ostringstream csv;
        gridfuse::writeCsv(csv, t);
        gridfuse::writeFileAtomic(out_dir, csv.str());
      }
      return emit({{"rows", t.rows()}, {"cols", t.cols()}, {"occupied", (t.data() > 0).count()}},
                  json);
    }
    if (score->parsed()) {
      const gridfuse::MapQuality q =
          gridfuse::mapQuality(gridfuse::readCsvFile(map_file), gridfuse::readCsvFile(truth_file));
      return emit({{"OO", q.oo}, {"EE", q.ee}, {"OE", q.oe}, {"EO", q.eo}}, json);
    }
    if (fr->parsed()) return friedmanCommand(scores_file, lower, json);
    if (cv->parsed()) {
      const gridfuse::CriticalValue c = gridfuse::criticalValue(k, n, alpha);
      return emit({{"value", c.value}, {"achieved_alpha", c.achieved_alpha}, {"method", c.method}},
                  json);
    }
    if (st->parsed())
      return emit(
          {{"wins", wins}, {"losses", losses}, {"p_value", gridfuse::signTestP(wins, losses)}},
          json);
    if (vo->parsed()) {
      const double v = gridfuse::volr(exp_min, exp_max, rep_min, rep_max);
      return emit({{"volr", v}, {"experiments_differ", v < 0}}, json);
    }
    if (evaluate->parsed()) {
      const gridfuse::Design d = gridfuse::loadDesign(design_file);
      gridfuse::EvaluateOptions eo;
      eo.out_dir = out_dir.empty() ? fs::path("out") / d.name : fs::path(out_dir);
      eo.jobs = jobs;
      eo.repetitions = reps;
      eo.progress = true;
      for (const auto& p : common.plugin_paths) eo.plugin_paths.emplace_back(p);
      std::stringstream ss(experiments);
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (!item.empty()) eo.experiments.push_back(item);
      }
      if (check) {
        gridfuse::SearchPath sp{eo.plugin_paths, d.base.plugin_paths};
        gridfuse::PluginRegistry registry(sp.resolve());
        gridfuse::Session session(d.base, registry);
        std::cout << design_file << ": ok (" << d.experiments.size() << " experiments x "
                  << d.repetitions << " repetitions, " << d.algorithms.size() << " algorithms)\n";
        return kOk;
      }
      const gridfuse::EvaluateResult r = gridfuse::evaluate(d, eo);
      std::cout << "design " << d.name << ": " << r.sessions << " sessions in " << r.wall_s
                << " s\n"
                << r.verdict << "\n"
                << "report:   " << (eo.out_dir / "report.md").string() << " and report.html\n"
                << "stats:    " << (eo.out_dir / "stats.json").string() << "\n"
                << "measures: " << (eo.out_dir / "measures.csv").string() << "\n";
      return kOk;
    }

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
