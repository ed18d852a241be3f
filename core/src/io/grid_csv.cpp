#include "gridfuse/io/grid_csv.hpp"

#include <charconv>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"

namespace gridfuse {

void writeCsv(std::ostream& out, const Grid& grid) {
  std::string line;
  char buf[16];
  for (int i = 0; i < grid.rows(); ++i) {
    line.clear();
    for (int j = 0; j < grid.cols(); ++j) {
      if (j) line.push_back(',');
      const auto res = std::to_chars(buf, buf + sizeof buf, grid(i, j));
      line.append(buf, res.ptr);
    }
    line.push_back('\n');
    out << line;
  }
}

std::string weightCsv(const WeightGrid& grid) {
  std::string out;
  char buf[32];
  for (int i = 0; i < grid.rows(); ++i) {
    for (int j = 0; j < grid.cols(); ++j) {
      if (j) out.push_back(',');
      const auto res = std::to_chars(buf, buf + sizeof buf, grid(i, j));
      out.append(buf, res.ptr);
    }
    out.push_back('\n');
  }
  return out;
}

Grid::Array readCsvArray(std::istream& in, const std::string& source) {
  std::vector<std::int32_t> values;
  long cols = -1, rows = 0, line_no = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    long n = 0;
    const char* p = line.data();
    const char* end = p + line.size();
    while (true) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      std::int32_t v = 0;
      const auto res = std::from_chars(p, end, v);
      if (res.ec != std::errc()) {
        throw DataError(source + ":" + std::to_string(line_no) + ": field " +
                        std::to_string(n + 1) + " is not an integer");
      }
      p = res.ptr;
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      values.push_back(v);
      ++n;
      if (p == end) break;
      if (*p != ',') {
        throw DataError(source + ":" + std::to_string(line_no) + ": field " + std::to_string(n) +
                        " is not an integer");
      }
      ++p;
    }
    if (cols < 0) cols = n;
    if (n != cols) {
      throw DataError(source + ":" + std::to_string(line_no) + ": expected " +
                      std::to_string(cols) + " fields like line 1, found " + std::to_string(n));
    }
    ++rows;
  }
  if (rows == 0) throw DataError(source + ": no grid rows");
  Grid::Array a(rows, cols);
  std::copy(values.begin(), values.end(), a.data());
  return a;
}

Grid::Array readCsvFile(const std::filesystem::path& path) {
  std::istringstream in(readWholeFile(path, "grid CSV"));
  return readCsvArray(in, path.string());
}

std::string gridCsv(const Grid& grid) {
  std::ostringstream s;
  writeCsv(s, grid);
  return s.str();
}

}  // namespace gridfuse
