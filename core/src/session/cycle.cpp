// One fusion cycle: shift the stale local grids to the current pose, apply the configured faults,
// grow the global maps, fuse with every algorithm (and step the cycle's paste beside), paste,
// measure every sensor against every fused map, publish the fused grids, tell the observers.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <optional>

#include "gridfuse/grid/ops.hpp"
#include "gridfuse/kernels/simd.hpp"
#include "session_impl.hpp"

namespace gridfuse {

namespace {

// How far a growing map's storage runs ahead of its extent: a fraction of the extent's size.
constexpr double kStorageSlack = 0.25;
// The extent planned from the pose driver's poses is taken for the first storage only if that
// holds at most this many times the cells the first storage would have without it.
constexpr double kPlannedExtentMaxCells = 16;
// How far a growing map's extent reaches beyond the footprint that made it grow [cm].
constexpr double kExtentMarginCm = 500;

// The first extent of a growing map: one cell, anchored on the cell lattice at the first
// footprint's lower corner.
GridGeometry firstExtent(const Eigen::Vector2d& footprint_lo, double cell_cm) {
  return {1, 1, cell_cm, (footprint_lo / cell_cm).array().floor().matrix() * cell_cm};
}

// The box [cm] a growing map's extent must take in after a cycle whose local grid covers
// `footprint`: none while the footprint lies within `extent`, else the footprint and the margin
// beyond (from the first extent's corner when `extent` is empty).
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> extentGrowth(
    const std::optional<GridGeometry>& extent,
    const std::pair<Eigen::Vector2d, Eigen::Vector2d>& footprint, double cell_cm) {
  Eigen::Vector2d lo = footprint.first;
  const Eigen::Vector2d& hi = footprint.second;
  if (extent) {
    const GridGeometry& cur = *extent;
    const Eigen::Vector2d end = cur.origin() + Eigen::Vector2d(cur.sizeXCm(), cur.sizeYCm());
    const bool outside = lo.x() < cur.origin().x() || lo.y() < cur.origin().y() ||
                         hi.x() > end.x() || hi.y() > end.y();
    if (!outside) return std::nullopt;
  } else {
    lo = firstExtent(lo, cell_cm).origin();
  }
  const Eigen::Vector2d margin(kExtentMarginCm, kExtentMarginCm);
  return std::pair<Eigen::Vector2d, Eigen::Vector2d>(lo - margin, hi + margin);
}

Grid applyFault(const Grid& g, const FaultConfig& f) {
  switch (f.mode) {
    case FaultConfig::Mode::kEmpty:
      return Grid(g.geometry(), kFree);  // a sensor that sees nothing anywhere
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

// The layers of `global` named as `local`'s, created (filled with the neutral value) when missing.
// All are created before any pointer is taken: growing the vector moves its elements.
std::vector<WeightGrid*> layersLike(const InstanceConfig& inst, GlobalMap& global,
                                    const std::vector<Layer>& local) {
  const auto find = [&](const std::string& name) {
    return std::find_if(global.layers.begin(), global.layers.end(),
                        [&](const Layer& g) { return g.name == name; });
  };
  for (const Layer& l : local) {
    detail::checkLayerName(inst, l.name);
    if (find(l.name) == global.layers.end()) {
      global.layers.push_back(
          {l.name, l.kind, l.neutral, WeightGrid(global.decision.geometry(), l.neutral)});
    }
  }
  std::vector<WeightGrid*> out;
  out.reserve(local.size());
  for (const Layer& l : local) out.push_back(&find(l.name)->grid);
  return out;
}

// The two passes below run over the local grid each cycle (the first over the observed window,
// the second over every cell): compiled for AVX2 as well as baseline x86-64 (kernels/simd.hpp),
// integer operations only, so either gives the same cells.

// Marks in rows [row0, row1) of `seen` (`cols` cells each) the cells some input observed, all
// of them within columns [col0, col1): the rows cleared, then each input's part of a row ORed in.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) void markSeen(std::uint8_t* __restrict__ const seen,
                                                             GridSpan inputs, long cols, int row0,
                                                             int row1, int col0, int col1) {
  std::fill(seen + row0 * cols, seen + row1 * cols, 0);
  for (const Grid& g : inputs) {
    const std::int32_t* __restrict__ const p = g.data().data();
    for (long row = row0 * cols; row < row1 * cols; row += cols) {
      for (long c = row + col0; c < row + col1; ++c) seen[c] |= p[c] != kUnknown ? 1 : 0;
    }
  }
}

struct FreeMarks {
  bool within = true;  // no occupied cell where no input observed anything
  long occupied = 0;
};

// `markFree`'s pass over the cells of `p` (`cols` columns) in the box [i0, i1) × [j0, j1), those
// outside being unknown: rows [row0, row1) are those of the inputs' observed window, whose cells
// `seen` tells apart.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) FreeMarks markFreeCells(
    std::int32_t* __restrict__ const p, const std::uint8_t* __restrict__ const seen, int cols,
    int row0, int row1, const CellWindow& box) {
  // `seen` may not alias the grid (a byte pointer could) and each choice is one select: the
  // loops then vectorise instead of branching on the rays' cells.
  static_assert(kUnknown == 0 && kFree == -1);
  std::int32_t stray = 0;
  long occupied = 0;
  for (int i = box.row0; i < box.row1; ++i) {
    const long base = static_cast<long>(i) * cols;
    std::int32_t row_occupied = 0;  // a 32-bit count vectorises
    if (i >= row0 && i < row1) {
      for (long c = base + box.col0; c < base + box.col1; ++c) {
        const std::int32_t v = p[c];
        const std::int32_t unseen = seen[c] == 0 ? 1 : 0;
        p[c] = v > 0 ? v : unseen - 1;  // kUnknown unseen, else kFree
        stray |= (v > 0 ? 1 : 0) & unseen;
        row_occupied += v > 0 ? 1 : 0;
      }
    } else {
      for (long c = base + box.col0; c < base + box.col1; ++c) {
        const std::int32_t v = p[c];
        p[c] = v > 0 ? v : kUnknown;
        stray |= v > 0 ? 1 : 0;
        row_occupied += v > 0 ? 1 : 0;
      }
    }
    occupied += row_occupied;
  }
  return {stray == 0, occupied};
}

}  // namespace

void Session::Impl::runCycle(const SessionConfig& config, detail::RunState& st) {
  forgetShownMaps();  // the maps change now
  st.frame = localFrame(config.local_heading, st.pose);
  shiftInputs(config.local_grid, st.frame, st);
  applyFaults(config, st);
  markObserved(st);
  FusionInput input{st.cycle, st.inputs, st.frame, st.fresh, true, st.windows};
  // The maps grow with the pose alone: before fusing, so that the plan can be stepped beside the
  // fusions.
  if (config.global_auto) growGlobals(config, st);
  // A rotated paste is stepped once per cycle, for the cells some input observed, and replayed
  // for every map (block pastes are cheaper stepped). Its bands of global rows, one per thread,
  // are tasks of the fusions' batch, after the fusions.
  const GridGeometry& global = sensors.front().global.geometry();
  std::vector<FusionOutput> fused;
  std::optional<PastePlan> plan;
  if (!st.observed_window.empty() && !isBlockPaste(global, config.local_grid, st.frame)) {
    const auto bands = static_cast<std::size_t>(st.pool->threads());
    plan.emplace(global, config.local_grid, st.frame, st.observed_window, st.observed, bands,
                 [&](std::size_t n, const auto& band) {
                   fused = fuseAll(config.local_grid, input, st, {n, band});
                 });
  } else {
    fused = fuseAll(config.local_grid, input, st, {});
  }
  input.paste = plan ? &*plan : nullptr;
  pasteAndMeasure(config, input, fused, st);
  publishFused(std::move(fused), st.frame, st.result.sim_time_s, st.observed_window);
  notify(st.cycle, st.frame, st.inputs);
}

void Session::Impl::markObserved(detail::RunState& st) const {
  // The union of the inputs' observed windows, and over its rows whether some input observed
  // each cell (no input observed a cell outside the union).
  st.observed_window = {};
  for (const CellWindow& w : st.windows) st.observed_window = st.observed_window.united(w);
  const CellWindow& w = st.observed_window;
  const int cols = st.inputs.front()->cols();
  st.observed.resize(static_cast<std::size_t>(st.inputs.front()->data().size()));
  if (w.empty()) return;
  // In one band of rows per thread.
  const auto parts = static_cast<std::size_t>(st.pool->threads());
  st.pool->run(parts, [&](std::size_t k) {
    const auto [row0, row1] = RowBand{k, parts}.of(w.row0, w.row1);
    markSeen(st.observed.data(), st.inputs, cols, row0, row1, w.col0, w.col1);
  });
}

bool Session::Impl::withinObserved(const detail::RunState& st, const Grid& g) {
  // Whether `g` is unknown wherever no input observed anything.
  const CellWindow& w = st.observed_window;
  const int rows = g.rows(), cols = g.cols();
  const std::int32_t* const d = g.data().data();
  const std::uint8_t* const seen = st.observed.data();
  const std::vector<std::int32_t> zeros(static_cast<std::size_t>(cols), kUnknown);
  const std::size_t row_bytes = static_cast<std::size_t>(cols) * sizeof(std::int32_t);
  for (int i = 0; i < rows; ++i) {
    const long base = static_cast<long>(i) * cols;
    if (i < w.row0 || i >= w.row1) {
      if (std::memcmp(d + base, zeros.data(), row_bytes) != 0) return false;
      continue;
    }
    int stray = 0;
    for (long c = base; c < base + cols; ++c) stray |= (d[c] != kUnknown) & (seen[c] == 0);
    if (stray != 0) return false;
  }
  return true;
}

void Session::Impl::shiftInputs(const GridGeometry& local, const Pose2D& pose,
                                detail::RunState& st) {
  // Every sensor's latest local grid, re-expressed at the current pose (a sensor that has not
  // mapped anything yet contributes an all-unknown grid), and its observed window; fresh if it is
  // new since last cycle. A grid made at this pose is read where it is, on the board (its reading
  // held until the next cycle), with the window found when it was published; the others are
  // shifted into the sensor's buffer and their windows found, one task per sensor.
  const std::size_t n = sensors.size();
  st.windows.resize(n);
  std::vector<const LocalGrid*> latest(n);
  std::vector<std::size_t> shifted;
  for (std::size_t k = 0; k < n; ++k) {
    detail::SensorSlot& s = sensors[k];
    const Reading* r = board.latest(s.channel);
    const LocalGrid* l = r != nullptr ? r->get<LocalGrid>() : nullptr;
    const std::uint64_t seq = board.stamp(s.channel).seq;
    st.fresh[k] = seq > s.fused ? 1 : 0;
    s.fused = seq;
    if (l != nullptr && l->grid.geometry() == local &&
        shiftMovesNothing(local.cellCm(), l->pose, pose)) {
      st.held[k] = *r;
      st.inputs[k] = &l->grid;
      st.windows[k] = s.window;
    } else {
      st.held[k] = {};
      latest[k] = l;
      shifted.push_back(k);
    }
  }
  // The grids the board's new ones replaced are read no more: their storage goes back to their
  // sensors (unless someone still holds a copy of the reading).
  for (detail::SensorSlot& s : sensors) {
    if (std::optional<LocalGrid> old = s.replaced.take<LocalGrid>()) {
      s.inst.call("lendGrid",
                  [&](LogicalSensor& p) { p.lendGrid(std::move(old->grid), s.replaced_window); });
    }
    s.replaced = {};
  }
  if (shifted.empty()) return;
  st.pool->run(shifted.size(), [&](std::size_t t) {
    const std::size_t k = shifted[t];
    const LocalGrid* const l = latest[k];
    Grid& buffer = st.buffers[k];
    buffer = l != nullptr ? rigidShift(l->grid, l->pose, pose) : Grid(local);
    st.inputs[k] = &buffer;
    st.windows[k] = l != nullptr ? observedWindow(buffer) : CellWindow{};
  });
}

void Session::Impl::applyFaults(const SessionConfig& config, detail::RunState& st) const {
  for (const FaultConfig& f : config.faults) {
    if (!f.activeAt(st.cycle)) continue;
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      if (sensors[k].inst.cfg.name != f.sensor) continue;
      st.buffers[k] = applyFault(*st.inputs[k], f);
      st.inputs[k] = &st.buffers[k];
      st.windows[k] = observedWindow(st.buffers[k]);
    }
  }
}

