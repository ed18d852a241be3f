#include "laser_endpoints.hpp"

#include "free_space.hpp"

#include <algorithm>
#include <cmath>
#include <gridfuse/plugin/api.hpp>
#include <gridfuse/sensors/stamp.hpp>

namespace gridfuse::plugins {

PluginInfo laserEndpointsInfo() {
  return {"laser_endpoints",
          PluginKind::kLogicalSensor,
          "1.0.0",
          "laser scan endpoints stamped as small discs (+12 per endpoint cell), optional ray free "
          "space",
          {{"stride",
            ParamType::kInt,
            "beams",
            "1",
            1.0,
            std::nullopt,
            {},
            "use beams 0, stride, 2·stride, ... (1 → LASER1, 3 → LASER2)"},
           {"stamp_radii_cm",
            ParamType::kNumberList,
            "cm",
            "[0, 2, 4]",
            0.0,
            std::nullopt,
            {},
            "radii of the stamped disc"},
           {"stamp_angle_step_deg",
            ParamType::kNumber,
            "deg",
            "30",
            1.0,
            360.0,
            {},
            "angle step around each radius"},
           {"mount",
            ParamType::kNumberList,
            "[cm, cm, deg]",
            "[-60, 0, 0]",
            std::nullopt,
            std::nullopt,
            {},
            "laser pose x, y, yaw relative to the local-grid origin"},
           {"mount_from_reading",
            ParamType::kBool,
            "",
            "false",
            std::nullopt,
            std::nullopt,
            {},
            "use the mount pose carried by each scan instead of `mount`"},
           {"max_range_cm",
            ParamType::kNumber,
            "cm",
            "0",
            0.0,
            std::nullopt,
            {},
            "readings at or beyond this are 'no return' (0: the scan's own maximum range)"},
           {"min_range_cm",
            ParamType::kNumber,
            "cm",
            "0",
            0.0,
            std::nullopt,
            {},
            "readings below this are invalid"},
           {"free_space",
            ParamType::kChoice,
            "",
            "none",
            std::nullopt,
            std::nullopt,
            {"none", "ray"},
            "'none' (thesis) or 'ray': mark cells crossed by each beam as observed free (-1)"}}};
}

void LaserEndpoints::onConfigure(const Params& params) {
  stride_ = static_cast<int>(params.integer("stride"));
  stamp_.clear();
  stamp_reach_ = 0;
  table_ = {};
  const double cell_cm = context().local_grid.cellCm();
  for (const Eigen::Vector2d& point :
       discStamp(params.numbers("stamp_radii_cm"), params.number("stamp_angle_step_deg"))) {
    const Eigen::Vector2d off = point / cell_cm;
    const auto same = std::find_if(stamp_.begin(), stamp_.end(),
                                   [&](const StampPoint& sp) { return sp.offset == off; });
    if (same != stamp_.end()) {
      ++same->weight;
    } else {
      stamp_.push_back({off, 1});
    }
    stamp_reach_ = std::max(stamp_reach_, off.lpNorm<Eigen::Infinity>() + 1e-9);
  }
  const std::vector<double> m = params.numbers("mount");
  if (m.size() != 3) params.fail("mount", "expected [x cm, y cm, yaw deg]");
  mount_ = {m[0], m[1], degToRad(m[2])};
  mount_from_reading_ = params.boolean("mount_from_reading");
  max_range_cm_ = params.number("max_range_cm");
  min_range_cm_ = params.number("min_range_cm");
  ray_ = params.text("free_space") == "ray";
}

const std::vector<Eigen::Vector2d>& LaserEndpoints::directions(const RangeScan& scan, double yaw) {
  BeamTable& t = table_;
  if (t.start != scan.start_angle || t.increment != scan.increment || t.yaw != yaw ||
      t.beams != scan.ranges_cm.size() || t.dirs.empty()) {
    t = {scan.start_angle, scan.increment, yaw, scan.ranges_cm.size(), {}};
    for (std::size_t n = 0; n < t.beams; n += static_cast<std::size_t>(stride_)) {
      const double bearing = yaw + scan.start_angle + static_cast<double>(n) * scan.increment;
      t.dirs.emplace_back(std::cos(bearing), std::sin(bearing));
    }
  }
  return t.dirs;
}

std::optional<LocalGrid> LaserEndpoints::update(const ChannelValue& reading) {
  const auto& scan = std::get<RangeScan>(reading);
  ++readings_;
  const GridGeometry& g = context().local_grid;
  const Pose2D mount = mount_from_reading_ ? scan.mount : mount_;
  const Eigen::Vector2d origin(mount.x, mount.y);
  const double max_range = max_range_cm_ > 0 ? max_range_cm_ : scan.max_range_cm;
  const std::vector<Eigen::Vector2d>& dirs = directions(scan, mount.yaw);
  hits_.clear();
  ray_ends_.clear();
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const double r = scan.ranges_cm[k * static_cast<std::size_t>(stride_)];
    if (!std::isfinite(r) || r < 0 || r < min_range_cm_) {
      ++invalid_;
      continue;
    }
    if (max_range > 0 && r >= max_range) {
      ++max_range_;  // no obstacle (SPEC 4.2); with rays the beam still saw free space
      if (ray_) ray_ends_.push_back(origin + max_range * dirs[k]);
      continue;
    }
    ++used_;
    hits_.push_back(origin + r * dirs[k]);
    if (ray_) ray_ends_.push_back(hits_.back());
  }
  Grid out(g);
  // Free space first, stamps after: a stamp lifts a free cell (−1) to its count as if it had been
  // 0, so free evidence never erases a mark, exactly as if rays only cleared unmarked cells.
  if (ray_) markFreeFan(out, origin, ray_ends_);
  const double inv_cell = 1.0 / g.cellCm(), rows = g.rows(), cols = g.cols();
  const long row_stride = g.cols();
  std::int32_t* const cells = out.data().data();
  const auto stamp = [&](double x, double y, int weight) {
    std::int32_t& cell = cells[static_cast<long>(x) * row_stride + static_cast<long>(y)];
    cell = std::max(cell, 0) + weight;
  };
  for (const Eigen::Vector2d& hit : hits_) {
    const Eigen::Vector2d at = (hit - g.origin()) * inv_cell;  // [cells]
    const double r = stamp_reach_;
    if (at.x() - r >= 0 && at.y() - r >= 0 && at.x() + r < rows && at.y() + r < cols) {
      for (const StampPoint& sp : stamp_)
        stamp(at.x() + sp.offset.x(), at.y() + sp.offset.y(), sp.weight);
      continue;
    }
    for (const StampPoint& sp : stamp_) {
      const double x = at.x() + sp.offset.x(), y = at.y() + sp.offset.y();
      if (x >= 0 && y >= 0 && x < rows && y < cols) stamp(x, y, sp.weight);
    }
  }
  return LocalGrid{std::move(out), scan.pose};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(LogicalSensor, gridfuse::plugins::LaserEndpoints,
                gridfuse::plugins::laserEndpointsInfo)
