#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>
#include <sstream>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/format.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/map_server.hpp"

namespace gridfuse {
namespace {

TEST(Pgm, MapServerOrientationAndTrinaryValues) {
  Grid g(GridGeometry(3, 2, 5, {0, -5}), kUnknown);
  g(2, 1) = 4;      // far forward, left column → top-right pixel
  g(0, 1) = kFree;  // top-left pixel
  const std::string pgm = encodeMapPgm(g);
  EXPECT_EQ(pgm.substr(0, 11), "P5\n3 2\n255\n");
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 2]), kPgmOccupied);
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 0]), kPgmFree);
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 1]), kPgmUnknown);
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 3]), kPgmUnknown);
  EXPECT_EQ(mapServerYaml(g.geometry(), "m.pgm"),
            "image: m.pgm\nresolution: 0.05\norigin: [0, -0.05, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
}

TEST(Pgm, LargeMapsAreTransposedCellForCell) {
  // Sizes that are not multiples of the encoder's 16 × 16 blocks and 64 × 64 tiles, counts, free
  // and unknown cells and values no map holds: every pixel (x, y) shows cell (x, cols − 1 − y).
  const std::int32_t values[] = {2, kFree, kUnknown, 1000, -7, kFree, kUnknown};
  for (const auto& [rows, cols] : {std::pair{131, 70}, std::pair{64, 129}, std::pair{1, 200},
                                   std::pair{16, 16}, std::pair{200, 1}}) {
    Grid g(GridGeometry(rows, cols, 5, {0, 0}));
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) g(i, j) = values[(i * 7 + j * 3) % 7];
    const std::string pgm = encodeMapPgm(g);
    const std::size_t header = pgm.size() - static_cast<std::size_t>(rows) * cols;
    for (int y = 0; y < cols; ++y)
      for (int x = 0; x < rows; ++x) {
        const std::int32_t v = g(x, cols - 1 - y);
        const int want = v > 0 ? kPgmOccupied : (v == kFree ? kPgmFree : kPgmUnknown);
        ASSERT_EQ(static_cast<std::uint8_t>(pgm[header + static_cast<std::size_t>(y) * rows + x]),
                  want)
            << rows << " x " << cols << " at " << x << ", " << y;
      }
  }
}

TEST(Pgm, ProbabilityShadesRoundHalvesAwayFromZero) {
  // 255 (1 − p) rounded half away from zero, as std::lround does, on values next to every
  // half-way point, both ends, out-of-range values and NaN (which std::lround maps to 0 here).
  std::vector<float> ps{0.0f,
                        1.0f,
                        -1.0f,
                        2.0f,
                        0.5f,
                        std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity(),
                        1e-30f};
  for (int k = 0; k <= 255; ++k) {
    const auto p = static_cast<float>(1.0 - (k + 0.5) / 255.0);
    ps.insert(ps.end(), {p, std::nextafter(p, 0.0f), std::nextafter(p, 1.0f)});
  }
  // In one column (cell by cell) and in 40 columns (16 × 16 blocks, a NaN among them).
  for (const int cols : {1, 40}) {
    const int rows = static_cast<int>(ps.size() + cols - 1) / cols;
    WeightGrid w(GridGeometry(rows, cols, 5, {0, 0}), 0.25f);
    for (std::size_t i = 0; i < ps.size(); ++i)
      w.data().data()[i] = ps[i];  // row-major: cell (i / cols, i % cols)
    const std::string pgm = encodeProbabilityPgm(w);
    const std::size_t header = pgm.size() - static_cast<std::size_t>(rows) * cols;
    for (int x = 0; x < rows; ++x)
      for (int c = 0; c < cols; ++c) {
        const float q = w(x, c);
        const double p = std::clamp(static_cast<double>(q), 0.0, 1.0);
        const auto want =
            static_cast<std::uint8_t>(static_cast<int>(std::lround(255.0 * (1.0 - p))));
        EXPECT_EQ(static_cast<std::uint8_t>(
                      pgm[header + static_cast<std::size_t>(cols - 1 - c) * rows + x]),
                  want)
            << "p = " << q << ", " << cols << " columns";
      }
  }
}

