// Boost 1.74's asio needs <utility> before its headers under C++20.
#include <utility>

#include "server.hpp"

#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>

namespace gridfuse::plugins::foxglove {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";

namespace {

class Connection;

}  // namespace

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  Impl(std::string n, std::vector<Channel> ch, std::size_t q)
      : name(std::move(n)), channels(std::move(ch)), client_queue(q) {}

  asio::io_context ioc{1};
  /// Keeps `ioc.run()` going while no operation is pending (between clients, while closing).
  asio::executor_work_guard<asio::io_context::executor_type> work = asio::make_work_guard(ioc);
  tcp::acceptor acceptor{ioc};
  std::string name;
  std::vector<Channel> channels;
  std::size_t client_queue;
  std::thread thread;

  // Owned by the io thread.
  std::set<std::shared_ptr<Connection>> connections;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::shared_ptr<const std::string>>> latest;
  bool closing = false;

  // Read from any thread.
  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::map<std::uint32_t, int> subscribers;  ///< per channel id
  int subscriptions = 0;
  bool stopped = false;
  ServerStats stats;

  void accept();
  void subscribe(std::uint32_t channel, int delta) {
    {
      const std::lock_guard lock(mutex);
      subscribers[channel] += delta;
      subscriptions += delta;
    }
    changed.notify_all();
  }
  void count(std::uint64_t ServerStats::*field) {
    const std::lock_guard lock(mutex);
    ++(stats.*field);
  }
};

