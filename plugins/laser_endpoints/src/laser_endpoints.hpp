#pragma once

#include <cmath>
#include <gridfuse/plugin/logical_sensor.hpp>
#include <vector>

namespace gridfuse::plugins {

/// What the laser mapper needs, in the session file's units.
struct LaserEndpointsOptions {
  int stride = 1;                               ///< use beams 0, stride, 2·stride, …
  std::vector<double> stamp_radii_cm{0, 2, 4};  ///< [cm] radii of the stamped disc
  double stamp_angle_step_deg = 30;             ///< [deg] angle step around each radius
  Pose2D mount{-60, 0, 0};                      ///< laser pose in the local-grid frame [cm, rad]
  bool mount_from_reading = false;              ///< use each scan's own mount instead
  double max_range_cm = 0;                      ///< [cm] 0: the scan's own maximum range
  double min_range_cm = 0;                      ///< [cm] shorter readings are invalid
  bool ray = false;                             ///< mark the cells each beam crosses as free
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] LaserEndpointsOptions parseLaserEndpointsOptions(const Params& params);

/// LASER1 / LASER2: laser scan → local grid by stamping a disc at every used endpoint (Kapach
/// 2007), optionally with the free space the beams crossed.
class LaserEndpoints final : public LogicalSensor {
 public:
  LaserEndpoints() = default;
  LaserEndpoints(PluginContext context, LaserEndpointsOptions options)
      : LogicalSensor(std::move(context)) {
    setOptions(std::move(options));
  }

  ReadingType inputType() const override { return readingType<RangeScan>(); }
  std::optional<LocalGrid> update(const Reading& reading) override;
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"readings", readings_},
            {"beams_used", used_},
            {"beams_max_range", max_range_},
            {"beams_invalid", invalid_}};
  }

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseLaserEndpointsOptions(params));
  }

 private:
  void setOptions(LaserEndpointsOptions options);

  LaserEndpointsOptions options_;
  struct StampPoint {
    Eigen::Vector2d offset;  // [cells]
    int weight;              // how many of the disc's points coincide here (12 at ρ = 0)
  };
  // Unit direction of every used beam in the local-grid frame, for one scan layout and mount
  // yaw: real logs keep their layout, so the trigonometry runs once, not per reading.
  struct BeamTable {
    double start = 0, increment = 0, yaw = 0;
    std::size_t beams = 0;
    std::vector<Eigen::Vector2d> dirs;
  };
  const std::vector<Eigen::Vector2d>& directions(const RangeScan& scan, double yaw);
  // A box of local cells holding every cell the last reading marked (`LocalGrid::bounds`), from
  // the beams' origin and ends and the stamps' reach.
  [[nodiscard]] CellWindow bounds(const Eigen::Vector2d& origin) const;
  std::vector<StampPoint> stamp_;
  double stamp_reach_ = 0;  // [cells] largest |offset| along either axis, plus a hair
  // Scratch, reused across readings [cm, local-grid frame]: where the used beams end, and where
  // every beam that clears free space ends (no-return beams at the maximum range).
  std::vector<Eigen::Vector2d> hits_, ray_ends_;
  BeamTable table_;
  // With `local_grid.heading: map`: the table's directions turned by the robot's heading.
  std::vector<Eigen::Vector2d> turned_;
  std::uint64_t readings_ = 0, used_ = 0, max_range_ = 0, invalid_ = 0;
};

PluginInfo laserEndpointsInfo();

}  // namespace gridfuse::plugins
