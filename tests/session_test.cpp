#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gridfuse/error.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/output_dir.hpp"
#include "gridfuse/measures/performance.hpp"
#include "gridfuse/report/session_report.hpp"
#include "gridfuse/session/outputs.hpp"
#include "gridfuse/session/session.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

// Two straight-driving fake robots: `a` (pose source) every 1 s, `b` every 2.5 s from 0.5 s.
const char* kBase = R"(session: {name: t, seed: 7, pose: a/pose}
local_grid: {size_x_cm: 140, size_y_cm: 240, cell_cm: 5}
global_grid: {size_x_cm: 800, size_y_cm: 240}
plugin_paths: [PLUGINS]
drivers:
  - {name: a, plugin: test_fake_driver, params: {period_s: 1.0, count: 10}}
  - {name: b, plugin: test_fake_driver, params: {period_s: 2.5, offset_s: 0.5, count: 4}}
logical_sensors:
  - {name: LA, plugin: test_fake_sensor, input: a/scan, params: {row: 2, col: 10}}
  - {name: LB, plugin: test_fake_sensor, input: b/scan, params: {row: 20, col: 30, value: 5}}
fusion:
  - {name: F, plugin: test_fake_fusion}
)";

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gridfuse_session_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(std::string yaml, const std::string& name = "s.yaml") {
    const auto at = yaml.find("PLUGINS");
    if (at != std::string::npos) yaml.replace(at, 7, GRIDFUSE_TEST_PLUGIN_DIR);
    std::ofstream(dir_ / name) << yaml;
    return dir_ / name;
  }
  static std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  }
  std::unique_ptr<Session> open(const std::string& yaml) {
    SessionConfig cfg = loadSession(write(yaml));
    registry_ =
        std::make_unique<PluginRegistry>(SearchPath{{}, cfg.plugin_paths, false, false}.resolve());
    return std::make_unique<Session>(cfg, *registry_);
  }
  std::string errorOf(const std::string& yaml) {
    try {
      auto s = open(yaml);
      s->run({});
    } catch (const Error& e) {
      std::string msg = e.what();
      const std::string prefix = (dir_ / "s.yaml").string();
      if (msg.starts_with(prefix)) msg.replace(0, prefix.size(), "s.yaml");
      return msg;
    }
    return "(no error)";
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
  std::unique_ptr<PluginRegistry> registry_;
};

TEST_F(SessionTest, OneCycleForEveryNewLocalGridInTimeOrder) {
  auto s = open(kBase);
  std::vector<double> xs;
  s->addObserver([&](const CycleView& v) { xs.push_back(v.pose.x); });
  const RunResult r = s->run({});
  // a: t = 0..9 (10 readings); b: t = 0.5, 3, 5.5, 8 (4 readings); ties go to the earlier driver.
  EXPECT_EQ(r.cycles, 14);
  EXPECT_EQ(r.end_reason, "input exhausted");
  EXPECT_DOUBLE_EQ(r.sim_time_s, 9.0);
  EXPECT_DOUBLE_EQ(r.distance_cm, 90.0);
  // The pose comes from a/pose only: b's readings do not move the robot.
  EXPECT_EQ(xs, (std::vector<double>{0, 0, 10, 20, 30, 30, 40, 50, 50, 60, 70, 80, 80, 90}));
}

TEST_F(SessionTest, ASensorReadingAnothersOutputSeesItInTheSameStepOnAnyThreads) {
  // LC maps LA's local grids: they run one after another, LA publishing before LC reads, so
  // every cycle's LC input already holds LA's mark of that step (side by side, LC would see
  // nothing in the first cycle and every grid one step late).
  const std::string yaml = replace(
      replace(kBase,
              "  - {name: b, plugin: test_fake_driver, params: {period_s: 2.5, offset_s: "
              "0.5, count: 4}}\n",
              ""),
      "{name: LB, plugin: test_fake_sensor, input: b/scan, params: {row: 20, col: 30, value: 5}}",
      "{name: LC, plugin: test_fake_sensor, input: ls/LA, params: {row: 20, col: 30, value: 5, "
      "reads_local_grid: true}}");
  for (const int threads : {1, 2}) {
    auto s = open(yaml);
    std::vector<int> both;  // per cycle: whether LC's input holds LA's mark and its own
    s->addObserver([&](const CycleView& v) {
      both.push_back(v.inputs[1](2, 10) == 1 && v.inputs[1](20, 30) == 5 ? 1 : 0);
    });
    RunOptions options;
    options.threads = threads;
    const RunResult r = s->run(options);
    EXPECT_EQ(r.cycles, 10) << threads << " threads";
    EXPECT_EQ(both, std::vector<int>(10, 1)) << threads << " threads";
  }
}

