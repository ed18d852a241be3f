#include "laser_endpoints.hpp"

#include "free_space.hpp"

#include <algorithm>
#include <cmath>
#include <gridfuse/kernels/stamp.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo laserEndpointsInfo() {
  return {.name = "laser_endpoints",
          .version = "1.0.0",
          .summary =
              "laser scan endpoints stamped as small discs (+12 per endpoint cell), cells along "
              "each beam free",
          .params = {
              {.name = "stride",
               .type = ParamType::kInt,
               .unit = "beams",
               .default_value = "1",
               .min = 1,
               .description = "use beams 0, stride, 2·stride, ... (1 → LASER1, 3 → LASER2)"},
              {.name = "stamp_radii_cm",
               .type = ParamType::kNumberList,
               .unit = "cm",
               .default_value = "[0, 2, 4]",
               .min = 0,
               .description = "radii of the stamped disc"},
              {.name = "stamp_angle_step_deg",
               .type = ParamType::kNumber,
               .unit = "deg",
               .default_value = "30",
               .min = 1,
               .max = 360,
               .description = "angle step around each radius"},
              {.name = "mount",
               .type = ParamType::kNumberList,
               .unit = "[cm, cm, deg]",
               .default_value = "[-60, 0, 0]",
               .description = "laser pose x, y, yaw relative to the local-grid origin"},
              {.name = "mount_from_reading",
               .type = ParamType::kBool,
               .default_value = "false",
               .description = "use the mount pose carried by each scan instead of `mount`"},
              {.name = "max_range_cm",
               .type = ParamType::kNumber,
               .unit = "cm",
               .default_value = "0",
               .min = 0,
               .description =
                   "readings at or beyond this are 'no return' (0: the scan's own maximum range)"},
              {.name = "min_range_cm",
               .type = ParamType::kNumber,
               .unit = "cm",
               .default_value = "0",
               .min = 0,
               .description = "readings below this are invalid"},
              {.name = "free_space",
               .type = ParamType::kChoice,
               .default_value = "ray",
               .choices = {"none", "ray"},
               .description = "'ray': cells crossed by each beam are observed free (-1); 'none': "
                              "endpoints only, every other cell unknown"}}};
}

LaserEndpointsOptions parseLaserEndpointsOptions(const Params& params) {
  LaserEndpointsOptions o;
  o.stride = static_cast<int>(params.integer("stride"));
  o.stamp_radii_cm = params.numbers("stamp_radii_cm");
  o.stamp_angle_step_deg = params.number("stamp_angle_step_deg");
  const std::vector<double> m = params.numbers("mount");
  if (m.size() != 3) params.fail("mount", "expected [x cm, y cm, yaw deg]");
  o.mount = {m[0], m[1], degToRad(m[2])};
  o.mount_from_reading = params.boolean("mount_from_reading");
  o.max_range_cm = params.number("max_range_cm");
  o.min_range_cm = params.number("min_range_cm");
  o.ray = params.text("free_space") == "ray";
  return o;
}

