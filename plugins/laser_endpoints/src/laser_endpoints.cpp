#include "laser_endpoints.hpp"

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
  stamp_ = discStamp(params.numbers("stamp_radii_cm"), params.number("stamp_angle_step_deg"));
  const std::vector<double> m = params.numbers("mount");
  if (m.size() != 3) params.fail("mount", "expected [x cm, y cm, yaw deg]");
  mount_ = {m[0], m[1], degToRad(m[2])};
  mount_from_reading_ = params.boolean("mount_from_reading");
  max_range_cm_ = params.number("max_range_cm");
  min_range_cm_ = params.number("min_range_cm");
  ray_ = params.text("free_space") == "ray";
}

std::optional<LocalGrid> LaserEndpoints::update(const ChannelValue& reading) {
  const auto& scan = std::get<RangeScan>(reading);
  ++readings_;
  const GridGeometry& g = context().local_grid;
  Grid out(g);
  const Pose2D mount = mount_from_reading_ ? scan.mount : mount_;
  const double max_range = max_range_cm_ > 0 ? max_range_cm_ : scan.max_range_cm;
  struct Beam {
    Eigen::Vector2d end;
  };
  std::vector<Beam> free_beams;
  for (std::size_t n = 0; n < scan.ranges_cm.size(); n += static_cast<std::size_t>(stride_)) {
    const double r = scan.ranges_cm[n];
    const double bearing = scan.start_angle + static_cast<double>(n) * scan.increment;
    if (!std::isfinite(r) || r < 0 || r < min_range_cm_) {
      ++invalid_;
      continue;
    }
    const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
    if (max_range > 0 && r >= max_range) {
      ++max_range_;  // no obstacle (SPEC 4.2); with rays the beam still saw free space
      if (ray_) free_beams.push_back({mount.apply(max_range * dir)});
      continue;
    }
    ++used_;
    const Eigen::Vector2d e = mount.apply(r * dir);
    for (const Eigen::Vector2d& off : stamp_) {
      if (const auto idx = g.indexOf(e + off)) ++out.at(*idx);
    }
    if (ray_) free_beams.push_back({e});
  }
  if (ray_) {
    // After stamping, so free evidence never erases a mark; the endpoint cell itself is not free.
    const Eigen::Vector2d origin(mount.x, mount.y);
    for (const Beam& b : free_beams) {
      const auto end_cell = g.unboundedIndexOf(b.end);
      traverse(g, origin, b.end, [&](Index idx) {
        if (!(idx == end_cell) && out.at(idx) == 0) out.at(idx) = -1;
      });
    }
  }
  return LocalGrid{std::move(out), scan.pose};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(LogicalSensor, gridfuse::plugins::LaserEndpoints,
                gridfuse::plugins::laserEndpointsInfo)
