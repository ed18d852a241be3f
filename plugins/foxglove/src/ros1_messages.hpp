#pragma once

// ROS 1 wire format of the messages the live view publishes: `nav_msgs/OccupancyGrid` and
// `tf2_msgs/TFMessage`, written by hand (no ROS headers), with the message definitions a
// ROS 1 consumer needs to decode them (the text rosbag and Foxglove call the schema).

#include <cstdint>
#include <string>
#include <vector>

#include <gridfuse/grid/pose.hpp>
#include <gridfuse/plugin/sink.hpp>

namespace gridfuse::plugins::ros1 {

/// ROS time: whole seconds and nanoseconds.
struct Time {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
};

/// A time in seconds as ROS time (negative and non-finite times become 0).
[[nodiscard]] Time toTime(double seconds);

/// A `nav_msgs/OccupancyGrid` as its fields.
struct OccupancyGrid {
  std::uint32_t seq = 0;
  Time stamp;
  std::string frame_id = "map";
  float resolution_m = 0.05f;                 ///< [m/cell]
  std::uint32_t width = 0;                    ///< cells along the map's x axis
  std::uint32_t height = 0;                   ///< cells along the map's y axis
  double origin_x_m = 0.0, origin_y_m = 0.0;  ///< corner of cell (0, 0) in the map frame [m]
  std::vector<std::int8_t> data;              ///< row-major with x fastest: −1 unknown, 0…100
};

/// The occupancy of a sink's map in ROS's layout: x (our rows) fastest, y (our columns) slowest;
/// −1 where nothing was observed, else P(occupied) in percent when the map has a probability
/// layer, 100 / 0 for occupied / free decisions without one.
[[nodiscard]] OccupancyGrid occupancyGrid(const SinkMap& map, Time stamp, std::uint32_t seq,
                                          const std::string& frame_id);

/// The serialised message (what a ROS 1 subscriber receives after the length prefix).
[[nodiscard]] std::string serialize(const OccupancyGrid& grid);

/// A `tf2_msgs/TFMessage` with one transform `parent` → `child` at the robot's pose
/// [cm, rad], serialised.
[[nodiscard]] std::string serializeTransform(const Pose2D& pose, Time stamp, std::uint32_t seq,
                                             const std::string& parent, const std::string& child);

/// The full ROS 1 message definitions (with every nested type) of the two messages.
[[nodiscard]] const std::string& occupancyGridDefinition();
[[nodiscard]] const std::string& tfMessageDefinition();

}  // namespace gridfuse::plugins::ros1
