#pragma once

#include <filesystem>
#include <string>

#include "gridfuse/session/session.hpp"

namespace gridfuse::report {

/// summary.md of a finished run: cycles, distance, end reason and, with an evaluation world, the
/// map-quality measures of every global map against the truth map, with links to the pictures.
[[nodiscard]] std::string sessionSummary(const Session& session, const RunResult& result);

/// Every output of a finished run, each file atomically and manifest.json last: the data files
/// (`writeSessionData`), the pictures (`global/<fusion>.png` and `ls/<sensor>.png` when `png` is
/// among the session's formats, `truth.png` with an evaluation world), summary.md and the manifest,
/// the files encoded on `threads` threads (0: one per core; the same bytes). Sets
/// `result.output_s`.
void writeSessionOutputs(const Session& session, RunResult& result,
                         const std::filesystem::path& out, int threads = 1);

}  // namespace gridfuse::report
