#include "gridfuse/report/figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/report/png.hpp"

namespace gridfuse::report {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kUnknownGrey{205, 205, 205};  // map_server's unknown
constexpr Rgb kOutside{238, 238, 238};      // beyond the grid's extent
constexpr Rgb kPath{31, 120, 180};

// Occupied counts: a perceptually ordered scale from pale yellow through orange and red to near
// black, on log(1 + n) so single hits stay visible beside walls seen a thousand times.
Rgb countColour(double t) {
  constexpr std::array<std::array<double, 3>, 5> kStops{
      {{255, 237, 160}, {254, 178, 76}, {240, 59, 32}, {150, 0, 40}, {30, 0, 20}}};
  const double pos = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(pos), kStops.size() - 2);
  const double f = pos - static_cast<double>(k);
  Rgb c{};
  for (std::size_t ch = 0; ch < 3; ++ch)
    c[ch] = static_cast<std::uint8_t>(std::lround(kStops[k][ch] * (1 - f) + kStops[k + 1][ch] * f));
  return c;
}
double countPosition(double v, double max) {
  return max <= 1 ? 1.0 : std::log1p(v) / std::log1p(max);
}
Rgb fractionColour(double v) {
  const auto g = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - std::clamp(v, 0.0, 1.0))));
  return {g, g, g};
}

// The cells of a grid that were mapped: [lo, hi) in cell indices, empty when none.
struct CellBox {
  int lo_i = 0, lo_j = 0, hi_i = 0, hi_j = 0;
  [[nodiscard]] bool empty() const { return hi_i <= lo_i || hi_j <= lo_j; }
};
CellBox mappedCells(const Grid& g, bool every_cell) {
  if (every_cell) return {0, 0, g.rows(), g.cols()};
  CellBox b{g.rows(), g.cols(), 0, 0};
  for (int j = 0; j < g.cols(); ++j)
    for (int i = 0; i < g.rows(); ++i) {
      if (g(i, j) == kUnknown) continue;
      b.lo_i = std::min(b.lo_i, i), b.hi_i = std::max(b.hi_i, i + 1);
      b.lo_j = std::min(b.lo_j, j), b.hi_j = std::max(b.hi_j, j + 1);
    }
  return b;
}

