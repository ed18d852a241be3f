#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <sstream>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/map_server.hpp"

namespace gridfuse {
namespace {

TEST(Pgm, MapServerOrientation) {
  Grid g(GridGeometry(3, 2, 5, {0, -5}));
  g(2, 1) = 4;  // far forward, left column → top-right pixel
  const std::string pgm = encodeMapPgm(g);
  EXPECT_EQ(pgm.substr(0, 11), "P5\n3 2\n255\n");
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 2]), 0);
  EXPECT_EQ(static_cast<std::uint8_t>(pgm[11 + 0]), 254);
  EXPECT_EQ(mapServerYaml(g, "m.pgm"),
            "image: m.pgm\nresolution: 0.05\norigin: [0, -0.05, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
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

TEST(Csv, RoundTripAndLayout) {
  Grid g(GridGeometry(2, 3, 5, {0, 0}));
  g.data() << 0, 12, -3, 4, 5, 600;
  std::ostringstream out;
  writeCsv(out, g);
  EXPECT_EQ(out.str(), "0,12,-3\n4,5,600\n");
  std::istringstream in(out.str());
  EXPECT_TRUE((readCsvArray(in, "x.csv") == g.data()).all());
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
