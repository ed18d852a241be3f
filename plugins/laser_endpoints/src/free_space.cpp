#include "free_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace gridfuse::plugins {
namespace {

// Minor-axis coordinates in 32.32 fixed point: one add per strip, and the cell is a shift.
using Fixed = std::int64_t;
constexpr double kFixedOne = 4294967296.0;  // 2^32

Fixed toFixed(double v) { return static_cast<Fixed>(v * kFixedOne); }  // |v| < 2^31
long cellOf(Fixed v) { return static_cast<long>(v >> 32); }

// One segment's strips.
struct Walk {
  bool along_x;         // strips are rows (minor stride 1) rather than columns
  std::int32_t* strip;  // first cell of the first strip
  long major_step;      // pointer step to the next strip
  long minor_stride;    // cell stride within a strip
  long in;              // offset of the cell the segment enters the first strip by
  Fixed w;              // minor coordinate where it leaves the first strip
  Fixed slope;          // change of that coordinate per strip
  long end;             // offset of the end cell within the final strip
  int left;             // strips before the final one
  bool end_inside;      // the end cell is in the grid (and is not marked)
};

std::optional<Walk> plan(Grid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const GridGeometry& g = grid.geometry();
  const double inv_cell = 1.0 / g.cellCm();
  const Eigen::Vector2d p = (a - g.origin()) * inv_cell, q = (b - g.origin()) * inv_cell;
  // Non-finite ends cannot be clipped (and would index outside the grid); far finite ends are
  // clipped below, so every coordinate that reaches the fixed-point walk is inside the grid.
  if (!p.allFinite() || !q.allFinite()) return std::nullopt;
  const double lim[2] = {static_cast<double>(g.rows()), static_cast<double>(g.cols())};
  const auto inside = [&](const Eigen::Vector2d& x) {
    return x.x() >= 0 && x.x() < lim[0] && x.y() >= 0 && x.y() < lim[1];
  };
  const bool end_inside = inside(q);
  const Eigen::Vector2d d = q - p;
  Eigen::Vector2d s = p, e = q;
  if (!end_inside || !inside(p)) {
    // Clip to [0, rows] × [0, cols] in cell units (Liang & Barsky).
    double t0 = 0, t1 = 1;
    for (int ax = 0; ax < 2; ++ax) {
      if (d[ax] == 0) {
        if (!(p[ax] >= 0 && p[ax] <= lim[ax])) return std::nullopt;
        continue;
      }
      double ta = -p[ax] / d[ax], tb = (lim[ax] - p[ax]) / d[ax];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1)) return std::nullopt;
    if (t0 > 0) s = p + t0 * d;
    if (t1 < 1) e = p + t1 * d;
  }
  const int major = std::abs(d.x()) >= std::abs(d.y()) ? 0 : 1, minor = 1 - major;
  const int major_last = static_cast<int>(lim[major]) - 1;
  // Clipped coordinates are ≥ 0 up to rounding, so truncation is the floor.
  const int i0 = std::min(static_cast<int>(s[major]), major_last);
  const int i1 = std::min(static_cast<int>(e[major]), major_last);
  // Keep every minor coordinate a hair inside [0, size) so no strip needs a bounds check; this
  // moves only segments that run along the grid's edge, by 2^-20 cell.
  const double eps = 1.0 / (1 << 20), hi = lim[minor] - eps;
  const double v0 = std::clamp(s[minor], eps, hi), v_end = std::clamp(e[minor], eps, hi);
  const double du = e[major] - s[major];
  const double slope = du != 0 ? (v_end - v0) / du : 0.0;
  const int step = i1 >= i0 ? 1 : -1;
  const double v1 = std::clamp(v0 + ((step > 0 ? i0 + 1 : i0) - s[major]) * slope, eps, hi);
  const long cols = g.cols(), major_stride = major == 0 ? cols : 1;
  const long minor_stride = major == 0 ? 1 : cols;
  return Walk{major == 0,
              grid.data().data() + i0 * major_stride,
              major_stride * step,
              minor_stride,
              cellOf(toFixed(v0)) * minor_stride,
              toFixed(v1),
              toFixed(slope * step),
              cellOf(toFixed(v_end)) * minor_stride,
              std::abs(i1 - i0),
              end_inside};
}

// Marks every strip of `walk`.
template <bool kAlongX>
void walkStrips(const Walk& walk) {
  const long minor_stride = kAlongX ? 1 : walk.minor_stride;
  std::int32_t* strip = walk.strip;
  long in = walk.in;
  Fixed w = walk.w;
  for (int k = walk.left; k > 0; --k) {
    const long out = cellOf(w) * minor_stride;  // the exit cell is the next strip's entry
    strip[in] = -1;
    strip[out] = -1;
    in = out;
    w += walk.slope;
    strip += walk.major_step;
  }
  if (in != walk.end || !walk.end_inside) strip[in] = -1;
  if (!walk.end_inside) strip[walk.end] = -1;
}

void walkAll(const Walk& walk) {
  if (walk.along_x) {
    walkStrips<true>(walk);
  } else {
    walkStrips<false>(walk);
  }
}

}  // namespace

void markFree(Grid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  if (auto walk = plan(grid, a, b)) walkAll(*walk);
}

void markFreeFan(Grid& grid, const Eigen::Vector2d& origin,
                 const std::vector<Eigen::Vector2d>& ends) {
  // Plan every beam before walking any: the plans are independent, so their long chains of
  // dependent arithmetic overlap instead of each starting after the previous walk's last strip.
  std::vector<Walk> walks;
  walks.reserve(ends.size());
  for (const Eigen::Vector2d& end : ends) {
    if (auto walk = plan(grid, origin, end)) walks.push_back(*walk);
  }
  for (Walk& walk : walks) walkAll(walk);
}

}  // namespace gridfuse::plugins
