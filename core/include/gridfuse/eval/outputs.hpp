#pragma once

#include <filesystem>
#include <string>

#include "gridfuse/eval/analysis.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// measures.csv: one row per experiment, repetition and algorithm with OO, EE, OE, EO (and, in a
/// held-out design, the held-out measures and scored_cells).
GRIDFUSE_API std::string evaluationMeasuresCsv(const Design& design, const EvaluationRuns& runs);

/// sensor_measures.csv of a held-out design: the same columns for every logical sensor's own
/// global map, one row per experiment, repetition and sensor the experiment has.
GRIDFUSE_API std::string sensorMeasuresCsv(const Design& design, const EvaluationRuns& runs);

/// stats.json: the design's settings and every result of `analysis`.
GRIDFUSE_API std::string statsJson(const Design& design, const EvaluationRuns& runs,
                                   const Analysis& analysis);

/// The scores of an evaluation read back from a measures.csv (this program's, or anyone's in the
/// same layout, such as a published table): every run's OO, EE, OE and EO, no maps. The design's
/// experiments present in the file are taken in design order; every one needs the same
/// repetitions 0…R−1 for every algorithm of the design.
/// @throws DataError naming `file:line` for malformed rows, unknown names or missing scores.
GRIDFUSE_API EvaluationRuns readEvaluationMeasures(const Design& design,
                                                   const std::filesystem::path& csv);

/// Writes measures.csv (and a held-out design's sensor_measures.csv) into `out` (atomically).
GRIDFUSE_API void writeEvaluationData(const Design& design, const EvaluationRuns& runs,
                                      const std::filesystem::path& out);
/// Writes stats.json into `out` (atomically): call last, after every other file.
GRIDFUSE_API void writeStats(const Design& design, const EvaluationRuns& runs,
                             const Analysis& analysis, const std::filesystem::path& out);

}  // namespace gridfuse
