#include "ros1_messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <gridfuse/io/map_server.hpp>

namespace gridfuse::plugins::ros1 {

namespace {

// Little-endian appends (ROS 1 serialises every field in the host's order, which is x86's).
class Writer {
 public:
  template <typename T>
  void put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void put(Time t) {
    put(t.sec);
    put(t.nsec);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  void header(std::uint32_t seq, Time stamp, const std::string& frame_id) {
    put(seq);
    put(stamp);
    put(frame_id);
  }
  void reserve(std::size_t n) { out_.reserve(n); }
  [[nodiscard]] std::string take() { return std::move(out_); }
  std::string out_;
};

const char* const kSeparator =
    "================================================================================\n";

std::string section(const char* type, const char* fields) {
  return std::string(kSeparator) + "MSG: " + type + "\n" + fields;
}

const char* const kHeader = "uint32 seq\ntime stamp\nstring frame_id\n";
const char* const kQuaternion = "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
const char* const kXyz = "float64 x\nfloat64 y\nfloat64 z\n";

}  // namespace

Time toTime(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return {};
  const double whole = std::floor(seconds);
  auto nsec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::uint32_t>(std::min(whole, 4294967295.0));
  if (nsec >= 1000000000u) {
    nsec -= 1000000000u;
    ++sec;
  }
  return {sec, nsec};
}

OccupancyGrid occupancyGrid(const SinkMap& map, Time stamp, std::uint32_t seq,
                            const std::string& frame_id) {
  const GridGeometry& g = map.decision.geometry();
  OccupancyGrid o;
  o.seq = seq;
  o.stamp = stamp;
  o.frame_id = frame_id;
  o.resolution_m = static_cast<float>(g.cellCm() / 100.0);
  o.width = static_cast<std::uint32_t>(g.rows());
  o.height = static_cast<std::uint32_t>(g.cols());
  o.origin_x_m = g.origin().x() / 100.0;
  o.origin_y_m = g.origin().y() / 100.0;
  o.data = occupancyData(map.decision, map.probability ? &*map.probability : nullptr);
  return o;
}

std::string serialize(const OccupancyGrid& m) {
  Writer w;
  w.reserve(m.data.size() + 128 + m.frame_id.size());
  w.header(m.seq, m.stamp, m.frame_id);
  w.put(m.stamp);  // map_load_time: when this version of the map was made
  w.put(m.resolution_m);
  w.put(m.width);
  w.put(m.height);
  w.put(m.origin_x_m);
  w.put(m.origin_y_m);
  w.put(0.0);  // origin z
  w.put(0.0);  // orientation x, y, z, w: identity
  w.put(0.0);
  w.put(0.0);
  w.put(1.0);
  w.put(static_cast<std::uint32_t>(m.data.size()));
  w.out_.append(reinterpret_cast<const char*>(m.data.data()), m.data.size());
  return w.take();
}

std::string serializeTransform(const Pose2D& pose, Time stamp, std::uint32_t seq,
                               const std::string& parent, const std::string& child) {
  Writer w;
  w.put(std::uint32_t{1});  // one transform
  w.header(seq, stamp, parent);
  w.put(child);
  w.put(pose.x / 100.0);
  w.put(pose.y / 100.0);
  w.put(0.0);
  w.put(0.0);  // rotation about z by yaw
  w.put(0.0);
  w.put(std::sin(pose.yaw / 2.0));
  w.put(std::cos(pose.yaw / 2.0));
  return w.take();
}

const std::string& occupancyGridDefinition() {
  static const std::string text =
      std::string("std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n") +
      section("std_msgs/Header", kHeader) +
      section("nav_msgs/MapMetaData",
              "time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
              "geometry_msgs/Pose origin\n") +
      section("geometry_msgs/Pose",
              "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n") +
      section("geometry_msgs/Point", kXyz) + section("geometry_msgs/Quaternion", kQuaternion);
  return text;
}

const std::string& tfMessageDefinition() {
  static const std::string text =
      std::string("geometry_msgs/TransformStamped[] transforms\n") +
      section(
          "geometry_msgs/TransformStamped",
          "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n") +
      section("std_msgs/Header", kHeader) +
      section("geometry_msgs/Transform",
              "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n") +
      section("geometry_msgs/Vector3", kXyz) + section("geometry_msgs/Quaternion", kQuaternion);
  return text;
}

}  // namespace gridfuse::plugins::ros1