namespace {

// A binary message-data frame: opcode 1, subscription id, timestamp, payload (little-endian).
std::shared_ptr<const std::string> messageFrame(std::uint32_t subscription,
                                                std::uint64_t timestamp_ns,
                                                const std::string& payload) {
  auto out = std::make_shared<std::string>();
  out->resize(1 + 4 + 8);
  (*out)[0] = 1;
  std::memcpy(out->data() + 1, &subscription, 4);
  std::memcpy(out->data() + 5, &timestamp_ns, 8);
  *out += payload;
  return out;
}

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<Server::Impl> server)
      : ws_(std::move(socket)), greeting_(ws_.get_executor()), server_(std::move(server)) {}

  void run() {
    http::async_read(
        ws_.next_layer(), buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRequest(ec); });
  }

  // A message on `channel` (io thread).
  void deliver(std::uint32_t channel, std::uint64_t timestamp_ns,
               const std::shared_ptr<const std::string>& payload) {
    for (const auto& [sub, ch] : subscriptions_) {
      if (ch == channel) send(messageFrame(sub, timestamp_ns, *payload), true);
    }
  }

  void close() {
    if (!open_) {  // still in the HTTP request: nothing to hand-shake with
      beast::get_lowest_layer(ws_).socket().close(ignored_);
      return;
    }
    if (closing_) return;
    closing_ = true;
    greeting_.cancel();
    ws_.async_close(websocket::close_code::normal,
                    [self = shared_from_this()](beast::error_code) {});
  }

  // Ends the connection without a handshake (the client did not answer the close frame in time).
  void abort() {
    greeting_.cancel();
    beast::get_lowest_layer(ws_).close();
    forget();
    queue_.clear();
  }

  void forget() {
    for (const auto& [sub, ch] : subscriptions_) server_->subscribe(ch, -1);
    subscriptions_.clear();
    open_ = false;
  }

 private:
  void onRequest(beast::error_code ec) {
    if (ec) return drop();
    std::string offered(request_[http::field::sec_websocket_protocol]);
    const bool has_protocol = offered.find(kSubprotocol) != std::string::npos;
    if (!websocket::is_upgrade(request_) || !has_protocol) {
      server_->count(&ServerStats::rejected_requests);
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request,
                                                                     request_.version());
      res->set(http::field::content_type, "text/plain");
      res->body() = std::string("this is a Foxglove WebSocket server: connect with the ") +
                    kSubprotocol + " subprotocol (Foxglove: Open connection, Foxglove WebSocket)\n";
      res->prepare_payload();
      res->keep_alive(false);
      http::async_write(
          ws_.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
            self->ws_.next_layer().socket().shutdown(tcp::socket::shutdown_both, self->ignored_);
            self->drop();
          });
      return;
    }
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& r) {
      r.set(http::field::sec_websocket_protocol, kSubprotocol);
      r.set(http::field::server, "gridfuse");
    }));
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code e) { self->onAccept(e); });
  }

  void onAccept(beast::error_code ec) {
    if (ec) return drop();
    open_ = true;
    server_->count(&ServerStats::clients);
    read();
    // The first messages wait a moment: clients that attach their handlers only once the
    // connection is open (Foxglove's own mcap-record does) would miss messages arriving in the
    // same packet as the handshake.
    greeting_.expires_after(std::chrono::milliseconds(100));
    greeting_.async_wait([self = shared_from_this()](beast::error_code e) {
      if (!e) self->greet();
    });
  }

  void greet() {
    if (!open_) return;
    Json info = {{"op", "serverInfo"},
                 {"name", server_->name},
                 {"capabilities", Json::array()},
                 {"supportedEncodings", Json::array()},
                 {"metadata", Json::object()}};
    send(std::make_shared<const std::string>(info.dump()), false);
    Json channels = Json::array();
    for (const Channel& c : server_->channels) {
      channels.push_back({{"id", c.id},
                          {"topic", c.topic},
                          {"encoding", c.encoding},
                          {"schemaName", c.schema_name},
                          {"schema", c.schema},
                          {"schemaEncoding", c.schema_encoding}});
    }
    send(std::make_shared<const std::string>(
             Json{{"op", "advertise"}, {"channels", channels}}.dump()),
         false);
    if (server_->closing) close();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->onRead(ec);
    });
  }

  void onRead(beast::error_code ec) {
    if (ec) return drop();
    if (ws_.got_text()) handle(beast::buffers_to_string(buffer_.data()));
    buffer_.consume(buffer_.size());
    read();
  }

  void status(int level, const std::string& message) {
    send(std::make_shared<const std::string>(
             Json{{"op", "status"}, {"level", level}, {"message", message}}.dump()),
         false);
  }

  // A client's JSON request; what this server does not offer is answered with a warning.
  void handle(const std::string& text) {
    const Json j = Json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
      return status(2, "expected a JSON object with an 'op'");
    }
    const std::string op = j["op"];
    if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
      for (const Json& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
            !s["id"].is_number_unsigned() || !s["channelId"].is_number_unsigned()) {
          status(2, "subscribe: expected {id, channelId}");
          continue;
        }
        const auto sub = s["id"].get<std::uint32_t>();
        const auto ch = s["channelId"].get<std::uint32_t>();
        bool known = false;
        for (const Channel& c : server_->channels) known = known || c.id == ch;
        if (!known) {
          status(1, "subscribe: no channel " + std::to_string(ch));
          continue;
        }
        if (subscriptions_.count(sub)) {
          status(1, "subscribe: subscription " + std::to_string(sub) + " exists");
          continue;
        }
        subscriptions_[sub] = ch;
        server_->subscribe(ch, +1);
        const auto latest = server_->latest.find(ch);
        if (latest != server_->latest.end())
          send(messageFrame(sub, latest->second.first, *latest->second.second), true);
      }
    } else if (op == "unsubscribe" && j.contains("subscriptionIds") &&
               j["subscriptionIds"].is_array()) {
      for (const Json& s : j["subscriptionIds"]) {
        if (!s.is_number_unsigned()) continue;
        const auto it = subscriptions_.find(s.get<std::uint32_t>());
        if (it == subscriptions_.end()) continue;
        server_->subscribe(it->second, -1);
        subscriptions_.erase(it);
      }
    } else {
      status(1, "'" + op + "' is not supported by this server");
    }
  }

  void send(std::shared_ptr<const std::string> data, bool binary) {
    if (!open_) return;
    if (binary) {
      if (queue_.size() >= server_->client_queue) {
        server_->count(&ServerStats::dropped);
        return;
      }
      server_->count(&ServerStats::messages);
    }
    queue_.push_back({std::move(data), binary});
    if (queue_.size() == 1) write();
  }

  void write() {
    ws_.binary(queue_.front().binary);
    ws_.async_write(asio::buffer(*queue_.front().data),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      if (ec) return self->drop();
                      self->queue_.pop_front();
                      if (!self->queue_.empty()) self->write();
                    });
  }

  void drop() {
    forget();
    queue_.clear();
    server_->connections.erase(shared_from_this());
    server_->changed.notify_all();
  }

  struct Outgoing {
    std::shared_ptr<const std::string> data;
    bool binary = false;
  };
  websocket::stream<beast::tcp_stream> ws_;
  asio::steady_timer greeting_;
  std::shared_ptr<Server::Impl> server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  std::deque<Outgoing> queue_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  ///< subscription id → channel id
  bool open_ = false, closing_ = false;
  beast::error_code ignored_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (self->closing) return;
    if (!ec) {
      auto c = std::make_shared<Connection>(std::move(socket), self);
      self->connections.insert(c);
      c->run();
    }
    self->accept();
  });
}

