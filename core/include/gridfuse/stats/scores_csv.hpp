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

/// Reads a scores CSV: a header of treatment names, then one row of numbers per block (blank
/// lines ignored). @throws DataError naming `file:line` for a missing header, a field that is not
/// a number or a row of the wrong length.
GRIDFUSE_API ScoresTable readScoresCsv(const std::filesystem::path& file);

}  // namespace gridfuse
