#include <gtest/gtest.h>

#include <random>
#include <utility>

#include "gridfuse/error.hpp"
#include "gridfuse/report/figure.hpp"
#include "gridfuse/report/html.hpp"
#include "gridfuse/report/png.hpp"
#include "gridfuse/report/svg.hpp"

namespace gridfuse::report {
namespace {

std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1))
    ++n;
  return n;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 2])) << 8) |
         static_cast<std::uint8_t>(s[at + 3]);
}

TEST(Png, HeaderAndRoundTrip) {
  const std::vector<std::uint8_t> rgb{1, 2, 3, 4, 5, 6};  // 2 x 1
  const std::string png = encodePng(2, 1, rgb);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 2u);
  EXPECT_EQ(be32(png, 20), 1u);
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
  const Image back = decodePng(png);
  EXPECT_EQ(back.width, 2);
  EXPECT_EQ(back.height, 1);
  EXPECT_EQ(back.rgb, rgb);
}

TEST(Png, RandomImagesRoundTrip) {
  // Rows whose bytes fall and rise from one to the next (the "up" filter wraps around), in
  // several sizes: the decoder (libpng) gives back every pixel. Fixed seed.
  std::mt19937 rng(4);
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 9}, {7, 1}, {33, 17}, {257, 64}}) {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
    for (std::uint8_t& b : rgb) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? rng() : 200);
    const Image back = decodePng(encodePng(w, h, rgb));
    EXPECT_EQ(back.width, w);
    EXPECT_EQ(back.height, h);
    EXPECT_TRUE(back.rgb == rgb) << w << " x " << h;
  }
}

TEST(Png, DamagedDataIsAnError) {
  const std::string png = encodePng(2, 1, {1, 2, 3, 4, 5, 6});
  EXPECT_THROW((void)decodePng("not a png"), Error);
  EXPECT_THROW((void)decodePng(png.substr(0, png.size() / 2)), Error);
  EXPECT_THROW((void)encodePng(3, 1, {1, 2, 3}), Error);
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
  const std::size_t lines = occurrences(svg, "<polyline");
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(svg.find(">A</text>"), std::string::npos);
  EXPECT_NE(svg.find(">B</text>"), std::string::npos);
}

// A 100 x 50 grid of 5 cm cells seen only in rows 40–59, columns 10–19: walls along rows 40 and
// 59, free inside except one occupied cell (50, 15) with 5 hits.
Grid seenPatch() {
  Grid g(GridGeometry(100, 50, 5.0, {0.0, 0.0}));
  for (int i = 40; i < 60; ++i)
    for (int j = 10; j < 20; ++j) g(i, j) = i == 40 || i == 59 ? 1 : kFree;
  g(50, 15) = 5;
  return g;
}

// Pixel (x, y) of a picture: the top-left of cell (i, j) of the frame's lattice plus (dx, dy).
std::array<int, 3> cellPixel(const Image& im, const MapFrame& f, int i, int j) {
  const int i0 = static_cast<int>(std::lround(f.min_cm.x() / f.cell_cm));
  const int j0 = static_cast<int>(std::lround(f.min_cm.y() / f.cell_cm));
  const int x = 64 + (i - i0) * f.px_per_cell + f.px_per_cell / 2;
  const int y = 34 + (f.cells_y - 1 - (j - j0)) * f.px_per_cell + f.px_per_cell / 2;
  const std::size_t p = (static_cast<std::size_t>(y) * im.width + x) * 3;
  return {im.rgb[p], im.rgb[p + 1], im.rgb[p + 2]};
}

TEST(Figure, FrameIsTheMappedCellsWithAMargin) {
  const Grid g = seenPatch();
  const std::vector<const Grid*> maps{&g};
  const MapFrame f = MapFrame::around(maps, {});
  EXPECT_EQ(f.cells_x, 20 + 2 * 3);  // the margin: 5 % of 100 cm is one cell, at least 3
  EXPECT_EQ(f.cells_y, 10 + 2 * 3);
  EXPECT_DOUBLE_EQ(f.min_cm.x(), 37 * 5.0);
  EXPECT_DOUBLE_EQ(f.min_cm.y(), 7 * 5.0);
  EXPECT_EQ(f.px_per_cell, 8);  // 26 cells: the largest scale
  // A known grid (a truth map) counts every cell: the frame covers it whole.
  const Grid truth(GridGeometry(30, 20, 5.0, {0.0, 0.0}));
  const std::vector<const Grid*> known{&truth};
  const MapFrame both = MapFrame::around(maps, known);
  EXPECT_DOUBLE_EQ(both.min_cm.x(), -3 * 5.0);
  EXPECT_EQ(both.cells_x, 60 + 6);
  // The path widens it too.
  const std::vector<Pose2D> path{{900.0, 60.0, 0.0, 0.0}};
  const MapFrame far = MapFrame::around(maps, {}, path);
  EXPECT_EQ(far.cells_x, 140 + 2 * 7);  // x from 200 to 900 cm; the margin 5 % of 700 cm
}

