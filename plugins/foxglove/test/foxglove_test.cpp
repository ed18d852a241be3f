// The foxglove sink: ROS 1 wire format by hand, the measures message, and the WebSocket server
// against a Beast client speaking foxglove.websocket.v1 (Foxglove's own client is used by the
// end-to-end test in tests/live).

#include <utility>  // before asio (Boost 1.74 under C++20)

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "foxglove_sink.hpp"
#include "ros1_messages.hpp"
#include "server.hpp"

namespace gridfuse::plugins {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Json = nlohmann::json;

template <typename T>
T readAt(const std::string& s, std::size_t offset) {
  T v;
  std::memcpy(&v, s.data() + offset, sizeof(T));
  return v;
}

SinkMap mapOf(Grid decision, std::optional<WeightGrid> probability = std::nullopt) {
  return {"OR", SinkMap::Source::kFusion, std::move(decision), std::move(probability)};
}

TEST(Ros1Messages, OccupancyGridLayoutIsXFastestWithMetresAndCorner) {
  // 3 rows along x, 2 columns along y, 10 cm cells, corner at (-100, 50) cm.
  Grid g(GridGeometry(3, 2, 10.0, {-100.0, 50.0}));
  g.data() << 2, kFree, kUnknown, 1, kFree, kUnknown;  // (i, j) row-major
  const ros1::OccupancyGrid o = ros1::occupancyGrid(mapOf(g), {7, 8}, 3, "map");
  EXPECT_EQ(o.width, 3u);
  EXPECT_EQ(o.height, 2u);
  EXPECT_FLOAT_EQ(o.resolution_m, 0.1f);
  EXPECT_DOUBLE_EQ(o.origin_x_m, -1.0);
  EXPECT_DOUBLE_EQ(o.origin_y_m, 0.5);
  // data[y * width + x] = cell (x, y): y = 0 is column 0 of rows 0, 1, 2.
  EXPECT_EQ(o.data, (std::vector<std::int8_t>{100, -1, 0, 0, 100, -1}));

  const std::string bytes = ros1::serialize(o);
  // header: seq, stamp, frame_id; info: load time, resolution, width, height, pose; data.
  ASSERT_EQ(bytes.size(), 4 + 8 + 4 + 3 + 8 + 4 + 4 + 4 + 7 * 8 + 4 + 6u);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 0), 3u);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 4), 7u);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 8), 8u);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 12), 3u);
  EXPECT_EQ(bytes.substr(16, 3), "map");
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 19), 7u);  // map_load_time = stamp
  EXPECT_FLOAT_EQ(readAt<float>(bytes, 27), 0.1f);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 31), 3u);
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 35), 2u);
  EXPECT_DOUBLE_EQ(readAt<double>(bytes, 39), -1.0);
  EXPECT_DOUBLE_EQ(readAt<double>(bytes, 47), 0.5);
  EXPECT_DOUBLE_EQ(readAt<double>(bytes, 87), 1.0);  // orientation w
  EXPECT_EQ(readAt<std::uint32_t>(bytes, 95), 6u);
  EXPECT_EQ(static_cast<std::int8_t>(bytes[99]), 100);
  EXPECT_EQ(static_cast<std::int8_t>(bytes[100]), -1);
}

TEST(Ros1Messages, ProbabilityLayerGivesPercentWhereObserved) {
  Grid g(GridGeometry(2, 1, 5.0, {0.0, 0.0}));
  g.data() << 1, kUnknown;
  WeightGrid p(g.geometry(), 0.5f);
  p.data() << 0.736f, 0.9f;
  const ros1::OccupancyGrid o = ros1::occupancyGrid(mapOf(g, p), {}, 0, "map");
  EXPECT_EQ(o.data, (std::vector<std::int8_t>{74, -1}));
}

TEST(Ros1Messages, TransformIsTranslationInMetresAndYawQuaternion) {
  const std::string b =
      ros1::serializeTransform({250.0, -100.0, M_PI / 2}, {1, 2}, 5, "map", "base_link");
  EXPECT_EQ(readAt<std::uint32_t>(b, 0), 1u);  // one transform
  EXPECT_EQ(readAt<std::uint32_t>(b, 4), 5u);
  EXPECT_EQ(b.substr(20, 3), "map");
  EXPECT_EQ(readAt<std::uint32_t>(b, 23), 9u);
  EXPECT_EQ(b.substr(27, 9), "base_link");
  EXPECT_DOUBLE_EQ(readAt<double>(b, 36), 2.5);
  EXPECT_DOUBLE_EQ(readAt<double>(b, 44), -1.0);
  EXPECT_NEAR(readAt<double>(b, 76), std::sqrt(0.5), 1e-12);  // z
  EXPECT_NEAR(readAt<double>(b, 84), std::sqrt(0.5), 1e-12);  // w
  EXPECT_EQ(b.size(), 92u);
}

