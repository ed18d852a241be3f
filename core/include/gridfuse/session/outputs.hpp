#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/session/task_pool.hpp"

namespace gridfuse {

/// Writes a finished session's data files into `out`, each atomically, as the session's
/// `outputs.formats` select: the decision maps `global/<fusion>.csv` and `ls/<sensor>.csv`
/// (evidence grids) with their trinary map_server pairs (`.pgm` + `.yaml`), every written layer
/// as `global/<fusion>.<layer>.csv` (probability layers also as `scale` map_server pairs),
/// `measures/<fusion>.csv` and, with an evaluation world, `truth.csv`. With a `pool`, the files
/// are encoded and written on its threads (the same bytes).
/// @throws Error on I/O failure (the first failed file's, in the order above).
GRIDFUSE_API void writeSessionData(const Session& session, const std::filesystem::path& out,
                                   TaskPool* pool = nullptr);
/// What `writeSessionData` runs: a job per file, in the order above, for a caller that runs them
/// in one batch with jobs of its own. They refer to `session` and `out`, which must outlive them.
GRIDFUSE_API std::vector<std::function<void()>> sessionDataJobs(const Session& session,
                                                                const std::filesystem::path& out);

/// A layer's values as the probability or fraction they stand for (log-odds are converted).
GRIDFUSE_API WeightGrid layerProbability(const Layer& layer);
/// The file-name part of a written layer: `probability` for log-odds layers, else its name.
GRIDFUSE_API std::string layerFileName(const Layer& layer);

/// Writes `manifest.json` (atomically): call last, after every other file.
GRIDFUSE_API void writeManifest(const Session& session, const RunResult& result,
                                const std::filesystem::path& out);

/// An observer (`Session::addObserver`) that writes every cycle's local grids and fused grids as
/// `cycles/NNNN/ls_<sensor>.csv` and `cycles/NNNN/fused_<fusion>.csv` under `out`.
GRIDFUSE_API std::function<void(const CycleView&)> cycleWriter(
    std::filesystem::path out, std::vector<std::string> sensor_names);

/// `measures/<fusion>.csv`: per cycle and sensor the Type I rates, UM, Type II and what the
/// algorithm reported (weight and named values).
GRIDFUSE_API std::string measuresCsv(const std::vector<MeasureRow>& rows,
                                     const std::vector<std::string>& sensors);

}  // namespace gridfuse
