#include "gridfuse/grid/ops.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "gridfuse/error.hpp"

namespace gridfuse {

std::optional<PasteRule> parsePasteRule(std::string_view text) {
  if (text == "overwrite_nonzero") return PasteRule::kOverwriteNonzero;
  if (text == "max") return PasteRule::kMax;
  if (text == "overwrite") return PasteRule::kOverwrite;
  return std::nullopt;
}

std::string_view toString(PasteRule rule) {
  switch (rule) {
    case PasteRule::kOverwriteNonzero:
      return "overwrite_nonzero";
    case PasteRule::kMax:
      return "max";
    case PasteRule::kOverwrite:
      return "overwrite";
  }
  return "?";
}

Grid binarize(const Grid& grid) {
  return Grid(grid.geometry(), (grid.data() > 0).cast<std::int32_t>());
}

Grid resample(const Grid& src, const GridGeometry& dst) {
  Grid out(dst);
  const GridGeometry& sg = src.geometry();
  for (int i = 0; i < dst.rows(); ++i) {
    for (int j = 0; j < dst.cols(); ++j) {
      if (const auto idx = sg.indexOf(dst.cellCenter({i, j}))) out(i, j) = src.at(*idx);
    }
  }
  return out;
}

Grid translateCells(const Grid& grid, int d_rows, int d_cols) {
  Grid out(grid.geometry());
  const int rows = grid.rows(), cols = grid.cols();
  const int r0 = std::max(0, d_rows), r1 = std::min(rows, rows + d_rows);
  const int c0 = std::max(0, d_cols), c1 = std::min(cols, cols + d_cols);
  if (r0 < r1 && c0 < c1) {
    out.data().block(r0, c0, r1 - r0, c1 - c0) =
        grid.data().block(r0 - d_rows, c0 - d_cols, r1 - r0, c1 - c0);
  }
  return out;
}

namespace {

// True when the rotation is negligible: the transform is then a pure whole-cell translation.
bool noRotation(double yaw) { return std::abs(Pose2D::normalizeAngle(yaw)) < 1e-9; }

// Whole cells in `v` cells, truncated toward zero / floored, tolerant to the rounding noise of
// pose arithmetic (9.999999999 cm must count as two 5 cm cells).
constexpr double kCellEps = 1e-9;
double truncCells(double v) { return std::trunc(v + (v > 0 ? kCellEps : -kCellEps)); }
// Nearest whole cell (halves away from zero).
double roundCells(double v) { return std::round(v); }

}  // namespace

Grid rigidShift(const Grid& grid, const Pose2D& from, const Pose2D& to) {
  // delta = pose of the new frame in the old frame; a point p (new frame) is delta.apply(p) (old).
  Pose2D delta = from.between(to);
  const double c = grid.geometry().cellCm();
  const double dr = truncCells(delta.x / c), dc = truncCells(delta.y / c);  // SPEC 2.3
  if (noRotation(delta.yaw)) {
    return translateCells(grid, -static_cast<int>(dr), -static_cast<int>(dc));
  }
  delta.x = dr * c;
  delta.y = dc * c;
  const GridGeometry& g = grid.geometry();
  Grid out(g);
  const double cd = std::cos(delta.yaw), sd = std::sin(delta.yaw);
  const Eigen::Vector2d step_c(-sd * c, cd * c);  // one column further, in the old frame
  for (int i = 0; i < g.rows(); ++i) {
    Eigen::Vector2d p = delta.apply(g.cellCenter({i, 0}));
    for (int j = 0; j < g.cols(); ++j, p += step_c) {
      if (const auto idx = g.indexOf(p)) out(i, j) = grid.at(*idx);
    }
  }
  return out;
}

namespace {

template <PasteRule kRule>
void apply(std::int32_t& dst, std::int32_t v) {
  if constexpr (kRule == PasteRule::kOverwriteNonzero) {
    dst = v != 0 ? v : dst;
  } else if constexpr (kRule == PasteRule::kMax) {
    dst = std::max(dst, v);
  } else {
    dst = v;
  }
}

// For global rows r0..r1 and columns c0..c1: each cell takes the local cell containing its centre
// mapped back by `inv` (robot ← global), if that is inside the local grid. The inverse transform
// is affine, so the local position is stepped along a row in local cell units: no trigonometry or
// division per cell.
template <PasteRule kRule>
void pull(Grid& global, const Grid& local, const Pose2D& inv, int r0, int r1, int c0, int c1) {
  const GridGeometry& gg = global.geometry();
  const GridGeometry& lg = local.geometry();
  const double lc = lg.cellCm(), rows = lg.rows(), cols = lg.cols();
  const double ci = std::cos(inv.yaw), si = std::sin(inv.yaw);
  // One global column further, in local cells.
  const Eigen::Vector2d step = Eigen::Vector2d(-si, ci) * (gg.cellCm() / lc);
  const std::int32_t* const src = local.data().data();
  const long src_cols = lg.cols();
  for (int i = r0; i <= r1; ++i) {
    Eigen::Vector2d p = (inv.apply(gg.cellCenter({i, c0})) - lg.origin()) / lc;
    std::int32_t* const dst = global.data().data() + static_cast<long>(i) * gg.cols();
    for (int j = c0; j <= c1; ++j, p += step) {
      if (p.x() >= 0 && p.y() >= 0 && p.x() < rows && p.y() < cols) {
        apply<kRule>(dst[j], src[static_cast<long>(p.x()) * src_cols + static_cast<long>(p.y())]);
      }
    }
  }
}

// Calls f(std::integral_constant<PasteRule, rule>{}), so each rule gets its own loops.
template <typename F>
void withRule(PasteRule rule, F&& f) {
  switch (rule) {
    case PasteRule::kOverwriteNonzero:
      return f(std::integral_constant<PasteRule, PasteRule::kOverwriteNonzero>{});
    case PasteRule::kMax:
      return f(std::integral_constant<PasteRule, PasteRule::kMax>{});
    case PasteRule::kOverwrite:
      return f(std::integral_constant<PasteRule, PasteRule::kOverwrite>{});
  }
}

}  // namespace

void paste(Grid& global, const Grid& local, const Pose2D& pose, PasteRule rule) {
  const GridGeometry& gg = global.geometry();
  const GridGeometry& lg = local.geometry();
  const double c = gg.cellCm();
  // The robot position is rounded to the nearest whole global cell. The thesis floors it, so an
  // odometry error of −0.01 cm across the path would move the whole fused map by one column.
  Pose2D q = pose;
  q.x = gg.origin().x() + c * roundCells((pose.x - gg.origin().x()) / c);
  q.y = gg.origin().y() + c * roundCells((pose.y - gg.origin().y()) / c);

  if (noRotation(pose.yaw) && lg.cellCm() == c) {
    // Fast path: a whole-cell block copy.
    const Eigen::Vector2d corner = q.apply(lg.origin()) - gg.origin();
    const int r_off = static_cast<int>(std::lround(corner.x() / c));
    const int c_off = static_cast<int>(std::lround(corner.y() / c));
    const int r0 = std::max(0, r_off), r1 = std::min(gg.rows(), r_off + lg.rows());
    const int c0 = std::max(0, c_off), c1 = std::min(gg.cols(), c_off + lg.cols());
    withRule(rule, [&](auto r) {
      for (int i = r0; i < r1; ++i) {
        for (int j = c0; j < c1; ++j)
          apply<decltype(r)::value>(global(i, j), local(i - r_off, j - c_off));
      }
    });
    return;
  }

  // General SE(2): bounding box of the transformed local extent, then pull per global cell.
  const Eigen::Vector2d o = lg.origin();
  const Eigen::Vector2d corners[4] = {q.apply(o), q.apply(o + Eigen::Vector2d(lg.sizeXCm(), 0)),
                                      q.apply(o + Eigen::Vector2d(0, lg.sizeYCm())),
                                      q.apply(o + Eigen::Vector2d(lg.sizeXCm(), lg.sizeYCm()))};
  Eigen::Vector2d lo = corners[0], hi = corners[0];
  for (const auto& p : corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Index a = gg.unboundedIndexOf(lo), b = gg.unboundedIndexOf(hi);
  const int r0 = std::max(0, a.row), r1 = std::min(gg.rows() - 1, b.row);
  const int c0 = std::max(0, a.col), c1 = std::min(gg.cols() - 1, b.col);
  // Pull: every global cell centre in the box, mapped back into the local frame.
  withRule(rule,
           [&](auto r) { pull<decltype(r)::value>(global, local, q.inverse(), r0, r1, c0, c1); });
}

Grid growToInclude(const Grid& grid, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const GridGeometry& g = grid.geometry();
  const double c = g.cellCm();
  const Eigen::Vector2d& o = g.origin();
  const Eigen::Vector2d end = o + Eigen::Vector2d(g.sizeXCm(), g.sizeYCm());
  if (lo.x() >= o.x() && lo.y() >= o.y() && hi.x() <= end.x() && hi.y() <= end.y()) return grid;
  // Whole cells of the old lattice on each side.
  const int grow_lo_r = std::max(0, static_cast<int>(std::ceil((o.x() - lo.x()) / c)));
  const int grow_lo_c = std::max(0, static_cast<int>(std::ceil((o.y() - lo.y()) / c)));
  const int grow_hi_r = std::max(0, static_cast<int>(std::ceil((hi.x() - end.x()) / c)));
  const int grow_hi_c = std::max(0, static_cast<int>(std::ceil((hi.y() - end.y()) / c)));
  const GridGeometry ng(g.rows() + grow_lo_r + grow_hi_r, g.cols() + grow_lo_c + grow_hi_c, c,
                        o - c * Eigen::Vector2d(grow_lo_r, grow_lo_c));
  Grid out(ng);
  out.data().block(grow_lo_r, grow_lo_c, g.rows(), g.cols()) = grid.data();
  return out;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> footprint(const GridGeometry& local,
                                                      const Pose2D& pose) {
  const Eigen::Vector2d& o = local.origin();
  Eigen::Vector2d lo = pose.apply(o), hi = lo;
  for (const Eigen::Vector2d& d :
       {Eigen::Vector2d(local.sizeXCm(), 0), Eigen::Vector2d(0, local.sizeYCm()),
        Eigen::Vector2d(local.sizeXCm(), local.sizeYCm())}) {
    const Eigen::Vector2d p = pose.apply(o + d);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

}  // namespace gridfuse
