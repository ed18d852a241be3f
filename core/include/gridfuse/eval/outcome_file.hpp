#pragma once

#include <string>
#include <string_view>

#include "gridfuse/eval/runner.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// One session's outcome as bytes, exactly: what a task of a distributed evaluation leaves for
/// the merge (every number bit for bit, so merged results equal a local run's). The layout is
/// this build's (native byte order and sizes), tagged with a format version and a byte-order mark.
GRIDFUSE_API std::string encodeOutcome(const RunOutcome& outcome);

/// The outcome encoded by `encodeOutcome`. `what` names the source in errors.
/// @throws DataError if the bytes are not an outcome of this format, or are cut short.
GRIDFUSE_API RunOutcome decodeOutcome(std::string_view bytes, const std::string& what);

}  // namespace gridfuse