TEST_F(SessionTest, TheHostsTypeIMeasuresAreThoseOfTheWholeGridsForBothKindsOfFusedGrid) {
  // The host counts a fused grid's occupied cells while marking its free cells, or, for a grid
  // that carries evidence itself, in the task that fused it: either way the measures are the
  // plain whole-grid rates of each cycle's input against its fused grid (also when the grid was
  // made by `fusedGridFor`, and the host marks only the box it left to the plugin).
  for (const std::string evidence : {"false", "true", "false, spare: true", "true, spare: true"}) {
    auto s =
        open(replace(kBase, "{name: F, plugin: test_fake_fusion}",
                     "{name: F, plugin: test_fake_fusion, params: {evidence: " + evidence + "}}"));
    std::map<int, std::pair<std::vector<Grid>, Grid>> cycles;
    s->addObserver([&](const CycleView& v) {
      cycles.emplace(v.cycle, std::pair{std::vector<Grid>(v.inputs.begin(), v.inputs.end()),
                                        *v.fused.at(0).second});
    });
    s->run({});
    const std::vector<MeasureRow>& rows = s->measures("F");
    ASSERT_EQ(rows.size(), 2 * cycles.size()) << evidence;
    for (const MeasureRow& r : rows) {
      const auto& [inputs, fused] = cycles.at(r.cycle);
      const TypeIRates want = typeI(inputs.at(static_cast<std::size_t>(r.sensor)), fused);
      const std::string where = std::string("evidence ") + evidence + ", cycle " +
                                std::to_string(r.cycle) + ", sensor " + std::to_string(r.sensor);
      EXPECT_DOUBLE_EQ(r.type1.tt, want.tt) << where;
      EXPECT_DOUBLE_EQ(r.type1.ff, want.ff) << where;
      EXPECT_DOUBLE_EQ(r.type1.tf, want.tf) << where;
      EXPECT_DOUBLE_EQ(r.type1.ft, want.ft) << where;
    }
  }
}

TEST_F(SessionTest, AFusedGridMadeOnTheStorageHandedBackIsTheFreshGrid) {
  // The host hands each instance its fused grid of two cycles ago; `fusedGridFor` rewrites only
  // what lies outside the new window and was written then. LB's grid, shifted by the motion
  // between its readings, moves the observed window from cycle to cycle.
  for (const char* evidence : {"false", "true"}) {
    std::map<std::string, std::vector<Grid>> fused;
    std::vector<MeasureRow> rows;
    for (const char* spare : {"false", "true"}) {
      auto s = open(replace(kBase, "{name: F, plugin: test_fake_fusion}",
                            std::string("{name: F, plugin: test_fake_fusion, params: {evidence: ") +
                                evidence + ", spare: " + spare + "}}"));
      s->addObserver([&, spare = std::string(spare)](const CycleView& v) {
        fused[spare].push_back(*v.fused.at(0).second);
      });
      s->run({});
      rows = s->measures("F");
    }
    ASSERT_GE(fused["true"].size(), 4U);
    ASSERT_EQ(fused["true"].size(), fused["false"].size());
    for (std::size_t c = 0; c < fused["true"].size(); ++c) {
      EXPECT_TRUE(fused["true"][c] == fused["false"][c])
          << "evidence " << evidence << ", cycle " << c;
    }
    // From the third cycle on, every cycle's grid was made on storage handed back.
    ASSERT_EQ(rows.size(), 2 * fused["true"].size());
    for (const MeasureRow& r : rows) {
      ASSERT_EQ(r.report.values.size(), 1U);
      EXPECT_EQ(r.report.values[0].second, r.cycle >= 2 ? 1.0 : 0.0) << "cycle " << r.cycle;
    }
  }
}

