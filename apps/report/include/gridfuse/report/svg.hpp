#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gridfuse::report {

/// Line plot of one series per name over cycles (x = cycle, y = value), as a self-contained SVG
/// with a legend of `names`.
[[nodiscard]] std::string svgLinePlot(
    const std::string& title, const std::vector<std::string>& names,
    const std::vector<std::vector<std::pair<int, double>>>& series);

/// A box plot's numbers: quartiles (linear interpolation between order statistics), whiskers
/// at the furthest values within 1.5 × IQR of the box, the values beyond them.
struct BoxStats {
  double q1 = 0, median = 0, q3 = 0, low = 0, high = 0;
  std::vector<double> outliers;
};
[[nodiscard]] BoxStats boxStats(std::vector<double> values);

/// Box plots grouped along x: `values[group][series]` are one box (e.g. per experiment, one box
/// per algorithm over its repetitions), coloured per series with a legend of `names`.
[[nodiscard]] std::string svgBoxPlot(const std::string& title,
                                     const std::vector<std::string>& groups,
                                     const std::vector<std::string>& names,
                                     const std::vector<std::vector<std::vector<double>>>& values);

/// Critical-difference diagram (Demšar 2006): the algorithms on an axis of mean rank (1 = best),
/// the critical difference `cd` to scale, and a bar joining each homogeneous subgroup of two or
/// more (from `letters`, as `subgroupLetters` gives them).
[[nodiscard]] std::string svgCriticalDifference(const std::string& title,
                                                const std::vector<std::string>& names,
                                                const std::vector<double>& mean_rank, double cd,
                                                const std::vector<std::string>& letters);

}  // namespace gridfuse::report
