// roscpp behind the plain interface of ros1_bridge.hpp. Compiled as C++17 (see there).

#include "ros1_bridge.hpp"

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace gridfuse::ros1bridge {

namespace {

std::string strip(const std::string& s) { return !s.empty() && s.front() == '/' ? s.substr(1) : s; }

Stamped fromPose(double t, const std::string& parent, const std::string& child, double x, double y,
                 const geometry_msgs::Quaternion& q) {
  return {t, strip(parent), strip(child), x, y, q.x, q.y, q.z, q.w};
}

class RosNode final : public Node {
 public:
  // A callback queue of its own: the driver's and the sink's copies of this bridge (one per plugin
  // library) each spin their own, so neither steals the other's callbacks.
  RosNode() : spinner_(1, &queue_) {
    nh_.setCallbackQueue(&queue_);
    spinner_.start();
  }
  ~RosNode() override {
    spinner_.stop();
    publishers_.clear();
  }

  std::shared_ptr<void> onScan(const std::string& topic, std::function<void(Scan)> f) override {
    auto sub = std::make_shared<ros::Subscriber>(nh_.subscribe<sensor_msgs::LaserScan>(
        topic, 100000,
        [f = std::move(f)](const sensor_msgs::LaserScan::ConstPtr& m) {
          Scan s;
          s.t = m->header.stamp.toSec();
          s.angle_min = m->angle_min;
          s.angle_increment = m->angle_increment;
          s.range_min = m->range_min;
          s.range_max = m->range_max;
          s.ranges = m->ranges;
          f(std::move(s));
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    return sub;
  }

  std::shared_ptr<void> onOdometry(const std::string& topic,
                                   std::function<void(Stamped)> f) override {
    auto sub = std::make_shared<ros::Subscriber>(nh_.subscribe<nav_msgs::Odometry>(
        topic, 100000,
        [f = std::move(f)](const nav_msgs::Odometry::ConstPtr& m) {
          const auto& p = m->pose.pose;
          f(fromPose(m->header.stamp.toSec(), m->header.frame_id, m->child_frame_id, p.position.x,
                     p.position.y, p.orientation));
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    return sub;
  }

  std::shared_ptr<void> onTf(const std::string& topic,
                             std::function<void(std::vector<Stamped>)> f) override {
    auto sub = std::make_shared<ros::Subscriber>(nh_.subscribe<tf2_msgs::TFMessage>(
        topic, 100000,
        [f = std::move(f)](const tf2_msgs::TFMessage::ConstPtr& m) {
          std::vector<Stamped> out;
          for (const auto& t : m->transforms) {
            out.push_back(fromPose(t.header.stamp.toSec(), t.header.frame_id, t.child_frame_id,
                                   t.transform.translation.x, t.transform.translation.y,
                                   t.transform.rotation));
          }
          f(std::move(out));
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    return sub;
  }

  std::function<void(const OccupancyGrid&)> advertiseMap(const std::string& topic) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ros::Publisher pub = nh_.advertise<nav_msgs::OccupancyGrid>(topic, 4, /*latch=*/true);
    publishers_[topic] = pub;
    return [pub](const OccupancyGrid& g) mutable {
      nav_msgs::OccupancyGrid m;
      m.header.seq = g.seq;
      m.header.stamp = ros::Time(g.t);
      m.header.frame_id = g.frame_id;
      m.info.map_load_time = m.header.stamp;
      m.info.resolution = g.resolution;
      m.info.width = g.width;
      m.info.height = g.height;
      m.info.origin.position.x = g.origin_x;
      m.info.origin.position.y = g.origin_y;
      m.info.origin.orientation.w = 1.0;
      m.data = g.data;
      pub.publish(m);
    };
  }

  int subscribers(const std::string& topic) const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = publishers_.find(topic);
    return it == publishers_.end() ? 0 : static_cast<int>(it->second.getNumSubscribers());
  }

  std::string masterUri() const override { return ros::master::getURI(); }

 private:
  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_;
  mutable std::mutex mutex_;
  std::map<std::string, ros::Publisher> publishers_;
};

}  // namespace

Node::~Node() = default;

std::shared_ptr<Node> Node::connect(const std::string& name, double timeout_s) {
  // ROS allows one node per process: the driver and the sink of a session share it (each plugin
  // library has its own copy of this function, so they share only ROS's own state).
  static std::mutex mutex;
  static std::weak_ptr<Node> shared;
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto n = shared.lock()) return n;
  if (!ros::isInitialized()) {
    int argc = 0;
    ros::init(argc, nullptr, name,
              ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  }
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > deadline) {
      throw std::runtime_error("no ROS master at " + ros::master::getURI() +
                               " (ROS_MASTER_URI) within " + std::to_string(timeout_s) +
                               " s; start one with 'roscore' or 'rosmaster --core'");
    }
    ros::WallDuration(0.1).sleep();
  }
  auto n = std::make_shared<RosNode>();
  shared = n;
  return n;
}

}  // namespace gridfuse::ros1bridge
