#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "free_space.hpp"
#include "gridfuse/grid/ops.hpp"
#include "laser_endpoints.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::paramsFrom;

const GridGeometry kLocal = GridGeometry::centred(140, 240, 5);

LaserEndpoints make(const std::string& yaml, const GridGeometry& local = kLocal,
                    LocalHeading heading = LocalHeading::kRobot) {
  LaserEndpoints l;
  PluginContext context = contextFor(local);
  context.local_heading = heading;
  l.configure(context, paramsFrom(laserEndpointsInfo().params, yaml));
  return l;
}

RangeScan scan(double start_deg, double inc_deg, std::vector<float> ranges,
               double max_range = 800) {
  RangeScan s;
  s.start_angle = degToRad(start_deg);
  s.increment = degToRad(inc_deg);
  s.max_range_cm = max_range;
  s.ranges_cm = std::move(ranges);
  return s;
}

TEST(LaserEndpoints, OneBeamStampsTwelvePerRadiusAroundTheEndpoint) {
  // Mount (−60, 2.5): r = 112.5 along X ends at (52.5, 2.5), the centre of cell (10, 24).
  LaserEndpoints l = make("{mount: [-60, 2.5, 0]}");
  const Grid g = l.update(scan(0, 1, {112.5f}))->grid;
  EXPECT_EQ(g(10, 24), 24);  // ρ = 0 (12×) and ρ = 2 (12 points, all inside the 5 cm cell)
  // ρ = 4: ψ = 330, 0, 30 → ahead; 60, 90, 120 → left; 150, 180, 210 → behind; 240..300 → right.
  EXPECT_EQ(g(11, 24), 3);
  EXPECT_EQ(g(10, 25), 3);
  EXPECT_EQ(g(9, 24), 3);
  EXPECT_EQ(g(10, 23), 3);
  EXPECT_EQ(g.data().max(0).sum(), 36);
  EXPECT_EQ((g.data() > 0).count(), 5);
}

TEST(LaserEndpoints, ThesisScanGeometryAndStride) {
  // 181 beams at (n − 90)°: beam n = 90 points straight ahead, n = 0 to the right.
  std::vector<float> r(181, 800.0f);
  for (int n = 84; n <= 96; ++n) r[static_cast<std::size_t>(n)] = 150.0f;
  LaserEndpoints l1 = make("{stride: 1, stamp_radii_cm: [0]}"),
                 l2 = make("{stride: 3, stamp_radii_cm: [0]}");
  const Grid g1 = l1.update(scan(-90, 1, r))->grid, g2 = l2.update(scan(-90, 1, r))->grid;
  EXPECT_EQ(g1.data().max(0).sum(), 13 * 12);
  EXPECT_EQ(g2.data().max(0).sum(), 5 * 12);  // beams 84, 87, 90, 93, 96
  // Beam 90: endpoint (−60 + 150, 0) = (90, 0) → row 18, column 24.
  EXPECT_GE(g1(18, 24), 12);
  EXPECT_EQ(l1.counters()[1].second, 13u);
  EXPECT_EQ(l1.counters()[2].second, 181u - 13u);
}

TEST(LaserEndpoints, AngleConventionsDoNotMatter) {
  // The same physical beam (20° left, 100 cm) in three scan layouts.
  std::vector<float> a(181, 800.0f), b(361, 800.0f), c(181, 800.0f);
  a[110] = 100.0f;  // −90° + 110·1°
  b[220] = 100.0f;  // −90° + 220·0.5°
  c[70] = 100.0f;   // +90° − 70·1° (left to right)
  const Grid ga = make("{}").update(scan(-90, 1, a))->grid;
  const Grid gb = make("{}").update(scan(-90, 0.5, b))->grid;
  const Grid gc = make("{}").update(scan(90, -1, c))->grid;
  EXPECT_EQ(ga, gb);
  EXPECT_EQ(ga, gc);
  EXPECT_EQ(ga.data().max(0).sum(), 36);
}