// 1, 2 or 5 × 10^k: the smallest such step of at least `at_least`.
double niceStep(double at_least) {
  const double p = std::pow(10.0, std::floor(std::log10(at_least)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= at_least * (1 - 1e-9)) return m * p;
  return 10 * p;
}

std::string metres(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", std::abs(v) < 1e-9 ? 0.0 : v);
  return b;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// One picture: a white canvas with the map's pixels at (kLeft, kTop), then vector decorations.
class Canvas {
 public:
  static constexpr int kLeft = 64, kRight = 190, kTop = 34, kBottom = 48;
  static constexpr int kLegendHeight = 230;

  explicit Canvas(const MapFrame& f)
      : map_w_(f.cells_x * f.px_per_cell),
        map_h_(f.cells_y * f.px_per_cell),
        width_(kLeft + map_w_ + kRight),
        height_(kTop + std::max(map_h_, kLegendHeight) + kBottom),
        surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_)),
        cr_(cairo_create(surface_.get())) {
    if (cairo_status(cr_.get()) != CAIRO_STATUS_SUCCESS)
      throw Error("picture: cairo could not make a " + std::to_string(width_) + " x " +
                  std::to_string(height_) + " image");
    cairo_set_source_rgb(cr_.get(), 1, 1, 1);
    cairo_paint(cr_.get());
    cairo_select_font_face(cr_.get(), "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_.get(), 12);
  }

  [[nodiscard]] cairo_t* cr() const { return cr_.get(); }
  [[nodiscard]] int mapWidth() const { return map_w_; }
  [[nodiscard]] int mapHeight() const { return map_h_; }

  // Fills the map area: pixel (x, y) (y down from the top) shows cell (column[x], row[y]) of
  // `cell(i, j)`, or `outside` where either index is −1. Colours are computed once per run of
  // equal cells along a row, and a pixel row that shows the same cells as the one above is
  // copied: the work is per cell, not per pixel.
  template <typename Cell>
  void fillMap(const std::vector<int>& column, const std::vector<int>& row, const Rgb& outside,
               Cell&& cell) {
    cairo_surface_flush(surface_.get());
    unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    const auto pack = [](const Rgb& c) {
      return (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | c[2];
    };
    const auto at = [&](int y) {
      return reinterpret_cast<std::uint32_t*>(data +
                                              static_cast<std::ptrdiff_t>(y + kTop) * stride) +
             kLeft;
    };
    for (int y = 0; y < map_h_; ++y) {
      std::uint32_t* out = at(y);
      if (y > 0 && row[static_cast<std::size_t>(y)] == row[static_cast<std::size_t>(y) - 1]) {
        std::copy(at(y - 1), at(y - 1) + map_w_, out);
        continue;
      }
      const int j = row[static_cast<std::size_t>(y)];
      std::uint32_t last = 0;
      for (int x = 0; x < map_w_; ++x) {
        const int i = column[static_cast<std::size_t>(x)];
        if (x == 0 || i != column[static_cast<std::size_t>(x) - 1])
          last = i < 0 || j < 0 ? pack(outside) : pack(cell(i, j));
        out[x] = last;
      }
    }
    cairo_surface_mark_dirty(surface_.get());
  }

  void text(double x, double y, const std::string& s, double size = 12, bool bold = false,
            double align = 0.0) {
    cairo_t* c = cr_.get();
    cairo_select_font_face(c, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, size);
    cairo_text_extents_t e;
    cairo_text_extents(c, s.c_str(), &e);
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_move_to(c, x - align * e.x_advance, y);
    cairo_show_text(c, s.c_str());
  }

  void rect(double x, double y, double w, double h, const Rgb& fill, bool outline) {
    cairo_t* c = cr_.get();
    cairo_rectangle(c, x, y, w, h);
    cairo_set_source_rgb(c, fill[0] / 255.0, fill[1] / 255.0, fill[2] / 255.0);
    if (outline) {
      cairo_fill_preserve(c);
      cairo_set_source_rgb(c, 0.3, 0.3, 0.3);
      cairo_set_line_width(c, 1);
      cairo_stroke(c);
    } else {
      cairo_fill(c);
    }
  }

  [[nodiscard]] std::string png() {
    cairo_surface_flush(surface_.get());
    const unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width_) * height_ * 3);
    std::size_t o = 0;
    for (int y = 0; y < height_; ++y) {
      const auto* row =
          reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < width_; ++x) {
        rgb[o++] = static_cast<std::uint8_t>(row[x] >> 16);
        rgb[o++] = static_cast<std::uint8_t>(row[x] >> 8);
        rgb[o++] = static_cast<std::uint8_t>(row[x]);
      }
    }
    return encodePng(width_, height_, rgb);
  }

 private:
  int map_w_, map_h_, width_, height_;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
  std::unique_ptr<cairo_t, ContextDeleter> cr_;
};

// Pixel centre (x, y) of the map area → world point [cm].
Eigen::Vector2d worldOf(const MapFrame& f, int x, int y, int map_h) {
  const double k = f.cell_cm / f.px_per_cell;
  return {f.min_cm.x() + (x + 0.5) * k, f.min_cm.y() + (map_h - y - 0.5) * k};
}
// World point [cm] → canvas coordinates.
std::array<double, 2> canvasOf(const MapFrame& f, const Eigen::Vector2d& p, int map_h) {
  const double k = f.px_per_cell / f.cell_cm;
  return {Canvas::kLeft + (p.x() - f.min_cm.x()) * k,
          Canvas::kTop + map_h - (p.y() - f.min_cm.y()) * k};
}

