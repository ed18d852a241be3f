#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/paste.hpp"

namespace gridfuse {

/// Cohen's Type I rates of a logical-sensor map against a fused map (algorithms.md §5.1).
/// TT = OO, FF = EE, TF = OE, FT = EO in the thesis's other notation.
struct TypeIRates {
  double tt = 0.0;  ///< LS occupied given fused occupied
  double ff = 0.0;  ///< LS empty given fused empty
  double tf = 0.0;  ///< LS occupied given fused empty
  double ft = 0.0;  ///< LS empty given fused occupied

  /// United measure ½(TT + FF − TF − FT) (algorithms.md §5.1 / 11.3), in [−1, 1].
  [[nodiscard]] double um() const { return 0.5 * (tt + ff - tf - ft); }
};

/// Cell counts from which Type I rates follow; fusion kernels accumulate them while fusing.
struct TypeICounts {
  long both = 0;            ///< LS > 0 and fused > 0
  long ls_occupied = 0;     ///< LS > 0
  long fused_occupied = 0;  ///< fused > 0
  long cells = 0;
};

/// Type I rates from counts (algorithms.md §5.1, with its degenerate cases).
GRIDFUSE_API TypeIRates typeIFromCounts(const TypeICounts& counts);

/// Sums from which the agreement measure follows; fusion kernels accumulate them while fusing.
struct AgreementSums {
  double value_ratio_sum = 0;  ///< Σ min/max over co-occupied cells
  long union_occupied = 0;     ///< cells occupied in either map
  long fused_empty = 0;        ///< cells empty in the fused map
  long both_empty = 0;         ///< cells empty in both
};

/// Agreement from sums (see `agreement`).
GRIDFUSE_API double agreementFromSums(const AgreementSums& sums);

/// Type I rates of `sensor` against `fused` (both binarised: > 0 is occupied), with the
/// algorithms.md §5.1 degenerate cases: a fused map without occupied cells takes TT from the FF
/// rate (FT = 1 − TT), one without empty cells takes FF from the TT rate (TF = 1 − FF).
/// @pre both grids have the same shape.
GRIDFUSE_API TypeIRates typeI(const Grid& sensor, const Grid& fused);

/// Kapach's raw Type II measure: Σ over co-occupied cells of ((LS − F) / F)² (algorithms.md §5.2).
/// @pre both grids have the same shape.
GRIDFUSE_API double typeIIRaw(const Grid& sensor, const Grid& fused);

/// A sensor grid's occupied cells (> 0), as flat row-major indices in storage order: all that
/// Type I and Type II read of the sensor. A laser's local grid has a few hundred of them among
/// hundreds of thousands of cells, so measuring it against several fused maps through this list
/// costs one pass over the sensor grid instead of one pass over both grids per fused map.
struct OccupiedCells {
  std::vector<long> index;
  long cells = 0;  ///< cells of the grid
};

/// The occupied cells of `sensor`.
GRIDFUSE_API OccupiedCells occupiedCells(const Grid& sensor);
/// The same list, reading only the cells of `window`'s box (clamped to the grid): the caller
/// knows the others hold none (they lie outside the sensor's observed window).
GRIDFUSE_API OccupiedCells occupiedCells(const Grid& sensor, const CellWindow& window);

/// Cells of `grid` that are > 0; with a row range, those of rows [row0, row1), which the caller
/// knows hold all of them.
GRIDFUSE_API long countOccupied(const Grid& grid, int row0 = 0,
                                int row1 = std::numeric_limits<int>::max());

/// `typeI(sensor, fused)` from the sensor's occupied cells and `countOccupied(fused)`: the same
/// counts, so the same rates.
GRIDFUSE_API TypeIRates typeI(const OccupiedCells& sensor, const Grid& fused, long fused_occupied);

/// `typeIIRaw(sensor, fused)` from the sensor's occupied cells: bit for bit the same sum (the
/// terms are added in storage order, as the whole-grid sum adds them; the others are +0).
/// @pre `occupied` is `occupiedCells(sensor)`.
GRIDFUSE_API double typeIIRaw(const OccupiedCells& occupied, const Grid& sensor, const Grid& fused);

/// Type II normalised across sensors: raw / max raw (all 0 if the max is 0) (algorithms.md §5.2).
GRIDFUSE_API std::vector<double> typeIINormalized(const std::vector<double>& raw);

/// GridFuse's `agreement` measure (algorithms.md §6.5, not from the thesis), in [0, 1]:
///   ½ · (A_occ + A_emp), where
///   A_occ = mean over cells occupied in either map of min(l, f) / max(l, f) (0 where only one
///           map marks the cell; 1 if neither map has an occupied cell), and
///   A_emp = share of the fused map's empty cells that the sensor also leaves empty (A_occ if the
///           fused map has no empty cell).
/// Identical maps score 1; every added disagreement (a cell marked by one map only, a value
/// further from the other, an empty cell the sensor marks) lowers it. Unlike Type II it rewards
/// agreement on empty cells and on values, and unlike Type I it sees the counts.
/// @pre both grids have the same shape.
GRIDFUSE_API double agreement(const Grid& sensor, const Grid& fused);

/// How an adaptive algorithm smooths a sensor's performance measure over cycles.
enum class Smoothing {
  /// The thesis prose: the value used at cycle t is (p^{t−1} + p^{t−2}) / 2.
  kTwoPoint,
  /// The thesis appendix code: p̄^t = (p^t + p̄^{t−1}) / 2, and p̄^{t−1} is used at cycle t.
  kExponential,
};

/// Parses `two_point` or `exponential`; `std::nullopt` otherwise.
GRIDFUSE_API std::optional<Smoothing> parseSmoothing(std::string_view text);

/// A smoothed performance measure. Before the first feedback both smoothings start from the
/// configured initial value (p^{−1} = p^{−2} = p̄^{−1} = initial).
class SmoothedMeasure {
 public:
  explicit SmoothedMeasure(double initial = 0.0, Smoothing smoothing = Smoothing::kTwoPoint)
      : smoothing_(smoothing), last_(initial), before_(initial) {}
  /// The value to use in the coming cycle.
  [[nodiscard]] double value() const {
    return smoothing_ == Smoothing::kTwoPoint ? 0.5 * (last_ + before_) : last_;
  }
  /// The last measure recorded (two-point), or the smoothed value (exponential).
  [[nodiscard]] double last() const { return last_; }
  /// Records the measure computed from this cycle's feedback.
  void push(double p) {
    if (smoothing_ == Smoothing::kTwoPoint) {
      before_ = last_;
      last_ = p;
    } else {
      last_ = 0.5 * (p + last_);
    }
  }
  /// Replaces the value `value()` returns (the exponential smoothing's normalisation step).
  void rescale(double factor) {
    last_ *= factor;
    before_ *= factor;
  }

 private:
  Smoothing smoothing_;
  double last_;
  double before_;
};

}  // namespace gridfuse
