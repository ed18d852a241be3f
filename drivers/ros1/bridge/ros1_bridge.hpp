#pragma once

// A plain interface to roscpp. ROS 1's generated message headers do not compile under C++20, so
// everything that includes them is in ros1_bridge.cpp, compiled as C++17; the plugins (C++20)
// see only the types below.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gridfuse::ros1bridge {

/// sensor_msgs/LaserScan, the fields a range scan needs.
struct Scan {
  double t = 0;  ///< header stamp [s]
  float angle_min = 0, angle_increment = 0, range_min = 0, range_max = 0;
  std::vector<float> ranges;  ///< [m]
};

/// A stamped pose: one transform of a tf message, or the pose of a nav_msgs/Odometry.
struct Stamped {
  double t = 0;                                         ///< header stamp [s]
  std::string parent, child;                            ///< frames without a leading '/'
  double x = 0, y = 0, qx = 0, qy = 0, qz = 0, qw = 1;  ///< [m]
};

/// nav_msgs/OccupancyGrid.
struct OccupancyGrid {
  double t = 0;
  std::uint32_t seq = 0;
  std::string frame_id = "map";
  float resolution = 0.05f;  ///< [m/cell]
  std::uint32_t width = 0, height = 0;
  double origin_x = 0, origin_y = 0;  ///< [m]
  std::vector<std::int8_t> data;      ///< x fastest; −1 unknown, 0…100
};

/// The process's ROS 1 node (ROS allows one per process), started on first use and shut down
/// when the last handle is gone. Callbacks run on a spinner thread of the node's.
class Node {
 public:
  /// Connects to the master of ROS_MASTER_URI as node `name`.
  /// @throws std::runtime_error if the master cannot be reached within `timeout_s`.
  static std::shared_ptr<Node> connect(const std::string& name, double timeout_s);
  virtual ~Node();

  /// Subscriptions live as long as the returned handle.
  [[nodiscard]] virtual std::shared_ptr<void> onScan(const std::string& topic,
                                                     std::function<void(Scan)> f) = 0;
  [[nodiscard]] virtual std::shared_ptr<void> onOdometry(const std::string& topic,
                                                         std::function<void(Stamped)> f) = 0;
  [[nodiscard]] virtual std::shared_ptr<void> onTf(const std::string& topic,
                                                   std::function<void(std::vector<Stamped>)> f) = 0;
  /// A latched publisher of maps on `topic`.
  [[nodiscard]] virtual std::function<void(const OccupancyGrid&)> advertiseMap(
      const std::string& topic) = 0;
  /// Subscribers connected to `topic`'s publisher (0 if not advertised).
  [[nodiscard]] virtual int subscribers(const std::string& topic) const = 0;
  /// The master's URI (for messages).
  [[nodiscard]] virtual std::string masterUri() const = 0;
};

}  // namespace gridfuse::ros1bridge
