#pragma once

#include <functional>
#include <gridfuse/plugin/logical_sensor.hpp>

namespace gridfuse::plugins {

/// Visits, in order, every cell of `g` that the segment a → b passes through (exact grid
/// traversal, Amanatides & Woo 1987), including the cells of both ends; cells outside `g` are
/// skipped. Points are in the grid's frame [cm].
void traverse(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              const std::function<void(Index)>& visit);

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
  std::vector<Eigen::Vector2d> stamp_;  // disc offsets [cm], one per increment
  Pose2D mount_;
  bool mount_from_reading_ = false;
  double max_range_cm_ = 0;
  double min_range_cm_ = 0;
  bool ray_ = false;
  std::uint64_t readings_ = 0, used_ = 0, max_range_ = 0, invalid_ = 0;
};

PluginInfo laserEndpointsInfo();

}  // namespace gridfuse::plugins