void drawAxes(Canvas& cv, const MapFrame& f) {
  cairo_t* c = cv.cr();
  const double w = cv.mapWidth(), h = cv.mapHeight();
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_line_width(c, 1);
  cairo_rectangle(c, Canvas::kLeft - 0.5, Canvas::kTop - 0.5, w + 1, h + 1);
  cairo_stroke(c);
  const double px_per_m = f.px_per_cell / f.cell_cm * 100.0;
  const double step = niceStep(80.0 / px_per_m);  // ticks at least 80 px apart
  const auto ticks = [&](double lo_m, double hi_m, const auto& draw) {
    for (double t = std::ceil(lo_m / step - 1e-9) * step; t <= hi_m + 1e-9; t += step) draw(t);
  };
  const double x0 = f.min_cm.x() / 100, y0 = f.min_cm.y() / 100;
  ticks(x0, x0 + w / px_per_m, [&](double t) {
    const double x = Canvas::kLeft + (t - x0) * px_per_m;
    cairo_move_to(c, x, Canvas::kTop + h);
    cairo_line_to(c, x, Canvas::kTop + h + 5);
    cairo_stroke(c);
    cv.text(x, Canvas::kTop + h + 18, metres(t), 11, false, 0.5);
  });
  ticks(y0, y0 + h / px_per_m, [&](double t) {
    const double y = Canvas::kTop + h - (t - y0) * px_per_m;
    cairo_move_to(c, Canvas::kLeft - 5, y);
    cairo_line_to(c, Canvas::kLeft, y);
    cairo_stroke(c);
    cv.text(Canvas::kLeft - 8, y + 4, metres(t), 11, false, 1.0);
  });
  cv.text(Canvas::kLeft + w / 2, Canvas::kTop + h + 38, "x [m]", 12, false, 0.5);
  cairo_save(c);
  cairo_translate(c, 14, Canvas::kTop + h / 2);
  cairo_rotate(c, -M_PI / 2);
  cv.text(0, 0, "y [m]", 12, false, 0.5);
  cairo_restore(c);

  // Scale bar: about a fifth of the width, in the lower-left corner on a white plate.
  const double bar_m = niceStep(std::max(w / px_per_m / 5.0, 1e-6));
  const double bar_px = bar_m * px_per_m;
  if (bar_px + 16 <= w && h >= 40) {
    const double bx = Canvas::kLeft + 8, by = Canvas::kTop + h - 14;
    cv.rect(bx - 4, by - 18, bar_px + 8, 28, kWhite, false);
    cv.rect(bx, by, bar_px / 2, 5, {0, 0, 0}, false);
    cv.rect(bx + bar_px / 2, by, bar_px / 2, 5, kWhite, true);
    cv.text(bx + bar_px / 2, by - 5, metres(bar_m) + " m", 11, false, 0.5);
  }
}

void drawPath(Canvas& cv, const MapFrame& f, std::span<const Pose2D> path) {
  if (path.empty()) return;
  cairo_t* c = cv.cr();
  cairo_save(c);
  cairo_rectangle(c, Canvas::kLeft, Canvas::kTop, cv.mapWidth(), cv.mapHeight());
  cairo_clip(c);
  cairo_set_source_rgb(c, kPath[0] / 255.0, kPath[1] / 255.0, kPath[2] / 255.0);
  cairo_set_line_width(c, 1.5);
  cairo_set_line_join(c, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto [x, y] = canvasOf(f, {path[k].x, path[k].y}, cv.mapHeight());
    if (k == 0)
      cairo_move_to(c, x, y);
    else
      cairo_line_to(c, x, y);
  }
  cairo_stroke(c);
  const auto [sx, sy] = canvasOf(f, {path.front().x, path.front().y}, cv.mapHeight());
  cairo_arc(c, sx, sy, 4, 0, 2 * M_PI);
  cairo_stroke(c);
  const auto [ex, ey] = canvasOf(f, {path.back().x, path.back().y}, cv.mapHeight());
  cairo_arc(c, ex, ey, 4, 0, 2 * M_PI);
  cairo_fill(c);
  cairo_restore(c);
}