std::vector<FusionOutput> Session::Impl::fuseAll(const GridGeometry& local,
                                                 const FusionInput& input, detail::RunState& st,
                                                 const ExtraTasks& extra) {
  const std::size_t n = fusions.size(), sensors_n = st.inputs.size();
  std::vector<std::optional<FusionOutput>> done(n);
  st.fused_within.assign(n, -1);
  st.fused_occupied.assign(n, -1);
  st.occupied.resize(sensors_n);
  // The fusions first (the longest tasks), then the extra tasks, then the inputs' cells.
  st.pool->run(n + extra.count + sensors_n, [&](std::size_t t) {
    if (t >= n + extra.count) {
      // Both measures read a sensor only where it is occupied: its cells, from its observed
      // window.
      const std::size_t k = t - n - extra.count;
      st.occupied[k] = occupiedCells(*st.inputs[k], st.windows[k]);
      return;
    }
    if (t >= n) {
      extra.run(t - n);
      return;
    }
    detail::FusionSlot& f = fusions[t];
    FusionInput in = input;
    in.layers = !f.update.accumulate;
    in.spare = &f.spare;
    f.spare.made.reset();
    FusionOutput fo = f.inst.call("fuse", [&](FusionAlgorithm& p) { return p.fuse(in); });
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
    // The measures' count of its occupied cells: the plugin's own, else taken here, while the
    // grid is in the cache.
    if (fo.evidence) {
      st.fused_occupied[t] = fo.occupied >= 0 ? fo.occupied : countOccupied(fo.fused);
    } else {
      markFree(st, t, fo);
    }
    done[t] = std::move(fo);
  });
  std::vector<FusionOutput> out;
  out.reserve(n);
  for (std::optional<FusionOutput>& fo : done) out.push_back(std::move(*fo));
  return out;
}

