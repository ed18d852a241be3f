#include "gridfuse/stats/scores_csv.hpp"

#include <fstream>
#include <sstream>

#include "gridfuse/error.hpp"

namespace gridfuse {

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    if (!f.empty() && f.back() == '\r') f.pop_back();
    out.push_back(f);
  }
  return out;
}

}  // namespace

ScoresTable readScoresCsv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw DataError(file + ": cannot open file");
  std::string line;
  if (!std::getline(in, line))
    throw DataError(file + ":1: empty file (expected a header of algorithm names)");
  ScoresTable t;
  t.treatments = splitCsvLine(line);
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    for (const std::string& f : splitCsvLine(line)) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(f, &used));
        if (used != f.size()) throw std::invalid_argument(f);
      } catch (const std::exception&) {
        throw DataError(file + ":" + std::to_string(n) + ": '" + f + "' is not a number");
      }
    }
    if (row.size() != t.treatments.size()) {
      throw DataError(file + ":" + std::to_string(n) + ": expected " +
                      std::to_string(t.treatments.size()) + " scores like the header, found " +
                      std::to_string(row.size()));
    }
    t.blocks.push_back(std::move(row));
  }
  return t;
}

}  // namespace gridfuse
