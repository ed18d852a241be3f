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

}  // namespace gridfuse::report
