#pragma once

#include <cstddef>
#include <iterator>
#include <span>
#include <vector>

#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// A read-only sequence of grids held elsewhere: either an array of grids or an array of pointers
/// to grids, so that grids kept in different places (a host's buffers, the blackboard's latest
/// readings) are passed as one sequence without being copied into one array. Reads like a
/// `std::span<const Grid>`: `size()`, `grids[i]`, range-for. Like a span, it does not own what
/// it shows.
class GridSpan {
 public:
  class Iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Grid;
    using difference_type = std::ptrdiff_t;
    using pointer = const Grid*;
    using reference = const Grid&;

    Iterator() = default;
    reference operator*() const { return pointers_ != nullptr ? *pointers_[i_] : values_[i_]; }
    pointer operator->() const { return &**this; }
    Iterator& operator++() {
      ++i_;
      return *this;
    }
    Iterator operator++(int) {
      Iterator before = *this;
      ++i_;
      return before;
    }
    bool operator==(const Iterator& o) const { return i_ == o.i_; }

   private:
    friend class GridSpan;
    Iterator(const Grid* values, const Grid* const* pointers, std::size_t i)
        : values_(values), pointers_(pointers), i_(i) {}
    const Grid* values_ = nullptr;
    const Grid* const* pointers_ = nullptr;
    std::size_t i_ = 0;
  };

  GridSpan() = default;
  GridSpan(std::span<const Grid> grids)  // NOLINT(google-explicit-constructor)
      : values_(grids.data()), size_(grids.size()) {}
  GridSpan(const std::vector<Grid>& grids)  // NOLINT(google-explicit-constructor)
      : GridSpan(std::span<const Grid>(grids)) {}
  /// @pre every pointer is non-null.
  GridSpan(std::span<const Grid* const> grids)  // NOLINT(google-explicit-constructor)
      : pointers_(grids.data()), size_(grids.size()) {}
  GridSpan(const std::vector<const Grid*>& grids)  // NOLINT(google-explicit-constructor)
      : GridSpan(std::span<const Grid* const>(grids)) {}

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] const Grid& operator[](std::size_t i) const {
    return pointers_ != nullptr ? *pointers_[i] : values_[i];
  }
  [[nodiscard]] const Grid& front() const { return (*this)[0]; }
  [[nodiscard]] Iterator begin() const { return {values_, pointers_, 0}; }
  [[nodiscard]] Iterator end() const { return {values_, pointers_, size_}; }

 private:
  const Grid* values_ = nullptr;
  const Grid* const* pointers_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace gridfuse
