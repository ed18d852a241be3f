#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gridfuse/error.hpp>
#include <iterator>

#include "bag_check.hpp"
#include "plugin_test_support.hpp"
#include "rosbag1.hpp"

namespace gridfuse::drivers {
namespace {

struct Writer {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void header(std::uint32_t sec, std::uint32_t nsec, const std::string& frame) {
    put<std::uint32_t>(7);
    put(sec);
    put(nsec);
    str(frame);
  }
};

TEST(RosDecode, LaserScanGolden) {
  Writer w;
  w.header(100, 500000000, "laser");
  for (const float f : {-1.5f, 1.5f, 0.5f, 0.0f, 0.1f, 0.02f, 5.6f}) w.put(f);
  w.put<std::uint32_t>(4);
  for (const float f : {1.25f, std::nanf(""), 0.01f, INFINITY}) w.put(f);
  w.put<std::uint32_t>(0);
  const BagScan s = decodeLaserScan(w.b.data(), w.b.size());
  EXPECT_DOUBLE_EQ(s.t, 100.5);
  EXPECT_FLOAT_EQ(static_cast<float>(s.start_angle), -1.5f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.increment), 0.5f);
  EXPECT_NEAR(s.max_range_cm, 560, 1e-4);
  ASSERT_EQ(s.ranges_cm.size(), 4u);
  EXPECT_FLOAT_EQ(s.ranges_cm[0], 125);
  EXPECT_TRUE(std::isnan(s.ranges_cm[1]));  // NaN: invalid
  EXPECT_TRUE(std::isnan(s.ranges_cm[2]));  // below range_min: an error code
  EXPECT_NEAR(s.ranges_cm[3], 560, 1e-3);   // inf: no return
  EXPECT_THROW(decodeLaserScan(w.b.data(), 10), DataError);
}

TEST(RosDecode, CorruptCountsAreRefusedBeforeAllocating) {
  // Regression: the decoder resized to a message's own array count first (n = 1e9 → 3.9 GB).
  for (const std::uint32_t n : {1'000'000'000u, 0xFFFFFFFFu, 3u}) {
    Writer w;
    w.header(1, 0, "laser");
    for (int k = 0; k < 7; ++k) w.put(1.0f);
    w.put<std::uint32_t>(n);
    w.put(1.0f);
    w.put(2.0f);  // two ranges present
    try {
      (void)decodeLaserScan(w.b.data(), w.b.size());
      ADD_FAILURE() << n;
    } catch (const DataError& e) {
      EXPECT_EQ(std::string(e.what()),
                "corrupt ROS message: an array of " + std::to_string(n) +
                    " elements does not fit the 8 bytes left in the message");
    }
  }
  Writer tf;
  tf.put<std::uint32_t>(0xFFFFFFFFu);
  EXPECT_THROW((void)decodeTf(tf.b.data(), tf.b.size()), DataError);
}

TEST(RosDecode, TfAndOdometryGolden) {
  Writer w;
  w.put<std::uint32_t>(1);
  w.header(5, 0, "/odom");
  w.str("/base_link");
  for (const double d : {1.0, -2.0, 0.0}) w.put(d);
  const double half = M_PI / 4;  // 90° about z
  for (const double d : {0.0, 0.0, std::sin(half), std::cos(half)}) w.put(d);
  const auto tf = decodeTf(w.b.data(), w.b.size());
  ASSERT_EQ(tf.size(), 1u);
  EXPECT_EQ(tf[0].parent, "odom");
  EXPECT_EQ(tf[0].child, "base_link");
  EXPECT_DOUBLE_EQ(tf[0].pose.x, 100);
  EXPECT_DOUBLE_EQ(tf[0].pose.y, -200);
  EXPECT_NEAR(tf[0].pose.yaw, M_PI / 2, 1e-12);
}

const std::string kBag = GRIDFUSE_DATASETS "/uob_pioneer3dx_lgfloor/trace0.bag";

struct Capture final : DriverOutput {
  std::vector<RangeScan> scans;
  std::vector<Pose2D> poses;
  void publishReading(const std::string& ch, Reading v) override {
    if (ch == "laser") scans.push_back(v.as<RangeScan>());
    if (ch == "pose") poses.push_back(v.as<Pose2D>());
  }
};

TEST(RosBag1Driver, ReadsTheUobTrace) {
  if (!std::filesystem::exists(kBag)) GTEST_SKIP() << kBag << " not present";
  for (const char* pose : {"odom", "map"}) {
    RosBag1Driver d;
    d.configure(
        testing::contextFor(GridGeometry::centred(140, 240, 5)),
        testing::paramsFrom(rosBag1Info().params,
                            "{file: '" + kBag + "', odom_topic: /odom, pose: " + pose + "}"));
    const std::vector<Pose2D> planned = d.plannedPoses();  // known before any step
    Capture c;
    while (d.nextTime()) d.step(c);
    ASSERT_EQ(c.scans.size(), 958u) << pose;  // the README's count
    ASSERT_EQ(planned.size(), c.poses.size()) << pose;
    for (std::size_t k = 0; k < planned.size(); ++k) {
      EXPECT_EQ(planned[k].x, c.poses[k].x) << pose << " " << k;
      EXPECT_EQ(planned[k].y, c.poses[k].y) << pose << " " << k;
      EXPECT_EQ(planned[k].yaw, c.poses[k].yaw) << pose << " " << k;
    }
    EXPECT_EQ(c.scans[0].ranges_cm.size(), 726u);
    EXPECT_NEAR(c.scans[0].mount.x, 13.5, 1e-6);  // base_link → laser
    EXPECT_NEAR(c.scans[0].start_angle, -2.35619, 1e-5);
  }
}

// Damaged copies of a real bag: each is refused with the offset of the damage, never handed to
// librosbag (which aborted or read out of bounds on such files).
TEST(BagStructure, DamagedBagsAreRefusedWithTheOffset) {
  if (!std::filesystem::exists(kBag)) GTEST_SKIP() << kBag << " not present";
  std::ifstream in(kBag, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("gridfuse_bag_" + std::to_string(::getpid()) + ".bag");
  const auto check = [&](const std::string& bytes) -> std::string {
    std::ofstream(tmp, std::ios::binary | std::ios::trunc) << bytes;
    try {
      checkBagStructure(tmp);
      return "accepted";
    } catch (const DataError& e) {
      return e.what();
    }
  };
  EXPECT_EQ(check(good), "accepted");
  const auto put32 = [](std::string s, std::size_t at, std::uint32_t v) {
    std::memcpy(s.data() + at, &v, 4);
    return s;
  };
  EXPECT_NE(check("#ROSBAG V1.2\n" + good.substr(13)).find("byte 0: damaged bag: not a ROS bag"),
            std::string::npos);
  EXPECT_NE(check(good.substr(0, good.size() - 5)).find("runs past the end"), std::string::npos);
  // The bag header record's header length (right after the 13-byte version line).
  EXPECT_NE(check(put32(good, 13, 0xFFFFFFF0u)).find("byte 13: damaged bag: record header runs"),
            std::string::npos);
  // Its first field's length.
  EXPECT_NE(check(put32(good, 17, 0x7FFFFFFFu)).find("header field runs past the header"),
            std::string::npos);
  // index_pos pointing into the middle of a record.
  std::string moved = good;
  const auto at = moved.find("index_pos=");
  ASSERT_NE(at, std::string::npos);
  std::uint64_t pos = 0;
  std::memcpy(&pos, moved.data() + at + 10, 8);
  pos += 3;
  std::memcpy(moved.data() + at + 10, &pos, 8);
  EXPECT_NE(check(moved).find("is not a record"), std::string::npos) << check(moved);
  std::filesystem::remove(tmp);
}

}  // namespace
}  // namespace gridfuse::drivers
