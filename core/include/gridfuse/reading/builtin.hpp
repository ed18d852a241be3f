#pragma once

// The reading types every GridFuse installation knows. A plugin may define more in a header of
// its own (see `reading.hpp`); these follow the same rules.

#include <cstdint>
#include <optional>
#include <vector>

#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/paste.hpp"
#include "gridfuse/grid/pose.hpp"
#include "gridfuse/reading/reading.hpp"

namespace gridfuse {

/// One planar laser scan. Beam n points along `start_angle + n·increment` in the sensor frame.
struct RangeScan {
  Pose2D pose;                   ///< robot pose at capture (odometry/world frame, [cm], [rad])
  Pose2D mount;                  ///< sensor pose in the robot frame
  double start_angle = 0.0;      ///< [rad] bearing of beam 0 (sensor frame)
  double increment = 0.0;        ///< [rad] between consecutive beams
  double max_range_cm = 0.0;     ///< [cm] readings at or beyond this are "no return"
  std::vector<float> ranges_cm;  ///< [cm]; NaN or negative = invalid
};

/// One reading of a ring of range transducers (sonar).
struct SonarRanges {
  struct Transducer {
    Pose2D mount;     ///< transducer pose in the robot frame ([cm], [rad])
    double range_cm;  ///< [cm]
  };
  Pose2D pose;                ///< robot pose at capture
  double max_range_cm = 0.0;  ///< [cm]
  std::vector<Transducer> transducers;
};

/// One camera image with its pan/tilt and the robot pose when it was captured.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;                 ///< 1 = grey, 3 = RGB (interleaved, row-major)
  std::vector<std::uint8_t> bytes;  ///< width · height · channels bytes
  double pan = 0.0;                 ///< [rad], from the robot's X axis, counter-clockwise
  double tilt = 0.0;                ///< [rad]
  Pose2D pose;                      ///< robot pose at capture
};

/// The images of one camera cycle (e.g. the four pan angles of the thesis lab), in capture order.
struct ImageSet {
  std::vector<Image> images;
};

/// A local grid in the robot frame of `pose`: what a logical sensor publishes on `ls/<name>` and
/// a fusion algorithm on `fusion/<name>`.
struct LocalGrid {
  Grid grid;
  Pose2D pose;
  /// A box of `grid`'s cells holding every cell that is not `kUnknown`, when the logical sensor
  /// knows one (the bounds of what it marked); the host then looks for the grid's observed window
  /// inside it only, instead of reading every cell. It must hold them all.
  std::optional<CellWindow> bounds;
};

}  // namespace gridfuse

GRIDFUSE_READING_TYPE(gridfuse::Pose2D, "Pose2D", 1)
GRIDFUSE_READING_TYPE(gridfuse::RangeScan, "RangeScan", 1)
GRIDFUSE_READING_TYPE(gridfuse::SonarRanges, "SonarRanges", 1)
GRIDFUSE_READING_TYPE(gridfuse::ImageSet, "ImageSet", 1)
GRIDFUSE_READING_TYPE(gridfuse::LocalGrid, "LocalGrid", 1)
