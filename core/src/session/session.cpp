// The session's run loop: the next reading, the robot pose, the logical sensors, then a fusion
// cycle whenever a logical sensor produced a local grid.

#include "gridfuse/session/session.hpp"
#include "gridfuse/io/format.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "gridfuse/world/world.hpp"
#include "session_impl.hpp"

namespace gridfuse {

using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// A new local grid's observed window: looked for within the bounds its sensor gave, if any.
CellWindow windowOf(const LocalGrid& l) {
  return l.bounds ? observedWindow(l.grid, *l.bounds) : observedWindow(l.grid);
}

// A progress line on stderr at most five times a second (terminals only).
// The progress display. `fraction` is asked for only when something is printed.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}
  template <typename Fraction>
  void cycle(int cycle, double distance_cm, Fraction fraction) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (tty_ && now - last_ < std::chrono::milliseconds(200)) return;
    const std::optional<double> f = fraction();
    const double elapsed = seconds(start_, now);
    if (!tty_) {  // a plain line at each tenth of the way
      if (!f || static_cast<int>(*f * 10) <= tenths_) return;
      tenths_ = static_cast<int>(*f * 10);
    }
    last_ = now;
    std::string line = "cycle " + std::to_string(cycle);
    if (f && *f > 0) {
      char percent[16];
      std::snprintf(percent, sizeof percent, "  %3.0f%%", 100 * *f);
      line += percent;
      line += "  ETA " + formatDuration(std::max(1.0, std::round(elapsed * (1 - *f) / *f)));
    }
    line += "  " + formatDistance(distance_cm) + "  " +
            formatQuantity(cycle / std::max(elapsed, 1e-9), "cycles/s", 3);
    std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", line.c_str());
  }
  ~Progress() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, tty_;
  int tenths_ = 0;
  Clock::time_point start_ = Clock::now(), last_ = start_;
};

}  // namespace

std::uint64_t instanceSeed(std::uint64_t session_seed, const std::string& instance) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : instance) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ULL;
  }
  std::uint64_t z = session_seed ^ h;
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::optional<Grid> evaluationTruth(const SessionConfig& config) {
  if (config.evaluation_world.empty()) return std::nullopt;
  return truthMap(loadWorld(config.evaluation_world));
}

std::optional<std::pair<std::size_t, double>> Session::Impl::nextDriver() const {
  // The driver whose next reading is due first; ties go to the earlier driver.
  std::optional<std::pair<std::size_t, double>> best;
  for (std::size_t d = 0; d < drivers.size(); ++d) {
    const auto t = drivers[d].inst.call("nextTime", [](Driver& p) { return p.nextTime(); });
    if (t && (!best || *t < best->second)) best = {d, *t};
  }
  return best;
}

void Session::Impl::stepDriver(std::size_t driver, double time, RunResult& result) {
  detail::DriverSlot& d = drivers[driver];
  d.out->time = time;
  result.sim_time_s = time;
  d.inst.call("step", [&](Driver& p) { p.step(*d.out); });
}

std::optional<double> Session::Impl::fractionDone(const SessionConfig& config,
                                                  const RunResult& r) const {
  // The end condition nearest to being met; the input's end when there is none.
  std::optional<double> f;
  const auto consider = [&](double v) { f = std::min(1.0, std::max(f.value_or(0.0), v)); };
  if (config.end.cycles) consider(static_cast<double>(r.cycles) / *config.end.cycles);
  if (config.end.distance_cm) consider(r.distance_cm / *config.end.distance_cm);
  if (config.end.time_s) consider(r.sim_time_s / *config.end.time_s);
  std::optional<double> input;  // the input ends when every driver has
  for (const auto& d : drivers) {
    const auto p = d.inst.call("progress", [](const Driver& x) { return x.progress(); });
    if (!p) return f;
    input = std::min(input.value_or(1.0), *p);
  }
  if (input) consider(*input);
  return f;
}

void Session::Impl::updatePose(const std::string& pose_channel, std::size_t driver,
                               detail::RunState& st) const {
  if (!board.newerThan(pose_channel, st.pose_seen)) return;
  st.pose_seen = board.stamp(pose_channel).seq;
  const Pose2D pose = *board.latestAs<Pose2D>(pose_channel);
  const std::string where = drivers[driver].inst.call("where", [](Driver& p) { return p.where(); });

  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    const std::string text = "(" + formatQuantity(pose.x, "cm") + ", " +
                             formatQuantity(pose.y, "cm") + ", " + formatQuantity(pose.yaw, "rad") +
                             ")";
    throw DataError("the pose on '" + pose_channel + "'" + (where.empty() ? "" : " from " + where) +
                    " is not finite: " + text);
  }
  const std::array<double, 4> v{pose.x, pose.x, pose.y, pose.y};
  for (std::size_t k = 0; k < 4; ++k) {
    const bool lower = k % 2 == 0;
    if (!st.have_pose || (lower ? v[k] < st.pose_extent[k] : v[k] > st.pose_extent[k])) {
      st.pose_extent[k] = v[k];
      st.pose_extent_where[k] = where;
    }
  }
  if (st.have_pose) st.result.distance_cm += std::hypot(pose.x - st.pose.x, pose.y - st.pose.y);
  st.pose = pose;
  st.have_pose = true;
}

