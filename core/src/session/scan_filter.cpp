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

std::vector<Eigen::Vector2d> placePhantoms(const ScanTrack& track, int count,
                                           std::mt19937_64& rng) {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (std::size_t k = 0; k < track.pose.size(); ++k) {
    const Pose2D& p = track.pose[k];
    x0 = k == 0 ? p.x : std::min(x0, p.x);
    x1 = k == 0 ? p.x : std::max(x1, p.x);
    y0 = k == 0 ? p.y : std::min(y0, p.y);
    y1 = k == 0 ? p.y : std::max(y1, p.y);
  }
  constexpr double kMargin = 200.0;
  std::uniform_real_distribution<double> ux(x0 - kMargin, x1 + kMargin);
  std::uniform_real_distribution<double> uy(y0 - kMargin, y1 + kMargin);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const double x = ux(rng);
    out.emplace_back(x, uy(rng));
  }
  return out;
}

ScanFilterState::ScanFilterState(ScanFilter filter, std::uint64_t seed)
    : filter_(std::move(filter)), rng_(seed) {
  for (const ScanFault& f : filter_.faults) {
    if (f.kind != ScanFault::Kind::kPhantom || !filter_.track) continue;
    std::vector<Eigen::Vector2d> more = placePhantoms(*filter_.track, f.count, rng_);
    phantoms_.insert(phantoms_.end(), more.begin(), more.end());
    phantom_radius_cm_ = f.value;
  }
}

namespace {

bool isReturn(float r, double max_range) {
  return std::isfinite(r) && r >= 0 && (max_range <= 0 || r < max_range);
}

// Distance along the unit direction `d` from `o` to the nearest phantom disc in front, or +inf.
double phantomHit(const std::vector<Eigen::Vector2d>& centres, double radius,
                  const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& c : centres) {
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
          const double t = phantomHit(phantoms_, phantom_radius_cm_, o, {std::cos(a), std::sin(a)});
          if (t < r && (max_range <= 0 || t < max_range)) r = static_cast<float>(t);
        }
        break;
      }
    }
  }
  return s;
}

}  // namespace gridfuse
