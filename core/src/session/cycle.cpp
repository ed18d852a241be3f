// One fusion cycle: shift the stale local grids to the current pose, apply the configured faults,
// fuse with every algorithm, grow the global maps, paste, measure every sensor against every
// fused map, publish the fused grids, tell the observers.

#include <cmath>

#include "gridfuse/grid/ops.hpp"
#include "session_impl.hpp"

namespace gridfuse {

namespace {

Grid applyFault(const Grid& g, const FaultConfig& f) {
  switch (f.mode) {
    case FaultConfig::Mode::kEmpty:
      return Grid(g.geometry(), 0);
    case FaultConfig::Mode::kFull:
      return Grid(g.geometry(), 1);
    case FaultConfig::Mode::kShift: {
      const double c = g.geometry().cellCm();
      return translateCells(g, static_cast<int>(std::trunc(f.dx_cm / c)),
                            static_cast<int>(std::trunc(f.dy_cm / c)));
    }
  }
  return g;
}

}  // namespace

void Session::Impl::runCycle(const SessionConfig& config, detail::RunState& st) {
  shiftInputs(config.local_grid, st.pose, st.inputs);
  applyFaults(config, st.cycle, st.inputs);
  std::vector<FusionOutput> fused =
      fuseAll(config.local_grid, FusionInput{st.cycle, st.inputs, st.pose});
  if (config.global_auto) growGlobals(config, st.pose, st.cycle == 0);
  pasteAll(config, st.inputs, fused, st.pose);
  measure(st.cycle, st.inputs, fused);
  publishFused(std::move(fused), st.pose, st.result.sim_time_s);
  notify(st.cycle, st.pose, st.inputs);
}

void Session::Impl::shiftInputs(const GridGeometry& local, const Pose2D& pose,
                                std::vector<Grid>& inputs) const {
  // Every sensor's latest local grid, re-expressed at the current pose (a sensor that has not
  // mapped anything yet contributes an empty grid).
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    const LocalGrid* latest = board.latestAs<LocalGrid>(sensors[k].channel);
    inputs[k] = latest ? rigidShift(latest->grid, latest->pose, pose) : Grid(local);
  }
}

void Session::Impl::applyFaults(const SessionConfig& config, int cycle,
                                std::vector<Grid>& inputs) const {
  for (const FaultConfig& f : config.faults) {
    if (!f.activeAt(cycle)) continue;
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      if (sensors[k].inst.cfg.name == f.sensor) inputs[k] = applyFault(inputs[k], f);
    }
  }
}

std::vector<FusionOutput> Session::Impl::fuseAll(const GridGeometry& local,
                                                 const FusionInput& input) {
  std::vector<FusionOutput> out;
  out.reserve(fusions.size());
  for (detail::FusionSlot& f : fusions) {
    FusionOutput fo = f.inst.call("fuse", [&](FusionAlgorithm& p) { return p.fuse(input); });
    const InstanceConfig& c = f.inst.cfg;
    if (!(fo.fused.geometry() == local)) {
      throw PluginError("instance '" + c.name + "' (plugin '" + c.plugin +
                        "') returned a fused grid that does not match the local grid");
    }
    if (!fo.sensors.empty() && fo.sensors.size() != input.grids.size()) {
      throw PluginError("instance '" + c.name + "' (plugin '" + c.plugin + "') reported " +
                        std::to_string(fo.sensors.size()) + " sensors, the session has " +
                        std::to_string(input.grids.size()));
    }
    out.push_back(std::move(fo));
  }
  return out;
}

void Session::Impl::growGlobals(const SessionConfig& config, const Pose2D& pose, bool first) {
  // `size: auto`: every global map grows to cover this cycle's footprint, in steps of at least
  // 5 m so that a building-sized map is reallocated only a few times.
  const GridGeometry& lg = config.local_grid;
  auto [lo, hi] = footprint(lg, pose);
  const GridGeometry& cur = sensors.front().global.geometry();
  const Eigen::Vector2d end = cur.origin() + Eigen::Vector2d(cur.sizeXCm(), cur.sizeYCm());
  const bool outside = lo.x() < cur.origin().x() || lo.y() < cur.origin().y() || hi.x() > end.x() ||
                       hi.y() > end.y();
  if (!first && !outside) return;
  const Eigen::Vector2d margin(500, 500);
  if (first) {
    // The first map is anchored on the cell lattice at the first footprint's corner.
    const double c = cur.cellCm();
    lo = (lo / c).array().floor().matrix() * c;
    const GridGeometry g0(1, 1, c, lo);
    for (auto& s : sensors) s.global = Grid(g0);
    for (auto& f : fusions) f.global = Grid(g0);
  }
  for (auto& s : sensors) s.global = growToInclude(s.global, lo - margin, hi + margin);
  for (auto& f : fusions) f.global = growToInclude(f.global, lo - margin, hi + margin);
}

void Session::Impl::pasteAll(const SessionConfig& config, const std::vector<Grid>& inputs,
                             const std::vector<FusionOutput>& fused, const Pose2D& pose) {
  for (std::size_t k = 0; k < sensors.size(); ++k)
    paste(sensors[k].global, inputs[k], pose, config.global_update);
  for (std::size_t f = 0; f < fusions.size(); ++f)
    paste(fusions[f].global, fused[f].fused, pose, config.global_update);
}

void Session::Impl::measure(int cycle, const std::vector<Grid>& inputs,
                            const std::vector<FusionOutput>& fused) {
  // The host's own measures of every sensor against every fused map, next to what the algorithm
  // reported about the sensor (the weight it used).
  for (std::size_t f = 0; f < fusions.size(); ++f) {
    const FusionOutput& fo = fused[f];
    std::vector<double> raw2(inputs.size());
    for (std::size_t k = 0; k < inputs.size(); ++k) raw2[k] = typeIIRaw(inputs[k], fo.fused);
    const std::vector<double> t2 = typeIINormalized(raw2);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      fusions[f].rows.push_back({cycle, static_cast<int>(k), typeI(inputs[k], fo.fused), t2[k],
                                 fo.sensors.empty() ? SensorReport{} : fo.sensors[k]});
    }
  }
}

void Session::Impl::publishFused(std::vector<FusionOutput> fused, const Pose2D& pose, double time) {
  for (std::size_t f = 0; f < fusions.size(); ++f)
    board.write(fusions[f].channel, Reading::of(LocalGrid{std::move(fused[f].fused), pose}), time);
}

void Session::Impl::notify(int cycle, const Pose2D& pose, const std::vector<Grid>& inputs) const {
  if (observers.empty()) return;
  CycleView view{cycle, pose, inputs, {}};
  for (const auto& f : fusions)
    view.fused.emplace_back(f.inst.cfg.name, &board.latestAs<LocalGrid>(f.channel)->grid);
  for (const auto& observer : observers) observer(view);
}

}  // namespace gridfuse
