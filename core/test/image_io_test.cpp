#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gridfuse/io/image_io.hpp"

namespace gridfuse {
namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 2])) << 8) |
         static_cast<std::uint8_t>(s[at + 3]);
}

TEST(Png, HeaderAndStoredPixels) {
  const std::vector<std::uint8_t> rgb{1, 2, 3, 4, 5, 6};  // 2 x 1
  const std::string png = encodePng(2, 1, rgb);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 2u);
  EXPECT_EQ(be32(png, 20), 1u);
  EXPECT_EQ(be32(png, 29), 0x7B40E8DDu) << "CRC of IHDR 2x1 RGB8";
  // IDAT holds zlib header, one final stored block of 7 bytes (filter + 6), adler32.
  const std::size_t idat = 33;
  EXPECT_EQ(png.substr(idat + 4, 4), "IDAT");
  const std::string z = png.substr(idat + 8, be32(png, idat));
  EXPECT_EQ(z.substr(0, 3), std::string("\x78\x01\x01", 3));
  EXPECT_EQ(z.substr(7, 7), std::string("\0\1\2\3\4\5\6", 7));
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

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

}  // namespace
}  // namespace gridfuse