TEST_F(SessionTest, ASensorsGridMadeOnTheStorageLentBackIsTheFreshGrid) {
  // The host lends each logical sensor back the storage of the grid its new one replaced, once
  // the cycle no longer reads it: every reading of LA but its first two is mapped on lent storage,
  // its old mark (another cell each time) cleared.
  std::map<std::string, std::vector<Grid>> inputs;
  nlohmann::json manifest;
  for (const char* lent : {"false", "true"}) {
    auto s = open(replace(kBase, "params: {row: 2, col: 10}",
                          std::string("params: {row: 2, col: 10, walk: 3, lent: ") + lent + "}"));
    s->addObserver(
        [&, lent = std::string(lent)](const CycleView& v) { inputs[lent].push_back(v.inputs[0]); });
    const RunResult result = s->run({});
    manifest = nlohmann::json::parse(s->manifest(result));
  }
  ASSERT_GE(inputs["true"].size(), 4U);
  ASSERT_EQ(inputs["true"].size(), inputs["false"].size());
  for (std::size_t c = 0; c < inputs["true"].size(); ++c)
    EXPECT_TRUE(inputs["true"][c] == inputs["false"][c]) << "cycle " << c;
  const nlohmann::json& la = manifest.at("logical_sensors").at(0);
  ASSERT_EQ(la.at("name"), "LA");
  EXPECT_EQ(la.at("counters").at("lent_grids"), 10 - 2) << "a (LA's input) sends 10 scans";
}

TEST_F(SessionTest, StaleGridsAreShiftedByTheMotionSinceTheyWereMade) {
  auto s = open(kBase);
  std::vector<int> lb_row;  // row of LB's mark in each cycle's input (−1: none)
  s->addObserver([&](const CycleView& v) {
    const Grid& g = v.inputs[1];
    int row = -1;
    for (int i = 0; i < g.rows(); ++i)
      if (g(i, 30)) row = i;
    lb_row.push_back(row);
  });
  s->run({});
  // LB's grid made at t = 0.5 (its own pose x = 5 cm); at t = 1 (x = 10) ΔX = 5 → 1 row;
  // t = 2 (x = 20): ΔX = 15 → 3 rows; refreshed at t = 3 (made at x = 30) → row 20 again.
  ASSERT_GE(lb_row.size(), 6u);
  EXPECT_EQ(lb_row[0], -1);  // cycle at t = 0: LB has produced nothing yet (zero grid)
  EXPECT_EQ(lb_row[1], 21);  // t = 0.5: LB's own grid at the pose of a (x = 0): ΔX = −5 → −1 row
  EXPECT_EQ(lb_row[2], 19);
  EXPECT_EQ(lb_row[3], 17);
  EXPECT_EQ(lb_row[4], 15);  // t = 3, a steps first (x = 30), LB still from x = 5: 25 cm → 5 rows
  EXPECT_EQ(lb_row[5], 20);  // t = 3, b: fresh grid made at x = 30
}

TEST_F(SessionTest, FaultsReplaceTheLocalGridInTheirCycles) {
  const std::string yaml = std::string(kBase) +
                           "faults:\n"
                           "  - {sensor: LA, mode: full, from_cycle: 2, to_cycle: 3}\n"
                           "  - {sensor: LB, mode: empty}\n"
                           "  - {sensor: LA, mode: shift, dx_cm: 10, dy_cm: -20, from_cycle: 5}\n";
  auto s = open(yaml);
  std::vector<long> la_sum;
  std::vector<bool> lb_free;
  std::vector<std::pair<int, int>> la_mark;
  s->addObserver([&](const CycleView& v) {
    la_sum.push_back(v.inputs[0].data().max(0).sum());
    lb_free.push_back((v.inputs[1].data() == kFree).all());  // `empty`: seen free everywhere
    const Grid& g = v.inputs[0];
    std::pair<int, int> at{-1, -1};
    for (int i = 0; i < g.rows(); ++i)
      for (int j = 0; j < g.cols(); ++j)
        if (g(i, j) > 0) at = {i, j};
    la_mark.push_back(at);
  });
  s->run({});
  EXPECT_EQ(la_sum[1], 1);
  EXPECT_EQ(la_sum[2], 28 * 48);
  EXPECT_EQ(la_sum[3], 28 * 48);
  EXPECT_EQ(la_sum[4], 1);
  for (const bool v : lb_free) EXPECT_TRUE(v);
  EXPECT_EQ(la_mark[4], (std::pair<int, int>{2, 10}));
  EXPECT_EQ(la_mark[5], (std::pair<int, int>{4, 6}));  // +2 rows, −4 columns
}

