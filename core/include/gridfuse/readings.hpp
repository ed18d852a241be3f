#pragma once

#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/pose.hpp"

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

/// The images of one camera cycle (e.g. the four pan angles of SPEC 3), in capture order.
struct ImageSet {
  std::vector<Image> images;
};

/// A local grid in the robot frame of `pose` (what a logical sensor publishes).
struct LocalGrid {
  Grid grid;
  Pose2D pose;
};

/// Everything a blackboard channel can hold. The order defines `ChannelType`.
using ChannelValue = std::variant<Pose2D, RangeScan, SonarRanges, ImageSet, LocalGrid>;

enum class ChannelType : std::uint8_t { kPose, kRangeScan, kSonarRanges, kImageSet, kLocalGrid };

[[nodiscard]] inline ChannelType typeOf(const ChannelValue& v) {
  return static_cast<ChannelType>(v.index());
}

[[nodiscard]] inline std::string_view toString(ChannelType t) {
  switch (t) {
    case ChannelType::kPose:
      return "Pose2D";
    case ChannelType::kRangeScan:
      return "RangeScan";
    case ChannelType::kSonarRanges:
      return "SonarRanges";
    case ChannelType::kImageSet:
      return "ImageSet";
    case ChannelType::kLocalGrid:
      return "LocalGrid";
  }
  return "?";
}

}  // namespace gridfuse