void Session::Impl::markFree(detail::RunState& st, std::size_t k, FusionOutput& fused) const {
  // Algorithms that decide only "occupied or not" leave free and unknown to the host: a cell they
  // do not occupy is free where some input observed it (occupied or free there), else unknown.
  // Noted on the way: whether the result is unknown wherever no input observed anything (then
  // the cycle's plan can paste it), and how many cells it occupies (for the measures).
  // Only the box `fusedGridFor` left to the plugin when it made the rest unknown.
  const CellWindow& w = st.observed_window;
  const Grid& g = fused.fused;
  const std::optional<SpareGrid::Made>& made = fusions[k].spare.made;
  const std::optional<CellWindow> made_box = made ? made->unknownOutside() : std::nullopt;
  const CellWindow box = made_box ? made_box->within(g.geometry()) : CellWindow::all(g.geometry());
  const FreeMarks m =
      markFreeCells(fused.fused.data().data(), st.observed.data(), g.cols(), w.row0, w.row1, box);
  st.fused_within[k] = m.within ? 1 : 0;
  st.fused_occupied[k] = m.occupied;
}

void Session::Impl::growGlobals(const SessionConfig& config, const detail::RunState& st) {
  // `size: auto`: the maps' extent grows to cover this cycle's footprint, in steps of at least
  // 5 m. Their storage runs ahead of the extent: when it must grow, it takes a slack of a quarter
  // of the extent on each side where it falls short, so that a building-sized map is reallocated a
  // few times instead of at every step. Readers see the extent (`shown`, `settleMaps`): the same
  // cells as maps grown step by step, since every map is pasted only within its footprint.
  const bool first = st.cycle == 0;
  const GridGeometry& lg = config.local_grid;
  const double c = sensors.front().global.geometry().cellCm();
  const auto fp = footprint(lg, st.frame);
  const auto growth = extentGrowth(first ? std::nullopt : map_extent, fp, c);
  if (!growth) return;
  const auto& [lo, hi] = *growth;
  if (first) {
    const GridGeometry g0 = firstExtent(fp.first, c);
    for (auto& s : sensors) s.global = Grid(g0);
    for (auto& f : fusions) {
      f.global.decision = Grid(g0);
      for (Layer& l : f.global.layers) l.grid = WeightGrid(g0, l.neutral);
    }
    map_extent = g0;
  }
  const auto limit = static_cast<double>(config.limits.max_map_cells);
  const Eigen::Vector2d extent_cells = grownCells(*map_extent, lo, hi);
  if (!(extent_cells.x() * extent_cells.y() <= limit)) {
    // Blame the axis along which the robot's poses spread most, naming both ends.
    const std::array<double, 4>& e = st.pose_extent;
    const std::size_t k = e[1] - e[0] >= e[3] - e[2] ? 0 : 2;
    const auto extreme = [&](std::size_t i) {
      char v[48];
      std::snprintf(v, sizeof v, "%.0f cm", e[i]);
      return std::string(v) +
             (st.pose_extent_where[i].empty() ? "" : " (" + st.pose_extent_where[i] + ")");
    };
    char text[200];
    std::snprintf(text, sizeof text,
                  "cycle %d: the global maps would grow to %.0f x %.0f cells, more than "
                  "session.limits.max_map_cells (%lld): the robot's poses span ",
                  st.cycle, extent_cells.x(), extent_cells.y(),
                  static_cast<long long>(config.limits.max_map_cells));
    throw DataError(text + std::string(k == 0 ? "x" : "y") + " from " + extreme(k) + " to " +
                    extreme(k + 1));
  }
  const GridGeometry extent = grownGeometry(*map_extent, lo, hi);
  map_extent = extent;
  const GridGeometry& stored = sensors.front().global.geometry();
  if (cellOffset(stored, extent)) return;
  // The storage: the extent, and the slack (whole cells) on each side where the storage falls
  // short of it; without slack if that would pass the cell limit. The first, when the pose
  // driver can tell where the robot will go, is the extent its poses will give the maps.
  const Eigen::Vector2d& e_lo = extent.origin();
  const Eigen::Vector2d e_hi = e_lo + Eigen::Vector2d(extent.sizeXCm(), extent.sizeYCm());
  const Eigen::Vector2d s_lo = stored.origin();
  const Eigen::Vector2d s_hi = s_lo + Eigen::Vector2d(stored.sizeXCm(), stored.sizeYCm());
  const Eigen::Vector2d slack =
      (Eigen::Vector2d(extent.rows(), extent.cols()) * kStorageSlack).array().round() * c;
  Eigen::Vector2d box_lo = e_lo, box_hi = e_hi;
  for (int d = 0; d < 2; ++d) {
    if (e_lo[d] < s_lo[d]) box_lo[d] -= slack[d];
    if (e_hi[d] > s_hi[d]) box_hi[d] += slack[d];
  }
  const auto cells = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    const Eigen::Vector2d n = grownCells(stored, from, to);
    return n.x() * n.y();
  };
  const auto within = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    return cells(from, to) <= limit;
  };
  if (!within(box_lo, box_hi)) box_lo = e_lo, box_hi = e_hi;
  if (first && st.planned_extent) {
    // Room at once for the extent the driver's planned poses will give the maps: that extent
    // alone when it holds this one (the maps then never grow past it), else with this box.
    const GridGeometry& p = *st.planned_extent;
    const Eigen::Vector2d p_lo = p.origin(),
                          p_hi = p_lo + Eigen::Vector2d(p.sizeXCm(), p.sizeYCm());
    const bool holds = (p_lo.array() <= e_lo.array()).all() && (p_hi.array() >= e_hi.array()).all();
    const Eigen::Vector2d lo_all = holds ? p_lo : box_lo.cwiseMin(p_lo);
    const Eigen::Vector2d hi_all = holds ? p_hi : box_hi.cwiseMax(p_hi);
    // A box far larger than the first storage (a pose far off, a run ended long before the log
    // is) is not worth filling up front: the maps grow as the robot goes instead.
    if (within(lo_all, hi_all) &&
        cells(lo_all, hi_all) <= kPlannedExtentMaxCells * cells(box_lo, box_hi)) {
      box_lo = lo_all;
      box_hi = hi_all;
    }
  }
  ++storage_allocations;
  storage_cells = std::max(storage_cells, static_cast<std::int64_t>(cells(box_lo, box_hi)));
  // Each map on a task of its own.
  std::vector<Grid*> grids;
  std::vector<Layer*> layers;
  for (auto& s : sensors) grids.push_back(&s.global);
  for (auto& f : fusions) {
    grids.push_back(&f.global.decision);
    for (Layer& l : f.global.layers) layers.push_back(&l);
  }
  st.pool->run(grids.size() + layers.size(), [&](std::size_t t) {
    if (t < grids.size()) {
      *grids[t] = growToInclude(*grids[t], box_lo, box_hi);
    } else {
      Layer& l = *layers[t - grids.size()];
      l.grid = growToInclude(l.grid, box_lo, box_hi, l.neutral);
    }
  });
}

