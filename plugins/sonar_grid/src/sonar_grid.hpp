#pragma once

#include <gridfuse/plugin/logical_sensor.hpp>

namespace gridfuse::plugins {

/// Three-valued cell of one transducer's map (algorithms.md §4.1). Counts are ≥ 0 (0 = empty
/// evidence); `kSonarUnknown` is a separate state. The local grid the plugin publishes uses the
/// host's evidence encoding instead: empty → `kFree`, UNKNOWN → `kUnknown`, counts as they are.
inline constexpr std::int32_t kSonarUnknown = -1;

enum class SonarCombine { kOr, kProbabilistic };

/// Combines two three-valued cells with the US1 (logical OR) or US2 (probabilistic) table.
[[nodiscard]] std::int32_t combineCells(std::int32_t i, std::int32_t j, SonarCombine rule);

/// Geometry of the cone model, in human units (algorithms.md §4.1).
struct SonarModel {
  double half_width_deg = 5;    ///< cone half-width [deg]
  double angle_step_deg = 1;    ///< bearing offset step [deg]
  double distance_step_cm = 1;  ///< step along each bearing [cm]
  double arc_cm = 10;           ///< depth of the occupied arc behind the range [cm]
};

/// One transducer's three-valued map for range `range_cm` from `mount` (robot frame), on `logm`.
[[nodiscard]] Grid::Array sonarMap(const GridGeometry& logm, const Pose2D& mount, double range_cm,
                                   const SonarModel& model, bool arc);

/// What the sonar mapper needs, in the session file's units.
struct SonarGridOptions {
  SonarCombine combine = SonarCombine::kOr;
  SonarModel model;
  double logm_cell_cm = 10;    ///< [cm] cell of the sonar's own map
  std::vector<Pose2D> mounts;  ///< transducer poses in the local-grid frame [cm, rad]
  bool max_range_arc = false;  ///< draw the arc for no-echo readings too
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] SonarGridOptions parseSonarGridOptions(const Params& params,
                                                     const PluginContext& context);

/// US1 / US2: sonar ring → local grid (the thesis's two combination tables).
class SonarGrid final : public LogicalSensor {
 public:
  SonarGrid() = default;
  SonarGrid(PluginContext context, SonarGridOptions options) : LogicalSensor(std::move(context)) {
    setOptions(std::move(options));
  }

  ReadingType inputType() const override { return readingType<SonarRanges>(); }
  std::optional<LocalGrid> update(const Reading& reading) override;
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {
        {"readings", readings_}, {"invalid_ranges", invalid_}, {"max_range_ranges", max_range_}};
  }

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseSonarGridOptions(params, context()));
  }

 private:
  void setOptions(SonarGridOptions options);

  SonarGridOptions options_;
  std::optional<GridGeometry> logm_;
  std::uint64_t readings_ = 0, invalid_ = 0, max_range_ = 0;
};

PluginInfo sonarGridInfo();

}  // namespace gridfuse::plugins
