#pragma once

#include <span>
#include <vector>

namespace gridfuse::plugins {

/// Trapezoidal fuzzy set (a, b, c, d) on [0, 1]: membership 1 on [b, c], linear on [a, b] and
/// [c, d], 0 outside; a = b or c = d gives a flat shoulder (algorithms.md §6.2).
struct Trapezoid {
  double a = 0, b = 0, c = 0, d = 0;

  [[nodiscard]] double operator()(double x) const {
    if (x >= b && x <= c) return 1.0;
    if (x > a && x < b) return (x - a) / (b - a);
    if (x > c && x < d) return (d - x) / (d - c);
    return 0.0;
  }
};

/// A consequent set clipped at a rule's firing strength.
struct Clipped {
  Trapezoid set;
  double level = 0;
};

/// ∫ m(y) dy and ∫ y·m(y) dy over [0, 1] of m(y) = max_k min(level_k, set_k(y)), computed
/// exactly: m is piecewise linear, so it is integrated between all of its possible kinks
/// (set corners, clip crossings and pairwise edge intersections) with the trapezoid rule, which
/// is exact for linear pieces.
struct AreaMoment {
  double area = 0;
  double moment = 0;
};
[[nodiscard]] AreaMoment integrate(std::span<const Clipped> sets);

/// Centroid of the max-aggregate of `sets`; 0 if the aggregate is empty (algorithms.md §6.2).
[[nodiscard]] double centroid(std::span<const Clipped> sets);

}  // namespace gridfuse::plugins
