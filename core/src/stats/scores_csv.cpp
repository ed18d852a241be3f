#include "gridfuse/stats/scores_csv.hpp"

#include <cmath>
#include <sstream>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"

namespace gridfuse {

namespace {

// One CSV record: fields split at commas outside double quotes; quotes removed ("" is a quote).
std::vector<std::string> splitCsvLine(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

}  // namespace

ScoresTable readScoresCsv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(readWholeFile(path, "scores CSV"));
  std::string line;
  if (!std::getline(in, line))
    throw DataError(file + ":1: empty file (expected a header of algorithm names)");
  ScoresTable t;
  t.treatments = splitCsvLine(line);
  for (std::size_t i = 0; i < t.treatments.size(); ++i) {
    if (t.treatments[i].empty()) {
      throw DataError(file + ":1: column " + std::to_string(i + 1) + " has no name");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (t.treatments[j] == t.treatments[i]) {
        throw DataError(file + ":1: column name '" + t.treatments[i] + "' appears twice");
      }
    }
  }
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    for (const std::string& f : splitCsvLine(line)) {
      double v = 0;
      try {
        std::size_t used = 0;
        v = std::stod(f, &used);
        if (used != f.size()) throw std::invalid_argument(f);
      } catch (const std::exception&) {
        throw DataError(file + ":" + std::to_string(n) + ": '" + f + "' is not a number");
      }
      if (!std::isfinite(v)) {
        throw DataError(file + ":" + std::to_string(n) + ": '" + f + "' is not a finite number");
      }
      row.push_back(v);
    }
    if (row.size() != t.treatments.size()) {
      throw DataError(file + ":" + std::to_string(n) + ": expected " +
                      std::to_string(t.treatments.size()) + " scores like the header, found " +
                      std::to_string(row.size()));
    }
    t.blocks.push_back(std::move(row));
  }
  if (t.blocks.empty()) throw DataError(file + ": no rows of scores below the header");
  return t;
}

}  // namespace gridfuse
