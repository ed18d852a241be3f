#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>

#include "carmen_log.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::drivers {
namespace {

namespace fs = std::filesystem;

fs::path writeLog(const std::string& name, const std::string& text) {
  const fs::path p =
      fs::temp_directory_path() / ("gridfuse_carmen_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const std::vector<std::string> kAll{"FLASER",    "RLASER",    "ROBOTLASER1", "RAWLASER1",
                                    "RAWLASER2", "RAWLASER3", "RAWLASER4"};

TEST(CarmenParse, GoldenSnippetOfEverySupportedType) {
  const fs::path p =
      writeLog("golden.log",
               "# message formats defined: PARAM ODOM FLASER\n"
               "PARAM robot_frontlaser_offset 0.25 nohost 0\n"
               "ODOM 1.5 -2 0.1 0.3 0 0 10.5 host 10.5\n"
               "TRUEPOS 1 2 0.5 1.1 2.1 0.6 11 host 11\n"
               "FLASER 3 1.0 2.0 3.0 1 2 0.5 1.1 2.1 0.6 12 host 12\n"
               "RLASER 2 0.5 0.5 -1 -2 3.1 -1 -2 3.1 13 host 13\n"
               "ROBOTLASER1 0 -1.5708 3.14159 0.0174533 81.9 0.01 0 2 4.0 5.0 1 7 "
               "0.1 0.2 0.3 0.4 0.5 0.6 0 0 0 0 0 14 host 14\n"
               "RAWLASER1 0 -1.5708 3.14159 0.0174533 81.9 0.01 0 2 6.0 7.0 0 15 host 15\n"
               "NEFF 12.3 pippo 12\n");
  const CarmenLog log = parseCarmenLog(p.string(), kAll, false, 180);
  EXPECT_EQ(log.skipped, 0u);
  EXPECT_EQ(log.ignored, 2u);  // the comment and NEFF
  ASSERT_EQ(log.params.size(), 1u);
  EXPECT_EQ(log.params[0].second, "0.25");
  ASSERT_EQ(log.odom.size(), 1u);
  EXPECT_DOUBLE_EQ(log.odom[0].pose.x, 150);
  EXPECT_DOUBLE_EQ(log.odom[0].pose.y, -200);
  EXPECT_DOUBLE_EQ(log.odom[0].t, 10.5);
  ASSERT_EQ(log.truepos.size(), 1u);
  EXPECT_DOUBLE_EQ(log.truepos[0].pose.yaw, 0.5);
  ASSERT_EQ(log.scans.size(), 4u);
  const CarmenScan& f = log.scans[0];
  EXPECT_EQ(f.ranges_cm, (std::vector<float>{100, 200, 300}));
  EXPECT_DOUBLE_EQ(f.laser_pose.x, 100);
  EXPECT_DOUBLE_EQ(f.odom_pose.x, 110.00000000000001);
  EXPECT_DOUBLE_EQ(f.t, 12);
  EXPECT_NEAR(f.start_angle, -M_PI / 2, 1e-12);
  EXPECT_NEAR(f.increment, M_PI / 3, 1e-12);  // 180° / 3 beams
  EXPECT_EQ(f.line, 5);
  EXPECT_NEAR(log.scans[1].laser_pose.yaw, 3.1, 1e-12);
  const CarmenScan& r = log.scans[2];
  EXPECT_EQ(r.ranges_cm, (std::vector<float>{400, 500}));
  EXPECT_NEAR(r.start_angle, -1.5708, 1e-12);
  EXPECT_NEAR(r.increment, 0.0174533, 1e-12);
  EXPECT_DOUBLE_EQ(r.max_range_cm, 8190);
  EXPECT_DOUBLE_EQ(r.laser_pose.x, 10);
  EXPECT_DOUBLE_EQ(r.odom_pose.x, 40);
  EXPECT_DOUBLE_EQ(r.t, 14);
  EXPECT_EQ(log.scans[3].ranges_cm, (std::vector<float>{600, 700}));
  EXPECT_DOUBLE_EQ(log.scans[3].t, 15);
  fs::remove(p);
}

TEST(CarmenParse, EveryBadLineVariantIsSkippedWithItsLineNumber) {
  const fs::path p = writeLog("bad.log",
                              "FLASER 3 1 2 3 0 0 0 0 0 0 1 h 1\n"     // 1 good
                              "FLASER 3 1 2 0 0 0 0 0 0 2 h 2\n"       // 2 wrong field count
                              "FLASER 3 1 x 3 0 0 0 0 0 0 3 h 3\n"     // 3 non-numeric
                              "FLASER 3 1 nan 3 0 0 0 0 0 0 4 h 4\n"   // 4 NaN range
                              "FLASER 3 1 -2 3 0 0 0 0 0 0 5 h 5\r\n"  // 5 negative range (CRLF)
                              "ODOM 1 2 3 0 0 0 6 h 6\r\n"             // 6 good, CRLF accepted
                              "FLASER 3 1 2 3 0 0 0 0 0 0 7 h");       // 7 truncated last line
  const CarmenLog log = parseCarmenLog(p.string(), kAll, false, 180);
  EXPECT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.odom.size(), 1u);
  EXPECT_EQ(log.skipped, 5u);
  EXPECT_EQ(log.crlf, 2u);
  ASSERT_EQ(log.warnings.size(), 5u);
  EXPECT_EQ(log.warnings[0], p.string() + ":2: FLASER: expected 14 fields, found 13");
  EXPECT_EQ(log.warnings[1], p.string() + ":3: FLASER: range 1 is not a number: 'x'");
  EXPECT_EQ(log.warnings[2], p.string() + ":4: FLASER: range 1 is NaN or negative");
  EXPECT_EQ(log.warnings[3], p.string() + ":5: FLASER: range 1 is NaN or negative");
  EXPECT_EQ(log.warnings[4],
            p.string() + ":7: FLASER: expected 14 fields, found 13 (truncated last line)");
  try {
    (void)parseCarmenLog(p.string(), kAll, true, 180);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ":2: FLASER: expected 14 fields, found 13");
  }
  fs::remove(p);
  EXPECT_THROW((void)parseCarmenLog("/nonexistent.log", kAll, false, 180), DriverError);
}