TEST(LaserEndpoints, OneInstanceFollowsChangingLayoutsAndMounts) {
  // Beam directions are cached per layout and mount yaw; a change must be picked up.
  std::vector<float> a(181, 800.0f), b(361, 800.0f);
  a[110] = 100.0f;
  b[300] = 150.0f;
  RangeScan turned = scan(-90, 1, a);
  turned.mount = {-60, 0, degToRad(30)};
  LaserEndpoints l = make("{free_space: ray}");
  LaserEndpoints from_reading = make("{free_space: ray, mount_from_reading: true}");
  for (int round = 0; round < 2; ++round) {
    EXPECT_EQ(l.update(scan(-90, 1, a))->grid,
              make("{free_space: ray}").update(scan(-90, 1, a))->grid);
    EXPECT_EQ(l.update(scan(-90, 0.5, b))->grid,
              make("{free_space: ray}").update(scan(-90, 0.5, b))->grid);
    EXPECT_EQ(from_reading.update(turned)->grid,
              make("{free_space: ray, mount: [-60, 0, 30]}").update(scan(-90, 1, a))->grid);
  }
}

TEST(LaserEndpoints, InvalidReadingsAreSkippedAndCounted) {
  LaserEndpoints l = make("{}");
  const Grid g = l.update(scan(-1, 1, {std::nanf(""), -5.0f, 800.0f, 900.0f}))->grid;
  EXPECT_EQ(g.data().max(0).sum(), 0);
  const auto c = l.counters();
  EXPECT_EQ(c[1].second, 0u);
  EXPECT_EQ(c[2].second, 2u);
  EXPECT_EQ(c[3].second, 2u);
  // An explicit max_range_cm overrides the scan's.
  EXPECT_EQ(make("{max_range_cm: 100}").update(scan(0, 1, {150.0f}))->grid.data().max(0).sum(), 0);
}

std::vector<Index> bruteForce(const GridGeometry& g, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  std::vector<Index> out;
  const int n = 200000;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
    const auto idx = g.indexOf(p);
    if (idx && (out.empty() || !(out.back() == *idx))) out.push_back(*idx);
  }
  return out;
}

// The cells markFree sets, against dense sampling of the segment minus the end point's cell.
void expectMarksMatchSampling(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const std::string& what) {
  Grid grid(kLocal);
  markFree(grid, a, b);
  std::set<std::pair<int, int>> marked;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) {
      if (grid(r, c) == -1) marked.insert({r, c});
      ASSERT_TRUE(grid(r, c) == 0 || grid(r, c) == -1) << what;
    }
  }
  const auto end = kLocal.indexOf(b);
  std::set<std::pair<int, int>> ref;
  for (const Index& i : bruteForce(kLocal, a, b)) {
    if (!end || !(i == *end)) ref.insert({i.row, i.col});
  }
  if (end) ASSERT_EQ(marked.count({end->row, end->col}), 0u) << what << ": end cell marked";
  for (const auto& cell : ref) {
    ASSERT_EQ(marked.count(cell), 1u)
        << what << ": missed (" << cell.first << ", " << cell.second << ")";
  }
  // Dense sampling may miss a cell the segment only clips by less than its step; never more.
  ASSERT_LE(marked.size(), ref.size() + 2) << what;
}

TEST(MarkFree, MatchesDenseSamplingOnRandomSegments) {
  const unsigned seed = 4242;  // fixed, printed on failure
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-30, 170), y(-150, 150);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d a(x(rng), y(rng)), b(x(rng), y(rng));
    expectMarksMatchSampling(a, b,
                             "seed " + std::to_string(seed) + " trial " + std::to_string(trial));
  }
}

