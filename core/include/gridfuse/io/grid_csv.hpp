#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Writes one line per row (X cell), comma-separated integers per column (Y cell).
GRIDFUSE_API void writeCsv(std::ostream& out, const Grid& grid);
/// Reads a CSV grid written by `writeCsv` (any integers; blank lines ignored).
/// @throws DataError naming `source:line` for ragged rows or non-integer fields.
GRIDFUSE_API Grid::Array readCsvArray(std::istream& in, const std::string& source);
/// Reads a CSV grid file.
/// @throws DataError if the file cannot be opened or is malformed.
GRIDFUSE_API Grid::Array readCsvFile(const std::filesystem::path& path);

/// The grid as CSV text (`writeCsv`).
GRIDFUSE_API std::string gridCsv(const Grid& grid);
/// A real-valued layer as CSV text: one line per row, the shortest decimal that reads back as
/// the same float per cell.
GRIDFUSE_API std::string weightCsv(const WeightGrid& grid);

/// Writes `gridCsv(grid)` to `path` as writeFileAtomic does, in pieces: the text is never whole
/// in memory. @throws Error as writeFileAtomic.
GRIDFUSE_API void writeGridCsvFile(const std::filesystem::path& path, const Grid& grid);
/// Writes `weightCsv(grid)` to `path` likewise.
GRIDFUSE_API void writeWeightCsvFile(const std::filesystem::path& path, const WeightGrid& grid);

}  // namespace gridfuse