class MapServerRead : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gridfuse_map_server_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    writeFileAtomic(dir_ / name, text);
    return dir_ / name;
  }
  // A 4 × 1 map (one picture row) with the given pixel values, the YAML with `extra` keys.
  std::filesystem::path map(const std::string& pixels, const std::string& extra) {
    write("m.pgm", "P5\n# a comment\n4 1\n255\n" + pixels);
    return write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\n" + extra);
  }
  std::filesystem::path dir_;
};

TEST_F(MapServerRead, TrinaryRoundTripsTheWrittenMap) {
  Grid g(GridGeometry(4, 3, 5, {-20, 10}), kUnknown);
  g(0, 0) = 7;
  g(3, 2) = kFree;
  g(1, 2) = 1;
  g(2, 0) = kFree;
  write("w.pgm", encodeMapPgm(g));
  const Grid back = readMapServer(write("w.yaml", mapServerYaml(g.geometry(), "w.pgm")));
  EXPECT_EQ(back.geometry(), g.geometry());
  Grid expected = g;
  expected(0, 0) = 1;  // counts become "occupied"
  EXPECT_EQ(back, expected);
}

TEST_F(MapServerRead, EveryMode) {
  // p = (255 − v) / 255: 0 → 1 occupied, 254 → 0.004 free, 205 → 0.196 (not < 0.196) unknown,
  // 100 → 0.61 unknown.
  const std::string px{'\x00', '\xfe', '\xcd', '\x64'};
  const Grid t = readMapServer(map(px, "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  EXPECT_EQ(t.geometry(), GridGeometry(4, 1, 10, {-100, 200}));
  EXPECT_EQ(t, (Grid(t.geometry(), Grid::Array{{1}, {kFree}, {kUnknown}, {kUnknown}})));
  // scale reads the same classes (a decision grid has no in-between).
  EXPECT_EQ(readMapServer(map(px, "mode: scale\n")), t);
  // negate: p = v / 255 → 0 free, 254 occupied, 205 (0.80) occupied, 100 (0.39) unknown.
  const auto grid = [&](Grid::Array a) { return Grid(t.geometry(), std::move(a)); };
  EXPECT_EQ(readMapServer(map(px, "negate: 1\n")), grid({{kFree}, {1}, {1}, {kUnknown}}));
  // raw: occupancy in percent; 0 free, 254 and 205 (> 100) unknown, 100 occupied.
  EXPECT_EQ(readMapServer(map(px, "mode: raw\n")), grid({{kFree}, {kUnknown}, {kUnknown}, {1}}));
  // Thresholds are the YAML's: with free_thresh 0.7, 100 (0.61) is free.
  EXPECT_EQ(readMapServer(map(px, "occupied_thresh: 0.9\nfree_thresh: 0.7\n"))(3, 0), kFree);
}

TEST_F(MapServerRead, ErrorsNameTheFileAndKey) {
  const auto msg = [](const std::filesystem::path& p) {
    try {
      (void)readMapServer(p);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      msg(map("\x00\x00\x00\x00", "mode: bayes\n")),
      (dir_ / "m.yaml").string() + ": mode: expected 'trinary', 'scale' or 'raw', got 'bayes'");
  write("m.yaml", "image: m.pgm\norigin: [0, 0, 0]\n");
  EXPECT_EQ(msg(dir_ / "m.yaml"),
            (dir_ / "m.yaml").string() + ": resolution: missing (a map_server map needs it)");
  write("m.pgm", "P5\n4 1\n255\n\x01\x01");
  write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(msg(dir_ / "m.yaml"),
            (dir_ / "m.pgm").string() + ": truncated: 4 pixels expected, the file holds 2");
}

TEST(AtomicWrite, LeavesOnlyTheFinalFile) {
  const auto dir = std::filesystem::temp_directory_path() / "gridfuse_atomic_test";
  std::filesystem::remove_all(dir);
  writeFileAtomic(dir / "sub" / "a.txt", "hello");
  std::ifstream in(dir / "sub" / "a.txt");
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "hello");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "sub"))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(ReadWholeFile, RegularFilesPipesAndFilesOfUnknownSize) {
  const auto dir = std::filesystem::temp_directory_path() / "gridfuse_read_whole_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // More than one read chunk, every byte value, no trailing newline.
  std::string bytes;
  for (int i = 0; i < 300000; ++i) bytes += static_cast<char>((i * 31 + i / 256) % 256);
  writeFileAtomic(dir / "big.bin", bytes);
  EXPECT_EQ(readWholeFile(dir / "big.bin"), bytes);
  writeFileAtomic(dir / "empty.txt", "");
  EXPECT_EQ(readWholeFile(dir / "empty.txt"), "");
  // A pipe has no size: read to its end.
  const auto fifo = dir / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << bytes; });
  EXPECT_EQ(readWholeFile(fifo), bytes);
  writer.join();
  // A file the system reports as empty while it has text.
  EXPECT_NE(readWholeFile("/proc/self/status").find("Name:"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Csv, RoundTripAndLayout) {
  Grid g(GridGeometry(2, 3, 5, {0, 0}));
  g.data() << 0, 12, -3, 4, 5, 600;
  std::ostringstream out;
  writeCsv(out, g);
  EXPECT_EQ(out.str(), "0,12,-3\n4,5,600\n");
  std::istringstream in(out.str());
  EXPECT_TRUE((readCsvArray(in, "x.csv") == g.data()).all());
}

TEST(Csv, WeightsAreTheShortestTextOfEachValue) {
  // Runs of one value, values that compare equal but print differently (0 and -0), the longest
  // texts a float has, NaN and infinities: every field is what to_chars writes for its value.
  WeightGrid w(GridGeometry(3, 5, 5, {0, 0}), 0.5f);
  w(0, 1) = -0.0f, w(0, 2) = 0.0f, w(0, 3) = -1.17549435e-38f, w(0, 4) = 0.1f;
  w(1, 0) = std::numeric_limits<float>::quiet_NaN(), w(1, 1) = -INFINITY;
  w(1, 2) = 3.4028235e38f, w(1, 3) = 1e-45f, w(2, 4) = 0.33333334f;
  std::string expected;
  for (int i = 0; i < w.rows(); ++i) {
    for (int j = 0; j < w.cols(); ++j) {
      char buf[32];
      expected.append(j ? "," : "").append(buf, std::to_chars(buf, buf + 32, w(i, j)).ptr);
    }
    expected += '\n';
  }
  EXPECT_EQ(weightCsv(w), expected);
  EXPECT_EQ(weightCsv(w).substr(0, 28), "0.5,-0,0,-1.1754944e-38,0.1\n");
  EXPECT_EQ(weightCsv(WeightGrid(GridGeometry(1, 1, 5, {0, 0}), -0.0f)), "-0\n");
}

TEST(Csv, WeightsOfTheLongestFormFillALargeMap) {
  // A long text in every cell (14 characters) and one short one at the end of the last row.
  WeightGrid w(GridGeometry(300, 400, 5, {0, 0}), -1.17549435e-38f);
  w(299, 399) = 0.25f;
  std::string row;
  for (int j = 0; j < w.cols(); ++j) row += j ? ",-1.1754944e-38" : "-1.1754944e-38";
  std::string expected;
  for (int i = 0; i + 1 < w.rows(); ++i) expected += row + '\n';
  expected += row.substr(0, row.size() - 14) + "0.25\n";
  EXPECT_EQ(weightCsv(w), expected);
}

TEST(Csv, FilesHoldTheTextWrittenInPieces) {
  // Texts of several pieces (1 MiB each) and of one, a row longer than a piece, and the files
  // equal to the texts.
  const auto dir = std::filesystem::temp_directory_path() / "gridfuse_csv_file_test";
  std::filesystem::remove_all(dir);
  std::mt19937 rng(3);
  Grid counts(GridGeometry(900, 700, 5, {0, 0}));
  for (long c = 0; c < counts.data().size(); ++c) {
    counts.data().data()[c] = std::uniform_int_distribution<std::int32_t>(-1, 40)(rng);
  }
  WeightGrid weights(GridGeometry(300, 400, 5, {0, 0}), 0.5f);
  for (long c = 0; c < weights.data().size(); c += 7) {
    weights.data().data()[c] = std::uniform_real_distribution<float>(0, 1)(rng);
  }
  const WeightGrid wide(GridGeometry(2, 80000, 5, {0, 0}), -1.17549435e-38f);
  const Grid one(GridGeometry(1, 1, 5, {0, 0}), 7);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  writeGridCsvFile(dir / "counts.csv", counts);
  writeGridCsvFile(dir / "one.csv", one);
  writeWeightCsvFile(dir / "weights.csv", weights);
  writeWeightCsvFile(dir / "wide.csv", wide);
  EXPECT_GT(gridCsv(counts).size(), 1u << 20);  // more than one piece
  EXPECT_EQ(slurp(dir / "counts.csv"), gridCsv(counts));
  EXPECT_EQ(slurp(dir / "one.csv"), "7\n");
  EXPECT_EQ(slurp(dir / "weights.csv"), weightCsv(weights));
  EXPECT_EQ(slurp(dir / "wide.csv"), weightCsv(wide));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 4);  // no temporary file left
  std::filesystem::remove_all(dir);
}

