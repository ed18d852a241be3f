#pragma once

#include <Eigen/Core>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "gridfuse/grid/geometry.hpp"
#include "gridfuse/grid/huge_pages.hpp"

namespace gridfuse {

/// A grid of values over a `GridGeometry`: a value type (copyable, movable, comparable).
///
/// Storage is a row-major Eigen array, so whole-grid Eigen expressions work on `data()` and a
/// row of the grid (one X strip) is contiguous.
template <typename T>
class BasicGrid {
 public:
  using Scalar = T;
  using Array = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  explicit BasicGrid(GridGeometry geometry, T fill = T{0})
      : geometry_(std::move(geometry)), data_(storage(geometry_)) {
    data_.setConstant(fill);
  }

  /// @pre `data` has `geometry.rows()` × `geometry.cols()` entries.
  BasicGrid(GridGeometry geometry, Array data)
      : geometry_(std::move(geometry)), data_(std::move(data)) {
    assert(data_.rows() == geometry_.rows() && data_.cols() == geometry_.cols());
  }

  /// A grid whose cells hold no defined value yet: for a pass that writes every cell before any
  /// is read (fusion kernels), so that the cells are not filled twice.
  [[nodiscard]] static BasicGrid uninitialized(GridGeometry geometry) {
    Array data = storage(geometry);
    return BasicGrid(std::move(geometry), std::move(data));
  }

  /// Storage for a grid over `geometry`, its cells undefined, asked to be backed by huge pages
  /// (adviseHugePages) before anything is written to it.
  [[nodiscard]] static Array storage(const GridGeometry& geometry) {
    Array data(geometry.rows(), geometry.cols());
    adviseHugePages(data.data(), static_cast<std::size_t>(data.size()) * sizeof(T));
    return data;
  }

  BasicGrid(const BasicGrid& other) : geometry_(other.geometry_), data_(storage(geometry_)) {
    data_ = other.data_;
  }
  BasicGrid& operator=(const BasicGrid& other) {
    if (this != &other) {
      // A grid of the same size keeps its storage.
      if (data_.rows() != other.data_.rows() || data_.cols() != other.data_.cols()) {
        data_ = storage(other.geometry_);
      }
      data_ = other.data_;
      geometry_ = other.geometry_;
    }
    return *this;
  }
  BasicGrid(BasicGrid&&) noexcept = default;
  BasicGrid& operator=(BasicGrid&&) noexcept = default;
  ~BasicGrid() = default;

  [[nodiscard]] const GridGeometry& geometry() const { return geometry_; }
  [[nodiscard]] int rows() const { return geometry_.rows(); }
  [[nodiscard]] int cols() const { return geometry_.cols(); }

  [[nodiscard]] const Array& data() const { return data_; }
  [[nodiscard]] Array& data() { return data_; }

  [[nodiscard]] T operator()(int row, int col) const { return data_(row, col); }
  [[nodiscard]] T& operator()(int row, int col) { return data_(row, col); }
  [[nodiscard]] T at(Index idx) const { return data_(idx.row, idx.col); }
  [[nodiscard]] T& at(Index idx) { return data_(idx.row, idx.col); }

  /// Sets every cell to `value`.
  void fill(T value) { data_.setConstant(value); }

  friend bool operator==(const BasicGrid& a, const BasicGrid& b) {
    return a.geometry_ == b.geometry_ && (a.data_ == b.data_).all();
  }

 private:
  GridGeometry geometry_;
  Array data_;
};

/// Evidence grid: one 32-bit cell per grid cell, in three states.
///
/// - n > 0: occupied, with the thesis's count (how many times a sensor declared the cell occupied);
/// - `kFree` (−1): observed free (a laser beam crossed it, a sonar cone's interior, the camera's
///   floor without a blob);
/// - `kUnknown` (0): never observed.
///
/// The thesis's algorithms read the *count view* max(cell, 0): free and unknown are both its
/// "empty", so they see exactly the binary counts they were written for (`cell > 0` is the only
/// test they make). Evidence-aware algorithms (log-odds, evidential) tell free from unknown.
using Grid = BasicGrid<std::int32_t>;
/// A cell seen free.
inline constexpr std::int32_t kFree = -1;
/// A cell never observed.
inline constexpr std::int32_t kUnknown = 0;
/// Real-valued grid (weights, probabilities, log-odds).
using WeightGrid = BasicGrid<float>;

}  // namespace gridfuse
