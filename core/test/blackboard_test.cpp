#include <gtest/gtest.h>

#include "gridfuse/blackboard/blackboard.hpp"
#include "gridfuse/error.hpp"

namespace gridfuse {
namespace {

TEST(Blackboard, SequenceNumbersAndLatestValue) {
  Blackboard bb;
  bb.declare("lab/pose", ChannelType::kPose);
  EXPECT_EQ(bb.stamp("lab/pose").seq, 0u);
  EXPECT_EQ(bb.latest<Pose2D>("lab/pose"), nullptr);
  bb.write("lab/pose", Pose2D{1, 2, 0}, 0.5);
  bb.write("lab/pose", Pose2D{3, 4, 0}, 0.75);
  EXPECT_EQ(bb.stamp("lab/pose").seq, 2u);
  EXPECT_DOUBLE_EQ(bb.stamp("lab/pose").time, 0.75);
  EXPECT_DOUBLE_EQ(bb.latest<Pose2D>("lab/pose")->x, 3);
  EXPECT_TRUE(bb.newerThan("lab/pose", 1));
  EXPECT_FALSE(bb.newerThan("lab/pose", 2));
  EXPECT_EQ(bb.latest<RangeScan>("lab/pose"), nullptr);
}

TEST(Blackboard, TypesAreEnforced) {
  Blackboard bb;
  bb.declare("a", ChannelType::kRangeScan);
  EXPECT_NO_THROW(bb.declare("a", ChannelType::kRangeScan));
  EXPECT_THROW(bb.declare("a", ChannelType::kSonarRanges), ConfigError);
  EXPECT_THROW(bb.write("a", Pose2D{}, 0), Error);
  EXPECT_THROW(bb.write("missing", Pose2D{}, 0), Error);
  EXPECT_EQ(bb.typeOf("a"), ChannelType::kRangeScan);
  EXPECT_FALSE(bb.typeOf("b"));
}

TEST(Pose2D, ComposeAndInverse) {
  const Pose2D a{10, 20, M_PI / 2};
  const Pose2D b{5, 0, 0};
  const Pose2D c = a.compose(b);
  EXPECT_NEAR(c.x, 10, 1e-12);
  EXPECT_NEAR(c.y, 25, 1e-12);
  const Pose2D back = a.between(c);
  EXPECT_NEAR(back.x, 5, 1e-12);
  EXPECT_NEAR(back.y, 0, 1e-12);
  EXPECT_NEAR(back.yaw, 0, 1e-12);
}

}  // namespace
}  // namespace gridfuse
