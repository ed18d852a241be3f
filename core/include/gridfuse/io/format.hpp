#pragma once

#include <string>
#include <string_view>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// A number as a person wrote it: the shortest text that reads back as the same double
/// ("0.1", "402.530407565983", "1e-07", "inf").
[[nodiscard]] GRIDFUSE_API std::string formatNumber(double v);

/// A measured number to `significant` digits with its unit: "402.5 cm", "12 deg", "0.0213".
/// An empty unit prints the number alone.
[[nodiscard]] GRIDFUSE_API std::string formatQuantity(double v, std::string_view unit,
                                                      int significant = 4);

/// A wall-clock duration: "850 ms", "14.7 s", "3 min 05 s", "2 h 04 min".
[[nodiscard]] GRIDFUSE_API std::string formatDuration(double seconds);

/// A distance given in cm: "35 cm" below a metre, "4.0 m" below a kilometre, "1.25 km" beyond.
[[nodiscard]] GRIDFUSE_API std::string formatDistance(double cm);

}  // namespace gridfuse
