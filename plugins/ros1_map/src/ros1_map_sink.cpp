#include "ros1_map_sink.hpp"

#include <algorithm>
#include <cstdio>
#include <gridfuse/io/map_server.hpp>
#include <gridfuse/plugin/api.hpp>
#include <thread>

namespace gridfuse::plugins {

Ros1MapSink::~Ros1MapSink() = default;

void Ros1MapSink::onConfigure(const Params& p) {
  options_.node_name = p.text("node_name");
  options_.map_topic = p.text("map_topic");
  options_.map_fusion = p.text("map_fusion");
  options_.topic_prefix = p.text("topic_prefix");
  options_.frame_id = p.text("frame_id");
  options_.max_rate_hz = p.number("max_rate_hz");
  options_.master_timeout_s = p.number("master_timeout_s");
  options_.linger_s = p.number("linger_s");
  rate_ = RateLimit(options_.max_rate_hz);
  const auto& fusions = context().fusions;
  if (fusions.empty()) p.fail("map_fusion", "the session has no fusion instance to publish");
  if (options_.map_fusion.empty()) options_.map_fusion = fusions.front();
  if (std::find(fusions.begin(), fusions.end(), options_.map_fusion) == fusions.end()) {
    std::string names;
    for (const auto& f : fusions) names += (names.empty() ? "" : ", ") + f;
    p.fail("map_fusion",
           "no fusion instance '" + options_.map_fusion + "'; the session has " + names);
  }
}

void Ros1MapSink::start() {
  node_ = ros1bridge::Node::connect(options_.node_name, options_.master_timeout_s);
  for (const std::string& f : context().fusions)
    publishers_[f] = node_->advertiseMap(options_.topic_prefix + "/" + f + "/map");
  std::fprintf(stderr, "ros1_map sink '%s': maps on %s/<fusion>/map, %s on %s (master %s)\n",
               context().instance.c_str(), options_.topic_prefix.c_str(),
               options_.map_fusion.c_str(), options_.map_topic.c_str(), node_->masterUri().c_str());
  publishers_[""] = node_->advertiseMap(options_.map_topic);
}

bool Ros1MapSink::wants(int /*cycle*/, double /*time_s*/) const { return rate_.take(); }

void Ros1MapSink::consume(const SinkFrame& frame) {
  ++seq_;
  for (const SinkMap& m : frame.maps) {
    if (m.source != SinkMap::Source::kFusion) continue;
    const GridGeometry& g = m.decision.geometry();
    ros1bridge::OccupancyGrid o;
    o.t = frame.time_s;
    o.seq = seq_;
    o.frame_id = options_.frame_id;
    o.resolution = static_cast<float>(g.cellCm() / 100.0);
    o.width = static_cast<std::uint32_t>(g.rows());
    o.height = static_cast<std::uint32_t>(g.cols());
    o.origin_x = g.origin().x() / 100.0;
    o.origin_y = g.origin().y() / 100.0;
    o.data = occupancyData(m.decision, m.probability ? &*m.probability : nullptr);
    publishers_.at(m.name)(o);
    ++published_;
    if (m.name == options_.map_fusion) {
      publishers_.at("")(o);
      ++published_;
    }
  }
}

void Ros1MapSink::finish(const SinkSummary& /*summary*/) { finished_ = true; }

void Ros1MapSink::stop() {
  if (finished_ && options_.linger_s > 0) {
    std::fprintf(stderr, "ros1_map sink '%s': keeping the final maps on the master for %g s\n",
                 context().instance.c_str(), options_.linger_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(options_.linger_s));
  }
  publishers_.clear();
  node_.reset();
}

PluginInfo ros1MapInfo() {
  using T = ParamType;
  return {
      .name = "ros1_map",
      .version = "1.0.0",
      .summary =
          "publishes the fused maps as latched nav_msgs/OccupancyGrid topics on a ROS 1 "
          "master (ROS_MASTER_URI)",
      .params = {
          {.name = "node_name",
           .type = T::kString,
           .default_value = "gridfuse",
           .description = "ROS node name (shared with a ros1 driver of the same session)"},
          {.name = "map_topic",
           .type = T::kString,
           .default_value = "/map",
           .description = "topic of the map_fusion instance's map"},
          {.name = "map_fusion",
           .type = T::kString,
           .default_value = "''",
           .description = "fusion instance published on map_topic; empty: the first"},
          {.name = "topic_prefix",
           .type = T::kString,
           .default_value = "/gridfuse",
           .description = "every fusion instance's map goes to <prefix>/<name>/map"},
          {.name = "frame_id",
           .type = T::kString,
           .default_value = "map",
           .description = "frame of the maps"},
          {.name = "max_rate_hz",
           .type = T::kNumber,
           .unit = "Hz",
           .default_value = "2",
           .min = 0,
           .description = "maps published per wall-clock second at most (0: every "
                          "cycle); the final maps always"},
          {.name = "master_timeout_s",
           .type = T::kNumber,
           .unit = "s",
           .default_value = "10",
           .min = 0,
           .description = "wait this long for the master when the run starts"},
          {.name = "linger_s",
           .type = T::kNumber,
           .unit = "s",
           .default_value = "0",
           .min = 0,
           .description = "after the session's files are written, keep the node (and its latched "
                          "maps) up this long"}}};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::Ros1MapSink, gridfuse::plugins::ros1MapInfo)
