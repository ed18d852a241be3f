#include "sonar_grid.hpp"

#include <cmath>
#include <gridfuse/error.hpp>
#include <gridfuse/grid/ops.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo sonarGridInfo() {
  return {.name = "sonar_grid",
          .version = "1.0.0",
          .summary =
              "sonar cone model with three-valued per-transducer maps combined by OR or "
              "probabilistic table",
          .params = {{.name = "combine",
                      .type = ParamType::kChoice,
                      .default_value = "or",
                      .choices = {"or", "probabilistic"},
                      .description = "transducer combination table: 'or' (US1) or "
                                     "'probabilistic' (US2, Ribo & Pinz)"},
                     {.name = "logm_cell_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "10",
                      .min = 0.5,
                      .max = 100,
                      .description = "cell size of the sonar's own map"},
                     {.name = "cone_half_width_deg",
                      .type = ParamType::kNumber,
                      .unit = "deg",
                      .default_value = "5",
                      .min = 0,
                      .max = 90,
                      .description = "half-width of the cone"},
                     {.name = "angle_step_deg",
                      .type = ParamType::kNumber,
                      .unit = "deg",
                      .default_value = "1",
                      .min = 0.01,
                      .max = 90,
                      .description = "bearing offset step inside the cone"},
                     {.name = "distance_step_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "1",
                      .min = 0.01,
                      .max = 100,
                      .description = "step along each bearing"},
                     {.name = "arc_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "10",
                      .min = 0,
                      .max = 1000,
                      .description = "depth of the occupied arc beyond the range"},
                     {.name = "mounts",
                      .type = ParamType::kTable,
                      .unit = "[x cm, y cm, bearing deg] per transducer",
                      .default_value = "[[-54.5, 11.5, 50], [-51, 8, 30], [-49, 2.5, 10], "
                                       "[-49, -2.5, -10], [-51, -8, -30], [-54.5, -11.5, -50]]",
                      .description = "transducer poses relative to the local-grid origin, in "
                                     "reading order"},
                     {.name = "max_range_arc",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "draw the occupied arc for readings at the maximum range (no "
                                     "echo) too"}}};
}

std::int32_t combineCells(std::int32_t i, std::int32_t j, SonarCombine rule) {
  const bool iu = i == kSonarUnknown, ju = j == kSonarUnknown;
  const bool io = i > 0, jo = j > 0;
  const bool ie = i == 0, je = j == 0;
  if (iu && ju) return kSonarUnknown;
  if (rule == SonarCombine::kOr) {
    // Any occupied → the larger count; otherwise empty wins over unknown.
    if (io || jo) return std::max(io ? i : 0, jo ? j : 0);
    return 0;
  }
  // Probabilistic (US2): empty on either side wins; occupied with occupied/unknown → Max.
  if (ie || je) return 0;
  return std::max(io ? i : 0, jo ? j : 0);
}

Grid::Array sonarMap(const GridGeometry& logm, const Pose2D& mount, double range_cm,
                     const SonarModel& m, bool arc) {
  Grid::Array map = Grid::Array::Constant(logm.rows(), logm.cols(), kSonarUnknown);
  const int n_angles = static_cast<int>(std::floor(2 * m.half_width_deg / m.angle_step_deg + 1e-9));
  const double reach = range_cm + (arc ? m.arc_cm : 0.0);
  const int n_steps = static_cast<int>(std::floor(reach / m.distance_step_cm + 1e-9));
  for (int a = 0; a <= n_angles; ++a) {
    const double bearing = mount.yaw + degToRad(-m.half_width_deg + a * m.angle_step_deg);
    const double c = std::cos(bearing), s = std::sin(bearing);
    for (int k = 1; k <= n_steps; ++k) {
      const double d = k * m.distance_step_cm;
      const auto idx = logm.indexOf({mount.x + d * c, mount.y + d * s});
      if (!idx) continue;
      std::int32_t& cell = map(idx->row, idx->col);
      if (d <= range_cm + 1e-9) {
        cell = cell == kSonarUnknown ? 0 : std::max(0, cell - 1);  // inside the arc: empty evidence
      } else {
        cell = cell == kSonarUnknown ? 1 : cell + 1;  // the arc: occupied evidence
      }
    }
  }
  return map;
}