std::optional<GridGeometry> Session::Impl::plannedExtent(const SessionConfig& config,
                                                         const std::vector<Pose2D>& poses) const {
  // The extent `growGlobals` would give the maps over a cycle at each of these poses; none past
  // the cell limit.
  const double c = sensors.front().global.geometry().cellCm();
  const auto limit = static_cast<double>(config.limits.max_map_cells);
  std::optional<GridGeometry> extent;
  for (const Pose2D& pose : poses) {
    const auto fp = footprint(config.local_grid, localFrame(config.local_heading, pose));
    const auto growth = extentGrowth(extent, fp, c);
    if (!growth) continue;
    if (!extent) extent = firstExtent(fp.first, c);
    const Eigen::Vector2d n = grownCells(*extent, growth->first, growth->second);
    if (!(n.x() * n.y() <= limit)) return std::nullopt;
    extent = grownGeometry(*extent, growth->first, growth->second);
  }
  return extent;
}

const Grid& Session::Impl::shown(detail::SensorSlot& slot) {
  if (!map_extent || slot.global.geometry() == *map_extent) return slot.global;
  const std::lock_guard lock(shown_mutex);
  if (!slot.shown) slot.shown = crop(slot.global, *map_extent);
  return *slot.shown;
}

const GlobalMap& Session::Impl::shown(detail::FusionSlot& slot) {
  if (!map_extent || slot.global.decision.geometry() == *map_extent) return slot.global;
  const std::lock_guard lock(shown_mutex);
  if (!slot.shown) {
    GlobalMap m{crop(slot.global.decision, *map_extent), {}};
    for (const Layer& l : slot.global.layers)
      m.layers.push_back({l.name, l.kind, l.neutral, crop(l.grid, *map_extent)});
    slot.shown = std::move(m);
  }
  return *slot.shown;
}

