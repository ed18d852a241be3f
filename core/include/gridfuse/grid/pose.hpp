#pragma once

#include <Eigen/Core>
#include <cmath>

namespace gridfuse {

/// Planar pose (REP-103: X forward, Y left, yaw counter-clockwise) with the time it refers to.
struct Pose2D {
  double x = 0.0;      ///< [cm]
  double y = 0.0;      ///< [cm]
  double yaw = 0.0;    ///< [rad]
  double stamp = 0.0;  ///< [s] simulated or recorded time

  /// Maps a point given in this pose's frame into the parent frame.
  [[nodiscard]] Eigen::Vector2d apply(const Eigen::Vector2d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }

  /// Composition: `this ∘ other`, i.e. `other` expressed in this pose's frame, lifted to the
  /// parent.
  [[nodiscard]] Pose2D compose(const Pose2D& other) const {
    const Eigen::Vector2d t = apply({other.x, other.y});
    return {t.x(), t.y(), normalizeAngle(yaw + other.yaw), other.stamp};
  }

  /// The inverse transform (parent frame expressed in this pose's frame).
  [[nodiscard]] Pose2D inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, -yaw, stamp};
  }

  /// Pose of `other` relative to this pose: `this⁻¹ ∘ other`.
  [[nodiscard]] Pose2D between(const Pose2D& other) const { return inverse().compose(other); }

  /// Linear interpolation from `a` (u = 0) to `b` (u = 1), heading the short way round.
  [[nodiscard]] static Pose2D interpolate(const Pose2D& a, const Pose2D& b, double u) {
    return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
            normalizeAngle(a.yaw + u * normalizeAngle(b.yaw - a.yaw)),
            a.stamp + u * (b.stamp - a.stamp)};
  }

  [[nodiscard]] static double normalizeAngle(double a) {
    return std::atan2(std::sin(a), std::cos(a));
  }
};

[[nodiscard]] inline double degToRad(double deg) { return deg * M_PI / 180.0; }
[[nodiscard]] inline double radToDeg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace gridfuse