TEST(Ros1Messages, TimeSplitsSecondsAndNanoseconds) {
  EXPECT_EQ(ros1::toTime(12.25).sec, 12u);
  EXPECT_EQ(ros1::toTime(12.25).nsec, 250000000u);
  EXPECT_EQ(ros1::toTime(-3).sec, 0u);
  EXPECT_EQ(ros1::toTime(std::nan("")).nsec, 0u);
}

TEST(Ros1Messages, DefinitionsNameEveryNestedType) {
  const std::string& d = ros1::occupancyGridDefinition();
  for (const char* t :
       {"MSG: std_msgs/Header", "MSG: nav_msgs/MapMetaData", "MSG: geometry_msgs/Pose",
        "MSG: geometry_msgs/Point", "MSG: geometry_msgs/Quaternion"})
    EXPECT_NE(d.find(t), std::string::npos) << t;
  EXPECT_EQ(d.rfind("std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n", 0), 0u);
  EXPECT_NE(ros1::tfMessageDefinition().find("MSG: geometry_msgs/TransformStamped"),
            std::string::npos);
}

TEST(FoxgloveSink, MeasuresMessageNestsFusionThenSensorAndNullsMissingWeights) {
  SinkFrame f;
  f.cycle = 4;
  f.time_s = 1.5;
  f.measures.push_back({"AdpWA1", "US1", {0.5, 0.75, 0.25, 0.0}, 0.2, 0.6});
  f.measures.push_back({"OR", "US1", {1, 1, 0, 0}, 0.0, std::nan("")});
  const Json j = Json::parse(measuresMessage(f));
  EXPECT_EQ(j["cycle"], 4);
  EXPECT_DOUBLE_EQ(j["fusion"]["AdpWA1"]["US1"]["um"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["fusion"]["AdpWA1"]["US1"]["weight"].get<double>(), 0.6);
  EXPECT_TRUE(j["fusion"]["OR"]["US1"]["weight"].is_null());
}

TEST(FoxgloveSink, ChannelsFollowTheSession) {
  PluginContext c;
  c.fusions = {"OR", "LogOdds"};
  c.sensors = {"L1"};
  const auto ch = liveChannels(c);
  ASSERT_EQ(ch.size(), 5u);
  EXPECT_EQ(ch[0].topic, "/gridfuse/OR/map");
  EXPECT_EQ(ch[1].topic, "/gridfuse/LogOdds/map");
  EXPECT_EQ(ch[2].topic, "/gridfuse/ls/L1/map");
  EXPECT_EQ(ch[3].topic, "/tf");
  EXPECT_EQ(ch[4].topic, "/gridfuse/measures");
  EXPECT_EQ(ch[4].encoding, "json");
  for (std::size_t k = 0; k < ch.size(); ++k) EXPECT_EQ(ch[k].id, k + 1);
}

// A client of the protocol, blocking, on its own io_context.
class Client {
 public:
  explicit Client(std::uint16_t port, const char* protocol = "foxglove.websocket.v1") : ws_(ioc_) {
    tcp::resolver resolver(ioc_);
    asio::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws_.set_option(websocket::stream_base::decorator([protocol](websocket::request_type& r) {
      r.set(beast::http::field::sec_websocket_protocol, protocol);
    }));
    ws_.handshake(response_, "127.0.0.1", "/");
  }
  std::string read(bool* binary = nullptr) {
    beast::flat_buffer b;
    ws_.read(b);
    if (binary) *binary = ws_.got_binary();
    return beast::buffers_to_string(b.data());
  }
  Json readJson() { return Json::parse(read()); }
  void send(const Json& j) { ws_.write(asio::buffer(j.dump())); }
  websocket::stream<tcp::socket>& ws() { return ws_; }
  const websocket::response_type& response() const { return response_; }

 private:
  asio::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  websocket::response_type response_;
};

std::vector<foxglove::Channel> twoChannels() {
  return {{1, "/a", "json", "A", "{}", "jsonschema"}, {2, "/b", "json", "B", "{}", "jsonschema"}};
}

TEST(FoxgloveServer, AdvertisesSubscribesAndSendsMessageFrames) {
  foxglove::Server server("127.0.0.1", 0, "test", twoChannels(), 16);
  ASSERT_NE(server.port(), 0);
  Client c(server.port());
  EXPECT_EQ(c.response()[beast::http::field::sec_websocket_protocol], "foxglove.websocket.v1");
  const Json info = c.readJson();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "test");
  const Json adv = c.readJson();
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 2u);
  EXPECT_EQ(adv["channels"][1]["topic"], "/b");
  EXPECT_EQ(adv["channels"][1]["schemaEncoding"], "jsonschema");
  EXPECT_FALSE(server.subscribed());

  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", 2}}}}});
  ASSERT_TRUE(server.waitForSubscriber(std::chrono::seconds(5)));
  server.publish(1234567890123ull, [](std::uint32_t id) {
    return std::make_shared<const std::string>(id == 2 ? "bee" : "ay");
  });
  bool binary = false;
  const std::string m = c.read(&binary);
  EXPECT_TRUE(binary);
  ASSERT_EQ(m.size(), 13u + 3u);
  EXPECT_EQ(m[0], 1);  // message data
  EXPECT_EQ(readAt<std::uint32_t>(m, 1), 7u);
  EXPECT_EQ(readAt<std::uint64_t>(m, 5), 1234567890123ull);
  EXPECT_EQ(m.substr(13), "bee");

  // A later subscriber to /a gets the latest message of /a at once.
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 8}, {"channelId", 1}}}}});
  const std::string late = c.read();
  EXPECT_EQ(readAt<std::uint32_t>(late, 1), 8u);
  EXPECT_EQ(late.substr(13), "ay");

  // Unknown requests are answered with a status warning, not a disconnect.
  c.send({{"op", "getParameters"}, {"parameterNames", Json::array()}});
  const Json st = c.readJson();
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);

  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {7, 8}}});
  for (int k = 0; k < 100 && server.subscribed(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(server.subscribed());
  EXPECT_EQ(server.stats().clients, 1u);
  EXPECT_EQ(server.stats().messages, 2u);
}

TEST(FoxgloveServer, ClosesWithACloseHandshake) {
  foxglove::Server server("127.0.0.1", 0, "test", twoChannels(), 16);
  Client c(server.port());
  c.readJson();
  c.readJson();
  std::thread closer([&] { server.close(std::chrono::seconds(5)); });
  beast::flat_buffer b;
  beast::error_code ec;
  c.ws().read(b, ec);  // the close frame: read answers it and reports `closed`
  closer.join();
  EXPECT_EQ(ec, websocket::error::closed);
  EXPECT_EQ(c.ws().reason().code, websocket::close_code::normal);
}

TEST(FoxgloveServer, RefusesClientsWithoutTheSubprotocol) {
  foxglove::Server server("127.0.0.1", 0, "test", twoChannels(), 16);
  EXPECT_THROW(Client(server.port(), "something.else"), beast::system_error);
  EXPECT_EQ(server.stats().rejected_requests, 1u);
}

TEST(FoxgloveServer, ABusyPortIsAClearError) {
  foxglove::Server first("127.0.0.1", 0, "test", twoChannels(), 16);
  try {
    foxglove::Server second("127.0.0.1", first.port(), "test", twoChannels(), 16);
    ADD_FAILURE() << "bound a busy port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
        std::string::npos)
        << e.what();
  }
  EXPECT_THROW(foxglove::Server("not-an-address", 0, "t", {}, 1), std::runtime_error);
}