void Session::Impl::settleMaps() {
  if (!map_extent) return;
  // In place: the storage shrinks to the extent, and what it frees serves the outputs' buffers.
  const GridGeometry& extent = *map_extent;
  const auto settle = [&](auto& g) {
    if (!(g.geometry() == extent)) cropInPlace(g, extent);
  };
  for (auto& s : sensors) settle(s.global);
  for (auto& f : fusions) {
    settle(f.global.decision);
    for (Layer& l : f.global.layers) settle(l.grid);
  }
  map_extent.reset();
  forgetShownMaps();
}

void Session::Impl::forgetShownMaps() {
  for (auto& s : sensors) s.shown.reset();
  for (auto& f : fusions) f.shown.reset();
}

void Session::Impl::pasteAndMeasure(const SessionConfig& config, const FusionInput& input,
                                    const std::vector<FusionOutput>& fused,
                                    const detail::RunState& st) {
  // Each map is written by its own task only; the measures read the fused grids and the inputs.
  // Tasks 0 … s_n − 1 paste the sensors' maps, the next f_n the fused maps, the last f_n measure.
  // They are handed out longest first, so that no long one starts last: the accumulating maps'
  // updates (each a plugin's pass over its global layers), the other pastes, the measures.
  const std::size_t s_n = sensors.size(), f_n = fusions.size();
  std::vector<std::size_t> order;
  order.reserve(s_n + 2 * f_n);
  for (const bool accumulating : {true, false}) {
    for (std::size_t f = 0; f < f_n; ++f) {
      if (fusions[f].update.accumulate == accumulating) order.push_back(s_n + f);
    }
  }
  for (std::size_t t = 0; t < s_n; ++t) order.push_back(t);
  for (std::size_t f = 0; f < f_n; ++f) order.push_back(s_n + f_n + f);
  st.pool->run(order.size(), [&](std::size_t k) {
    const std::size_t t = order[k];
    if (t < s_n) {
      paste(sensors[t].global, input.grids[t], input.pose, config.global_update,
            input.observedWindow(t), input.paste);
    } else if (t < s_n + f_n) {
      pasteFused(input, t - s_n, fused[t - s_n], st);
    } else {
      measure(st, t - s_n - f_n, fused[t - s_n - f_n]);
    }
  });
}