TEST_F(SessionTest, OutputsAreCompleteAndDeterministic) {
  auto run = [&](const std::string& out) {
    auto s = open(kBase);
    OutputDir o(dir_ / out, "run");
    RunResult r = s->run({});
    report::writeSessionOutputs(*s, r, o.staging());
    o.commit();
    return r;
  };
  run("o1");
  run("o2");
  for (const char* f : {"global/F.csv", "global/F.pgm", "global/F.yaml", "global/F.png",
                        "ls/LA.csv", "ls/LB.png", "measures/F.csv", "manifest.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "o1" / f)) << f;
    if (std::string(f) != "manifest.json")
      EXPECT_EQ(slurp(dir_ / "o1" / f), slurp(dir_ / "o2" / f)) << f;
  }
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "o1")) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  const std::string measures = slurp(dir_ / "o1" / "measures" / "F.csv");
  std::istringstream lines(measures);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header, "cycle,sensor,TT,FF,TF,FT,UM,type2,weight,sum");
  EXPECT_EQ(row, "0,LA,1,1,0,0,1,0,0.5,1");  // cycle 0: only LA's mark, fused = LA
  const std::string manifest = slurp(dir_ / "o1" / "manifest.json");
  EXPECT_NE(manifest.find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(manifest.find("\"cycles\": 14"), std::string::npos);
  EXPECT_NE(manifest.find("\"skipped_lines\": 6"),
            std::string::npos);  // fake driver reports 3 each
  // The global map of F holds LA's marks along the 90 cm path: row 2 + floor(x / 5).
  const Grid::Array g = readCsvFile((dir_ / "o1" / "global" / "F.csv").string());
  EXPECT_EQ(g(2, 10), 1);
  EXPECT_EQ(g(20, 10), 1);
}

TEST_F(SessionTest, PluginThrowingInConfigureNamesTheInstance) {
  EXPECT_EQ(errorOf(replace(kBase, "plugin: test_fake_fusion}",
                            "plugin: test_fake_fusion, params: {throw_in_configure: true}}")),
            "instance 'F' (plugin 'test_fake_fusion') failed in configure: deliberate failure in "
            "configure");
}

TEST_F(SessionTest, PluginThrowingMidSessionLeavesTheEarlierRunIntact) {
  auto s = open(replace(kBase, "plugin: test_fake_fusion}",
                        "plugin: test_fake_fusion, params: {throw_at_cycle: 3}}"));
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "manifest.json") << "{\"status\": \"ok\"}";  // from an earlier run
  try {
    OutputDir o(out, "run");
    RunResult r = s->run({});
    report::writeSessionOutputs(*s, r, o.staging());
    o.commit();
    ADD_FAILURE();
  } catch (const PluginError& e) {
    EXPECT_STREQ(
        e.what(),
        "instance 'F' (plugin 'test_fake_fusion') failed in fuse: deliberate failure at cycle 3");
  }
  // Nothing of the failed run: the earlier run's files as they were, no staging folder beside.
  EXPECT_EQ(slurp(out / "manifest.json"), "{\"status\": \"ok\"}");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);  // s.yaml
}

