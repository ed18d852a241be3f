#include "ros1_driver.hpp"

#include <cmath>
#include <gridfuse/error.hpp>
#include <gridfuse/io/format.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::drivers {

using rosconv::planar;

void ScanSequencer::addScan(ros1bridge::Scan s) {
  if (!started_) {
    t0_ = s.t;
    started_ = true;
  }
  const double t = s.t;
  scans_.emplace(t, std::move(s));
}

namespace {

void insertSorted(std::vector<rosconv::StampedPose>& v, double t, const Pose2D& p) {
  // Feeds arrive in time order; a late sample goes where it belongs (stable for equal stamps).
  auto it = std::upper_bound(v.begin(), v.end(), t,
                             [](double x, const rosconv::StampedPose& s) { return x < s.t; });
  v.insert(it, {t, p});
}

}  // namespace

void ScanSequencer::addOdometry(double t, const Pose2D& pose) { insertSorted(odom_, t, pose); }
void ScanSequencer::addMapOdom(double t, const Pose2D& pose) { insertSorted(map_odom_, t, pose); }
void ScanSequencer::setMount(const Pose2D& mount) {
  if (!mount_) mount_ = mount;  // the first base→laser transform, as the bag replay takes it
}

std::optional<RangeScan> ScanSequencer::next(bool ended) {
  if (scans_.empty()) return std::nullopt;
  const double t = scans_.begin()->first;
  const bool odom_known = !odom_.empty() && odom_.back().t >= t;
  const bool map_known = !use_map_ || (!map_odom_.empty() && map_odom_.back().t >= t);
  if (!ended && !(odom_known && map_known && mount_)) return std::nullopt;
  if (odom_.empty() || (use_map_ && map_odom_.empty())) return std::nullopt;
  const ros1bridge::Scan s = std::move(scans_.begin()->second);
  scans_.erase(scans_.begin());
  Pose2D robot = rosconv::poseAt(odom_, s.t, true);
  if (use_map_) robot = rosconv::poseAt(map_odom_, s.t, false).compose(robot);
  robot.stamp = s.t - t0_;
  RangeScan scan;
  scan.pose = robot;
  scan.mount = mount_.value_or(Pose2D{});
  scan.start_angle = s.angle_min;
  scan.increment = s.angle_increment;
  scan.max_range_cm = s.range_max * 100.0;
  scan.ranges_cm.resize(s.ranges.size());
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
    scan.ranges_cm[i] = rosconv::rangeCm(s.ranges[i], s.range_min, scan.max_range_cm);
  return scan;
}

Ros1Driver::~Ros1Driver() {
  subscriptions_.clear();  // no callbacks after this
  node_.reset();
}

Ros1DriverOptions parseRos1DriverOptions(const Params& p) {
  Ros1DriverOptions o;
  o.node_name = p.text("node_name");
  o.scan_topic = p.text("scan_topic");
  o.odom_topic = p.text("odom_topic");
  o.tf_topic = p.text("tf_topic");
  o.odom_frame = p.text("odom_frame");
  o.base_frame = p.text("base_frame");
  o.laser_frame = p.text("laser_frame");
  o.use_map = p.text("pose") == "map";
  o.master_timeout_s = p.number("master_timeout_s");
  o.first_message_s = p.number("first_message_s");
  o.idle_s = p.number("idle_s");
  if (o.scan_topic.empty()) p.fail("scan_topic", "expected a topic");
  return o;
}

void Ros1Driver::onConfigure(const Params& params) {
  options_ = parseRos1DriverOptions(params);
  sequencer_ = ScanSequencer(options_.use_map);
}

void Ros1Driver::connect() const {
  // On the first call of the run, not when configuring: `gridfuse validate` needs no master.
  if (node_) return;
  node_ = ros1bridge::Node::connect(options_.node_name, options_.master_timeout_s);
  last_message_ = std::chrono::steady_clock::now();
  const auto touched = [this] {
    last_message_ = std::chrono::steady_clock::now();
    ++received_;
    changed_.notify_all();
  };
  subscriptions_.push_back(node_->onScan(options_.scan_topic, [this, touched](ros1bridge::Scan s) {
    const std::lock_guard lock(mutex_);
    sequencer_.addScan(std::move(s));
    touched();
  }));
  const auto pose = [](const ros1bridge::Stamped& s) {
    return planar(s.x, s.y, s.qx, s.qy, s.qz, s.qw);
  };
  const auto valid = [](const Pose2D& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw) &&
           std::abs(p.x) <= 1e8 && std::abs(p.y) <= 1e8;
  };
  if (!options_.odom_topic.empty()) {
    subscriptions_.push_back(node_->onOdometry(
        options_.odom_topic, [this, touched, pose, valid](const ros1bridge::Stamped& s) {
          const std::lock_guard lock(mutex_);
          const Pose2D p = pose(s);
          if (valid(p)) {
            sequencer_.addOdometry(s.t, p);
          } else {
            ++skipped_;
          }
          touched();
        }));
  }
  subscriptions_.push_back(node_->onTf(
      options_.tf_topic, [this, touched, pose, valid](const std::vector<ros1bridge::Stamped>& v) {
        const std::lock_guard lock(mutex_);
        for (const ros1bridge::Stamped& s : v) {
          const Pose2D p = pose(s);
          if (!valid(p)) {
            ++skipped_;
            continue;
          }
          if (options_.odom_topic.empty() && s.parent == options_.odom_frame &&
              s.child == options_.base_frame)
            sequencer_.addOdometry(s.t, p);
          if (s.parent == "map" && s.child == options_.odom_frame) sequencer_.addMapOdom(s.t, p);
          if (s.parent == options_.base_frame && s.child == options_.laser_frame)
            sequencer_.setMount(p);
        }
        touched();
      }));
}

