#pragma once

#include <cmath>
#include <gridfuse/plugin/logical_sensor.hpp>
#include <limits>

namespace gridfuse::plugins {

/// Visits, in order, every cell of `g` that the segment a → b passes through (exact grid
/// traversal, Amanatides & Woo 1987), including the cells of both ends; cells outside `g` are
/// skipped. Points are in the grid's frame [cm]. A template so the visitor inlines.
template <typename Visit>
void traverse(const GridGeometry& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              Visit&& visit) {
  const double c = g.cellCm();
  const Eigen::Vector2d p = (a - g.origin()) / c, q = (b - g.origin()) / c;  // in cell units
  Index cell{static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))};
  const Index last{static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
  const Eigen::Vector2d d = q - p;
  const int step_r = d.x() > 0 ? 1 : -1, step_c = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t along the segment at which the next row / column boundary is crossed.
  double t_max_r = d.x() != 0 ? ((step_r > 0 ? cell.row + 1 : cell.row) - p.x()) / d.x() : inf;
  double t_max_c = d.y() != 0 ? ((step_c > 0 ? cell.col + 1 : cell.col) - p.y()) / d.y() : inf;
  const double t_delta_r = d.x() != 0 ? std::abs(1.0 / d.x()) : inf;
  const double t_delta_c = d.y() != 0 ? std::abs(1.0 / d.y()) : inf;
  const int n = std::abs(last.row - cell.row) + std::abs(last.col - cell.col);
  for (int k = 0;; ++k) {
    if (g.contains(cell)) visit(cell);
    if (k == n) break;
    if (t_max_r < t_max_c) {
      cell.row += step_r;
      t_max_r += t_delta_r;
    } else {
      cell.col += step_c;
      t_max_c += t_delta_c;
    }
  }
}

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