TEST_F(SessionTest, WiringErrorsAreConfigurationErrors) {
  EXPECT_EQ(
      errorOf(replace(kBase, "plugin: test_fake_fusion}", "plugin: nope}")).substr(0, 136),
      "s.yaml:12:23: fusion[0].plugin: unknown fusion plugin 'nope'; available fusion plugins: "
      "test_fake_fusion, test_lifetime_probe; searched:");
  EXPECT_EQ(errorOf(replace(kBase, "input: a/scan", "input: a/pose")),
            "s.yaml:9:49: logical_sensors[0].input: channel 'a/pose' carries Pose2D but plugin "
            "'test_fake_sensor' reads RangeScan");
  EXPECT_EQ(errorOf(replace(kBase, "input: a/scan", "input: a/scna")),
            "s.yaml:9:49: logical_sensors[0].input: no channel 'a/scna'; RangeScan channels: "
            "a/scan, b/scan");
  EXPECT_EQ(errorOf(replace(kBase, "{row: 2, col: 10}", "{row: 2, col: 99}")),
            "s.yaml:9:79: logical_sensors[0].params.col: outside the local grid");
  EXPECT_EQ(
      errorOf(replace(kBase, "pose: a/pose}", "pose: a/scan}")),
      "s.yaml:1:35: session.pose: 'a/scan' is not a Pose2D channel; pose channels: a/pose, b/pose");
  EXPECT_EQ(errorOf(replace(kBase, "{name: t, seed: 7, pose: a/pose}", "{name: t}")),
            "s.yaml:1:10: session: several pose channels (a/pose, b/pose); set session.pose");
  // update: accumulate needs an algorithm that keeps its own map; a rule must be known.
  EXPECT_EQ(errorOf(replace(kBase, "plugin: test_fake_fusion}",
                            "plugin: test_fake_fusion, update: accumulate}")),
            "s.yaml:12:49: fusion[0].update: plugin 'test_fake_fusion' cannot accumulate a global "
            "map; expected 'overwrite_nonzero', 'max', 'overwrite' or 'overwrite_observed'");
  EXPECT_EQ(errorOf(replace(kBase, "plugin: test_fake_fusion}",
                            "plugin: test_fake_fusion, update: newest}")),
            "s.yaml:12:49: fusion[0].update: expected 'overwrite_nonzero', 'max', 'overwrite', "
            "'overwrite_observed' or 'accumulate', got 'newest'");
}

TEST_F(SessionTest, GlobalAccumulateFallsBackToPastingForOtherAlgorithms) {
  // global_grid.update: accumulate applies to algorithms that can accumulate; the others (and
  // the per-sensor maps) paste with overwrite_nonzero, and the manifest says which.
  auto s = open(replace(kBase, "global_grid: {size_x_cm: 800, size_y_cm: 240}",
                        "global_grid: {size_x_cm: 800, size_y_cm: 240, update: accumulate}"));
  EXPECT_FALSE(s->fusionUpdate("F").accumulate);
  EXPECT_EQ(s->fusionUpdate("F").paste, PasteRule::kOverwriteNonzero);
  const RunResult r = s->run({});
  const auto m = nlohmann::json::parse(s->manifest(r));
  EXPECT_EQ(m["fusion"][0]["name"], "F");
  EXPECT_EQ(m["fusion"][0]["update"], "overwrite_nonzero");
}

TEST_F(SessionTest, EndConditions) {
  auto s = open(replace(kBase, "seed: 7,", "seed: 7, end: {cycles: 4},"));
  EXPECT_EQ(s->run({}).cycles, 4);
  auto d = open(replace(kBase, "seed: 7,", "seed: 7, end: {distance_cm: 35},"));
  const RunResult r = d->run({});
  EXPECT_EQ(r.end_reason, "distance");
  EXPECT_DOUBLE_EQ(r.distance_cm, 40.0);
  EXPECT_EQ(r.cycles, 6);  // t = 0, 0.5, 1, 2, 3(a), 3(b); stops when a reaches x = 40
}

