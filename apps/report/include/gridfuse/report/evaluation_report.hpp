#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "gridfuse/eval/analysis.hpp"

namespace gridfuse::report {

/// report.md of an evaluation: verdict, design table, multiple-comparison tables per measure,
/// sign test, the overlap and repetitions checks, and the first repetition's maps and weight
/// plots (linked as `maps/…png` and `plots/…svg`).
[[nodiscard]] std::string evaluationMarkdown(const Design& design, const EvaluationRuns& runs,
                                             const Analysis& analysis);

/// Writes the report of an evaluation into `out`: `maps/` (the truth map and the first
/// repetition's global maps), `plots/` (what the adaptive algorithms trusted per sensor),
/// report.md and report.html (self-contained: pictures inline).
void writeEvaluationReport(const Design& design, const EvaluationRuns& runs,
                           const Analysis& analysis, const std::filesystem::path& out);

/// Every output of an analysed evaluation into `out`: measures.csv, results.sqlite, the report,
/// and stats.json last (what `gridfuse evaluate` writes, whichever executor ran the sessions).
void writeEvaluationOutputs(const Design& design, const EvaluationRuns& runs,
                            const Analysis& analysis, const std::filesystem::path& out);

}  // namespace gridfuse::report
