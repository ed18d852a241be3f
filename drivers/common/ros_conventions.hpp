#pragma once

// ROS 1 conventions shared by the drivers that read ROS data (rosbag1 from bags, ros1 from a live
// master), so that a bag replayed offline and played to the live driver give the same readings.

#include <algorithm>
#include <cmath>
#include <gridfuse/grid/pose.hpp>
#include <string>
#include <vector>

namespace gridfuse::drivers::rosconv {

/// A frame name without its leading '/' (ROS 1 allowed both spellings).
inline std::string stripFrame(std::string s) {
  return !s.empty() && s.front() == '/' ? s.substr(1) : s;
}

/// The planar part of a pose [m] and quaternion: (x, y) [cm] and the yaw about z [rad].
inline Pose2D planar(double x, double y, double qx, double qy, double qz, double qw) {
  return {x * 100.0, y * 100.0, std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))};
}

/// One LaserScan range [m] as a RangeScan range [cm]: infinite readings are "no return" (the
/// maximum range); NaN and readings below `range_min` are error codes (NaN, counted invalid by the
/// logical sensor); 0, which some drivers use for "no return", is one when `range_min` is 0.
inline float rangeCm(float v, float range_min, double max_range_cm) {
  if (std::isinf(v)) return static_cast<float>(max_range_cm);
  if (!std::isfinite(v) || v < range_min) return std::nanf("");
  if (v == 0) return static_cast<float>(max_range_cm);
  return v * 100.0f;
}

/// A pose sample of a trajectory.
struct StampedPose {
  double t = 0;  ///< [s]
  Pose2D pose;
};

/// The trajectory `v` (sorted by time) at `t`: interpolated between the samples around `t`, or
/// the latest sample before `t` without `interpolate`; the first / last sample outside it.
inline Pose2D poseAt(const std::vector<StampedPose>& v, double t, bool interpolate) {
  auto it = std::lower_bound(v.begin(), v.end(), t,
                             [](const StampedPose& s, double x) { return s.t < x; });
  if (it == v.begin()) return v.front().pose;
  if (it == v.end()) return v.back().pose;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (!interpolate) return a.pose;
  return Pose2D::interpolate(a.pose, b.pose, b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0);
}

}  // namespace gridfuse::drivers::rosconv
