#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <gridfuse/plugin/rate_limit.hpp>
#include <gridfuse/plugin/sink.hpp>
#include <map>
#include <memory>
#include <string>

#include "ros1_bridge.hpp"

namespace gridfuse::plugins {

/// The `ros1` sink's parameters.
struct Ros1MapOptions {
  std::string node_name = "gridfuse";
  std::string map_topic = "/map";
  std::string map_fusion;  ///< the fusion instance published on `map_topic`; empty: the first
  std::string topic_prefix = "/gridfuse";
  std::string frame_id = "map";
  double max_rate_hz = 2.0;
  double master_timeout_s = 10.0;
  double linger_s = 0.0;
};

/// A session's maps as latched nav_msgs/OccupancyGrid topics on a ROS 1 master:
/// `<prefix>/<fusion>/map` for every fusion instance and `map_topic` for one of them.
class Ros1MapSink final : public Sink {
 public:
  Ros1MapSink() = default;
  ~Ros1MapSink() override;
  void start() override;
  [[nodiscard]] bool wants(int cycle, double time_s) const override;
  void consume(const SinkFrame& frame) override;
  void finish(const SinkSummary& summary) override;
  void stop() override;
  [[nodiscard]] std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"maps_published", published_}};
  }

 protected:
  void onConfigure(const Params& params) override;

 private:
  Ros1MapOptions options_;
  std::shared_ptr<ros1bridge::Node> node_;
  std::map<std::string, std::function<void(const ros1bridge::OccupancyGrid&)>> publishers_;
  std::uint32_t seq_ = 0;
  std::uint64_t published_ = 0;
  bool finished_ = false;
  RateLimit rate_;
};

PluginInfo ros1MapInfo();

}  // namespace gridfuse::plugins
