// A session outcome survives the trip through bytes exactly, and damaged bytes are refused; the
// sessions of a design run in any split give the outcomes of one local run.
#include <gtest/gtest.h>

#include <cstring>

#include "gridfuse/error.hpp"
#include "gridfuse/eval/outcome_file.hpp"
#include "gridfuse/eval/outputs.hpp"

namespace gridfuse {
namespace {

const std::filesystem::path kConfigs = GRIDFUSE_CONFIG_DIR;

RunOutcome sample() {
  RunOutcome o;
  o.cycles = 38;
  o.quality = {{0.1, 0.9, 1e-17, 0.3333333333333333}, {1, 0, 0, 1}};
  o.ls_bin = {{1, 0, 1}, {}};
  Grid g(GridGeometry(2, 3, 5.0, {-120.0, 7.5}));
  g.data() << 1, -1, 0, 4, 2147483647, -2147483647;
  o.fused = {g};
  o.sensors = {g, Grid(GridGeometry(1, 1, 1.0, {0.0, 0.0}))};
  MeasureRow r;
  r.cycle = 3;
  r.sensor = 1;
  r.type1 = {0.5, 0.25, 0.125, std::nextafter(1.0, 2.0)};
  r.type2 = std::numeric_limits<double>::quiet_NaN();
  r.report.weight = 0.7;
  r.report.values = {{"tt", 0.85}, {"", -0.0}};
  o.rows = {{r, MeasureRow{}}, {}};
  o.path = {{1.0, 2.0, 0.5, 3.25}};
  MapQuality held;  // a held-out design's measures: NaN where a map defines none
  held.cell_accuracy = 0.875;
  held.scored_cells = 50309;
  o.sensor_quality = {held, MapQuality{}};
  o.blocks = {{{100, 37.5, 0}, {3, 1e-300, -0.0}}, {}};
  return o;
}

TEST(OutcomeFile, RoundTripIsExact) {
  const RunOutcome o = sample();
  const std::string bytes = encodeOutcome(o);
  const RunOutcome back = decodeOutcome(bytes, "x");
  EXPECT_EQ(encodeOutcome(back), bytes);
  EXPECT_EQ(back.cycles, 38);
  ASSERT_EQ(back.quality.size(), 2u);
  EXPECT_EQ(back.quality[0].eo, 0.3333333333333333);
  EXPECT_EQ(back.ls_bin[0], (std::vector<std::uint8_t>{1, 0, 1}));
  ASSERT_EQ(back.fused.size(), 1u);
  EXPECT_TRUE(back.fused[0].geometry() == o.fused[0].geometry());
  EXPECT_TRUE((back.fused[0].data() == o.fused[0].data()).all());
  EXPECT_EQ(back.rows[0][0].report.values[0].first, "tt");
  EXPECT_TRUE(std::isnan(back.rows[0][0].type2));
  EXPECT_TRUE(std::signbit(back.rows[0][0].report.values[1].second));
  EXPECT_EQ(back.path[0].stamp, 3.25);
  ASSERT_EQ(back.sensor_quality.size(), 2u);
  EXPECT_EQ(back.sensor_quality[0].cell_accuracy, 0.875);
  EXPECT_EQ(back.sensor_quality[0].scored_cells, 50309);
  EXPECT_TRUE(std::isnan(back.sensor_quality[1].auc));
  ASSERT_EQ(back.blocks.size(), 2u);
  EXPECT_EQ(back.blocks[0][1].a, 1e-300);
  EXPECT_TRUE(back.blocks[1].empty());
}

TEST(OutcomeFile, DamagedBytesAreRefusedNamingTheSource) {
  const std::string bytes = encodeOutcome(sample());
  EXPECT_THROW((void)decodeOutcome("hello", "results/3.outcome"), DataError);
  try {
    (void)decodeOutcome(bytes.substr(0, bytes.size() - 5), "results/3.outcome");
    FAIL() << "a cut outcome was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("results/3.outcome: cut short"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)decodeOutcome(bytes + "x", "r"), DataError);
  std::string huge = bytes;  // a grid claiming more cells than the file holds
  const std::size_t at = huge.find(std::string("\x02\x00\x00\x00\x03\x00\x00\x00", 8));
  ASSERT_NE(at, std::string::npos);
  huge[at + 1] = '\x7f';
  EXPECT_THROW((void)decodeOutcome(huge, "r"), DataError);
}

TEST(OutcomeFile, SessionsRunInAnySplitGiveTheLocalOutcomes) {
  const Design d = loadDesign(kConfigs / "experiments" / "adpwa.yaml");
  EvaluateOptions o;
  o.repetitions = 2;
  o.experiments = {"1", "4"};
  o.jobs = 2;
  const EvaluationRuns whole = runDesign(d, o);
  EvaluationRuns split = planDesign(d, o);
  ASSERT_EQ(split.runs.size(), 4u);
  std::vector<std::size_t> seen;
  runSessions(d, o, split, {3, 0}, [&](std::size_t k) { seen.push_back(k); });
  runSessions(d, o, split, {2});
  runSessions(d, o, split, {1});
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 3}));
  for (std::size_t k = 0; k < 4; ++k) {  // through bytes, as a task leaves them
    split.runs[k] = decodeOutcome(encodeOutcome(split.runs[k]), "k");
  }
  EXPECT_EQ(evaluationMeasuresCsv(d, split), evaluationMeasuresCsv(d, whole));
  EXPECT_THROW(runSessions(d, o, split, {4}), Error);
}

}  // namespace
}  // namespace gridfuse
