#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/eval/design.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// How to run a design.
struct EvaluateOptions {
  std::filesystem::path out_dir;
  int jobs = 0;                                     ///< worker threads; 0 = all cores
  std::vector<std::string> experiments;             ///< names to run; empty = all
  int repetitions = 0;                              ///< 0 = the design's
  std::vector<std::filesystem::path> plugin_paths;  ///< searched before the default folders
  bool progress = false;                            ///< progress line on stderr (terminals only)
};

/// Summary of an evaluation (everything else is in `stats.json` and the reports).
struct EvaluateResult {
  int sessions = 0;
  double wall_s = 0;
  std::string verdict;
};

/// Runs every (experiment, repetition) session of `design` in parallel, scores every algorithm's
/// global map against the truth map (SPEC 8), applies SPEC 9.2–9.4, and writes `measures.csv`,
/// `stats.json`, `report.md`, `report.html` and `maps/` to `options.out_dir` (atomically; a
/// manifest-like `stats.json` is written last). Results are identical for any number of jobs.
/// @throws ConfigError / PluginLoadError / PluginError like a session.
GRIDFUSE_API EvaluateResult evaluate(const Design& design, const EvaluateOptions& options);

}  // namespace gridfuse