void Session::Impl::pasteFused(const FusionInput& input, std::size_t f, const FusionOutput& fo,
                               const detail::RunState& st) {
  detail::FusionSlot& slot = fusions[f];
  const auto pasteWindow = [&](const Grid& g) {
    return slot.update.paste == PasteRule::kOverwrite ? CellWindow::all(g.geometry())
                                                      : observedWindow(g);
  };
  // The plan holds only the cells some input observed: a fused grid that marks others is
  // stepped through its own window.
  const auto planFor = [&](const Grid& g) {
    if (input.paste == nullptr) return static_cast<const PastePlan*>(nullptr);
    const bool within = st.fused_within[f] >= 0 ? st.fused_within[f] == 1 : withinObserved(st, g);
    return within ? input.paste : nullptr;
  };
  const auto windowFor = [&](const Grid& g, const PastePlan* plan) {
    return plan != nullptr ? st.observed_window : pasteWindow(g);
  };
  if (slot.update.accumulate) {
    const GridGeometry before = slot.global.decision.geometry();
    const std::size_t layers = slot.global.layers.size();
    slot.inst.call("accumulate", [&](FusionAlgorithm& p) { p.accumulate(input, fo, slot.global); });
    bool same = slot.global.decision.geometry() == before && slot.global.layers.size() == layers;
    for (const Layer& l : slot.global.layers) same = same && l.grid.geometry() == before;
    if (!same) {
      throw PluginError("instance '" + slot.inst.cfg.name + "' (plugin '" + slot.inst.cfg.plugin +
                        "') changed the shape of its global map");
    }
  } else if (fo.layers.empty()) {
    const PastePlan* const plan = planFor(fo.fused);
    paste(slot.global.decision, fo.fused, input.pose, slot.update.paste, windowFor(fo.fused, plan),
          plan);
  } else {
    const std::vector<WeightGrid*> global_layers =
        layersLike(slot.inst.cfg, slot.global, fo.layers);
    std::vector<const WeightGrid*> local_layers;
    for (const Layer& l : fo.layers) {
      if (!(l.grid.geometry() == fo.fused.geometry())) {
        throw PluginError("instance '" + slot.inst.cfg.name + "' (plugin '" + slot.inst.cfg.plugin +
                          "') returned layer '" + l.name + "' that does not match the local grid");
      }
      local_layers.push_back(&l.grid);
    }
    const PastePlan* const plan = planFor(fo.fused);
    pasteWithLayers(slot.global.decision, global_layers, fo.fused, local_layers, input.pose,
                    slot.update.paste, windowFor(fo.fused, plan), plan);
  }
}