// A vertical colour bar from `low` (bottom) to `high` (top) under its title; moves `y` below.
void drawColourBar(Canvas& cv, double x, double& y, const std::string& title,
                   const std::function<Rgb(double)>& bar, const std::string& low,
                   const std::string& high) {
  cv.text(x, y, title, 11, true);
  y += 8;
  constexpr int kBar = 100;
  for (int k = 0; k < kBar; ++k) cv.rect(x, y + k, 14, 1, bar(1.0 - (k + 0.5) / kBar), false);
  cairo_set_source_rgb(cv.cr(), 0.3, 0.3, 0.3);
  cairo_set_line_width(cv.cr(), 1);
  cairo_rectangle(cv.cr(), x - 0.5, y - 0.5, 15, kBar + 1);
  cairo_stroke(cv.cr());
  cv.text(x + 20, y + 9, high, 11);
  cv.text(x + 20, y + kBar, low, 11);
  y += kBar + 22;
}

// The legend column right of the map: the colour bar when `bar` is set, then one swatch per
// class, then the path.
struct Swatch {
  Rgb colour;
  std::string label;
};
void drawLegend(Canvas& cv, const std::string& bar_title, const std::function<Rgb(double)>& bar,
                const std::string& low, const std::string& high,
                const std::vector<Swatch>& swatches, bool path) {
  const double x = Canvas::kLeft + cv.mapWidth() + 16;
  double y = Canvas::kTop + 12;
  if (bar) drawColourBar(cv, x, y, bar_title, bar, low, high);
  for (const Swatch& s : swatches) {
    cv.rect(x + 0.5, y - 10.5, 14, 12, s.colour, true);
    cv.text(x + 22, y, s.label, 11);
    y += 20;
  }
  if (path) {
    cairo_t* c = cv.cr();
    cairo_set_source_rgb(c, kPath[0] / 255.0, kPath[1] / 255.0, kPath[2] / 255.0);
    cairo_set_line_width(c, 1.5);
    cairo_move_to(c, x, y - 4);
    cairo_line_to(c, x + 14, y - 4);
    cairo_stroke(c);
    cv.text(x + 22, y, "robot path (o start)", 11);
  }
}

// Values along one axis, each with how many cells lie at it.
struct Tally {
  std::vector<std::pair<double, std::size_t>> values;
  std::size_t n = 0;  // cells in all

  void add(double v, std::size_t count) {
    values.emplace_back(v, count);
    n += count;
  }
  void sort() { std::sort(values.begin(), values.end()); }
  // The k-th smallest value of the cells (from 0), after `sort`. @pre k < n.
  [[nodiscard]] double at(std::size_t k) const {
    for (const auto& [v, count] : values) {
      if (k < count) return v;
      k -= count;
    }
    return values.back().first;
  }
};

// Adds the occupied cells of `g` to the tallies of their X (row) and Y (column) positions [cm].
void tallyOccupied(const Grid& g, Tally& xs, Tally& ys) {
  const GridGeometry& q = g.geometry();
  const int rows = g.rows(), cols = g.cols();
  std::vector<std::int32_t> per_col(static_cast<std::size_t>(cols), 0);
  std::int32_t* const pc = per_col.data();
  const std::int32_t* const d = g.data().data();
  for (int i = 0; i < rows; ++i) {
    const std::int32_t* const row = d + static_cast<long>(i) * cols;
    std::int32_t in_row = 0;
    for (int j = 0; j < cols; ++j) {  // no branch: vectorised
      const std::int32_t o = row[j] > 0 ? 1 : 0;
      pc[j] += o;
      in_row += o;
    }
    if (in_row > 0) xs.add(q.origin().x() + i * q.cellCm(), static_cast<std::size_t>(in_row));
  }
  for (int j = 0; j < cols; ++j) {
    if (pc[j] > 0) ys.add(q.origin().y() + j * q.cellCm(), static_cast<std::size_t>(pc[j]));
  }
}