void LaserEndpoints::setOptions(LaserEndpointsOptions options) {
  options_ = std::move(options);
  stamp_.clear();
  stamp_reach_ = 0;
  table_ = {};
  const double cell_cm = context().local_grid.cellCm();
  for (const Eigen::Vector2d& point :
       discStamp(options_.stamp_radii_cm, options_.stamp_angle_step_deg)) {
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
}

const std::vector<Eigen::Vector2d>& LaserEndpoints::directions(const RangeScan& scan, double yaw) {
  BeamTable& t = table_;
  if (t.start != scan.start_angle || t.increment != scan.increment || t.yaw != yaw ||
      t.beams != scan.ranges_cm.size() || t.dirs.empty()) {
    t = {scan.start_angle, scan.increment, yaw, scan.ranges_cm.size(), {}};
    for (std::size_t n = 0; n < t.beams; n += static_cast<std::size_t>(options_.stride)) {
      const double bearing = yaw + scan.start_angle + static_cast<double>(n) * scan.increment;
      t.dirs.emplace_back(std::cos(bearing), std::sin(bearing));
    }
  }
  return t.dirs;
}

std::optional<LocalGrid> LaserEndpoints::update(const Reading& reading) {
  const auto& scan = reading.as<RangeScan>();
  ++readings_;
  const GridGeometry& g = context().local_grid;
  const Pose2D mount = options_.mount_from_reading ? scan.mount : options_.mount;
  const double max_range = options_.max_range_cm > 0 ? options_.max_range_cm : scan.max_range_cm;
  // At the map's heading (`local_grid.heading: map`) the beams are drawn turned by the robot's
  // heading about the robot (the local frame's origin): the mount and the table's directions.
  const bool turn = context().local_heading == LocalHeading::kMap;
  const double yaw = turn ? scan.pose.yaw : 0.0, cy = std::cos(yaw), sy = std::sin(yaw);
  const auto turned = [&](const Eigen::Vector2d& v) -> Eigen::Vector2d {
    return turn ? Eigen::Vector2d(cy * v.x() - sy * v.y(), sy * v.x() + cy * v.y()) : v;
  };
  const Eigen::Vector2d origin = turned({mount.x, mount.y});
  const std::vector<Eigen::Vector2d>* table = &directions(scan, mount.yaw);
  if (turn) {
    turned_.resize(table->size());
    for (std::size_t k = 0; k < table->size(); ++k) turned_[k] = turned((*table)[k]);
    table = &turned_;
  }
  const std::vector<Eigen::Vector2d>& dirs = *table;
  hits_.clear();
  ray_ends_.clear();
  // A beam whose geometry is not finite (a NaN or infinite mount, start angle or increment, or a
  // range that overflows) is invalid: it must never reach the grid traversal or the stamps.
  const bool mount_ok = origin.allFinite() && std::isfinite(mount.yaw) && std::isfinite(yaw);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const double r = scan.ranges_cm[k * static_cast<std::size_t>(options_.stride)];
    if (!mount_ok || !dirs[k].allFinite() || !std::isfinite(r) || r < 0 ||
        r < options_.min_range_cm) {
      ++invalid_;
      continue;
    }
    if (max_range > 0 && r >= max_range) {
      const Eigen::Vector2d end = origin + max_range * dirs[k];
      if (!end.allFinite()) {
        ++invalid_;
        continue;
      }
      ++max_range_;  // no obstacle (algorithms.md §4.2); with rays the beam still saw free space
      if (options_.ray) ray_ends_.push_back(end);
      continue;
    }
    const Eigen::Vector2d end = origin + r * dirs[k];
    if (!end.allFinite()) {
      ++invalid_;
      continue;
    }
    ++used_;
    hits_.push_back(end);
    if (options_.ray) ray_ends_.push_back(end);
  }
  Grid out = emptyGrid();
  // Free space first, stamps after: a stamp lifts a free cell (−1) to its count as if it had been
  // 0, so free evidence never erases a mark, exactly as if rays only cleared unmarked cells.
  if (options_.ray) markFreeFan(out, origin, ray_ends_);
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
  return LocalGrid{std::move(out), localFrame(context().local_heading, scan.pose), bounds(origin)};
}

CellWindow LaserEndpoints::bounds(const Eigen::Vector2d& origin) const {
  // Each beam marks cells between its ends, each stamp within its reach of the hit: their box in
  // cell units, a cell wider each way for rounding and clamped to the grid.
  const GridGeometry& g = context().local_grid;
  const double inv_cell = 1.0 / g.cellCm();
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  const auto add = [&](const Eigen::Vector2d& p, double reach) {
    const Eigen::Vector2d at = (p - g.origin()) * inv_cell;
    const Eigen::Vector2d r(reach, reach);
    lo = lo.cwiseMin(at - r);
    hi = hi.cwiseMax(at + r);
  };
  if (!ray_ends_.empty()) add(origin, 0);
  for (const Eigen::Vector2d& end : ray_ends_) add(end, 0);
  for (const Eigen::Vector2d& hit : hits_) add(hit, stamp_reach_);
  if (!(lo.x() <= hi.x())) return {};  // nothing marked
  const auto cell = [](double v, int n, int widen) {
    return static_cast<int>(std::clamp(std::floor(v) + widen, 0.0, static_cast<double>(n)));
  };
  const CellWindow w{cell(lo.x(), g.rows(), -1), cell(hi.x(), g.rows(), 2),
                     cell(lo.y(), g.cols(), -1), cell(hi.y(), g.cols(), 2)};
  return w.empty() ? CellWindow{} : w;
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::LaserEndpoints, gridfuse::plugins::laserEndpointsInfo)
