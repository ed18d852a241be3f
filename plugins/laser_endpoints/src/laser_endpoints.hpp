#pragma once

#include <cmath>
#include <gridfuse/plugin/logical_sensor.hpp>
#include <vector>

namespace gridfuse::plugins {

/// LASER1 / LASER2: laser scan → local grid by stamping a disc at every used endpoint (SPEC 4.2).
class LaserEndpoints final : public LogicalSensor {
 public:
  ChannelType inputType() const override { return ChannelType::kRangeScan; }
  std::optional<LocalGrid> update(const ChannelValue& reading) override;
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"readings", readings_},
            {"beams_used", used_},
            {"beams_max_range", max_range_},
            {"beams_invalid", invalid_}};
  }

 protected:
  void onConfigure(const Params& params) override;

 private:
  int stride_ = 1;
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
  std::vector<StampPoint> stamp_;
  double stamp_reach_ = 0;  // [cells] largest |offset| along either axis, plus a hair
  // Scratch, reused across readings [cm, local-grid frame]: where the used beams end, and where
  // every beam that clears free space ends (no-return beams at the maximum range).
  std::vector<Eigen::Vector2d> hits_, ray_ends_;
  BeamTable table_;
  Pose2D mount_;
  bool mount_from_reading_ = false;
  double max_range_cm_ = 0;
  double min_range_cm_ = 0;
  bool ray_ = false;
  std::uint64_t readings_ = 0, used_ = 0, max_range_ = 0, invalid_ = 0;
};

PluginInfo laserEndpointsInfo();

}  // namespace gridfuse::plugins
