#pragma once

// A server of the Foxglove WebSocket protocol (subprotocol `foxglove.websocket.v1`): it advertises
// a fixed set of channels, lets clients subscribe to them and sends each subscriber the
// messages published on its channels. Boost.Beast on one thread of its own.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gridfuse::plugins::foxglove {

/// One advertised channel.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         ///< message encoding: "ros1", "json"
  std::string schema_name;      ///< e.g. "nav_msgs/OccupancyGrid"
  std::string schema;           ///< the schema text (ROS 1 definition, JSON Schema)
  std::string schema_encoding;  ///< "ros1msg", "jsonschema"
};

/// What the server has done so far.
struct ServerStats {
  std::uint64_t clients = 0;            ///< connections that completed the handshake
  std::uint64_t messages = 0;           ///< message-data frames queued for clients
  std::uint64_t dropped = 0;            ///< frames not sent: the client's queue was full
  std::uint64_t rejected_requests = 0;  ///< connections refused (no WebSocket, wrong subprotocol)
};

class Server {
 public:
  /// Binds `host:port` (port 0: any free port) and starts serving.
  /// @throws std::runtime_error if the address cannot be bound.
  Server(const std::string& host, std::uint16_t port, std::string name,
         std::vector<Channel> channels, std::size_t client_queue);
  ~Server();  ///< `close(1 s)` if not closed
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  /// Whether some client subscribes to some channel (any thread).
  [[nodiscard]] bool subscribed() const;
  /// Waits up to `timeout` until some client subscribes; true if one did.
  bool waitForSubscriber(std::chrono::duration<double> timeout) const;
  /// Sends messages stamped `timestamp_ns` to the subscribers of each channel: `payload(id)` is
  /// asked once per channel and returns the encoded message, or null for none. The latest message
  /// of each channel goes to clients that subscribe later. Any thread.
  void publish(std::uint64_t timestamp_ns,
               const std::function<std::shared_ptr<const std::string>(std::uint32_t)>& payload);
  /// Closes every connection with a close handshake, waits up to `timeout` for the clients to
  /// answer, then stops. Idempotent.
  void close(std::chrono::duration<double> timeout);
  [[nodiscard]] ServerStats stats() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace gridfuse::plugins::foxglove