template <typename T, typename Colour, typename Legend>
std::string draw(const BasicGrid<T>& grid, const MapFrame& f, const MapPicture& picture,
                 const Colour& colour, const Legend& legend) {
  Canvas cv(f);
  // The frame is axis-aligned with every grid: a pixel column shows one grid row (X) and a pixel
  // row one grid column (Y), or lies outside the grid (−1).
  const GridGeometry& g = grid.geometry();
  const auto cellOf = [](double at, double origin, double cell, int count) {
    const double q = std::floor((at - origin) / cell);
    return q >= 0 && q < count ? static_cast<int>(q) : -1;
  };
  std::vector<int> grid_row(static_cast<std::size_t>(cv.mapWidth()));
  std::vector<int> grid_col(static_cast<std::size_t>(cv.mapHeight()));
  for (int x = 0; x < cv.mapWidth(); ++x) {
    grid_row[static_cast<std::size_t>(x)] =
        cellOf(worldOf(f, x, 0, cv.mapHeight()).x(), g.origin().x(), g.cellCm(), g.rows());
  }
  for (int y = 0; y < cv.mapHeight(); ++y) {
    grid_col[static_cast<std::size_t>(y)] =
        cellOf(worldOf(f, 0, y, cv.mapHeight()).y(), g.origin().y(), g.cellCm(), g.cols());
  }
  const bool outside = std::find(grid_row.begin(), grid_row.end(), -1) != grid_row.end() ||
                       std::find(grid_col.begin(), grid_col.end(), -1) != grid_col.end();
  cv.fillMap(grid_row, grid_col, kOutside, [&](int i, int j) { return colour(grid(i, j)); });
  drawPath(cv, f, picture.path);
  drawAxes(cv, f);
  cv.text(Canvas::kLeft, 22, picture.title, 13, true);
  legend(cv, outside);
  return cv.png();
}

}  // namespace

MapFrame MapFrame::around(std::span<const Grid* const> evidence, std::span<const Grid* const> known,
                          std::span<const Pose2D> path, int max_px) {
  const Grid* first = !evidence.empty() ? evidence.front() : known.front();
  const GridGeometry& g0 = first->geometry();
  const double c = g0.cellCm();
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  const auto extend = [&](double x0, double y0, double x1, double y1) {
    lo_x = std::min(lo_x, x0), lo_y = std::min(lo_y, y0);
    hi_x = std::max(hi_x, x1), hi_y = std::max(hi_y, y1);
  };
  // What was mapped is where the occupied cells are — free rays through windows and doors reach
  // far beyond the building — without the stray 0.2 % at either end of each axis. Each axis's
  // order statistics come from how many occupied cells lie on each of its grid lines: the same
  // values (origin + index · cell) as a list of every cell's, counted instead of listed.
  Tally xs, ys;
  for (const Grid* g : evidence) tallyOccupied(*g, xs, ys);
  if (xs.n > 0) {
    const std::size_t n = xs.n;
    const std::size_t trim = n >= 1000 ? n / 500 : 0;
    xs.sort(), ys.sort();
    extend(xs.at(trim), ys.at(trim), xs.at(n - 1 - trim) + c, ys.at(n - 1 - trim) + c);
  } else {
    for (const Grid* g : evidence) {  // nothing occupied: the observed cells
      const CellBox b = mappedCells(*g, false);
      if (b.empty()) continue;
      const GridGeometry& q = g->geometry();
      extend(q.origin().x() + b.lo_i * q.cellCm(), q.origin().y() + b.lo_j * q.cellCm(),
             q.origin().x() + b.hi_i * q.cellCm(), q.origin().y() + b.hi_j * q.cellCm());
    }
  }
  for (const Grid* g : known) {
    const GridGeometry& q = g->geometry();
    extend(q.origin().x(), q.origin().y(), q.origin().x() + q.sizeXCm(),
           q.origin().y() + q.sizeYCm());
  }
  for (const Pose2D& p : path) {
    if (std::isfinite(p.x) && std::isfinite(p.y)) extend(p.x, p.y, p.x, p.y);
  }
  if (!(lo_x < hi_x && lo_y < hi_y)) {  // nothing mapped: the whole first grid
    lo_x = g0.origin().x(), lo_y = g0.origin().y();
    hi_x = lo_x + g0.sizeXCm(), hi_y = lo_y + g0.sizeYCm();
  }
  // On the first grid's lattice, widened by the margin.
  const double margin = std::max(3.0, std::ceil(0.05 * std::max(hi_x - lo_x, hi_y - lo_y) / c));
  MapFrame f;
  f.cell_cm = c;
  const double i0 = std::floor((lo_x - g0.origin().x()) / c) - margin;
  const double j0 = std::floor((lo_y - g0.origin().y()) / c) - margin;
  const double i1 = std::ceil((hi_x - g0.origin().x()) / c) + margin;
  const double j1 = std::ceil((hi_y - g0.origin().y()) / c) + margin;
  f.min_cm = g0.origin() + Eigen::Vector2d(i0 * c, j0 * c);
  // Grids are capped far below int range; a picture is capped at 2^14 cells a side (it stays
  // legible at one pixel per cell and a few hundred MiB of pixels at most).
  f.cells_x = static_cast<int>(std::min(i1 - i0, 16384.0));
  f.cells_y = static_cast<int>(std::min(j1 - j0, 16384.0));
  f.px_per_cell = std::clamp(max_px / std::max(f.cells_x, f.cells_y), 1, 8);
  return f;
}