TEST(CarmenPoses, InterpolatedInTime) {
  const std::vector<CarmenPose> poses{{0, {0, 0, 3.0}}, {2, {100, -50, -3.0}}};
  const Pose2D mid = interpolatePose(poses, 1);
  EXPECT_DOUBLE_EQ(mid.x, 50);
  EXPECT_DOUBLE_EQ(mid.y, -25);
  // Yaw interpolates across ±π the short way: 3.0 → −3.0 passes through π.
  EXPECT_NEAR(std::abs(mid.yaw), M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(interpolatePose(poses, -5).x, 0);
  EXPECT_DOUBLE_EQ(interpolatePose(poses, 9).x, 100);
  EXPECT_DOUBLE_EQ(interpolatePose(poses, 0.5).x, 25);
}

struct Capture final : DriverOutput {
  std::vector<Reading> laser;
  std::vector<Pose2D> poses;
  void publishReading(const std::string& ch, Reading v) override {
    if (ch == "pose") poses.push_back(v.as<Pose2D>());
    if (ch == "laser") laser.push_back(std::move(v));
  }
};

TEST(CarmenDriver, PoseSourcesAndGeometry) {
  const fs::path p = writeLog("drv.log",
                              "PARAM robot_frontlaser_offset 0.2 nohost 0\n"
                              "ODOM 0 0 0 0 0 0 100 h 100\n"
                              "FLASER 2 1 9000 5 6 1.0 7 8 0.5 101 h 101\n"
                              "ODOM 2 0 0 0 0 0 102 h 102\n");
  for (const auto& [source, x] :
       {std::pair{"laser", 500.0}, std::pair{"odom_fields", 700.0}, std::pair{"odom", 100.0}}) {
    CarmenLogDriver d;
    PluginContext ctx = testing::contextFor(GridGeometry::centred(140, 240, 5));
    d.configure(ctx, testing::paramsFrom(carmenLogInfo().params,
                                         "{file: '" + p.string() + "', pose: " + source + "}"));
    ASSERT_EQ(*d.nextTime(), 0.0);
    Capture c;
    d.step(c);
    EXPECT_FALSE(d.nextTime());
    ASSERT_EQ(c.poses.size(), 1u);
    EXPECT_NEAR(c.poses[0].x, x, 1e-9) << source;
    const auto& scan = c.laser[0].as<RangeScan>();
    EXPECT_DOUBLE_EQ(scan.mount.x, 20);  // PARAM robot_frontlaser_offset 0.2 m
    EXPECT_DOUBLE_EQ(scan.max_range_cm, 8000);
    EXPECT_EQ(scan.ranges_cm, (std::vector<float>{100, 900000}));
    EXPECT_NEAR(scan.increment, M_PI / 2, 1e-12);
  }
  fs::remove(p);
}

TEST(CarmenDriver, FieldOfViewFromParamLines) {
  const fs::path p = writeLog("fov.log",
                              "PARAM laser_front_laser_fov 100 nohost 0\n"
                              "FLASER 2 1 1 0 0 0 0 0 0 1 h 1\n");
  CarmenLogDriver d;
  d.configure(testing::contextFor(GridGeometry::centred(140, 240, 5)),
              testing::paramsFrom(carmenLogInfo().params, "{file: '" + p.string() + "'}"));
  Capture c;
  d.step(c);
  const auto& scan = c.laser[0].as<RangeScan>();
  EXPECT_NEAR(scan.start_angle, -50 * M_PI / 180, 1e-12);
  EXPECT_NEAR(scan.increment, 50 * M_PI / 180, 1e-12);
  CarmenLogDriver e;  // an explicit fov_deg wins
  e.configure(
      testing::contextFor(GridGeometry::centred(140, 240, 5)),
      testing::paramsFrom(carmenLogInfo().params, "{file: '" + p.string() + "', fov_deg: 180}"));
  Capture c2;
  e.step(c2);
  EXPECT_NEAR(c2.laser[0].as<RangeScan>().start_angle, -M_PI / 2, 1e-12);
  fs::remove(p);
}

TEST(CarmenDriver, RealExcerpt) {
  CarmenLogDriver d;
  d.configure(testing::contextFor(GridGeometry::centred(140, 240, 5)),
              testing::paramsFrom(carmenLogInfo().params,
                                  "{file: '" GRIDFUSE_TEST_DATA "/intel_excerpt.log'}"));
  Capture c;
  while (d.nextTime()) d.step(c);
  EXPECT_EQ(c.laser.size(), 28u);  // grep -c "^FLASER"
  EXPECT_EQ(d.stats().skipped_lines, 0u);
  EXPECT_EQ(d.stats().ignored_lines, 30u);  // 28 NEFF lines and 2 comments
  for (const auto& v : c.laser) EXPECT_EQ(v.as<RangeScan>().ranges_cm.size(), 180u);
}

TEST(CarmenDriver, PlannedPosesAreEveryPublishedPose) {
  for (const char* source : {"laser", "odom_fields"}) {
    CarmenLogDriver d;
    d.configure(testing::contextFor(GridGeometry::centred(140, 240, 5)),
                testing::paramsFrom(carmenLogInfo().params, "{file: '" GRIDFUSE_TEST_DATA
                                                            "/intel_excerpt.log', pose: " +
                                                                std::string(source) + "}"));
    const std::vector<Pose2D> planned = d.plannedPoses();  // known before any step
    Capture c;
    while (d.nextTime()) d.step(c);
    ASSERT_EQ(planned.size(), c.poses.size()) << source;
    for (std::size_t k = 0; k < planned.size(); ++k) {
      EXPECT_EQ(planned[k].x, c.poses[k].x) << source << " " << k;
      EXPECT_EQ(planned[k].y, c.poses[k].y) << source << " " << k;
      EXPECT_EQ(planned[k].yaw, c.poses[k].yaw) << source << " " << k;
    }
    EXPECT_GT(std::abs(c.poses.back().x - c.poses.front().x), 100.0) << source;  // it moves
  }
}

}  // namespace
}  // namespace gridfuse::drivers