Server::Server(const std::string& host, std::uint16_t port, std::string name,
               std::vector<Channel> channels, std::size_t client_queue)
    : impl_(std::make_shared<Impl>(std::move(name), std::move(channels), client_queue)) {
  beast::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("'" + host + "' is not an IP address");
  const tcp::endpoint endpoint(address, port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                             ec.message());
  }
  impl_->accept();
  impl_->thread = std::thread([impl = impl_] { impl->ioc.run(); });
}

Server::~Server() { close(std::chrono::seconds(1)); }

std::uint16_t Server::port() const { return impl_->acceptor.local_endpoint().port(); }

bool Server::subscribed() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->subscriptions > 0;
}

bool Server::waitForSubscriber(std::chrono::duration<double> timeout) const {
  std::unique_lock lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [&] { return impl_->subscriptions > 0; });
}

void Server::publish(
    std::uint64_t timestamp_ns,
    const std::function<std::shared_ptr<const std::string>(std::uint32_t)>& payload) {
  {
    const std::lock_guard lock(impl_->mutex);
    if (impl_->stopped) return;
  }
  // Every channel is encoded, subscribed or not, so that a client subscribing later gets the
  // latest message at once (what ROS calls latched topics).
  std::vector<std::pair<std::uint32_t, std::shared_ptr<const std::string>>> messages;
  for (const Channel& c : impl_->channels) {
    auto p = payload(c.id);
    if (p) messages.emplace_back(c.id, std::move(p));
  }
  asio::post(impl_->ioc, [impl = impl_, timestamp_ns, messages = std::move(messages)] {
    for (const auto& [ch, p] : messages) {
      impl->latest[ch] = {timestamp_ns, p};
      for (const auto& c : impl->connections) c->deliver(ch, timestamp_ns, p);
    }
  });
}

void Server::close(std::chrono::duration<double> timeout) {
  {
    const std::lock_guard lock(impl_->mutex);
    if (impl_->stopped) return;
    impl_->stopped = true;
  }
  asio::post(impl_->ioc, [impl = impl_] {
    impl->closing = true;
    beast::error_code ec;
    impl->acceptor.close(ec);
    for (const auto& c : std::set(impl->connections)) c->close();
  });
  // The clients answer the close frame and the connections end; then the loop stops.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::promise<bool> empty;
    auto done = empty.get_future();
    asio::post(impl_->ioc, [&] { empty.set_value(impl_->connections.empty()); });
    if (done.wait_for(timeout) != std::future_status::ready || done.get()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Clients that did not answer in time are cut off. Every pending operation then completes, the
  // handlers (which hold their connections, and these the server) are released, and the loop
  // ends on its own once the work guard is gone.
  asio::post(impl_->ioc, [impl = impl_] {
    for (const auto& c : std::set(impl->connections)) c->abort();
    impl->work.reset();
  });
  const auto cut = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!impl_->ioc.stopped() && std::chrono::steady_clock::now() < cut)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  impl_->ioc.stop();  // a handler that still did not finish
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->connections.clear();
}

ServerStats Server::stats() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

}  // namespace gridfuse::plugins::foxglove
