#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <gridfuse/error.hpp>
#include <gridfuse/plugin/driver.hpp>
#include <string>
#include <vector>
#include "ros_conventions.hpp"

namespace gridfuse::drivers {

/// Little-endian reader of ROS 1 serialised messages (the bag's message payloads).
class RosReader {
 public:
  RosReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  template <typename T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  /// An array length followed by its elements of at least `element_size` bytes each: refused
  /// before anything is allocated when the elements cannot fit the rest of the message (a
  /// corrupted count would otherwise ask for gigabytes).
  std::uint32_t count(std::size_t element_size) {
    const auto n = get<std::uint32_t>();
    const auto left = static_cast<std::size_t>(end_ - p_);
    if (static_cast<std::uint64_t>(n) * element_size > left) {
      throw DataError("corrupt ROS message: an array of " + std::to_string(n) +
                      " elements does not fit the " + std::to_string(left) +
                      " bytes left in the message");
    }
    return n;
  }
  std::string string() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  /// std_msgs/Header: seq, stamp, frame_id. Returns the stamp [s] and sets `frame`.
  double header(std::string& frame) {
    (void)get<std::uint32_t>();
    const double sec = get<std::uint32_t>(), nsec = get<std::uint32_t>();
    frame = string();
    return sec + nsec * 1e-9;
  }

 private:
  void need(std::size_t n) const;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// One transform of a tf message, planar part only (frames without a leading '/').
struct PlanarTransform {
  double t = 0;
  std::string parent, child;
  Pose2D pose;  ///< [cm, rad]
};

/// sensor_msgs/LaserScan → RangeScan fields (ranges [cm]; NaN for non-finite or below range_min).
struct BagScan {
  double t = 0;
  double start_angle = 0, increment = 0, max_range_cm = 0;
  std::vector<float> ranges_cm;
};

BagScan decodeLaserScan(const std::uint8_t* data, std::size_t size);
std::vector<PlanarTransform> decodeTf(const std::uint8_t* data, std::size_t size);
PlanarTransform decodeOdometry(const std::uint8_t* data, std::size_t size);

/// What the replay needs: the bag, its topics and frames.
struct RosBag1Options {
  std::filesystem::path file;  ///< the bag (absolute)
  std::string scan_topic = "/base_scan", odom_topic, tf_topic = "/tf";
  std::string odom_frame = "odom", base_frame = "base_link", laser_frame = "laser";
  bool use_map = false;  ///< pose in the map frame (map→odom transforms) instead of odom
};

/// @throws ConfigError located at the offending parameter (the file must exist).
[[nodiscard]] RosBag1Options parseRosBag1Options(const Params& params);

/// Replays a ROS 1 bag (read with Debian's librosbag-storage, no ROS master): LaserScan, Odometry
/// and tf (odom→base_link, base_link→laser, map→odom).
class RosBag1Driver final : public Driver {
 public:
  RosBag1Driver() = default;
  /// Reads the bag. @throws DriverError, DataError or ParamError if it cannot be used.
  RosBag1Driver(PluginContext context, RosBag1Options options) : Driver(std::move(context)) {
    load(std::move(options));
  }

  std::vector<ChannelSpec> channels() const override {
    return {{"pose", readingType<Pose2D>()}, {"laser", readingType<RangeScan>()}};
  }
  std::optional<double> nextTime() const override;
  void step(DriverOutput& out) override;
  DriverStats stats() const override { return {published_, skipped_, ignored_}; }
  std::optional<double> progress() const override {
    return static_cast<double>(next_) / static_cast<double>(scans_.size());
  }
  std::string where() const override {
    return options_.file.string() + ": scan " + std::to_string(next_) + " on " +
           options_.scan_topic;
  }
  /// Every scan's robot pose, in order: the bag is read whole when the driver is configured.
  std::vector<Pose2D> plannedPoses() const override;

 protected:
  void onConfigure(const Params& params) override { load(parseRosBag1Options(params)); }

 private:
  void load(RosBag1Options options);
  /// The robot pose at scan `s`, in the configured frame.
  [[nodiscard]] Pose2D robotPose(const BagScan& s) const;

  std::vector<BagScan> scans_;
  std::vector<rosconv::StampedPose> odom_, map_odom_;
  RosBag1Options options_;
  Pose2D mount_;
  double t0_ = 0;
  std::size_t next_ = 0;
  std::uint64_t published_ = 0, skipped_ = 0, ignored_ = 0;
};

PluginInfo rosBag1Info();

}  // namespace gridfuse::drivers
