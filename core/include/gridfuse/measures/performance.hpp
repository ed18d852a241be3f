#pragma once

#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Cohen's Type I rates of a logical-sensor map against a fused map (SPEC 5.1).
/// TT = OO, FF = EE, TF = OE, FT = EO in the thesis's other notation.
struct TypeIRates {
  double tt = 0.0;  ///< LS occupied given fused occupied
  double ff = 0.0;  ///< LS empty given fused empty
  double tf = 0.0;  ///< LS occupied given fused empty
  double ft = 0.0;  ///< LS empty given fused occupied

  /// United measure ½(TT + FF − TF − FT) (SPEC 5.1 / 11.3), in [−1, 1].
  [[nodiscard]] double um() const { return 0.5 * (tt + ff - tf - ft); }
};

/// Type I rates of `sensor` against `fused` (both binarised: > 0 is occupied), with the SPEC 5.1
/// degenerate cases: a fused map without occupied cells takes TT from the FF rate (FT = 1 − TT),
/// one without empty cells takes FF from the TT rate (TF = 1 − FF).
/// @pre both grids have the same shape.
GRIDFUSE_API TypeIRates typeI(const Grid& sensor, const Grid& fused);

/// Kapach's raw Type II measure: Σ over co-occupied cells of ((LS − F) / F)² (SPEC 5.2).
/// @pre both grids have the same shape.
GRIDFUSE_API double typeIIRaw(const Grid& sensor, const Grid& fused);

/// Type II normalised across sensors: raw / max raw (all 0 if the max is 0) (SPEC 5.2).
GRIDFUSE_API std::vector<double> typeIINormalized(const std::vector<double>& raw);

}  // namespace gridfuse
