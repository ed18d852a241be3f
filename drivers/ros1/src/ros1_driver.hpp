#pragma once

#include <condition_variable>
#include <deque>
#include <gridfuse/plugin/driver.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ros1_bridge.hpp"
#include "ros_conventions.hpp"

namespace gridfuse::drivers {

/// The `ros1` driver's parameters.
struct Ros1DriverOptions {
  std::string node_name = "gridfuse";
  std::string scan_topic = "/base_scan", odom_topic, tf_topic = "/tf";
  std::string odom_frame = "odom", base_frame = "base_link", laser_frame = "laser";
  bool use_map = false;
  double master_timeout_s = 10.0;  ///< wait this long for the master
  double first_message_s = 60.0;   ///< wait this long for the first scan
  double idle_s = 3.0;             ///< the input has ended after this long without messages
};

/// Scans held until the poses around their stamps are known, released in stamp order: the
/// readings a live ROS 1 feed gives are the readings the rosbag1 driver gives for a bag of it.
class ScanSequencer {
 public:
  explicit ScanSequencer(bool use_map) : use_map_(use_map) {}

  void addScan(ros1bridge::Scan s);
  void addOdometry(double t, const Pose2D& pose);
  void addMapOdom(double t, const Pose2D& pose);
  void setMount(const Pose2D& mount);
  /// The next scan as a RangeScan with its robot pose (stamps relative to the first scan), once
  /// every pose it needs has arrived, or at the end of the input (`ended`) with what there is.
  [[nodiscard]] std::optional<RangeScan> next(bool ended);
  [[nodiscard]] bool hasPending() const { return !scans_.empty(); }
  [[nodiscard]] double nextStamp() const { return scans_.begin()->first; }
  [[nodiscard]] double t0() const { return t0_; }
  [[nodiscard]] bool started() const { return started_; }

 private:
  bool use_map_;
  std::multimap<double, ros1bridge::Scan> scans_;  ///< by stamp
  std::vector<rosconv::StampedPose> odom_, map_odom_;
  std::optional<Pose2D> mount_;
  double t0_ = 0;
  bool started_ = false;
};

/// Reads a live ROS 1 robot: sensor_msgs/LaserScan, nav_msgs/Odometry and tf from a master.
class Ros1Driver final : public Driver {
 public:
  Ros1Driver() = default;
  ~Ros1Driver() override;

  std::vector<ChannelSpec> channels() const override {
    return {{"pose", readingType<Pose2D>()}, {"laser", readingType<RangeScan>()}};
  }
  std::optional<double> nextTime() const override;
  void step(DriverOutput& out) override;
  DriverStats stats() const override;
  std::string where() const override;

 protected:
  void onConfigure(const Params& params) override;

 private:
  void connect() const;
  /// Waits until a scan can be released or the input has ended; call with `mutex_` held.
  void waitForScan(std::unique_lock<std::mutex>& lock) const;

  Ros1DriverOptions options_;
  mutable std::shared_ptr<ros1bridge::Node> node_;
  mutable std::vector<std::shared_ptr<void>> subscriptions_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  mutable ScanSequencer sequencer_{false};
  mutable std::optional<RangeScan> ready_;
  mutable bool ended_ = false;
  mutable std::chrono::steady_clock::time_point last_message_;
  std::uint64_t published_ = 0;
  mutable std::uint64_t received_ = 0, skipped_ = 0;
};

[[nodiscard]] Ros1DriverOptions parseRos1DriverOptions(const Params& params);
PluginInfo ros1DriverInfo();

}  // namespace gridfuse::drivers
