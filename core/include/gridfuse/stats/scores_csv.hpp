#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Scores of treatments (columns) in blocks (rows), as the statistics subcommands read them.
struct ScoresTable {
  std::vector<std::string> treatments;      ///< header names
  std::vector<std::vector<double>> blocks;  ///< one row of scores per block
};

/// Reads a scores CSV: a header of treatment names (CSV quotes removed), then one row of finite
/// numbers per block (blank lines ignored). @throws DataError naming `file:line` for a missing
/// header, an empty or repeated name, a field that is not a finite number, a row of the wrong
/// length, or no rows at all.
GRIDFUSE_API ScoresTable readScoresCsv(const std::filesystem::path& file);

}  // namespace gridfuse