TEST_F(SessionTest, AGrowingMapShowsItsExtentMidRunAndAtTheEnd) {
  // `size: auto` with robot a driving 10 cm/s along X for 300 s: the maps' extent grows whenever
  // the footprint (X from x to x + 140 cm, Y ±120 cm) leaves it, to the footprint and 5 m
  // beyond. First [−500, 640) × [−620, 620) cm, then at x = 510, 1020, …, 2550 to an end of
  // x + 640: [−500, 3190) at the end, 738 × 248 cells. The storage behind the maps runs ahead of
  // the extent; what a reader sees is the extent, mid-run as at the end of a run stopped there.
  const std::string yaml = replace(replace(kBase, "global_grid: {size_x_cm: 800, size_y_cm: 240}",
                                           "global_grid: {size: auto, cell_cm: 5}"),
                                   "period_s: 1.0, count: 10", "period_s: 1.0, count: 300");
  auto s = open(yaml);
  const auto endedAt = [&](int cycles) {
    auto e =
        open(replace(yaml, "seed: 7,", "seed: 7, end: {cycles: " + std::to_string(cycles) + "},"));
    e->run({});
    return std::array<Grid, 3>{e->fusedGlobal("F"), e->sensorGlobal("LA"), e->sensorGlobal("LB")};
  };
  int cycle = 0;
  for (const int k : {1, 60, 61, 62, 200}) {
    while (cycle < k) {
      ASSERT_TRUE(s->step());
      ++cycle;
    }
    const std::array<Grid, 3> ended = endedAt(k);
    EXPECT_EQ(s->fusedGlobal("F"), ended[0]) << k;
    EXPECT_EQ(s->sensorGlobal("LA"), ended[1]) << k;
    EXPECT_EQ(s->sensorGlobal("LB"), ended[2]) << k;
  }
  EXPECT_EQ(s->fusedGlobal("F").geometry().origin(), Eigen::Vector2d(-500, -620));
  EXPECT_EQ(s->fusedGlobal("F").rows(), 228 + 102 * 3);  // cycle 200: a at x = 1950
  const RunResult r = s->run({});
  EXPECT_EQ(r.end_reason, "input exhausted");
  const auto storage = [](const Session& session, const RunResult& result) {
    const nlohmann::json m = nlohmann::json::parse(session.manifest(result))["growing_maps"];
    return std::pair<int, long>(m["storage_allocations"], m["largest_storage_cells"]);
  };
  const std::pair<int, long> grown = storage(*s, r);
  EXPECT_EQ(s->fusedGlobal("F").geometry(), GridGeometry(738, 248, 5, {-500, -620}));
  EXPECT_EQ(s->sensorGlobal("LA").geometry(), s->fusedGlobal("F").geometry());
  // The fake sensor marks one cell at a fixed spot of each local grid: every pose leaves one.
  EXPECT_EQ((s->sensorGlobal("LA").data() > 0).count(), 300);
  // A driver that says where its poses will be (Driver::plannedPoses) gets room at once for the
  // extent they will give the maps, exactly that when it names every pose; the maps are the same
  // with every pose, with a plan that leaves poses out, with one that would pass the cell limit
  // and with one more than 16 times the first storage's cells (both ignored).
  EXPECT_EQ(grown.first, 4);  // the first storage and three growths (the slack saved two)
  struct Plan {
    const char* params;
    int allocations;  // of the maps' storage
  };
  for (const Plan& plan : {Plan{"planned: 300", 1}, Plan{"planned: 100", 3},
                           Plan{"planned: 300, planned_extra_cm: [50000, 50000]", 4},
                           Plan{"planned: 300, planned_extra_cm: [0, 9000, 0, -9000]", 4}}) {
    auto b = open(replace(yaml, "period_s: 1.0, count: 300",
                          std::string("period_s: 1.0, count: 300, ") + plan.params));
    const RunResult rb = b->run({});
    EXPECT_EQ(b->fusedGlobal("F"), s->fusedGlobal("F")) << plan.params;
    EXPECT_EQ(b->sensorGlobal("LA"), s->sensorGlobal("LA")) << plan.params;
    EXPECT_EQ(b->sensorGlobal("LB"), s->sensorGlobal("LB")) << plan.params;
    const std::pair<int, long> with_plan = storage(*b, rb);
    EXPECT_EQ(with_plan.first, plan.allocations) << plan.params;
    if (plan.allocations == 1) EXPECT_EQ(with_plan.second, 738 * 248) << plan.params;
    if (plan.allocations == grown.first) EXPECT_EQ(with_plan.second, grown.second) << plan.params;
  }
}