TEST(MarkFree, EdgesCornersAndDegenerateSegments) {
  // kLocal: X ∈ [0, 140), Y ∈ [-120, 120), 5 cm cells.
  expectMarksMatchSampling({0, 0}, {0, 0}, "zero length");
  expectMarksMatchSampling({-50, 0}, {-10, 0}, "wholly outside");
  expectMarksMatchSampling({2.5, -130}, {2.5, 130}, "across the grid along Y");
  expectMarksMatchSampling({-20, 2.5}, {200, 2.5}, "across the grid along X");
  expectMarksMatchSampling({0.5, -119.5}, {139.5, 119.5}, "corner to corner");
  expectMarksMatchSampling({139.9, -100}, {139.9, 100}, "along the last row");
  expectMarksMatchSampling({10, 119.99}, {130, 119.99}, "along the last column");
  expectMarksMatchSampling({70, 0}, {70.5, 0.3}, "inside one cell");
  expectMarksMatchSampling({70, 0}, {-500, -1000}, "leaving through a corner region");
  Grid grid(kLocal);
  markFree(grid, {12.5, 2.5}, {32.5, 2.5});  // cells (2, 24) … (6, 24); the last is the end
  EXPECT_EQ((grid.data() == -1).count(), 4);
  for (int row = 2; row < 6; ++row) EXPECT_EQ(grid(row, 24), -1) << row;
}

TEST(LaserEndpoints, RayFreeSpaceMarksTheBeamPath) {
  LaserEndpoints l = make("{mount: [0, 2.5, 0], free_space: ray, stamp_radii_cm: [0]}");
  const Grid g = l.update(scan(0, 1, {52.5f}))->grid;  // endpoint (52.5, 2.5): cell (10, 24)
  EXPECT_EQ(g(10, 24), 12);
  for (int row = 0; row < 10; ++row) EXPECT_EQ(g(row, 24), -1) << row;
  EXPECT_EQ((g.data() == -1).count(), 10);
  // A no-return beam clears all along its length inside the grid.
  const Grid h = make("{mount: [0, 2.5, 0], free_space: ray}").update(scan(0, 1, {800.0f}))->grid;
  EXPECT_EQ((h.data() == -1).count(), 28);
  EXPECT_EQ((h.data() > 0).count(), 0);
}

TEST(LaserEndpoints, AtTheMapsHeadingItDrawsTheBeamsTurned) {
  // A 5 m square around the robot, which heads 90° left. One beam along the laser's x axis from
  // the mount (0, 2.5) ends at (52.5, 2.5) in the robot frame: cell (60, 50). At the map's
  // heading the grid keeps the map's axes, so the beam runs from (−2.5, 0) to (−2.5, 52.5): free
  // cells (49, 50 … 59) and the hit in cell (49, 60); the grid's pose is the robot's position at
  // heading 0.
  const GridGeometry square(100, 100, 5, {-250, -250});
  const std::string params = "{mount: [0, 2.5, 0], free_space: ray, stamp_radii_cm: [0]}";
  RangeScan s = scan(0, 1, {52.5f});
  s.pose = {300, -40, degToRad(90), 7.5};
  const LocalGrid robot = *make(params, square).update(s);
  EXPECT_EQ(robot.grid(60, 50), 12);
  EXPECT_EQ(robot.pose.yaw, degToRad(90));
  const LocalGrid map = *make(params, square, LocalHeading::kMap).update(s);
  EXPECT_EQ(map.grid(49, 60), 12);
  for (int col = 50; col < 60; ++col) EXPECT_EQ(map.grid(49, col), kFree) << col;
  EXPECT_EQ((map.grid.data() == kFree).count(), 10);
  EXPECT_EQ((map.grid.data() > 0).count(), 1);
  EXPECT_EQ(map.pose.x, 300);
  EXPECT_EQ(map.pose.y, -40);
  EXPECT_EQ(map.pose.yaw, 0.0);
  EXPECT_EQ(map.pose.stamp, 7.5);
  ASSERT_TRUE(map.bounds);
  EXPECT_TRUE(map.bounds->holds(observedWindow(map.grid)));
}

