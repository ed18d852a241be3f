#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "gridfuse/blackboard/blackboard.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/reading/builtin.hpp"

namespace test_readings {
// A reading type the core does not know, declared as a plugin's shared header would.
struct Depth {
  std::vector<float> cm;
};
struct DepthV2 {
  std::vector<float> cm;
  double stamp = 0;
};
// Records when it is destroyed (moved-from copies record nothing).
struct Logged {
  std::shared_ptr<std::vector<std::string>> log;
  Logged(std::shared_ptr<std::vector<std::string>> l) : log(std::move(l)) {}
  Logged(Logged&& o) noexcept : log(std::move(o.log)) {}
  ~Logged() {
    if (log) log->push_back("payload");
  }
};
}  // namespace test_readings
GRIDFUSE_READING_TYPE(test_readings::Depth, "test.Depth", 1)
GRIDFUSE_READING_TYPE(test_readings::DepthV2, "test.Depth", 2)
GRIDFUSE_READING_TYPE(test_readings::Logged, "test.Logged", 1)

namespace gridfuse {
namespace {

TEST(Blackboard, SequenceNumbersAndLatestValue) {
  Blackboard bb;
  bb.declare("lab/pose", readingType<Pose2D>());
  EXPECT_EQ(bb.stamp("lab/pose").seq, 0u);
  EXPECT_EQ(bb.latestAs<Pose2D>("lab/pose"), nullptr);
  bb.write("lab/pose", Reading::of(Pose2D{1, 2, 0}), 0.5);
  bb.write("lab/pose", Reading::of(Pose2D{3, 4, 0}), 0.75);
  EXPECT_EQ(bb.stamp("lab/pose").seq, 2u);
  EXPECT_DOUBLE_EQ(bb.stamp("lab/pose").time, 0.75);
  EXPECT_DOUBLE_EQ(bb.latestAs<Pose2D>("lab/pose")->x, 3);
  EXPECT_TRUE(bb.newerThan("lab/pose", 1));
  EXPECT_FALSE(bb.newerThan("lab/pose", 2));
  EXPECT_EQ(bb.latestAs<RangeScan>("lab/pose"), nullptr);
}

TEST(Blackboard, TypesAreEnforced) {
  Blackboard bb;
  bb.declare("a", readingType<RangeScan>());
  EXPECT_NO_THROW(bb.declare("a", readingType<RangeScan>()));
  try {
    bb.declare("a", readingType<SonarRanges>());
    ADD_FAILURE() << "redeclared with another type";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "channel 'a' is declared as SonarRanges v1 but already carries RangeScan v1");
  }
  EXPECT_THROW(bb.write("a", Reading::of(Pose2D{}), 0), Error);
  EXPECT_THROW(bb.write("missing", Reading::of(Pose2D{}), 0), Error);
  EXPECT_EQ(bb.typeOf("a"), readingType<RangeScan>());
  EXPECT_FALSE(bb.typeOf("b"));
}

TEST(Reading, CarriesAnyDeclaredTypeAndChecksNameAndVersion) {
  const Reading r = Reading::of(test_readings::Depth{{1.5f, 2.5f}});
  EXPECT_EQ(r.type().str(), "test.Depth v1");
  ASSERT_NE(r.get<test_readings::Depth>(), nullptr);
  EXPECT_FLOAT_EQ(r.get<test_readings::Depth>()->cm[1], 2.5f);
  EXPECT_EQ(r.get<test_readings::DepthV2>(), nullptr) << "same name, other version";
  EXPECT_EQ(r.get<RangeScan>(), nullptr);
  try {
    (void)r.as<test_readings::DepthV2>();
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "reading is test.Depth v1, not test.Depth v2");
  }
  Blackboard bb;
  bb.declare("d", readingType<test_readings::DepthV2>());
  EXPECT_THROW(bb.write("d", r, 0), Error);
}

TEST(Reading, CopiesSharePayloadAndOwnerOutlivesIt) {
  // The owner (a plugin's code) is released only after the payload it created.
  auto log = std::make_shared<std::vector<std::string>>();
  {
    Reading a = Reading::of(test_readings::Logged{log});
    a.retain(std::shared_ptr<const void>(nullptr, [log](const void*) { log->push_back("owner"); }));
    const Reading b = a;
    EXPECT_EQ(a.get<test_readings::Logged>(), b.get<test_readings::Logged>())
        << "copies share one payload";
    EXPECT_TRUE(log->empty());
  }
  EXPECT_EQ(*log, (std::vector<std::string>{"payload", "owner"}));
}

TEST(Reading, TakeMovesThePayloadOutOnlyFromItsLastHolder) {
  Reading a = Reading::of(test_readings::Depth{{1.5f, 2.5f}});
  const float* const storage = a.get<test_readings::Depth>()->cm.data();
  EXPECT_FALSE(a.take<test_readings::DepthV2>()) << "another type";
  {
    const Reading copy = a;
    EXPECT_FALSE(a.take<test_readings::Depth>()) << "a copy still reads it";
    ASSERT_NE(a.get<test_readings::Depth>(), nullptr);
    EXPECT_EQ(copy.get<test_readings::Depth>()->cm.size(), 2U);
  }
  const std::optional<test_readings::Depth> taken = a.take<test_readings::Depth>();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->cm, (std::vector<float>{1.5f, 2.5f}));
  EXPECT_EQ(taken->cm.data(), storage) << "moved, not copied";
  EXPECT_TRUE(a.empty());
  EXPECT_FALSE(a.take<test_readings::Depth>());
}

TEST(Blackboard, WriteReturnsTheValueItReplaces) {
  Blackboard bb;
  bb.declare("lab/pose", readingType<Pose2D>());
  EXPECT_TRUE(bb.write("lab/pose", Reading::of(Pose2D{1, 2, 0}), 0.5).empty());
  Reading old = bb.write("lab/pose", Reading::of(Pose2D{3, 4, 0}), 0.75);
  ASSERT_NE(old.get<Pose2D>(), nullptr);
  EXPECT_DOUBLE_EQ(old.get<Pose2D>()->x, 1);
  const std::optional<Pose2D> taken = old.take<Pose2D>();
  ASSERT_TRUE(taken) << "the board no longer holds it";
  EXPECT_DOUBLE_EQ(bb.latestAs<Pose2D>("lab/pose")->x, 3);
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