// Sinks: the same session with a contract sink appended to it.
class SinkTest : public SessionTest {
 protected:
  std::string withSink(const std::string& params, const std::string& queue = "") {
    return std::string(kBase) + "sinks:\n  - {name: K, plugin: test_fake_sink" + queue +
           ", params: {log: " + (dir_ / "sink.log").string() + (params.empty() ? "" : ", ") +
           params + "}}\n";
  }
  std::vector<std::string> sinkLog() {
    std::vector<std::string> lines;
    std::istringstream in(slurp(dir_ / "sink.log"));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
  nlohmann::json runAndManifest(const std::string& yaml, const std::string& out) {
    auto s = open(yaml);
    OutputDir o(dir_ / out, "run");
    RunResult r = s->run({});
    report::writeSessionOutputs(*s, r, o.staging());
    o.commit();
    failures_ = s->sinkFailures();
    return nlohmann::json::parse(slurp(dir_ / out / "manifest.json"));
  }
  std::vector<std::string> failures_;
};

TEST_F(SinkTest, ReceivesEveryCycleInOrderThenTheEnd) {
  const auto m = runAndManifest(withSink("", ", when_full: wait, queue: 1"), "o");
  const auto lines = sinkLog();
  ASSERT_EQ(lines.size(), 15u);  // 14 cycles and the end
  EXPECT_EQ(lines.front().rfind("cycle 1 t 0 x 0 maps F/f:", 0), 0u) << lines.front();
  // The maps are the global maps (800 x 240 cm at 5 cm: 160 x 48), fusion first, then sensors;
  // the measures are the cycle's rows with the weight the algorithm reported.
  EXPECT_NE(lines.front().find(" maps F/f:160x48:1 LA/s:160x48:1 LB/s:160x48:0 measures "
                               "F/LA=0.5 F/LB=0.5"),
            std::string::npos)
      << lines.front();
  EXPECT_EQ(lines[13].rfind("cycle 14 ", 0), 0u);
  EXPECT_EQ(lines.back(), "end 14 input exhausted");
  ASSERT_EQ(m["sinks"].size(), 1u);
  EXPECT_EQ(m["sinks"][0]["name"], "K");
  EXPECT_EQ(m["sinks"][0]["frames_delivered"], 14);
  EXPECT_EQ(m["sinks"][0]["frames_dropped"], 0);
  EXPECT_EQ(m["sinks"][0]["failed"], false);
  EXPECT_EQ(m["sinks"][0]["counters"]["probe"], 42);
  EXPECT_EQ(m["plugins"].back()["kind"], "sink");
  EXPECT_TRUE(failures_.empty());
}

TEST_F(SinkTest, TheSessionsFilesDoNotDependOnItsSinks) {
  runAndManifest(kBase, "plain");
  runAndManifest(withSink("throw_at_cycle: 3, delay_ms: 2", ", queue: 1"), "sunk");
  for (const char* f : {"global/F.csv", "ls/LA.csv", "ls/LB.csv", "measures/F.csv"})
    EXPECT_EQ(slurp(dir_ / "plain" / f), slurp(dir_ / "sunk" / f)) << f;
}

TEST_F(SinkTest, AFailingSinkIsSwitchedOffAndTheRunCompletes) {
  const auto m = runAndManifest(withSink("throw_at_cycle: 3", ", when_full: wait"), "o");
  EXPECT_EQ(m["status"], "ok");
  EXPECT_EQ(m["cycles"], 14);
  const auto& k = m["sinks"][0];
  EXPECT_EQ(k["failed"], true);
  EXPECT_EQ(k["error"],
            "instance 'K' (plugin 'test_fake_sink') failed in consume: deliberate failure at "
            "cycle 3");
  EXPECT_EQ(k["frames_delivered"], 2);
  EXPECT_EQ(k["frames_offered"].get<int>(),
            k["frames_delivered"].get<int>() + 1 + k["frames_dropped"].get<int>());
  ASSERT_EQ(failures_.size(), 1u);
  EXPECT_NE(failures_[0].find("deliberate failure at cycle 3; its later frames were dropped"),
            std::string::npos)
      << failures_[0];
  EXPECT_EQ(sinkLog().size(), 2u);  // no end line: a failed sink is not finished
}

TEST_F(SinkTest, ASlowSinkLosesTheOldestFramesButGetsTheFinalMaps) {
  const auto m = runAndManifest(withSink("delay_ms: 100", ", queue: 1"), "o");
  const auto& k = m["sinks"][0];
  EXPECT_GT(k["frames_dropped"].get<int>(), 0);
  EXPECT_EQ(k["frames_offered"], 14);
  EXPECT_EQ(k["frames_delivered"].get<int>() + k["frames_dropped"].get<int>(), 14);
  const auto lines = sinkLog();
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[lines.size() - 2].rfind("cycle 14 ", 0), 0u);
  EXPECT_EQ(lines.back(), "end 14 input exhausted");
}

