#include "gridfuse/eval/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "gridfuse/error.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/session/task_pool.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<const Experiment*> selectExperiments(const Design& design,
                                                 const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (std::none_of(design.experiments.begin(), design.experiments.end(),
                     [&](const Experiment& e) { return e.name == n; })) {
      throw ConfigError("--experiments: the design has no experiment '" + n + "'");
    }
  }
  std::vector<const Experiment*> out;
  for (const Experiment& e : design.experiments) {
    if (names.empty() || std::find(names.begin(), names.end(), e.name) != names.end())
      out.push_back(&e);
  }
  return out;
}

// A session of a held-out design: every map resampled onto the reference's cells and scored
// there; a sensor the experiment lacks leaves an all-unknown map.
RunOutcome scoreOnReference(const Design& design, const EvaluationRuns& plan, const Experiment& e,
                            int r, const Session& session, const RunResult& rr) {
  RunOutcome out;
  out.cycles = rr.cycles;
  const Grid& ref = plan.truth;
  const GridGeometry& g = ref.geometry();
  for (const std::string& a : design.algorithms) {
    const Grid& map = session.fusedGlobal(a);
    HeldOutCells cells;
    out.quality.push_back(heldOutQuality(map, mapProbability(map, session.fusedLayers(a), g), ref,
                                         r == 0 ? &cells : nullptr));
    if (r == 0) {
      for (const HeldOutCells::Values& v : cells.measures) {
        const std::vector<double> none(v.value.size(), 0.0);
        out.blocks.push_back(blockSums(v.rows, v.cols, v.value, none, kBootstrapBlockCells));
      }
      out.fused.push_back(resample(map, g));
      out.rows.push_back(session.measures(a));
    }
  }
  for (const std::string& s : plan.sensors) {
    const bool has = std::find(e.sensors.begin(), e.sensors.end(), s) != e.sensors.end();
    Grid m = has ? resample(session.sensorGlobal(s), g) : Grid(g);
    MapQuality q;
    if (has) q = heldOutQuality(m, mapProbability(m, {}, g), ref);
    out.sensor_quality.push_back(q);
    std::vector<std::uint8_t> bin(static_cast<std::size_t>(m.data().size()));
    for (std::size_t c = 0; c < bin.size(); ++c) bin[c] = m.data().data()[c] > 0 ? 1 : 0;
    out.ls_bin.push_back(std::move(bin));
    if (r == 0) out.sensors.push_back(std::move(m));
  }
  if (r == 0) out.path = session.path();
  return out;
}

// One session: run it and keep what the analysis (and, for the first repetition, the report)
// needs.
RunOutcome runOne(const Design& design, const EvaluationRuns& plan, const Experiment& e, int r,
                  PluginRegistry& registry) {
  Session session(experimentSession(design, e, r, plan.log.get()), registry);
  const RunResult rr = session.run({});
  if (design.heldout) return scoreOnReference(design, plan, e, r, session, rr);
  RunOutcome out;
  out.cycles = rr.cycles;
  const Grid& truth = plan.truth;
  for (const std::string& a : design.algorithms)
    out.quality.push_back(mapQuality(session.fusedGlobal(a).data(), truth.data()));
  for (const std::string& s : plan.sensors) {
    const Grid& g = session.sensorGlobal(s);
    std::vector<std::uint8_t> bin(static_cast<std::size_t>(truth.rows() * truth.cols()));
    for (int i = 0; i < truth.rows(); ++i)
      for (int j = 0; j < truth.cols(); ++j)
        bin[static_cast<std::size_t>(i) * static_cast<std::size_t>(truth.cols()) +
            static_cast<std::size_t>(j)] = (i < g.rows() && j < g.cols() && g(i, j) > 0);
    out.ls_bin.push_back(std::move(bin));
    if (r == 0) out.sensors.push_back(g);
  }
  if (r == 0) {
    for (const std::string& a : design.algorithms) {
      out.fused.push_back(session.fusedGlobal(a));
      out.rows.push_back(session.measures(a));
    }
    out.path = session.path();
  }
  return out;
}

// A design whose YAML trees are this thread's own. yaml-cpp nodes are not safe to read from two
// threads at once (they cache sizes lazily), and every session reads its parameters from the
// base session's tree, so each worker parses a deep copy; copying reads the shared tree, hence
// the lock.
Design privateCopy(const Design& design, std::mutex& yaml_lock) {
  const std::lock_guard<std::mutex> lock(yaml_lock);
  Design d = design;
  d.base = parseSession(design.base.root.clone());
  for (Experiment& e : d.experiments) {
    // reset, not assignment: assigning a yaml-cpp node merges the two documents' memory.
    for (auto& [key, value] : e.sets) value.reset(YAML::Clone(value));
  }
  return d;
}

}  // namespace

