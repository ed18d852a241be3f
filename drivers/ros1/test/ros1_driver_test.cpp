// The ros1 driver's sequencing: scans wait for the poses around their stamps, so a live feed gives
// the readings the rosbag1 replay computes from the whole bag (the end-to-end comparison on a real
// master is tests/ros1_test.sh).

#include <gtest/gtest.h>

#include <cmath>

#include "ros1_driver.hpp"

namespace gridfuse::drivers {
namespace {

ros1bridge::Scan scanAt(double t) {
  ros1bridge::Scan s;
  s.t = t;
  s.angle_min = -1.0f;
  s.angle_increment = 0.5f;
  s.range_min = 0.1f;
  s.range_max = 5.0f;
  s.ranges = {1.0f, std::numeric_limits<float>::infinity(), 0.05f, 0.0f, std::nanf("")};
  return s;
}

TEST(ScanSequencer, HoldsAScanUntilOdometryPastItsStampAndTheMountArrive) {
  ScanSequencer q(false);
  q.addOdometry(10.0, {0.0, 0.0, 0.0});
  q.addScan(scanAt(10.5));
  EXPECT_FALSE(q.next(false));  // no odometry after 10.5 yet
  q.addOdometry(11.0, {100.0, 0.0, 0.0});
  EXPECT_FALSE(q.next(false));  // no mount yet
  q.setMount({20.0, 0.0, 0.0});
  q.setMount({99.0, 0.0, 0.0});  // the first mount counts, as in the bag replay
  const auto s = q.next(false);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->pose.x, 50.0);  // interpolated at 10.5
  EXPECT_DOUBLE_EQ(s->pose.stamp, 0.0);
  EXPECT_DOUBLE_EQ(s->mount.x, 20.0);
  EXPECT_DOUBLE_EQ(s->max_range_cm, 500.0);
  ASSERT_EQ(s->ranges_cm.size(), 5u);
  EXPECT_FLOAT_EQ(s->ranges_cm[0], 100.0f);
  EXPECT_FLOAT_EQ(s->ranges_cm[1], 500.0f);  // inf: no return
  EXPECT_TRUE(std::isnan(s->ranges_cm[2]));  // below range_min: an error code
  EXPECT_TRUE(std::isnan(s->ranges_cm[3]));  // 0 is below range_min here too
  EXPECT_TRUE(std::isnan(s->ranges_cm[4]));
}

TEST(ScanSequencer, ReleasesInStampOrderAndFlushesAtTheEnd) {
  ScanSequencer q(true);
  q.setMount({});
  q.addScan(scanAt(2.0));
  q.addScan(scanAt(1.0));  // late, but earlier
  q.addOdometry(0.0, {0.0, 0.0, 0.0});
  q.addOdometry(3.0, {300.0, 0.0, 0.0});
  EXPECT_FALSE(q.next(false));  // pose: map needs map→odom past the stamp
  q.addMapOdom(0.5, {0.0, 10.0, 0.0});
  EXPECT_FALSE(q.next(false));
  const auto a = q.next(true);  // the end: the latest map→odom there is
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->pose.x, 100.0);
  EXPECT_DOUBLE_EQ(a->pose.y, 10.0);
  EXPECT_DOUBLE_EQ(a->pose.stamp, -1.0);  // stamps count from the first scan received
  const auto b = q.next(true);
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->pose.x, 200.0);
  EXPECT_FALSE(q.next(true));
}

TEST(ScanSequencer, MatchesTheBagReplaysInterpolation) {
  // The same samples in a different arrival order give the trajectory the replay interpolates.
  std::vector<rosconv::StampedPose> bag{{0.0, {0, 0, 0}}, {1.0, {10, 0, 0.2}}, {2.0, {30, 5, 0.4}}};
  ScanSequencer q(false);
  q.setMount({});
  q.addOdometry(1.0, bag[1].pose);
  q.addOdometry(0.0, bag[0].pose);
  q.addOdometry(2.0, bag[2].pose);
  q.addScan(scanAt(1.25));
  const auto s = q.next(false);
  ASSERT_TRUE(s);
  const Pose2D want = rosconv::poseAt(bag, 1.25, true);
  EXPECT_EQ(s->pose.x, want.x);
  EXPECT_EQ(s->pose.y, want.y);
  EXPECT_EQ(s->pose.yaw, want.yaw);
}

}  // namespace
}  // namespace gridfuse::drivers