TEST_F(SinkTest, DroppingTheNewestStillDeliversTheFinalMaps) {
  const auto m =
      runAndManifest(withSink("delay_ms: 100", ", queue: 1, when_full: drop_newest"), "o");
  EXPECT_GT(m["sinks"][0]["frames_dropped"].get<int>(), 0);
  const auto lines = sinkLog();
  ASSERT_GE(lines.size(), 2u);  // the final frame replaces what waits in the full queue
  EXPECT_EQ(lines[lines.size() - 2].rfind("cycle 14 ", 0), 0u);
  EXPECT_EQ(lines.back(), "end 14 input exhausted");
}

TEST_F(SinkTest, CyclesItDeclinesCostNoCopyAndTheLastOneStillArrives) {
  const auto m = runAndManifest(withSink("take_every: 5", ", when_full: wait"), "o");
  const auto lines = sinkLog();
  ASSERT_EQ(lines.size(), 4u);  // cycles 5, 10, then the final 14, then the end
  EXPECT_EQ(lines[0].rfind("cycle 5 ", 0), 0u);
  EXPECT_EQ(lines[1].rfind("cycle 10 ", 0), 0u);
  EXPECT_EQ(lines[2].rfind("cycle 14 ", 0), 0u);
  EXPECT_EQ(m["sinks"][0]["cycles_declined"], 12);
}

TEST_F(SinkTest, ASinkMayDeclineTheFinalMaps) {
  const auto m =
      runAndManifest(withSink("take_every: 5, take_final: false", ", when_full: wait"), "o");
  const auto lines = sinkLog();
  ASSERT_EQ(lines.size(), 3u);  // cycles 5 and 10, no final frame, the end
  EXPECT_EQ(lines[0].rfind("cycle 5 ", 0), 0u);
  EXPECT_EQ(lines[1].rfind("cycle 10 ", 0), 0u);
  EXPECT_EQ(lines[2], "end 14 input exhausted");
  EXPECT_EQ(m["sinks"][0]["frames_offered"], 2);
  EXPECT_EQ(m["sinks"][0]["frames_delivered"], 2);
}

TEST_F(SinkTest, StartFailuresFailTheRunAndConfigErrorsAreLocated) {
  EXPECT_EQ(errorOf(withSink("throw_in_start: true")),
            "instance 'K' (plugin 'test_fake_sink') failed in start: deliberate failure in start");
  EXPECT_EQ(errorOf(withSink("", ", when_full: later")),
            "s.yaml:14:50: sinks[0].when_full: expected 'drop_oldest', 'drop_newest' or 'wait', "
            "got 'later'");
  const std::string unknown = errorOf(replace(withSink(""), "test_fake_sink", "test_fake_snk"));
  EXPECT_NE(unknown.find("unknown sink plugin 'test_fake_snk'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("available sink plugins: test_fake_sink"), std::string::npos) << unknown;
  EXPECT_NE(
      errorOf(replace(withSink(""), "name: K", "name: F")).find("duplicate instance name 'F'"),
      std::string::npos);
}

TEST(InstanceSeed, DependsOnSeedAndName) {
  EXPECT_EQ(instanceSeed(1, "US1"), instanceSeed(1, "US1"));
  EXPECT_NE(instanceSeed(1, "US1"), instanceSeed(2, "US1"));
  EXPECT_NE(instanceSeed(1, "US1"), instanceSeed(1, "US2"));
}

}  // namespace
}  // namespace gridfuse