std::optional<LocalGrid> Session::Impl::mapReading(detail::SensorSlot& s, const Reading& reading,
                                                   const GridGeometry& local, double time) {
  std::optional<LocalGrid> grid;
  if (s.filter) {
    std::optional<RangeScan> scan = s.filter->apply(reading.as<RangeScan>(), s.scans++, time);
    if (!scan) return grid;
    const Reading filtered = Reading::of(std::move(*scan));
    grid = s.inst.call("update", [&](LogicalSensor& p) { return p.update(filtered); });
  } else {
    grid = s.inst.call("update", [&](LogicalSensor& p) { return p.update(reading); });
  }
  if (grid && !(grid->grid.geometry() == local)) {
    throw PluginError("instance '" + s.inst.cfg.name + "' (plugin '" + s.inst.cfg.plugin +
                      "') returned a " + std::to_string(grid->grid.rows()) + " x " +
                      std::to_string(grid->grid.cols()) + " grid; the local grid is " +
                      std::to_string(local.rows()) + " x " + std::to_string(local.cols()));
  }
  return grid;
}

bool Session::Impl::updateSensors(const GridGeometry& local, double time, TaskPool& pool) {
  // Every sensor whose input has a new reading maps it. When no sensor reads another's output,
  // they map side by side (each instance on one task) and publish in order; otherwise in order,
  // each publishing before the next reads.
  const std::size_t n = sensors.size();
  const auto due = [&](detail::SensorSlot& s) -> const Reading* {
    if (!board.newerThan(s.inst.cfg.input, s.seen)) return nullptr;
    s.seen = board.stamp(s.inst.cfg.input).seq;
    return board.latest(s.inst.cfg.input);
  };
  // Each new grid's observed window is found in its sensor's task (the cycle reads it).
  bool fresh = false;
  const auto publish = [&](detail::SensorSlot& s, std::optional<LocalGrid>& grid,
                           const CellWindow& window) {
    if (!grid) return;
    s.replaced = board.write(s.channel, Reading::of(std::move(*grid)), time);
    s.replaced_window = std::exchange(s.window, window);
    fresh = true;
  };
  if (chained_sensors) {
    for (detail::SensorSlot& s : sensors) {
      const Reading* reading = due(s);
      if (reading == nullptr) continue;
      std::optional<LocalGrid> grid = mapReading(s, *reading, local, time);
      publish(s, grid, grid ? windowOf(*grid) : CellWindow{});
    }
    return fresh;
  }
  std::vector<const Reading*> readings(n);
  for (std::size_t k = 0; k < n; ++k) readings[k] = due(sensors[k]);
  std::vector<std::optional<LocalGrid>> grids(n);
  std::vector<CellWindow> windows(n);
  pool.run(n, [&](std::size_t k) {
    if (readings[k] == nullptr) return;
    grids[k] = mapReading(sensors[k], *readings[k], local, time);
    if (grids[k]) windows[k] = windowOf(*grids[k]);
  });
  for (std::size_t k = 0; k < n; ++k) publish(sensors[k], grids[k], windows[k]);
  return fresh;
}