TEST(LaserEndpoints, NonFiniteGeometryIsInvalidNotAWriteOutsideTheGrid) {
  // Regression: a NaN / infinite mount, angle or an overflowing range used to be cast to a cell
  // index by the ray traversal and written outside the grid.
  const double inf = std::numeric_limits<double>::infinity();
  // (The session file refuses non-finite numbers; a log's PARAM or a bag's tf can carry them.)
  const double nan = std::nan("");
  for (const Pose2D mount : {Pose2D{nan, 0, 0}, Pose2D{0, inf, 0}, Pose2D{0, 0, nan}}) {
    LaserEndpoints l = make("{mount_from_reading: true}");
    RangeScan s = scan(-90, 1, {100.0f, 800.0f});
    s.mount = mount;
    const Grid g = l.update(s)->grid;
    EXPECT_EQ((g.data() != kUnknown).count(), 0);
    EXPECT_EQ(l.counters()[3].second, 2u);  // beams_invalid
  }
  // An infinite increment makes every bearing NaN (0 · inf): both beams invalid.
  LaserEndpoints l = make("{}");
  EXPECT_EQ((l.update(scan(0, inf, {100.0f, 100.0f}))->grid.data() != kUnknown).count(), 0);
  EXPECT_EQ(l.counters()[3].second, 2u);
  // A finite but absurd range (no maximum range known): the ray is clipped to the grid, the
  // stamp falls outside it.
  RangeScan far = scan(0, 1, {std::numeric_limits<float>::max()}, 0);
  const Grid f = make("{}").update(far)->grid;
  EXPECT_EQ((f.data() > 0).count(), 0);
  EXPECT_EQ((f.data() == kFree).count(), 28);
  Grid grid(kLocal);
  markFree(grid, {10, 0}, {std::nan(""), 5});
  markFree(grid, {10, 0}, {inf, -inf});
  markFree(grid, {10, 0}, {1e300, 1e300});  // finite and far: clipped
  EXPECT_EQ((grid.data() != kUnknown && grid.data() != kFree).count(), 0);
}

TEST(LaserEndpoints, ItsBoundsHoldEveryCellItMarks) {
  // Random scans from mounts inside, at the edge of and outside the grid, with and without rays,
  // stamps of several radii, beams beyond the grid and at the maximum range: the grid's observed
  // window lies in the bounds it reports, which are no larger than the grid.
  std::mt19937 rng(23);  // fixed seed
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const CellWindow all = CellWindow::all(kLocal);
  for (int trial = 0; trial < 300; ++trial) {
    const std::string ray = trial % 3 == 0 ? "none" : "ray";
    const std::string radii = trial % 4 == 0 ? "[0, 5, 10]" : "[0]";
    // Every other scan at the map's heading, the robot turned anywhere.
    const LocalHeading heading = trial % 2 == 0 ? LocalHeading::kRobot : LocalHeading::kMap;
    LaserEndpoints l =
        make("{mount_from_reading: true, free_space: " + ray + ", stamp_radii_cm: " + radii + "}",
             kLocal, heading);
    RangeScan s = scan(-180 + 360 * unit(rng), 0.25 + 2 * unit(rng), {}, 900);
    s.pose.yaw = 6.3 * unit(rng);
    const double reach = trial % 5 == 0 ? 1200 : 400;  // [cm] beyond the 700 × 1200 cm grid
    s.mount = {reach * (2 * unit(rng) - 1), reach * (2 * unit(rng) - 1), 6.3 * unit(rng)};
    for (int k = 0; k < 1 + trial % 90; ++k)
      s.ranges_cm.push_back(static_cast<float>(trial % 7 == 0 ? 900 : 950 * unit(rng)));
    const std::optional<LocalGrid> out = l.update(s);
    ASSERT_TRUE(out && out->bounds) << "trial " << trial;
    EXPECT_TRUE(out->bounds->holds(observedWindow(out->grid))) << "trial " << trial;
    EXPECT_TRUE(all.holds(*out->bounds)) << "trial " << trial;
  }
  // A reading that marks nothing is bounded by nothing.
  LaserEndpoints l = make("{min_range_cm: 50}");
  EXPECT_TRUE(l.update(scan(0, 1, {10.0f, 20.0f}))->bounds->empty());
}

