#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gridfuse/eval/design.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/stats/stats.hpp"

namespace gridfuse {

/// How to run a design.
struct EvaluateOptions {
  int jobs = 0;  ///< worker threads; 0 = one per core this process may use (`TaskPool::allCores`)
  std::vector<std::string> experiments;             ///< names to run; empty = all
  int repetitions = 0;                              ///< 0 = the design's
  std::vector<std::filesystem::path> plugin_paths;  ///< searched before the default folders
  bool progress = false;                            ///< progress line on stderr (terminals only)
};

/// What one session of a design left behind for the analysis and the report.
/// Side of the square blocks of reference cells the paired bootstrap resamples.
inline constexpr int kBootstrapBlockCells = 10;

struct RunOutcome {
  std::vector<MapQuality> quality;                // per design algorithm
  std::vector<std::vector<std::uint8_t>> ls_bin;  // per logical sensor: binarised evaluation window
  // Kept for the first repetition only (pictures and plots).
  std::vector<Grid> fused, sensors;
  std::vector<std::vector<MeasureRow>> rows;
  std::vector<Pose2D> path;  // the robot pose per cycle
  // Held-out designs, first repetition: per algorithm × measure of kPerCellMeasures
  // (`blocks[a · 4 + m]`), the sums of the per-cell values over each block of 10 × 10 reference
  // cells (BlockSum::a; b unused), for the paired block bootstrap.
  std::vector<std::vector<BlockSum>> blocks;
  // Held-out designs: each logical sensor's own global map scored like the fused maps (per
  // `EvaluationRuns::sensors`; a sensor the experiment lacks has no scored cells).
  std::vector<MapQuality> sensor_quality;
  int cycles = 0;
};

/// Every session of a design, run: experiment e, repetition r is `runs[e · repetitions + r]`.
struct EvaluationRuns {
  std::vector<const Experiment*> experiments;  ///< the experiments run, design order
  int repetitions = 0;
  /// The logical sensors of every experiment's sessions, in order (an experiment that splits a
  /// sensor into fewer parts lacks some).
  std::vector<std::string> sensors;
  /// What every map is scored against: the world's truth map, or in a held-out design the
  /// reference from the withheld scans (1 occupied, kFree free, kUnknown not scored).
  Grid truth{GridGeometry(1, 1, 1.0, {0.0, 0.0})};
  std::shared_ptr<const LogPlan> log;  ///< held-out designs: the scans shared by every session
  std::vector<RunOutcome> runs;
  double wall_s = 0;

  [[nodiscard]] const RunOutcome& at(std::size_t experiment, int repetition) const {
    return runs[experiment * static_cast<std::size_t>(repetitions) +
                static_cast<std::size_t>(repetition)];
  }
};

/// The sessions of `design` under `options`, not run: the experiments selected, the repetitions,
/// the sensors and the truth map, and `runs` sized (session k is experiment k / repetitions,
/// repetition k % repetitions) with empty outcomes.
/// @throws ConfigError (unknown experiment names, fewer than 2 repetitions).
GRIDFUSE_API EvaluationRuns planDesign(const Design& design, const EvaluateOptions& options);

/// Runs the sessions `sessions` (indices into `plan.runs`) of a planned design on
/// `options.jobs` threads and stores their outcomes in `plan.runs`; `finished(k)` is called after
/// session k, one call at a time. Each outcome depends only on the design and k.
/// @throws whatever a session throws (the first error; the other workers stop).
GRIDFUSE_API void runSessions(const Design& design, const EvaluateOptions& options,
                              EvaluationRuns& plan, const std::vector<std::size_t>& sessions,
                              const std::function<void(std::size_t)>& finished = {});

/// Runs every (experiment, repetition) session of `design` on a pool of `options.jobs` threads
/// and scores every algorithm's global map against the truth map. Results do not depend on the
/// number of jobs.
/// @throws ConfigError (unknown experiment names, fewer than 2 repetitions) and whatever a
/// session throws.
GRIDFUSE_API EvaluationRuns runDesign(const Design& design, const EvaluateOptions& options);

}  // namespace gridfuse