TEST(FoxgloveSink, TakesFramesOnlyWithASubscriberAndAtMostAtItsRate) {
  PluginContext ctx;
  ctx.instance = "live";
  ctx.fusions = {"OR"};
  FoxgloveOptions o;
  o.port = 0;
  o.max_rate_hz = 0.001;  // one frame per 1000 s
  FoxgloveSink sink(ctx, o);
  sink.start();
  EXPECT_FALSE(sink.wants(0, 0.0));  // nobody is watching
  EXPECT_FALSE(sink.wantsFinal());   // nor could anyone see the final maps
  Client c(sink.port());
  c.readJson();
  c.readJson();
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 0}, {"channelId", 2}}}}});  // /tf
  for (int k = 0; k < 500 && !sink.wants(1, 0.1); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(sink.wants(2, 0.2));  // within the period
  EXPECT_TRUE(sink.wantsFinal());    // the subscriber sees the final maps
  SinkFrame f;
  f.cycle = 1;
  f.time_s = 2.5;
  f.pose = {100.0, 0.0, 0.0};
  f.maps.push_back(mapOf(Grid(GridGeometry(2, 2, 5.0, {0.0, 0.0}))));
  sink.consume(f);
  const std::string m = c.read();
  EXPECT_EQ(readAt<std::uint64_t>(m, 5), 2500000000ull);
  EXPECT_DOUBLE_EQ(readAt<double>(m.substr(13), 4 + 4 + 8 + 4 + 3 + 4 + 9), 1.0);  // x [m]
  sink.stop();
}

TEST(FoxgloveSink, ALingeringServerTakesTheFinalMapsForClientsToCome) {
  PluginContext ctx;
  ctx.instance = "live";
  FoxgloveOptions o;
  o.port = 0;
  FoxgloveSink quiet(ctx, o);
  EXPECT_FALSE(quiet.wantsFinal());  // not started: nothing serves them
  quiet.start();
  EXPECT_FALSE(quiet.wantsFinal());
  quiet.stop();
  o.linger_s = 0.01;
  FoxgloveSink lingering(ctx, o);
  lingering.start();
  EXPECT_TRUE(lingering.wantsFinal());
  lingering.stop();
}

}  // namespace
}  // namespace gridfuse::plugins