void Ros1Driver::waitForScan(std::unique_lock<std::mutex>& lock) const {
  using Clock = std::chrono::steady_clock;
  while (!ready_ && !ended_) {
    ready_ = sequencer_.next(false);
    if (ready_) return;
    const auto quiet = std::chrono::duration<double>(Clock::now() - last_message_).count();
    const double limit = sequencer_.started() ? options_.idle_s : options_.first_message_s;
    if (quiet >= limit) {
      ended_ = true;  // the feed went quiet: what is held goes out with the poses there are
      break;
    }
    changed_.wait_for(lock, std::chrono::duration<double>(std::min(0.05, limit - quiet)));
  }
  if (!ready_ && ended_) ready_ = sequencer_.next(true);
  // A feed that never started, or scans without any odometry, is an error, not an empty run.
  if (!ready_ && ended_ && !sequencer_.started()) {
    throw DriverError("no sensor_msgs/LaserScan on '" + options_.scan_topic + "' within " +
                      formatQuantity(options_.first_message_s, "s") + " (master " +
                      node_->masterUri() + ")");
  }
  if (!ready_ && ended_ && sequencer_.hasPending()) {
    throw DriverError(
        "scans on '" + options_.scan_topic + "' but no odometry (" +
        (options_.odom_topic.empty() ? "tf " + options_.odom_frame + "→" + options_.base_frame
                                     : "'" + options_.odom_topic + "'") +
        (options_.use_map ? ", or no map→" + options_.odom_frame + " transform" : "") +
        ") before the feed went quiet");
  }
}

std::optional<double> Ros1Driver::nextTime() const {
  connect();
  std::unique_lock lock(mutex_);
  waitForScan(lock);
  if (!ready_) return std::nullopt;
  return ready_->pose.stamp;
}

void Ros1Driver::step(DriverOutput& out) {
  std::unique_lock lock(mutex_);
  waitForScan(lock);
  if (!ready_) return;
  RangeScan scan = std::move(*ready_);
  ready_.reset();
  lock.unlock();
  out.publish("pose", scan.pose);
  out.publish("laser", std::move(scan));
  ++published_;
}

DriverStats Ros1Driver::stats() const {
  const std::lock_guard lock(mutex_);
  return {published_, skipped_, 0};
}

std::string Ros1Driver::where() const {
  return "ROS 1 " + options_.scan_topic + (node_ ? " (master " + node_->masterUri() + ")" : "");
}

PluginInfo ros1DriverInfo() {
  using T = ParamType;
  return {.name = "ros1",
          .version = "1.0.0",
          .summary =
              "a live ROS 1 robot: sensor_msgs/LaserScan, nav_msgs/Odometry and tf from a "
              "master (ROS_MASTER_URI)",
          .params = {
              {.name = "node_name",
               .type = T::kString,
               .default_value = "gridfuse",
               .description = "ROS node name"},
              {.name = "scan_topic",
               .type = T::kString,
               .default_value = "/base_scan",
               .description = "sensor_msgs/LaserScan topic"},
              {.name = "odom_topic",
               .type = T::kString,
               .default_value = "''",
               .description = "nav_msgs/Odometry topic; empty: odometry from tf odom→base_link"},
              {.name = "tf_topic",
               .type = T::kString,
               .default_value = "/tf",
               .description = "tf2_msgs/TFMessage topic"},
              {.name = "odom_frame",
               .type = T::kString,
               .default_value = "odom",
               .description = "odometry frame"},
              {.name = "base_frame",
               .type = T::kString,
               .default_value = "base_link",
               .description = "robot frame"},
              {.name = "laser_frame",
               .type = T::kString,
               .default_value = "laser",
               .description = "laser frame (mount from tf base→laser)"},
              {.name = "pose",
               .type = T::kChoice,
               .default_value = "odom",
               .choices = {"odom", "map"},
               .description = "robot pose: odometry, or a localizer's map→odom composed with it"},
              {.name = "master_timeout_s",
               .type = T::kNumber,
               .unit = "s",
               .default_value = "10",
               .min = 0,
               .description = "wait this long for the master when the run starts"},
              {.name = "first_message_s",
               .type = T::kNumber,
               .unit = "s",
               .default_value = "60",
               .min = 0,
               .description = "wait this long for the first scan"},
              {.name = "idle_s",
               .type = T::kNumber,
               .unit = "s",
               .default_value = "3",
               .min = 0.1,
               .description = "the input has ended after this long without messages"}}};
}

}  // namespace gridfuse::drivers

GRIDFUSE_PLUGIN(gridfuse::drivers::Ros1Driver, gridfuse::drivers::ros1DriverInfo)
