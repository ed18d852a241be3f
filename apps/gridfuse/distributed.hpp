#pragma once

// `gridfuse evaluate --executor slurm`: a design's sessions as a Slurm job array, resumable, merged
// into the same files as a local run.

#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/eval/analysis.hpp"
#include "gridfuse/eval/design.hpp"
#include "gridfuse/eval/runner.hpp"

namespace gridfuse::cli {

/// What `evaluate` was asked for (the design and the options that decide its sessions).
struct EvaluationRequest {
  std::filesystem::path design;
  std::vector<std::string> overrides;
  EvaluateOptions options;
};

/// How to submit.
struct SlurmOptions {
  std::filesystem::path out;
  bool resume = false;
  bool force = false;
  bool wait = true;
  std::string slurm_args;     ///< extra sbatch options, split like a shell
  int sessions_per_task = 0;  ///< 0: as many as keep the array within 1000 tasks
};

/// Plans the design into `out/slurm/`, submits the sessions without results as one job array,
/// waits (unless `!wait`) and merges. Returns the exit code.
int evaluateOnSlurm(const EvaluationRequest& request, const SlurmOptions& slurm);

/// One array task: the sessions `task` of submission `submission` of the evaluation in `dir`,
/// each outcome written atomically to `dir/slurm/results/`. Returns the exit code.
int evaluateTask(const std::filesystem::path& dir, int submission, int task);

/// The sessions of a design, one line each (`gridfuse evaluate --plan`).
std::string planText(const Design& design, const EvaluationRuns& plan);

}  // namespace gridfuse::cli
