// Scoring maps of real logs against withheld scans: the split of a log, the reference's counts
// and classes, every held-out measure by hand, the scan filters' selections and faults, and the
// equivalence statistics against closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gridfuse/eval/heldout.hpp"
#include "gridfuse/session/scan_filter.hpp"
#include "gridfuse/stats/stats.hpp"

namespace gridfuse {
namespace {

RangeScan beams(std::vector<float> ranges, double max_range, Pose2D pose = {0.5, 0.5, 0.0, 0.0}) {
  RangeScan s;
  s.pose = pose;
  s.max_range_cm = max_range;
  s.start_angle = 0.0;
  s.increment = 0.0;  // every beam along the robot's X axis
  s.ranges_cm = std::move(ranges);
  return s;
}

TEST(HeldOut, WhichScansAreWithheld) {
  HeldOutProtocol every;
  every.kind = HeldOutProtocol::Kind::kEvery;
  every.every = 3;
  EXPECT_EQ(heldOutScans(8, every), (std::vector<std::uint8_t>{0, 0, 1, 0, 0, 1, 0, 0}));
  HeldOutProtocol split;
  split.split = 0.8;
  EXPECT_EQ(heldOutScans(10, split), (std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(heldOutScans(4, split), (std::vector<std::uint8_t>{0, 0, 0, 1}));  // ⌊3.2⌋ = 3 map
}

TEST(HeldOut, CountsHitsAndPassThroughsOfTheHeldOutBeams) {
  HeldOutProtocol p;
  p.max_range_cm = 40;
  // Held out: a hit at 35 cm, a no-return beam (clears to the 40 cm cut-off) and a 45 cm reading
  // beyond the cut-off (dropped). The scan that maps is not counted.
  const std::vector<RangeScan> scans{beams({35.0f, 100.0f, 45.0f}, 100.0), beams({15.0f}, 100.0)};
  const ReferenceCounts c = countHeldOut(scans, {1, 0}, p, 10.0);
  EXPECT_EQ(c.geometry, GridGeometry(5, 1, 10.0, {0.0, 0.0}));  // x from 0.5 to 40.5 cm
  EXPECT_EQ(c.hits(3, 0), 1);
  EXPECT_EQ(c.hits.sum(), 1);
  const std::vector<int> passes{2, 2, 2, 1, 1};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c.passes(i, 0), passes[static_cast<std::size_t>(i)]) << i;

  p.min_observations = 2;
  const Grid ref = referenceMap(c, p);
  // Cell 3 is hit once and passed once: 0.5 is not above the threshold, so free.
  const std::vector<std::int32_t> expect{kFree, kFree, kFree, kFree, kUnknown};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(ref(i, 0), expect[static_cast<std::size_t>(i)]) << i;
  p.occupied_above = 0.4;
  EXPECT_EQ(referenceMap(c, p)(3, 0), 1);
  EXPECT_THROW((void)countHeldOut(scans, {0, 0}, p, 10.0), DataError);
}

TEST(HeldOut, DiagonalBeamsVisitEveryCellTheyCross) {
  // From (0.5, 0.5) at 45° to (30.5, 30.5) in 10 cm cells: through the corners (1, 1) and (2, 2)
  // the traversal steps one axis at a time, so 7 cells in all; the last is the hit.
  RangeScan s = beams({static_cast<float>(30.0 * std::sqrt(2.0))}, 100.0);
  s.start_angle = M_PI / 4;
  const ReferenceCounts c = countHeldOut({s}, {1}, {}, 10.0);
  EXPECT_EQ(c.hits(3, 3), 1);
  EXPECT_EQ(c.hits.sum() + c.passes.sum(), 7);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.passes(k, k), 1) << k;
}

TEST(HeldOut, MeasuresByHand) {
  const GridGeometry g(1, 4, 10.0, {0.0, 0.0});
  Grid ref(g), map(g);
  ref.data() << 1, kFree, kFree, kUnknown;
  map.data() << 1, kFree, 1, kFree;
  WeightGrid p(g);
  p.data() << 0.9f, 0.2f, 0.6f, 0.3f;
  HeldOutCells cells;
  const MapQuality q = heldOutQuality(map, p, ref, &cells);
  const auto f = [](float v) { return static_cast<double>(v); };
  EXPECT_EQ(q.scored_cells, 3);
  EXPECT_DOUBLE_EQ(q.cell_accuracy, 2.0 / 3.0);  // the third cell is free but marked occupied
  EXPECT_NEAR(q.brier, (std::pow(f(0.9f) - 1, 2) + std::pow(f(0.2f), 2) + std::pow(f(0.6f), 2)) / 3,
              1e-12);
  EXPECT_NEAR(q.log_loss, -(std::log(f(0.9f)) + std::log(1 - f(0.2f)) + std::log(1 - f(0.6f))) / 3,
              1e-12);
  EXPECT_DOUBLE_EQ(q.auc, 1.0);  // the one wall scores above both free cells
  // The wall's gradient: one-sided along the row (0.2 − 0.9), none across (one row).
  EXPECT_NEAR(q.boundary_sharpness, f(0.9f) - f(0.2f), 1e-12);
  // OO: the one wall found, but two cells marked for one wall: c_o = 1/2.
  EXPECT_DOUBLE_EQ(q.oo, 0.5);
  EXPECT_EQ(cells.measures[0].value, (std::vector<double>{1, 1, 0}));
  EXPECT_EQ(cells.measures[3].rows.size(), 1u);
}

TEST(HeldOut, RocAreaCountsTiesHalf) {
  EXPECT_DOUBLE_EQ(rocAuc({0.1f, 0.4f, 0.35f, 0.8f}, {0, 0, 1, 1}), 0.75);
  // Positives 0.5 and 0.9 against negatives 0.5, 0.5: two ties (½ each) and two wins.
  EXPECT_DOUBLE_EQ(rocAuc({0.5f, 0.5f, 0.5f, 0.9f}, {0, 1, 0, 1}), 0.75);
  EXPECT_DOUBLE_EQ(rocAuc({0.5f, 0.5f}, {0, 1}), 0.5);  // a decision map without evidence
  EXPECT_TRUE(std::isnan(rocAuc({0.3f, 0.4f}, {1, 1})));
}

TEST(HeldOut, ProbabilityFromLayersOrDecisions) {
  const GridGeometry g(1, 3, 10.0, {0.0, 0.0});
  Grid d(g);
  d.data() << 1, kFree, kUnknown;
  const GridGeometry wide(1, 4, 10.0, {0.0, 0.0});  // one cell past the map: 0.5
  const WeightGrid from_decision = mapProbability(d, {}, wide);
  EXPECT_EQ(from_decision.data()(0, 0), 1.0f);
  EXPECT_EQ(from_decision.data()(0, 1), 0.0f);
  EXPECT_EQ(from_decision.data()(0, 2), 0.5f);
  EXPECT_EQ(from_decision.data()(0, 3), 0.5f);
  Layer lo{"log_odds", Layer::Kind::kLogOdds, 0.0f, WeightGrid(g, 0.0f)};
  lo.grid.data() << 2.0f, -0.5f, 0.0f;
  const WeightGrid from_layer = mapProbability(d, {lo}, g);
  EXPECT_FLOAT_EQ(from_layer.data()(0, 0), static_cast<float>(1 / (1 + std::exp(-2.0))));
  EXPECT_FLOAT_EQ(from_layer.data()(0, 2), 0.5f);
}

TEST(ScanFilter, SelectsScansAndBeams) {
  ScanFilter f;
  f.scans = std::make_shared<std::vector<std::uint8_t>>(std::vector<std::uint8_t>{1, 0, 1});
  f.beam_every = 3;
  f.beam_phase = 1;
  ScanFilterState st(f, 7);
  RangeScan s = beams({10, 20, 30, 40, 50, 60}, 100.0);
  s.start_angle = -0.5;
  s.increment = 0.1;
  const auto a = st.apply(s, 0, 0.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->ranges_cm, (std::vector<float>{20, 50}));
  EXPECT_DOUBLE_EQ(a->start_angle, -0.4);
  EXPECT_NEAR(a->increment, 0.3, 1e-15);
  EXPECT_FALSE(st.apply(s, 1, 0.0));
  EXPECT_TRUE(st.apply(s, 2, 0.0));
  EXPECT_FALSE(st.apply(s, 3, 0.0));  // past the selection
}

TEST(ScanFilter, CutOffDropsFarReadingsAndKeepsNoReturns) {
  ScanFilter f;
  f.max_range_cm = 40;
  ScanFilterState st(f, 1);
  const auto a = st.apply(beams({10, 40, 50, 100}, 100.0), 0, 0.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->ranges_cm[0], 10.0f);
  EXPECT_TRUE(std::isnan(a->ranges_cm[1]));
  EXPECT_TRUE(std::isnan(a->ranges_cm[2]));
  EXPECT_EQ(a->ranges_cm[3], 100.0f);  // no return: clears up to the new maximum range
  EXPECT_EQ(a->max_range_cm, 40.0);
}

TEST(ScanFilter, FaultsAreSeededAndDoWhatTheySay) {
  const RangeScan s = beams(std::vector<float>(200, 500.0f), 1000.0);
  ScanFilter noise;
  noise.faults.push_back({ScanFault::Kind::kNoise, 10.0, {}, 0});
  ScanFilterState a(noise, 3), b(noise, 3), c(noise, 4);
  const auto na = *a.apply(s, 0, 0.0), nb = *b.apply(s, 0, 0.0), nc = *c.apply(s, 0, 0.0);
  EXPECT_EQ(na.ranges_cm, nb.ranges_cm);
  EXPECT_NE(na.ranges_cm, nc.ranges_cm);
  double mean = 0, sq = 0;
  for (const float r : na.ranges_cm) mean += (r - 500.0) / 200;
  for (const float r : na.ranges_cm) sq += (r - 500.0 - mean) * (r - 500.0 - mean) / 199;
  EXPECT_NEAR(mean, 0.0, 3.0);
  EXPECT_NEAR(std::sqrt(sq), 10.0, 2.0);
  const RangeScan no_return = beams({1000.0f}, 1000.0);
  EXPECT_EQ(a.apply(no_return, 1, 0.0)->ranges_cm[0], 1000.0f);  // no return stays one

  ScanFilter drop;
  drop.faults.push_back({ScanFault::Kind::kDropScans, 0.5, {}, 0});
  ScanFilterState d(drop, 5);
  int kept = 0;
  for (int k = 0; k < 2000; ++k) kept += d.apply(s, static_cast<std::uint64_t>(k), 0.0) ? 1 : 0;
  EXPECT_NEAR(kept, 1000, 100);

  ScanFilter beams_lost;
  beams_lost.faults.push_back({ScanFault::Kind::kDropBeams, 1.0, {}, 0});
  ScanFilterState bl(beams_lost, 5);
  const RangeScan lost = *bl.apply(s, 0, 0.0);
  for (const float r : lost.ranges_cm) EXPECT_TRUE(std::isnan(r));

  ScanFilter mount;
  mount.faults.push_back({ScanFault::Kind::kMount, 0.0, {5.0, 0.0, 0.1, 0.0}, 0});
  ScanFilterState m(mount, 5);
  RangeScan mounted = s;
  mounted.mount = {10.0, 0.0, 0.0, 0.0};
  const RangeScan mm = *m.apply(mounted, 0, 0.0);
  EXPECT_DOUBLE_EQ(mm.mount.x, 15.0);
  EXPECT_DOUBLE_EQ(mm.mount.yaw, 0.1);
  EXPECT_EQ(mm.ranges_cm, s.ranges_cm);
}

TEST(ScanFilter, TimeOffsetTakesThePoseOfAnotherTime) {
  auto track = std::make_shared<ScanTrack>();
  track->time_s = {0.0, 1.0, 2.0};
  track->pose = {{0, 0, 0, 0}, {100, 0, 0, 1}, {200, 50, 0, 2}};
  EXPECT_DOUBLE_EQ(track->poseAt(0.75).x, 75.0);
  EXPECT_DOUBLE_EQ(track->poseAt(1.5).y, 25.0);
  EXPECT_DOUBLE_EQ(track->poseAt(-1).x, 0.0);
  EXPECT_DOUBLE_EQ(track->poseAt(9).x, 200.0);
  ScanFilter f;
  f.track = track;
  f.faults.push_back({ScanFault::Kind::kTimeOffset, 0.25, {}, 0});
  ScanFilterState st(f, 1);
  const RangeScan out = *st.apply(beams({10.0f}, 100.0, {50, 0, 0, 0.5}), 0, 0.5);
  EXPECT_DOUBLE_EQ(out.pose.x, 75.0);
  EXPECT_DOUBLE_EQ(out.pose.stamp, 0.5);  // the scan's own time is kept
}

TEST(ScanFilter, PhantomsOnlyShortenBeams) {
  auto track = std::make_shared<ScanTrack>();
  track->time_s = {0.0};
  track->pose = {{0, 0, 0, 0}};
  ScanFilter f;
  f.track = track;
  f.faults.push_back({ScanFault::Kind::kPhantom, 30.0, {}, 400});
  f.faults.push_back({ScanFault::Kind::kPhantom, 1.0, {}, 1});  // its own radius, not theirs
  ScanFilterState st(f, 2);
  RangeScan s = beams(std::vector<float>(90, 800.0f), 1000.0, {0, 0, 0, 0});
  s.increment = 2 * M_PI / 90;
  const RangeScan out = *st.apply(s, 0, 0.0);
  int shorter = 0;
  for (std::size_t b = 0; b < out.ranges_cm.size(); ++b) {
    EXPECT_LE(out.ranges_cm[b], 800.0f);
    shorter += out.ranges_cm[b] < 800.0f ? 1 : 0;
  }
  EXPECT_GT(shorter, 80);  // 400 discs of 30 cm within 2 m of the robot block nearly every beam
}

TEST(Tost, AgainstTheClosedFormOfStudentsTWithTwoDegreesOfFreedom) {
  // With 2 degrees of freedom F(t) = 1/2 + t / (2·√(2 + t²)) and its quantile is
  // (2p − 1) / √(2p(1 − p)).
  const auto F = [](double t) { return 0.5 + t / (2 * std::sqrt(2 + t * t)); };
  const TostResult r = tost({0.01, 0.02, 0.015}, 0.03, 0.05);
  const double se = 0.005 / std::sqrt(3.0);
  EXPECT_NEAR(r.mean, 0.015, 1e-15);
  EXPECT_NEAR(r.sd, 0.005, 1e-15);
  EXPECT_NEAR(r.p_lower, 1 - F(0.045 / se), 1e-12);
  EXPECT_NEAR(r.p_upper, F(-0.015 / se), 1e-12);
  EXPECT_DOUBLE_EQ(r.p_value, std::max(r.p_lower, r.p_upper));
  const double q = 0.9 / std::sqrt(2 * 0.95 * 0.05);
  EXPECT_NEAR(r.ci_low, 0.015 - q * se, 1e-12);
  EXPECT_NEAR(r.ci_high, 0.015 + q * se, 1e-12);
  EXPECT_TRUE(r.equivalent);
  EXPECT_FALSE(tost({0.01, 0.02, 0.015}, 0.012, 0.05).equivalent);  // p_upper ≈ 0.19
  EXPECT_TRUE(tost({0.01, 0.01}, 0.02, 0.05).equivalent);           // no spread
  EXPECT_FALSE(tost({0.03, 0.03}, 0.02, 0.05).equivalent);
  EXPECT_THROW((void)tost({0.01}, 0.02, 0.05), Error);
  EXPECT_THROW((void)tost({0.01, 0.02}, 0.0, 0.05), Error);
}

TEST(Bootstrap, BlocksResampledTogether) {
  // Two blocks of 100 cells: one where a is right and b wrong everywhere, one where both are
  // wrong. Resampled means: 1 (¼), ½ (½), 0 (¼), so the 95 % interval is [0, 1].
  std::vector<int> rows, cols;
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j) {
      rows.push_back(i);
      cols.push_back(j);
      a.push_back(i < 10 ? 1 : 0);
      b.push_back(0);
    }
  const std::vector<BlockSum> blocks = blockSums(rows, cols, a, b, 10);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].cells, 100);
  EXPECT_EQ(blocks[0].a, 100);
  const BootstrapResult r = blockBootstrap(blocks, 2000, 0.95, 1);
  EXPECT_DOUBLE_EQ(r.estimate, 0.5);
  EXPECT_DOUBLE_EQ(r.ci_low, 0.0);
  EXPECT_DOUBLE_EQ(r.ci_high, 1.0);
  const BootstrapResult again = blockBootstrap(blocks, 2000, 0.95, 1);
  EXPECT_EQ(again.ci_low, r.ci_low);
  // One block: every resample is the data.
  const BootstrapResult one = blockBootstrap({{10, 7, 2}}, 50, 0.9, 3);
  EXPECT_DOUBLE_EQ(one.ci_low, 0.5);
  EXPECT_DOUBLE_EQ(one.ci_high, 0.5);
  // Negative cell indices fall in their own blocks.
  EXPECT_EQ(blockSums({-1, 0}, {0, 0}, {1, 1}, {0, 0}, 10).size(), 2u);
  EXPECT_THROW((void)blockBootstrap({}, 100, 0.95, 1), Error);
}

}  // namespace
}  // namespace gridfuse
