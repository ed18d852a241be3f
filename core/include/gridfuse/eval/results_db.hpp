#pragma once

#include <filesystem>
#include <vector>

#include "gridfuse/eval/design.hpp"
#include "gridfuse/eval/runner.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// Writes `results.sqlite` (atomically) for an evaluated design, in the shape of OMPL's benchmark
/// database: `designs` (one row: name, file, version, repetitions, seed, measures), `algorithms`
/// (name, plugin, parameters as JSON), `sessions` (experiment, repetition, seed, cycles, the
/// environment, and one `sensor_<NAME>` column per logical sensor with its condition: the
/// design's factors) and `results` (one row per session × algorithm × measure: `value`), plus
/// the view `results_flat` that joins them.
/// @throws Error on SQLite failures.
GRIDFUSE_API void writeResultsDatabase(const Design& design, const EvaluationRuns& runs,
                                       const std::filesystem::path& file);

/// Writes into `target` (atomically) the rows of every `sources` database, ids renumbered, the
/// union of their factor columns (a design without a sensor leaves its column NULL). Returns the
/// number of designs merged. @throws Error naming a file that is not a results database.
GRIDFUSE_API int mergeResultsDatabases(const std::vector<std::filesystem::path>& sources,
                                       const std::filesystem::path& target);

}  // namespace gridfuse