SonarGridOptions parseSonarGridOptions(const Params& params, const PluginContext& context) {
  SonarGridOptions o;
  o.combine = params.text("combine") == "or" ? SonarCombine::kOr : SonarCombine::kProbabilistic;
  o.model = {params.number("cone_half_width_deg"), params.number("angle_step_deg"),
             params.number("distance_step_cm"), params.number("arc_cm")};
  o.max_range_arc = params.boolean("max_range_arc");
  o.logm_cell_cm = params.number("logm_cell_cm");
  const GridGeometry& lg = context.local_grid;
  try {
    (void)GridGeometry::fromExtent(lg.sizeXCm(), lg.sizeYCm(), o.logm_cell_cm, lg.origin());
  } catch (const ConfigError& e) {
    params.fail("logm_cell_cm",
                std::string("the local grid must be a whole number of LOGM cells: ") + e.what());
  }
  const ConfigNode mounts = params.node("mounts");
  if (!mounts.isSequence() || mounts.size() == 0)
    mounts.fail("expected a list of [x, y, bearing] triples");
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    const ConfigNode m = mounts[i];
    if (!m.isSequence() || m.size() != 3) m.fail("expected [x cm, y cm, bearing deg]");
    o.mounts.push_back({m[0].as<double>(), m[1].as<double>(), degToRad(m[2].as<double>())});
  }
  return o;
}

void SonarGrid::setOptions(SonarGridOptions options) {
  options_ = std::move(options);
  const GridGeometry& lg = context().local_grid;
  logm_ = GridGeometry::fromExtent(lg.sizeXCm(), lg.sizeYCm(), options_.logm_cell_cm, lg.origin());
}

std::optional<LocalGrid> SonarGrid::update(const Reading& reading) {
  const auto& sonar = reading.as<SonarRanges>();
  const std::vector<Pose2D>& mounts = options_.mounts;
  if (sonar.transducers.size() != mounts.size()) {
    throw DataError("sonar reading has " + std::to_string(sonar.transducers.size()) +
                    " transducers, " + "the 'mounts' parameter describes " +
                    std::to_string(mounts.size()));
  }
  ++readings_;
  Grid::Array combined = Grid::Array::Constant(logm_->rows(), logm_->cols(), kSonarUnknown);
  for (std::size_t t = 0; t < mounts.size(); ++t) {
    const double r = sonar.transducers[t].range_cm;
    if (!std::isfinite(r) || r < 0) {
      ++invalid_;
      continue;
    }
    const bool at_max = sonar.max_range_cm > 0 && r >= sonar.max_range_cm;
    max_range_ += at_max;
    const Grid::Array map =
        sonarMap(*logm_, mounts[t], r, options_.model, !at_max || options_.max_range_arc);
    // Serial combination: map 1 with map 2, the result with map 3, ... (algorithms.md §4.1). An
    // all-UNKNOWN start is the identity of both tables, so the first map passes through unchanged.
    combined = combined.binaryExpr(map, [rule = options_.combine](std::int32_t a, std::int32_t b) {
      return combineCells(a, b, rule);
    });
  }
  // Into the host's evidence encoding: the cone interior (empty evidence) is free, UNKNOWN stays
  // unknown; the count view (max(cell, 0)) is the thesis's "UNKNOWN → 0".
  const Grid logm(
      *logm_,
      (combined == kSonarUnknown).select(kUnknown, (combined == 0).select(kFree, combined)));
  return LocalGrid{resample(logm, context().local_grid), sonar.pose};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::SonarGrid, gridfuse::plugins::sonarGridInfo)