TEST(LaserEndpoints, AGridMappedOnLentStorageIsTheFreshGrid) {
  // As the host does: each grid goes back to the sensor with its observed window, and the next
  // reading is mapped on its storage. Random scans, each lent grid from a different one: the
  // grids equal those of a sensor that never gets storage back.
  std::mt19937 rng(29);  // fixed seed
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LaserEndpoints lent = make("{mount_from_reading: true, free_space: ray}");
  LaserEndpoints fresh = make("{mount_from_reading: true, free_space: ray}");
  const std::int32_t* previous = nullptr;
  for (int trial = 0; trial < 60; ++trial) {
    RangeScan s = scan(-180 + 360 * unit(rng), 0.5 + 2 * unit(rng), {}, 900);
    s.mount = {300 * (2 * unit(rng) - 1), 500 * (2 * unit(rng) - 1), 6.3 * unit(rng)};
    for (int k = 0; k < 1 + trial % 70; ++k)
      s.ranges_cm.push_back(static_cast<float>(900 * unit(rng)));
    std::optional<LocalGrid> a = lent.update(s);
    const std::optional<LocalGrid> b = fresh.update(s);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->grid == b->grid) << "trial " << trial;
    if (trial > 0) EXPECT_EQ(a->grid.data().data(), previous) << "on the lent storage";
    previous = a->grid.data().data();
    lent.lendGrid(std::move(a->grid), observedWindow(b->grid));
  }
}

TEST(LaserEndpoints, FanEvidenceByHand) {
  // Laser at (2.5, 2.5), the centre of cell (0, 24); beams to the right (−90°, 20 cm), ahead
  // (0°, 50 cm) and to the left (+90°, no return).
  LaserEndpoints l = make("{mount: [2.5, 2.5, 0], stamp_radii_cm: [0]}");
  const Grid g = l.update(scan(-90, 90, {20.0f, 50.0f, 800.0f}))->grid;
  // Occupied: the two endpoints, (2.5, −17.5) → cell (0, 20) and (52.5, 2.5) → cell (10, 24).
  EXPECT_EQ(g(0, 20), 12);
  EXPECT_EQ(g(10, 24), 12);
  EXPECT_EQ((g.data() > 0).count(), 2);
  // Free: row 0 from column 21 (next to the right endpoint) to the grid's left edge (column 47,
  // the no-return beam), and column 24 from row 1 up to the cell before the forward endpoint.
  Grid expected(kLocal, kUnknown);
  for (int col = 21; col <= 47; ++col) expected(0, col) = kFree;
  for (int row = 1; row <= 9; ++row) expected(row, 24) = kFree;
  expected(0, 20) = 12;
  expected(10, 24) = 12;
  EXPECT_EQ(g, expected);
  // Unknown: behind the endpoints and everywhere the beams did not go.
  EXPECT_EQ(g(11, 24), kUnknown);
  EXPECT_EQ(g(0, 19), kUnknown);
  EXPECT_EQ((g.data() == kUnknown).count(), kLocal.cells() - 2 - 27 - 9);
  // Without rays: the endpoints only.
  const Grid e = make("{mount: [2.5, 2.5, 0], stamp_radii_cm: [0], free_space: none}")
                     .update(scan(-90, 90, {20.0f, 50.0f, 800.0f}))
                     ->grid;
  EXPECT_EQ((e.data() == kFree).count(), 0);
  EXPECT_EQ((e.data() > 0).count(), 2);
}

}  // namespace
}  // namespace gridfuse::plugins
