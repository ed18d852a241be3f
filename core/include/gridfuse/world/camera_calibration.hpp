#pragma once

#include <Eigen/Core>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// Pixel → floor calibration of the pan-tilt camera (algorithms.md §4.3, thesis Appendix V), in the
/// camera-pivot frame. Shared by the camera logical sensor and the simulator that renders for it,
/// so that a rendered scene point is detected where it was placed.
struct CameraCalibration {
  std::vector<double> x_poly{406.14,   -2.3348, 0.007846,
                             -1.54e-5, 1.59e-8, -6.17e-12};  ///< X(ρ) = Σ cₖρᵏ [cm]
  double lateral_gain = 60.459;                              ///< [cm]
  double lateral_col0 = 385;                                 ///< [px] column of the optical axis
  double lateral_row0 = 117;                                 ///< [px]
  double lateral_offset = 0.2418;                            ///< [cm]

  /// Forward distance X(ρ) [cm] of image row ρ.
  [[nodiscard]] double forward(double row) const {
    double x = 0, p = 1;
    for (const double c : x_poly) {
      x += c * p;
      p *= row;
    }
    return x;
  }
  /// Lateral distance to the right Y_r [cm] of pixel (row, col).
  [[nodiscard]] double right(double row, double col) const {
    return lateral_gain * (col - lateral_col0) / (row + lateral_row0) + lateral_offset;
  }
  /// Floor point in the camera frame (X forward, Y left) [cm] of pixel (row, col).
  [[nodiscard]] Eigen::Vector2d ground(double row, double col) const {
    return {forward(row), -right(row, col)};
  }
};

/// Parses `{x_poly: [...], lateral_gain, lateral_col0, lateral_row0, lateral_offset}`; absent keys
/// keep the thesis values. @throws ConfigError.
GRIDFUSE_API CameraCalibration parseCameraCalibration(const ConfigNode& node);

}  // namespace gridfuse
