#pragma once

// A reading type GridFuse's core does not know: planar points in the sensor frame. The driver
// that publishes it and the logical sensor that reads it both include this header; the host only
// checks that the two agree on its name and version when it wires them.

#include <gridfuse/grid/pose.hpp>
#include <gridfuse/reading/reading.hpp>
#include <vector>

#ifndef EXAMPLE_POINT_CLOUD_VERSION
#define EXAMPLE_POINT_CLOUD_VERSION 1
#endif

namespace example {

struct PointCloud2D {
  gridfuse::Pose2D pose;          ///< robot pose at capture [cm, rad]
  gridfuse::Pose2D mount;         ///< sensor pose in the robot frame [cm, rad]
  std::vector<float> x_cm, y_cm;  ///< points in the sensor frame [cm]
};

}  // namespace example

GRIDFUSE_READING_TYPE(example::PointCloud2D, "example.PointCloud2D", EXAMPLE_POINT_CLOUD_VERSION)
