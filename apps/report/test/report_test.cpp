#include <gtest/gtest.h>
#include <zlib.h>

#include "gridfuse/report/html.hpp"
#include "gridfuse/report/png.hpp"
#include "gridfuse/report/svg.hpp"

namespace gridfuse::report {
namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 2])) << 8) |
         static_cast<std::uint8_t>(s[at + 3]);
}

TEST(Png, HeaderAndCompressedPixels) {
  const std::vector<std::uint8_t> rgb{1, 2, 3, 4, 5, 6};  // 2 x 1
  const std::string png = encodePng(2, 1, rgb);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 2u);
  EXPECT_EQ(be32(png, 20), 1u);
  EXPECT_EQ(be32(png, 29), 0x7B40E8DDu) << "CRC of IHDR 2x1 RGB8";
  // IDAT is a zlib stream of the scanlines: filter byte 0, then the pixels.
  const std::size_t idat = 33;
  EXPECT_EQ(png.substr(idat + 4, 4), "IDAT");
  const std::string z = png.substr(idat + 8, be32(png, idat));
  std::string raw(7, '\xff');
  uLongf n = raw.size();
  ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &n,
                       reinterpret_cast<const Bytef*>(z.data()), z.size()),
            Z_OK);
  EXPECT_EQ(n, 7u);
  EXPECT_EQ(raw, std::string("\0\1\2\3\4\5\6", 7));
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

TEST(Png, AMapCompresses) {
  // A 400 x 400 picture of one colour with a line: far below the raw 480 kB.
  constexpr std::size_t kSide = 400;
  std::vector<std::uint8_t> rgb(kSide * kSide * 3, 255);
  for (std::size_t x = 0; x < kSide; ++x) rgb[(200 * kSide + x) * 3] = 0;
  EXPECT_LT(encodePng(400, 400, rgb).size(), 5000u);
}
TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(Html, TablesHeadingsAndInlineImages) {
  const std::string md =
      "# Title\n\n| a | **b** |\n|---|---|\n| `c` | ![x](p.svg) |\n\ntext ![y](q.png)\n";
  const std::string html = markdownToHtml(md, "T", {{"p.svg", "<svg/>"}}, {{"q.png", "foo"}});
  EXPECT_NE(html.find("<title>T</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Title</h1>"), std::string::npos);
  EXPECT_NE(html.find("<table><tr><td>a</td><td><b>b</b></td></tr>\n"
                      "<tr><td><code>c</code></td><td><svg/></td></tr>\n</table>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<p>text <img alt=\"y\" src=\"data:image/png;base64,Zm9v\"></p>"),
            std::string::npos);
}

TEST(Svg, OnePolylinePerSeriesWithLegend) {
  const std::string svg = svgLinePlot("w", {"A", "B"}, {{{0, 0.5}, {1, 1.0}}, {{0, 0.2}}});
  std::size_t lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1))
    ++lines;
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(svg.find(">A</text>"), std::string::npos);
  EXPECT_NE(svg.find(">B</text>"), std::string::npos);
}

}  // namespace
}  // namespace gridfuse::report