void Session::Impl::measure(const detail::RunState& st, std::size_t f, const FusionOutput& fo) {
  // The host's own measures of every sensor against a fused map, next to what the algorithm
  // reported about the sensor (the weight it used). The fused grid's occupied cells were counted
  // in its fuse task.
  const GridSpan inputs = st.inputs;
  const long fused_occupied = st.fused_occupied[f];
  std::vector<double> raw2(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k)
    raw2[k] = typeIIRaw(st.occupied[k], inputs[k], fo.fused);
  const std::vector<double> t2 = typeIINormalized(raw2);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    fusions[f].rows.push_back({st.cycle, static_cast<int>(k),
                               typeI(st.occupied[k], fo.fused, fused_occupied), t2[k],
                               fo.sensors.empty() ? SensorReport{} : fo.sensors[k]});
  }
}

void Session::Impl::publishFused(std::vector<FusionOutput> fused, const Pose2D& pose, double time,
                                 const CellWindow& observed) {
  // The grid each new one replaces goes back to its instance as the spare, unless someone still
  // holds a copy of its reading; with it goes where it may hold something other than unknown:
  // the window `fusedGridFor` left to the plugin, and the observed cells `markFree` set.
  for (std::size_t f = 0; f < fusions.size(); ++f) {
    detail::FusionSlot& slot = fusions[f];
    const std::optional<SpareGrid::Made>& made = slot.spare.made;
    std::optional<CellWindow> dirty = made ? made->unknownOutside() : std::nullopt;
    if (dirty && !fused[f].evidence) dirty = dirty->united(observed);
    Reading replaced =
        board.write(slot.channel, Reading::of(LocalGrid{std::move(fused[f].fused), pose}), time);
    if (std::optional<LocalGrid> old = replaced.take<LocalGrid>()) {
      slot.spare.grid = std::move(old->grid);
      slot.spare.dirty = slot.published_dirty;
    }
    slot.published_dirty = dirty;
  }
}

void Session::Impl::notify(int cycle, const Pose2D& pose, GridSpan inputs) const {
  if (observers.empty()) return;
  CycleView view{cycle, pose, inputs, {}};
  for (const auto& f : fusions)
    view.fused.emplace_back(f.inst.cfg.name, &board.latestAs<LocalGrid>(f.channel)->grid);
  for (const auto& observer : observers) observer(view);
}

}  // namespace gridfuse