TEST(AtomicWrite, AFileNotCommittedLeavesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "gridfuse_atomic_writer_test";
  std::filesystem::remove_all(dir);
  {
    AtomicFileWriter out(dir / "a.csv");
    out.write("1,2\n");
  }  // an error on the way: not committed
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  {
    AtomicFileWriter out(dir / "a.csv");
    out.write("1,2\n");
    out.write("3,4\n");
    out.commit();
  }
  EXPECT_EQ(readWholeFile(dir / "a.csv"), "1,2\n3,4\n");
  std::filesystem::remove_all(dir);
}

TEST(Csv, MalformedInputNamesTheLine) {
  std::istringstream ragged("1,2,3\n4,5\n");
  try {
    (void)readCsvArray(ragged, "m.csv");
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "m.csv:2: expected 3 fields like line 1, found 2");
  }
  std::istringstream text("1,2\n3,x\n");
  try {
    (void)readCsvArray(text, "m.csv");
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "m.csv:2: field 2 is not an integer");
  }
  std::istringstream crlf("1,2\r\n3,4\r\n");
  EXPECT_EQ(readCsvArray(crlf, "m.csv").sum(), 10);
}

}  // namespace
}  // namespace gridfuse

namespace gridfuse {
namespace {

TEST(Format, NumbersReadBackAsWritten) {
  EXPECT_EQ(formatNumber(1), "1");
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(402.530407565983), "402.530407565983");
  EXPECT_EQ(formatNumber(1e-7), "1e-07");
  EXPECT_EQ(formatNumber(1e30), "1e+30");
}

TEST(Format, QuantitiesDurationsDistances) {
  EXPECT_EQ(formatQuantity(402.530407565983, "cm"), "402.5 cm");
  EXPECT_EQ(formatQuantity(0.021327, ""), "0.02133");
  EXPECT_EQ(formatDuration(0.85), "850 ms");
  EXPECT_EQ(formatDuration(14.6909), "14.7 s");
  EXPECT_EQ(formatDuration(185), "3 min 05 s");
  EXPECT_EQ(formatDuration(7440), "2 h 04 min");
  EXPECT_EQ(formatDistance(35), "35 cm");
  EXPECT_EQ(formatDistance(402.53), "4.0 m");
  EXPECT_EQ(formatDistance(125000), "1.25 km");
}

}  // namespace
}  // namespace gridfuse
