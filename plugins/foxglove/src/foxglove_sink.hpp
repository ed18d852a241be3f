#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <gridfuse/plugin/rate_limit.hpp>
#include <gridfuse/plugin/sink.hpp>

#include "server.hpp"

namespace gridfuse::plugins {

/// The `foxglove` sink's parameters.
struct FoxgloveOptions {
  std::string host = "127.0.0.1";
  int port = 8765;            ///< 0: any free port (printed when the server starts)
  double max_rate_hz = 10.0;  ///< frames sent per wall-clock second at most; 0: every cycle
  double wait_for_client_s = 0.0;
  double linger_s = 0.0;
  std::string map_frame = "map";
  std::string robot_frame = "base_link";
  int client_queue = 64;  ///< messages queued per client before new ones are dropped
};

/// The channels the live view advertises for a session: `/gridfuse/<fusion>/map` per fusion
/// instance, `/gridfuse/ls/<sensor>/map` per logical sensor (both `nav_msgs/OccupancyGrid`,
/// ROS 1 encoding), `/tf` (`tf2_msgs/TFMessage`, map → robot) and `/gridfuse/measures` (JSON).
[[nodiscard]] std::vector<foxglove::Channel> liveChannels(const PluginContext& context);

/// The JSON message of `/gridfuse/measures` for one frame: cycle, time and per fusion instance
/// and logical sensor the Type I rates, UM, Type II and the weight used (null when none).
[[nodiscard]] std::string measuresMessage(const SinkFrame& frame);

/// A live view of a session for Foxglove (or any client of the Foxglove WebSocket protocol).
class FoxgloveSink final : public Sink {
 public:
  FoxgloveSink() = default;
  FoxgloveSink(PluginContext context, FoxgloveOptions options)
      : Sink(std::move(context)), options_(std::move(options)), rate_(options_.max_rate_hz) {}
  ~FoxgloveSink() override;

  void start() override;
  [[nodiscard]] bool wants(int cycle, double time_s) const override;
  /// While a client is subscribed, or when the server lingers for clients to come.
  [[nodiscard]] bool wantsFinal() const override;
  void consume(const SinkFrame& frame) override;
  void finish(const SinkSummary& summary) override;
  void stop() override;
  [[nodiscard]] std::vector<std::pair<std::string, std::uint64_t>> counters() const override;

  /// The port the server listens on (after `start()`).
  [[nodiscard]] std::uint16_t port() const { return server_ ? server_->port() : 0; }

 protected:
  void onConfigure(const Params& params) override;

 private:
  FoxgloveOptions options_;
  std::unique_ptr<foxglove::Server> server_;
  std::uint32_t seq_ = 0;
  bool finished_ = false;
  RateLimit rate_;
};

PluginInfo foxgloveInfo();

}  // namespace gridfuse::plugins