std::string drawCountMap(const Grid& grid, const MapFrame& frame, const MapPicture& picture) {
  const double max = std::max(1, grid.data().maxCoeff());
  const bool known = picture.background == Background::kKnown;
  // The colours of counts 1 … 65536 once; counts beyond are computed when met.
  std::vector<Rgb> lut(static_cast<std::size_t>(std::min(max, 65536.0)) + 1);
  for (std::size_t v = 1; v < lut.size(); ++v)
    lut[v] = countColour(countPosition(static_cast<double>(v), max));
  const auto colour = [&](std::int32_t v) {
    if (v > 0) {
      return static_cast<std::size_t>(v) < lut.size() ? lut[static_cast<std::size_t>(v)]
                                                      : countColour(countPosition(v, max));
    }
    return v == kUnknown && !known ? kUnknownGrey : kWhite;
  };
  return draw(grid, frame, picture, colour, [&](Canvas& cv, bool outside) {
    std::vector<Swatch> s;
    if (max <= 1) s.push_back({countColour(1.0), "occupied"});
    if (known) {
      s.push_back({kWhite, "empty"});
    } else {
      s.push_back({kWhite, "free"});
      s.push_back({kUnknownGrey, "unknown"});
    }
    if (outside) s.push_back({kOutside, "outside the grid"});
    char high[32];
    std::snprintf(high, sizeof high, "%.0f", max);
    if (max <= 1) {
      drawLegend(cv, "", nullptr, "", "", s, !picture.path.empty());
      return;
    }
    drawLegend(
        cv, "occupied (hits)",
        [&](double t) {
          const double p1 = countPosition(1, max);  // the colour bar runs from 1 hit to max
          return countColour(p1 + (1 - p1) * t);
        },
        "1", high, s, !picture.path.empty());
  });
}

std::string drawFractionMap(const WeightGrid& grid, const MapFrame& frame,
                            const MapPicture& picture, const std::string& what) {
  const auto colour = [](float v) { return fractionColour(v); };
  return draw(grid, frame, picture, colour, [&](Canvas& cv, bool outside) {
    std::vector<Swatch> s;
    if (outside) s.push_back({kOutside, "outside the grid"});
    drawLegend(cv, what, fractionColour, "0", "1", s, !picture.path.empty());
  });
}

}  // namespace gridfuse::report

#if defined(__SANITIZE_ADDRESS__)
// Fontconfig (loaded by cairo for the pictures' text) keeps its configuration and font caches
// for the life of the process and never frees them; LeakSanitizer would report them at every exit
// of a program that drew a picture. Linked into every such program through this file.
extern "C" __attribute__((visibility("default"), used)) const char*
__lsan_default_suppressions() {  // NOLINT
  return "leak:libfontconfig.so\n";
}
#endif
