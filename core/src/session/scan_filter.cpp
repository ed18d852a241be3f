#include "gridfuse/session/scan_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gridfuse {

Pose2D ScanTrack::poseAt(double t) const {
  if (time_s.empty()) return {};
  const auto it = std::upper_bound(time_s.begin(), time_s.end(), t);
  if (it == time_s.begin()) return pose.front();
  if (it == time_s.end()) return pose.back();
  const auto k = static_cast<std::size_t>(it - time_s.begin());
  const double t0 = time_s[k - 1], t1 = time_s[k];
  const double u = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  return Pose2D::interpolate(pose[k - 1], pose[k], u);
}

ScanFilterState::ScanFilterState(ScanFilter filter, std::uint64_t seed)
    : filter_(std::move(filter)), rng_(seed) {
  // Phantom discs drawn uniformly over the trajectory's bounding box, grown by 2 m.
  for (const ScanFault& f : filter_.faults) {
    if (f.kind != ScanFault::Kind::kPhantom || !filter_.track || filter_.track->pose.empty())
      continue;
    const std::vector<Pose2D>& poses = filter_.track->pose;
    const auto [xl, xh] = std::minmax_element(
        poses.begin(), poses.end(), [](const Pose2D& a, const Pose2D& b) { return a.x < b.x; });
    const auto [yl, yh] = std::minmax_element(
        poses.begin(), poses.end(), [](const Pose2D& a, const Pose2D& b) { return a.y < b.y; });
    constexpr double kMargin = 200.0;
    std::uniform_real_distribution<double> ux(xl->x - kMargin, xh->x + kMargin);
    std::uniform_real_distribution<double> uy(yl->y - kMargin, yh->y + kMargin);
    for (int i = 0; i < f.count; ++i) {
      const double x = ux(rng_);
      phantoms_.push_back({{x, uy(rng_)}, f.value});
    }
  }
}

namespace {

bool isReturn(float r, double max_range) {
  return std::isfinite(r) && r >= 0 && (max_range <= 0 || r < max_range);
}

// Distance along the unit direction `d` from `o` to the nearest disc (centre, radius) in front,
// or +inf.
template <typename Discs>
double phantomHit(const Discs& discs, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [c, radius] : discs) {
    const Eigen::Vector2d oc = c - o;
    const double along = oc.dot(d);
    const double miss2 = oc.squaredNorm() - along * along;
    if (miss2 > radius * radius) continue;
    const double half = std::sqrt(radius * radius - miss2);
    const double t = along - half >= 0 ? along - half : along + half;  // inside: the far side
    if (t >= 0) best = std::min(best, t);
  }
  return best;
}

}  // namespace

std::optional<RangeScan> ScanFilterState::apply(const RangeScan& in, std::uint64_t index,
                                                double time_s) {
  const auto* sel = filter_.scans.get();
  if (sel != nullptr && (index >= sel->size() || (*sel)[index] == 0)) return std::nullopt;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const ScanFault& f : filter_.faults) {
    if (f.kind == ScanFault::Kind::kDropScans && unit(rng_) < f.value) return std::nullopt;
  }
  RangeScan s;
  s.pose = in.pose;
  s.mount = in.mount;
  s.max_range_cm = in.max_range_cm;
  if (filter_.beam_every > 1) {
    const auto every = static_cast<std::size_t>(filter_.beam_every);
    const auto phase = static_cast<std::size_t>(filter_.beam_phase);
    s.start_angle = in.start_angle + static_cast<double>(phase) * in.increment;
    s.increment = in.increment * static_cast<double>(every);
    for (std::size_t b = phase; b < in.ranges_cm.size(); b += every)
      s.ranges_cm.push_back(in.ranges_cm[b]);
  } else {
    s.start_angle = in.start_angle;
    s.increment = in.increment;
    s.ranges_cm = in.ranges_cm;
  }
  if (const double cut = filter_.max_range_cm; cut > 0) {
    const double max = s.max_range_cm;
    for (float& r : s.ranges_cm) {
      if (r >= cut && !(max > 0 && r >= max)) r = std::numeric_limits<float>::quiet_NaN();
    }
    if (max <= 0 || cut < max) s.max_range_cm = cut;
  }
  const double max_range = s.max_range_cm;
  for (const ScanFault& f : filter_.faults) {
    switch (f.kind) {
      case ScanFault::Kind::kDropScans:
        break;
      case ScanFault::Kind::kTimeOffset:
        if (filter_.track) {
          const double stamp = s.pose.stamp;
          s.pose = filter_.track->poseAt(time_s + f.value);
          s.pose.stamp = stamp;
        }
        break;
      case ScanFault::Kind::kMount:
        s.mount = s.mount.compose(f.mount);
        break;
      case ScanFault::Kind::kDropBeams:
        for (float& r : s.ranges_cm) {
          if (unit(rng_) < f.value) r = std::numeric_limits<float>::quiet_NaN();
        }
        break;
      case ScanFault::Kind::kNoise: {
        std::normal_distribution<double> n(0.0, f.value);
        for (float& r : s.ranges_cm) {
          if (isReturn(r, max_range)) {
            const double noisy = std::max(0.0, r + n(rng_));
            r = static_cast<float>(max_range > 0 ? std::min(noisy, std::nextafter(max_range, 0.0))
                                                 : noisy);
          }
        }
        break;
      }
      case ScanFault::Kind::kPhantom: {
        const Pose2D sensor = s.pose.compose(s.mount);
        const Eigen::Vector2d o(sensor.x, sensor.y);
        for (std::size_t b = 0; b < s.ranges_cm.size(); ++b) {
          float& r = s.ranges_cm[b];
          if (!(std::isfinite(r) && r >= 0)) continue;
          const double a = sensor.yaw + s.start_angle + static_cast<double>(b) * s.increment;
          const double t = phantomHit(phantoms_, o, {std::cos(a), std::sin(a)});
          if (t < r && (max_range <= 0 || t < max_range)) r = static_cast<float>(t);
        }
        break;
      }
    }
  }
  return s;
}

}  // namespace gridfuse