EvaluationRuns planDesign(const Design& design, const EvaluateOptions& options) {
  EvaluationRuns plan;
  plan.experiments = selectExperiments(design, options.experiments);
  plan.repetitions = options.repetitions > 0 ? options.repetitions : design.repetitions;
  if (plan.repetitions < 2) throw ConfigError("--repetitions: at least 2 repetitions are needed");
  if (plan.repetitions > kMaxRepetitions) {
    throw ConfigError("--repetitions: at most " + std::to_string(kMaxRepetitions) + " repetitions");
  }
  for (const Experiment* e : plan.experiments) {
    for (const std::string& s : e->sensors) {
      if (std::find(plan.sensors.begin(), plan.sensors.end(), s) == plan.sensors.end())
        plan.sensors.push_back(s);
    }
  }
  if (design.heldout) {
    // The log is replayed once here: its scans give the split points and the reference.
    SearchPath sp;
    sp.cli = options.plugin_paths;
    sp.session = design.base.plugin_paths;
    PluginRegistry registry(sp.resolve());
    ScanLog scans = collectScans(design.base, registry, design.scan_channel);
    auto log = std::make_shared<LogPlan>();
    log->held_out = heldOutScans(scans.scans.size(), *design.heldout);
    log->track = std::make_shared<const ScanTrack>(std::move(scans.track));
    const ReferenceCounts counts =
        countHeldOut(scans.scans, log->held_out, *design.heldout, design.base.global_grid.cellCm());
    plan.truth = referenceMap(counts, *design.heldout);
    plan.log = std::move(log);
  } else {
    plan.truth = truthMap(loadWorld(design.base.evaluation_world));
  }
  plan.runs.resize(plan.experiments.size() * static_cast<std::size_t>(plan.repetitions));
  return plan;
}

void runSessions(const Design& design, const EvaluateOptions& options, EvaluationRuns& plan,
                 const std::vector<std::size_t>& sessions,
                 const std::function<void(std::size_t)>& finished) {
  const auto t0 = Clock::now();
  const std::size_t R = static_cast<std::size_t>(plan.repetitions);
  for (const std::size_t k : sessions) {
    if (k >= plan.runs.size()) {
      throw Error("session " + std::to_string(k) + " is not in the plan (" +
                  std::to_string(plan.runs.size()) + " sessions)");
    }
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex, yaml_lock, finished_lock;
  std::exception_ptr error;
  const int jobs = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : TaskPool::allCores(),
                                             static_cast<int>(sessions.size())));
  const bool show = options.progress && ::isatty(STDERR_FILENO);
  auto worker = [&] {
    try {
      const Design mine = privateCopy(design, yaml_lock);
      SearchPath sp;
      sp.cli = options.plugin_paths;
      sp.session = design.base.plugin_paths;
      PluginRegistry registry(sp.resolve());
      while (true) {
        const std::size_t n = next++;
        if (n >= sessions.size()) break;
        {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error) break;
        }
        const std::size_t job = sessions[n];
        // The same experiment in this worker's own copy of the design.
        const auto e =
            static_cast<std::size_t>(plan.experiments[job / R] - design.experiments.data());
        plan.runs[job] =
            runOne(mine, plan, mine.experiments[e], static_cast<int>(job % R), registry);
        if (finished) {
          const std::lock_guard<std::mutex> lock(finished_lock);
          finished(job);
        }
        const std::size_t d = ++done;
        if (show) {
          const double el = std::chrono::duration<double>(Clock::now() - t0).count();
          const double rate = static_cast<double>(d) / std::max(el, 1e-9);
          std::fprintf(stderr, "\r%zu/%zu sessions  %.1f/s  ETA %.0f s   ", d, sessions.size(),
                       rate, static_cast<double>(sessions.size() - d) / std::max(rate, 1e-9));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(jobs));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (show) std::fprintf(stderr, "\n");
  if (error) std::rethrow_exception(error);
}

EvaluationRuns runDesign(const Design& design, const EvaluateOptions& options) {
  const auto t0 = Clock::now();
  EvaluationRuns plan = planDesign(design, options);
  std::vector<std::size_t> all(plan.runs.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  runSessions(design, options, plan, all);
  plan.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return plan;
}

}  // namespace gridfuse