bool Session::step(const RunOptions& options) {
  Impl& im = *impl_;
  if (!im.run) {
    im.run = std::make_unique<detail::RunState>();
    detail::RunState& st = *im.run;
    st.buffers.assign(im.sensors.size(), Grid(config_.local_grid));
    st.held.assign(im.sensors.size(), Reading{});
    for (const Grid& g : st.buffers) st.inputs.push_back(&g);
    st.pool = std::make_unique<TaskPool>(options.threads);
    st.fresh.assign(im.sensors.size(), 0);
    st.progress = std::make_shared<Progress>(options.progress);
    if (config_.global_auto) {  // only maps that grow have use for where the robot will go
      const std::string pose_driver = pose_channel_.substr(0, pose_channel_.find('/'));
      for (const auto& d : im.drivers) {
        if (d.inst.cfg.name != pose_driver) continue;
        const std::vector<Pose2D> poses =
            d.inst.call("plannedPoses", [](Driver& p) { return p.plannedPoses(); });
        st.planned_extent = im.plannedExtent(config_, poses);
      }
    }
    im.path.clear();
    for (const auto& sink : im.sinks) sink->start();
    st.wall0 = Clock::now();  // after the sinks' start: waiting for a viewer is not the run's time
  }
  detail::RunState& st = *im.run;
  if (st.ended) return false;
  RunResult& result = st.result;
  const auto finish = [&](const char* reason) {
    result.end_reason = reason;
    for (const auto& d : im.drivers) {
      result.skipped_lines +=
          d.inst.call("stats", [](Driver& p) { return p.stats(); }).skipped_lines;
    }
    st.progress.reset();  // ends the progress line
    st.ended = true;
    im.settleMaps();
    im.finishSinks(st);
    result.wall_s = seconds(st.wall0, Clock::now());
    return false;
  };
  while (true) {
    const auto next = im.nextDriver();
    if (!next) return finish("input exhausted");
    const auto [driver, t] = *next;
    if (config_.end.time_s && t > *config_.end.time_s) return finish("time");
    if (options.realtime) {
      std::this_thread::sleep_until(st.wall0 + std::chrono::duration<double>(t));
    }
    const auto t0 = Clock::now();
    im.stepDriver(driver, t, result);
    const auto t1 = Clock::now();
    result.drivers_s += seconds(t0, t1);
    im.updatePose(pose_channel_, driver, st);
    if (config_.end.distance_cm && result.distance_cm >= *config_.end.distance_cm) {
      return finish("distance");
    }
    const bool fresh = im.updateSensors(config_.local_grid, t, *st.pool);
    const auto t2 = Clock::now();
    result.sensors_s += seconds(t1, t2);
    if (!fresh) continue;
    im.runCycle(config_, st);
    result.fusion_s += seconds(t2, Clock::now());
    im.path.push_back(st.pose);
    result.cycles = ++st.cycle;
    im.cycles_done.store(st.cycle, std::memory_order_relaxed);
    if (!im.sinks.empty()) im.offerSinks(st, t);
    static_cast<Progress*>(st.progress.get())->cycle(st.cycle, result.distance_cm, [&] {
      return im.fractionDone(config_, result);
    });
    if (config_.end.cycles && st.cycle >= *config_.end.cycles) {
      finish("cycles");
      return true;  // this call did complete a cycle; the next one reports the end
    }
    result.wall_s = seconds(st.wall0, Clock::now());
    return true;
  }
}

RunResult Session::run(const RunOptions& options) {
  while (step(options)) {
  }
  return impl_->run->result;
}

RunResult Session::result() const { return impl_->run ? impl_->run->result : RunResult{}; }

bool Session::finished() const { return impl_->run && impl_->run->ended; }

int Session::cycle() const { return impl_->cycles_done.load(std::memory_order_relaxed); }

const Grid& Session::sensorLocal(const std::string& sensor) const {
  for (std::size_t k = 0; k < impl_->sensors.size(); ++k) {
    if (impl_->sensors[k].inst.cfg.name != sensor) continue;
    if (!impl_->run) throw Error("no local grid of logical sensor '" + sensor + "' before a cycle");
    return *impl_->run->inputs[k];
  }
  throw Error("no logical sensor '" + sensor + "'");
}

const std::vector<Pose2D>& Session::path() const { return impl_->path; }

void Session::addObserver(std::function<void(const CycleView&)> observer) {
  impl_->observers.push_back(std::move(observer));
}

std::vector<std::string> Session::fusionNames() const {
  std::vector<std::string> out;
  for (const auto& f : impl_->fusions) out.push_back(f.inst.cfg.name);
  return out;
}

namespace {

template <typename Slots>
auto& slotNamed(Slots& slots, const std::string& name, const char* what) {
  for (auto& s : slots) {
    if (s.inst.cfg.name == name) return s;
  }
  throw Error(std::string("no ") + what + " '" + name + "'");
}

}  // namespace

const Grid& Session::fusedGlobal(const std::string& fusion) const {
  return impl_->shown(slotNamed(impl_->fusions, fusion, "fusion instance")).decision;
}

const std::vector<Layer>& Session::fusedLayers(const std::string& fusion) const {
  return impl_->shown(slotNamed(impl_->fusions, fusion, "fusion instance")).layers;
}

UpdateRule Session::fusionUpdate(const std::string& fusion) const {
  return slotNamed(impl_->fusions, fusion, "fusion instance").update;
}

const Grid& Session::sensorGlobal(const std::string& sensor) const {
  return impl_->shown(slotNamed(impl_->sensors, sensor, "logical sensor"));
}

const std::vector<MeasureRow>& Session::measures(const std::string& fusion) const {
  return slotNamed(impl_->fusions, fusion, "fusion instance").rows;
}

const Blackboard& Session::blackboard() const { return impl_->board; }

std::vector<std::string> Session::sinkFailures() const {
  std::vector<std::string> out;
  for (const auto& sink : impl_->sinks) {
    const std::string why = sink->failure();
    if (!why.empty()) out.push_back(why);
  }
  return out;
}

}  // namespace gridfuse
