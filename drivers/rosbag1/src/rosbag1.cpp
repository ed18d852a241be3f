#include "rosbag1.hpp"

#include "bag_check.hpp"
#include "ros_conventions.hpp"

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <gridfuse/error.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::drivers {

PluginInfo rosBag1Info() {
  return {.name = "rosbag1",
          .version = "1.0.0",
          .summary =
              "replays ROS 1 bags: sensor_msgs/LaserScan, nav_msgs/Odometry and tf (no ROS master "
              "needed)",
          .params = {
              {.name = "file",
               .type = ParamType::kPath,
               .description = "bag file (relative to the session file)"},
              {.name = "scan_topic",
               .type = ParamType::kString,
               .default_value = "/base_scan",
               .description = "sensor_msgs/LaserScan topic"},
              {.name = "odom_topic",
               .type = ParamType::kString,
               .default_value = "''",
               .description = "nav_msgs/Odometry topic; empty: odometry from tf odom→base_link"},
              {.name = "tf_topic",
               .type = ParamType::kString,
               .default_value = "/tf",
               .description = "tf topic (tf/tfMessage or tf2_msgs/TFMessage)"},
              {.name = "odom_frame",
               .type = ParamType::kString,
               .default_value = "odom",
               .description = "odometry frame"},
              {.name = "base_frame",
               .type = ParamType::kString,
               .default_value = "base_link",
               .description = "robot frame"},
              {.name = "laser_frame",
               .type = ParamType::kString,
               .default_value = "laser",
               .description = "laser frame (mount from tf base→laser)"},
              {.name = "pose",
               .type = ParamType::kChoice,
               .default_value = "odom",
               .choices = {"odom", "map"},
               .description =
                   "robot pose: wheel odometry, or map→odom (a localizer's tf) composed with it"}}};
}

void RosReader::need(std::size_t n) const {
  if (static_cast<std::size_t>(end_ - p_) < n) throw DataError("truncated ROS message");
}

using rosconv::planar;
using rosconv::stripFrame;

BagScan decodeLaserScan(const std::uint8_t* data, std::size_t size) {
  RosReader r(data, size);
  std::string frame;
  BagScan s;
  s.t = r.header(frame);
  s.start_angle = r.get<float>();
  (void)r.get<float>();  // angle_max
  s.increment = r.get<float>();
  (void)r.get<float>();  // time_increment
  (void)r.get<float>();  // scan_time
  const float range_min = r.get<float>(), range_max = r.get<float>();
  s.max_range_cm = range_max * 100.0;
  const std::uint32_t n = r.count(sizeof(float));
  s.ranges_cm.resize(n);
  for (std::uint32_t i = 0; i < n; ++i)
    s.ranges_cm[i] = rosconv::rangeCm(r.get<float>(), range_min, s.max_range_cm);
  return s;
}

namespace {

// Header, child frame, then a position/translation and an orientation/rotation quaternion: the
// common prefix of geometry_msgs/TransformStamped and nav_msgs/Odometry.
PlanarTransform readStampedPose(RosReader& r) {
  PlanarTransform t;
  t.t = r.header(t.parent);
  t.parent = stripFrame(t.parent);
  t.child = stripFrame(r.string());
  const double x = r.get<double>(), y = r.get<double>();
  (void)r.get<double>();  // z
  const double qx = r.get<double>(), qy = r.get<double>(), qz = r.get<double>(),
               qw = r.get<double>();
  t.pose = planar(x, y, qx, qy, qz, qw);
  if (!std::isfinite(t.pose.x) || !std::isfinite(t.pose.y) || !std::isfinite(t.pose.yaw) ||
      std::abs(x) > 1e6 || std::abs(y) > 1e6) {
    throw DataError("pose is not finite or beyond 1000 km");
  }
  return t;
}

}  // namespace

std::vector<PlanarTransform> decodeTf(const std::uint8_t* data, std::size_t size) {
  RosReader r(data, size);
  // geometry_msgs/TransformStamped: header (4 + 8 + 4), child frame (4), 7 doubles at least.
  const std::uint32_t n = r.count(4 + 8 + 4 + 4 + 7 * 8);
  std::vector<PlanarTransform> out;
  for (std::uint32_t i = 0; i < n; ++i) out.push_back(readStampedPose(r));
  return out;
}

PlanarTransform decodeOdometry(const std::uint8_t* data, std::size_t size) {
  RosReader r(data, size);
  return readStampedPose(r);  // the covariance and twist that follow are not needed
}

RosBag1Options parseRosBag1Options(const Params& p) {
  RosBag1Options o;
  o.file = p.path("file");
  if (!std::filesystem::exists(o.file))
    p.fail("file", "bag file " + p.text("file") + " not found; " + p.pathSearchNote());
  o.scan_topic = p.text("scan_topic");
  o.odom_topic = p.text("odom_topic");
  o.tf_topic = p.text("tf_topic");
  o.odom_frame = p.text("odom_frame");
  o.base_frame = p.text("base_frame");
  o.laser_frame = p.text("laser_frame");
  o.use_map = p.text("pose") == "map";
  return o;
}

void RosBag1Driver::load(RosBag1Options options) {
  options_ = std::move(options);
  const std::filesystem::path& file = options_.file;
  const std::string &scan_topic = options_.scan_topic, &odom_topic = options_.odom_topic,
                    &tf_topic = options_.tf_topic;
  const std::string &odom_frame = options_.odom_frame, &base = options_.base_frame,
                    &laser = options_.laser_frame;
  bool have_mount = false;
  checkBagStructure(file);  // librosbag trusts what it reads
  try {
    rosbag::Bag bag(file.string(), rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::vector<std::uint8_t> buf;
    for (const rosbag::MessageInstance& m : view) {
      buf.resize(m.size());
      ros::serialization::OStream os(buf.data(), static_cast<std::uint32_t>(buf.size()));
      m.write(os);
      const std::string& topic = m.getTopic();
      try {
        if (topic == scan_topic) {
          scans_.push_back(decodeLaserScan(buf.data(), buf.size()));
        } else if (!odom_topic.empty() && topic == odom_topic) {
          const PlanarTransform o = decodeOdometry(buf.data(), buf.size());
          odom_.push_back({o.t, o.pose});
        } else if (topic == tf_topic) {
          for (const PlanarTransform& t : decodeTf(buf.data(), buf.size())) {
            if (odom_topic.empty() && t.parent == odom_frame && t.child == base)
              odom_.push_back({t.t, t.pose});
            if (t.parent == "map" && t.child == odom_frame) map_odom_.push_back({t.t, t.pose});
            if (!have_mount && t.parent == base && t.child == laser) {
              mount_ = t.pose;
              have_mount = true;
            }
          }
        } else {
          ++ignored_;
        }
      } catch (const DataError& e) {
        if (context().strict)
          throw DataError(file.string() + ": message on " + topic + ": " + e.what());
        ++skipped_;
      }
    }
  } catch (const rosbag::BagException& e) {
    throw DriverError(file.string() + ": cannot read bag: " + e.what());
  }
  if (scans_.empty())
    throw ParamError("scan_topic", "no messages on '" + scan_topic + "' in " + file.string());
  if (odom_.empty()) {
    throw ParamError(odom_topic.empty() ? "odom_frame" : "odom_topic",
                     "no odometry found in " + file.string());
  }
  if (options_.use_map && map_odom_.empty())
    throw ParamError("pose", "pose: map needs map→" + odom_frame + " transforms; the bag has none");
  auto by_t = [](const auto& a, const auto& b) { return a.t < b.t; };
  std::stable_sort(scans_.begin(), scans_.end(), by_t);
  std::stable_sort(odom_.begin(), odom_.end(), by_t);
  std::stable_sort(map_odom_.begin(), map_odom_.end(), by_t);
  t0_ = scans_.front().t;
}

std::optional<double> RosBag1Driver::nextTime() const {
  if (next_ >= scans_.size()) return std::nullopt;
  return scans_[next_].t - t0_;
}

Pose2D RosBag1Driver::robotPose(const BagScan& s) const {
  const Pose2D robot = rosconv::poseAt(odom_, s.t, true);
  return options_.use_map ? rosconv::poseAt(map_odom_, s.t, false).compose(robot) : robot;
}

std::vector<Pose2D> RosBag1Driver::plannedPoses() const {
  std::vector<Pose2D> poses;
  poses.reserve(scans_.size());
  for (const BagScan& s : scans_) poses.push_back(robotPose(s));
  return poses;
}

void RosBag1Driver::step(DriverOutput& out) {
  const BagScan& s = scans_[next_++];
  Pose2D robot = robotPose(s);
  robot.stamp = s.t - t0_;
  RangeScan scan;
  scan.pose = robot;
  scan.mount = mount_;
  scan.start_angle = s.start_angle;
  scan.increment = s.increment;
  scan.max_range_cm = s.max_range_cm;
  scan.ranges_cm = s.ranges_cm;
  out.publish("pose", robot);
  out.publish("laser", std::move(scan));
  ++published_;
}

}  // namespace gridfuse::drivers

GRIDFUSE_PLUGIN(gridfuse::drivers::RosBag1Driver, gridfuse::drivers::rosBag1Info)
