#include "gridfuse/io/grid_csv.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string_view>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"

namespace gridfuse {

namespace {

// The rows of `grid` as CSV lines, handed to `take(begin, end)` in pieces of about 1 MiB;
// `format(value, at)` writes a value of at most `max_chars` characters at `at` and returns its
// end. The rows are formatted into one buffer kept for the whole grid, so a piece is still in
// the cache when it is copied on.
template <typename T, typename Format, typename Take>
void csvPieces(const BasicGrid<T>& grid, std::size_t max_chars, Format&& format, Take&& take) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  const auto cols = static_cast<std::size_t>(grid.cols());
  std::vector<char> buffer(kPiece + cols * (max_chars + 1) + 1);
  char* const begin = buffer.data();
  char* p = begin;
  for (int i = 0; i < grid.rows(); ++i) {
    const T* const row = grid.data().data() + static_cast<long>(i) * grid.cols();
    for (std::size_t j = 0; j < cols; ++j) {
      if (j != 0) *p++ = ',';
      p = format(row[j], p);
    }
    *p++ = '\n';
    if (static_cast<std::size_t>(p - begin) >= kPiece) {
      take(begin, p);
      p = begin;
    }
  }
  if (p != begin) take(begin, p);
}

// The whole text, in one string.
template <typename T, typename Format>
std::string csvText(const BasicGrid<T>& grid, std::size_t max_chars, Format&& format) {
  std::string out;
  csvPieces(grid, max_chars, format, [&](const char* b, const char* e) { out.append(b, e); });
  return out;
}

// The text written to `path` piece by piece (never whole in memory), as writeFileAtomic does.
template <typename T, typename Format>
void csvFile(const std::filesystem::path& path, const BasicGrid<T>& grid, std::size_t max_chars,
             Format&& format) {
  AtomicFileWriter out(path);
  csvPieces(grid, max_chars, format, [&](const char* b, const char* e) {
    out.write(std::string_view(b, static_cast<std::size_t>(e - b)));
  });
  out.commit();
}

constexpr std::size_t kMaxCountChars = 11;  // -2147483648

char* formatCount(std::int32_t v, char* at) {
  return std::to_chars(at, at + kMaxCountChars, v).ptr;
}

// The shortest text that reads back as the same float; a map holds few distinct values (most
// cells keep the neutral one), so the text of the last value met is kept and copied.
constexpr std::size_t kMaxWeightChars = 16;  // -1.17549435e-38 is 15

class WeightFormat {
 public:
  char* operator()(float v, char* at) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    if (last_len_ == 0 || bits != last_bits_) {
      last_len_ =
          static_cast<std::size_t>(std::to_chars(last_, last_ + kMaxWeightChars, v).ptr - last_);
      last_bits_ = bits;
    }
    std::memcpy(at, last_, kMaxWeightChars);  // fixed length: one copy, the rest overwritten later
    return at + last_len_;
  }

 private:
  std::uint32_t last_bits_ = 0;
  char last_[kMaxWeightChars] = {};
  std::size_t last_len_ = 0;
};

}  // namespace

void writeCsv(std::ostream& out, const Grid& grid) {
  csvPieces(grid, kMaxCountChars, formatCount, [&](const char* b, const char* e) {
    out.write(b, static_cast<std::streamsize>(e - b));
  });
}

std::string weightCsv(const WeightGrid& grid) {
  return csvText(grid, kMaxWeightChars, WeightFormat());
}

void writeWeightCsvFile(const std::filesystem::path& path, const WeightGrid& grid) {
  csvFile(path, grid, kMaxWeightChars, WeightFormat());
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

std::string gridCsv(const Grid& grid) { return csvText(grid, kMaxCountChars, formatCount); }

void writeGridCsvFile(const std::filesystem::path& path, const Grid& grid) {
  csvFile(path, grid, kMaxCountChars, formatCount);
}

}  // namespace gridfuse
