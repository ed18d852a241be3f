#pragma once

#include <Eigen/Core>
#include <optional>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Cell index: (row, column) = (i along X, j along Y).
struct Index {
  int row = 0;
  int col = 0;
  friend bool operator==(const Index&, const Index&) = default;
};

/// Immutable, validated description of a square-cell grid in some frame.
///
/// Cell (i, j) covers X ∈ [x0 + c·i, x0 + c·(i+1)) and Y ∈ [y0 + c·j, y0 + c·(j+1)), where
/// (x0, y0) is `origin()` and c is `cellCm()` (algorithms.md §2.1: rows along X, columns along Y,
/// column 0 the right-most strip).
class GRIDFUSE_API GridGeometry {
 public:
  /// @throws ConfigError if rows/cols are not positive or the cell size is not positive/finite.
  GridGeometry(int rows, int cols, double cell_cm, Eigen::Vector2d origin_cm);

  /// Grid of `size_x_cm` × `size_y_cm` [cm]; both must be whole multiples of `cell_cm`.
  /// @throws ConfigError if the sizes are not positive multiples of the cell size.
  static GridGeometry fromExtent(double size_x_cm, double size_y_cm, double cell_cm,
                                 Eigen::Vector2d origin_cm);

  /// The thesis-style local grid: X ∈ [0, size_x), Y centred on 0.
  static GridGeometry centred(double size_x_cm, double size_y_cm, double cell_cm);

  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] long cells() const { return static_cast<long>(rows_) * cols_; }
  [[nodiscard]] double cellCm() const { return cell_cm_; }                 ///< [cm/cell]
  [[nodiscard]] const Eigen::Vector2d& origin() const { return origin_; }  ///< [cm]
  [[nodiscard]] double sizeXCm() const { return rows_ * cell_cm_; }
  [[nodiscard]] double sizeYCm() const { return cols_ * cell_cm_; }

  [[nodiscard]] bool contains(Index idx) const {
    return idx.row >= 0 && idx.row < rows_ && idx.col >= 0 && idx.col < cols_;
  }
  /// Index of the cell containing `p` [cm]; `std::nullopt` outside the grid.
  [[nodiscard]] std::optional<Index> indexOf(const Eigen::Vector2d& p) const {
    const double qx = (p.x() - origin_.x()) / cell_cm_, qy = (p.y() - origin_.y()) / cell_cm_;
    // Compare in floating point first so huge coordinates cannot overflow the int conversion.
    if (!(qx >= 0.0 && qy >= 0.0 && qx < rows_ && qy < cols_)) return std::nullopt;
    return Index{static_cast<int>(qx), static_cast<int>(qy)};
  }
  /// Index of the cell containing `p` even when outside (may be negative or past the end).
  [[nodiscard]] Index unboundedIndexOf(const Eigen::Vector2d& p) const;
  /// Centre of cell `idx` [cm].
  [[nodiscard]] Eigen::Vector2d cellCenter(Index idx) const {
    return origin_ + Eigen::Vector2d((idx.row + 0.5) * cell_cm_, (idx.col + 0.5) * cell_cm_);
  }

  friend bool operator==(const GridGeometry& a, const GridGeometry& b) {
    return a.rows_ == b.rows_ && a.cols_ == b.cols_ && a.cell_cm_ == b.cell_cm_ &&
           a.origin_ == b.origin_;
  }

 private:
  int rows_;
  int cols_;
  double cell_cm_;
  Eigen::Vector2d origin_;
};

}  // namespace gridfuse