TEST(Figure, CellsPathAndLegendAreDrawn) {
  const Grid g = seenPatch();
  const std::vector<const Grid*> maps{&g};
  const MapFrame f = MapFrame::around(maps, {});
  const std::vector<Pose2D> path{{205.0, 60.0, 0.0, 0.0}, {290.0, 60.0, 0.0, 1.0}};
  const Image im = decodePng(drawCountMap(g, f, {"t", Background::kEvidence, path}));
  EXPECT_EQ(im.width, 64 + 26 * 8 + 190);
  EXPECT_EQ(im.height, 34 + 230 + 48);  // the legend is taller than the map
  EXPECT_EQ(cellPixel(im, f, 50, 15), (std::array<int, 3>{30, 0, 20}));      // the most hits
  EXPECT_EQ(cellPixel(im, f, 41, 18), (std::array<int, 3>{255, 255, 255}));  // free
  EXPECT_EQ(cellPixel(im, f, 61, 21), (std::array<int, 3>{205, 205, 205}));  // unknown
  // The path at y = 60 cm, the edge between rows j = 11 and 12, is drawn blue (antialiased).
  int blue = 0;
  const int y_edge = 34 + (f.cells_y - 5) * f.px_per_cell;
  for (int x = 64 + 5 * 8; x < 64 + 20 * 8; ++x)
    for (int y = y_edge - 1; y <= y_edge; ++y) {
      const std::size_t p = (static_cast<std::size_t>(y) * im.width + x) * 3;
      blue += im.rgb[p + 2] > 150 && im.rgb[p] < 150;
    }
  EXPECT_GT(blue, 100);
  // Legend and labels put dark pixels right of the map and below it.
  auto dark = [&](int x0, int x1, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        n += im.rgb[(static_cast<std::size_t>(y) * im.width + x) * 3] < 100;
    return n;
  };
  EXPECT_GT(dark(64 + 208 + 16, im.width, 34, im.height), 100);
  EXPECT_GT(dark(64, 64 + 208, 34 + 128 + 2, im.height), 20);
}

TEST(Figure, SameFrameSameSize) {
  const Grid g = seenPatch();
  Grid other(GridGeometry(10, 10, 5.0, {200.0, 50.0}), kFree);
  const std::vector<const Grid*> maps{&g, &other};
  const MapFrame f = MapFrame::around(maps, {});
  const Image a = decodePng(drawCountMap(g, f, {}));
  const Image b = decodePng(drawCountMap(other, f, {}));
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  // Cell (38, 21) lies outside `other`'s extent: drawn as outside.
  EXPECT_EQ(cellPixel(b, f, 38, 21), (std::array<int, 3>{238, 238, 238}));
  EXPECT_EQ(cellPixel(b, f, 42, 12), (std::array<int, 3>{255, 255, 255}));
}

TEST(Svg, BoxStatsQuartilesAndOutliers) {
  const BoxStats b = boxStats({1, 2, 3, 4, 5, 6, 7, 8, 100});
  EXPECT_DOUBLE_EQ(b.median, 5);
  EXPECT_DOUBLE_EQ(b.q1, 3);
  EXPECT_DOUBLE_EQ(b.q3, 7);
  EXPECT_DOUBLE_EQ(b.low, 1);
  EXPECT_DOUBLE_EQ(b.high, 8);
  EXPECT_EQ(b.outliers, (std::vector<double>{100}));
}

TEST(Svg, BoxPlotHasOneBoxPerGroupAndSeries) {
  const std::string svg = svgBoxPlot("m", {"e1", "e2"}, {"A", "B", "C"},
                                     {{{1, 2}, {2, 3}, {3, 4}}, {{1, 1}, {2, 2}, {}}});
  const std::size_t boxes = occurrences(svg, "class=\"box\"");
  EXPECT_EQ(boxes, 5u);  // the empty series draws nothing
  EXPECT_NE(svg.find(">e2</text>"), std::string::npos);
}

TEST(Svg, CriticalDifferenceJoinsSubgroups) {
  // A and B in group A, B and C in group B, D alone.
  const std::string svg = svgCriticalDifference("cd", {"A", "B", "C", "D"}, {1.2, 1.9, 2.6, 4.0},
                                                1.0, {"A", "AB", "B", "C"});
  const std::size_t bars = occurrences(svg, "class=\"cd-group\"");
  EXPECT_EQ(bars, 2u);
  EXPECT_NE(svg.find("CD = 1"), std::string::npos);
  EXPECT_NE(svg.find(">D (4)</text>"), std::string::npos);
}

}  // namespace
}  // namespace gridfuse::report
