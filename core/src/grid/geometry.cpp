#include "gridfuse/grid/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gridfuse/error.hpp"

namespace gridfuse {

GridGeometry::GridGeometry(int rows, int cols, double cell_cm, Eigen::Vector2d origin_cm)
    : rows_(rows), cols_(cols), cell_cm_(cell_cm), origin_(std::move(origin_cm)) {
  if (rows <= 0 || cols <= 0) {
    std::ostringstream msg;
    msg << "grid must have at least one cell, got " << rows << " x " << cols;
    throw ConfigError(msg.str());
  }
  if (!(cell_cm > 0.0) || !std::isfinite(cell_cm)) {
    throw ConfigError("cell size must be a positive number of centimetres");
  }
  if (!origin_.allFinite()) throw ConfigError("grid origin must be finite");
}

namespace {
int wholeCells(double size_cm, double cell_cm, const char* axis) {
  const double n = size_cm / cell_cm;
  const double rounded = std::round(n);
  if (!(size_cm > 0.0) || std::abs(n - rounded) > 1e-9 * std::max(1.0, n)) {
    std::ostringstream msg;
    msg << axis << " extent " << size_cm << " cm is not a positive whole number of " << cell_cm
        << " cm cells";
    throw ConfigError(msg.str());
  }
  constexpr double kMaxSide = 1 << 30;
  if (rounded > kMaxSide) {
    std::ostringstream msg;
    msg << axis << " extent " << size_cm << " cm is " << rounded << " cells of " << cell_cm
        << " cm; at most " << kMaxSide << " per side";
    throw ConfigError(msg.str());
  }
  return static_cast<int>(rounded);
}
}  // namespace

GridGeometry GridGeometry::fromExtent(double size_x_cm, double size_y_cm, double cell_cm,
                                      Eigen::Vector2d origin_cm) {
  if (!(cell_cm > 0.0) || !std::isfinite(cell_cm)) {
    throw ConfigError("cell size must be a positive number of centimetres");
  }
  const int rows = wholeCells(size_x_cm, cell_cm, "X");  // X first: errors in a fixed order
  const int cols = wholeCells(size_y_cm, cell_cm, "Y");
  return GridGeometry(rows, cols, cell_cm, std::move(origin_cm));
}

GridGeometry GridGeometry::centred(double size_x_cm, double size_y_cm, double cell_cm) {
  return fromExtent(size_x_cm, size_y_cm, cell_cm, Eigen::Vector2d(0.0, -size_y_cm / 2.0));
}

Index GridGeometry::unboundedIndexOf(const Eigen::Vector2d& p) const {
  // Saturated, so that a far or non-finite point gives an index outside every grid, never UB.
  const auto cell = [](double v) {
    constexpr double kLimit = 1 << 30;
    return static_cast<int>(std::isnan(v) ? -kLimit : std::clamp(std::floor(v), -kLimit, kLimit));
  };
  const Eigen::Vector2d q = (p - origin_) / cell_cm_;
  return {cell(q.x()), cell(q.y())};
}

}  // namespace gridfuse
