#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "gridfuse/grid/pose.hpp"

namespace gridfuse {

/// Offsets [cm] of the thesis's disc stamp (algorithms.md §4.2, 4.3): for every radius ρ and every
/// angle ψ = 0, step, 2·step, … < 360°, the point ρ·(cos ψ, sin ψ). ρ = 0 contributes 360/step
/// copies of the centre, which is how one endpoint adds 12 to its own cell with a 30° step.
[[nodiscard]] inline std::vector<Eigen::Vector2d> discStamp(const std::vector<double>& radii_cm,
                                                            double step_deg) {
  std::vector<Eigen::Vector2d> out;
  for (const double rho : radii_cm) {
    for (double psi = 0; psi < 360.0 - 1e-9; psi += step_deg) {
      out.emplace_back(rho * std::cos(degToRad(psi)), rho * std::sin(degToRad(psi)));
    }
  }
  return out;
}

}  // namespace gridfuse
