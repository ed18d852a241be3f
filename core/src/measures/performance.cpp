#include "gridfuse/measures/performance.hpp"

#include <algorithm>
#include <cassert>
#include <utility>
#include <vector>

#include "gridfuse/kernels/simd.hpp"

namespace gridfuse {

std::optional<Smoothing> parseSmoothing(std::string_view text) {
  if (text == "two_point") return Smoothing::kTwoPoint;
  if (text == "exponential") return Smoothing::kExponential;
  return std::nullopt;
}

TypeIRates typeIFromCounts(const TypeICounts& c) {
  const double tt = static_cast<double>(c.both);
  const double ft = static_cast<double>(c.fused_occupied - c.both);
  const double tf = static_cast<double>(c.ls_occupied - c.both);
  const double ff = static_cast<double>(c.cells - c.ls_occupied - c.fused_occupied + c.both);
  const bool has_occupied = c.fused_occupied > 0;
  const bool has_empty = c.fused_occupied < c.cells;
  // Rates of the classes the fused map has; the other class borrows (Kapach & Edan 2007,
  // Type I performance measure).
  TypeIRates r;
  if (has_occupied) {
    r.tt = tt / (tt + ft);
    r.ft = ft / (tt + ft);
  }
  if (has_empty) {
    r.ff = ff / (ff + tf);
    r.tf = tf / (ff + tf);
  }
  if (!has_occupied) {
    r.tt = r.ff;
    r.ft = 1.0 - r.tt;
  }
  if (!has_empty) {
    r.ff = r.tt;
    r.tf = 1.0 - r.ff;
  }
  return r;
}

TypeIRates typeI(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const std::int32_t* s = sensor.data().data();
  const std::int32_t* f = fused.data().data();
  const long n = sensor.data().size();
  long both = 0, ls = 0, fo = 0;
  for (long i = 0; i < n; ++i) {  // one pass, branch-free: vectorises
    const long a = s[i] > 0, b = f[i] > 0;
    both += a & b;
    ls += a;
    fo += b;
  }
  return typeIFromCounts({both, ls, fo, n});
}

double typeIIRaw(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const auto s = sensor.data().cast<double>();
  const auto f = fused.data().cast<double>();
  const auto both = (sensor.data() > 0) && (fused.data() > 0);
  // Cells where F = 0 are masked out before the division can matter.
  return both.select(((s - f) / f.max(1.0)).square(), 0.0).sum();
}

namespace {

// The flat cells of rows [row0, row1) of `grid`, clamped to the grid.
std::pair<long, long> rowCells(const Grid& grid, int row0, int row1) {
  const long cols = grid.cols();
  const int r0 = std::clamp(row0, 0, grid.rows()), r1 = std::clamp(row1, r0, grid.rows());
  return {r0 * cols, r1 * cols};
}

// The host runs these two over the local grids every cycle: compiled for AVX2 as well as
// baseline x86-64 (kernels/simd.hpp), integer operations only.

// Appends to `index` the cells of [begin, end) that are > 0, in order.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) void appendOccupied(const std::int32_t* const d,
                                                                   long begin, long end,
                                                                   std::vector<long>& index) {
  // Blocks of 64 cells are tested with one branch (the block's maximum vectorises); the few
  // blocks holding an occupied cell are then read cell by cell.
  constexpr long kBlock = 64;
  long i = begin;
  for (; i + kBlock <= end; i += kBlock) {
    std::int32_t m = 0;
    for (long k = 0; k < kBlock; ++k) m = std::max(m, d[i + k]);
    if (m <= 0) continue;
    for (long k = i; k < i + kBlock; ++k) {
      if (d[k] > 0) index.push_back(k);
    }
  }
  for (; i < end; ++i) {
    if (d[i] > 0) index.push_back(i);
  }
}

// How many cells of [begin, end) are > 0.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) long countPositive(const std::int32_t* const d,
                                                                  long begin, long end) {
  // 32-bit counts per block vectorise (a 64-bit count would be widened cell by cell).
  constexpr long kBlock = 1L << 20;
  long count = 0;
  for (long b = begin; b < end; b += kBlock) {
    const long e = std::min(end, b + kBlock);
    std::int32_t k = 0;
    for (long i = b; i < e; ++i) k += d[i] > 0 ? 1 : 0;
    count += k;
  }
  return count;
}

}  // namespace

OccupiedCells occupiedCells(const Grid& sensor) {
  return occupiedCells(sensor, CellWindow::all(sensor.geometry()));
}

OccupiedCells occupiedCells(const Grid& sensor, const CellWindow& window) {
  OccupiedCells out;
  out.cells = sensor.data().size();
  const auto [r0, r1, c0, c1] = window.within(sensor.geometry());
  const long cols = sensor.cols();
  const std::int32_t* const d = sensor.data().data();
  if (c0 == 0 && c1 == cols) {
    appendOccupied(d, r0 * cols, r1 * cols, out.index);  // whole rows: one run
  } else {
    for (long row = r0 * cols; row < r1 * cols; row += cols)
      appendOccupied(d, row + c0, row + c1, out.index);
  }
  return out;
}

long countOccupied(const Grid& grid, int row0, int row1) {
  const auto [begin, end] = rowCells(grid, row0, row1);
  return countPositive(grid.data().data(), begin, end);
}

TypeIRates typeI(const OccupiedCells& sensor, const Grid& fused, long fused_occupied) {
  assert(sensor.cells == fused.data().size());
  const std::int32_t* const f = fused.data().data();
  long both = 0;
  for (const long i : sensor.index) both += f[i] > 0 ? 1 : 0;
  return typeIFromCounts(
      {both, static_cast<long>(sensor.index.size()), fused_occupied, sensor.cells});
}

double typeIIRaw(const OccupiedCells& occupied, const Grid& sensor, const Grid& fused) {
  assert(occupied.cells == sensor.data().size() && occupied.cells == fused.data().size());
  const std::int32_t* const s = sensor.data().data();
  const std::int32_t* const f = fused.data().data();
  double sum = 0.0;
  for (const long i : occupied.index) {
    if (f[i] <= 0) continue;
    const double t = (static_cast<double>(s[i]) - f[i]) / static_cast<double>(f[i]);
    sum += t * t;
  }
  return sum;
}

std::vector<double> typeIINormalized(const std::vector<double>& raw) {
  std::vector<double> out(raw.size(), 0.0);
  const double mx = raw.empty() ? 0.0 : *std::max_element(raw.begin(), raw.end());
  if (mx > 0.0) {
    for (std::size_t i = 0; i < raw.size(); ++i) out[i] = raw[i] / mx;
  }
  return out;
}

double agreementFromSums(const AgreementSums& a) {
  const double a_occ =
      a.union_occupied > 0 ? a.value_ratio_sum / static_cast<double>(a.union_occupied) : 1.0;
  const double a_emp = a.fused_empty > 0
                           ? static_cast<double>(a.both_empty) / static_cast<double>(a.fused_empty)
                           : a_occ;
  return 0.5 * (a_occ + a_emp);
}

double agreement(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const auto l = sensor.data().max(0).cast<double>();
  const auto f = fused.data().max(0).cast<double>();
  AgreementSums a;
  a.union_occupied = ((l > 0) || (f > 0)).count();
  a.value_ratio_sum = ((l > 0) && (f > 0)).select(l.min(f) / l.max(f).max(1.0), 0.0).sum();
  a.fused_empty = (f <= 0).count();
  a.both_empty = ((f <= 0) && (l <= 0)).count();
  return agreementFromSums(a);
}

}  // namespace gridfuse
