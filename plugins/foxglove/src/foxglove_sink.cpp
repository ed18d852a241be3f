#include "foxglove_sink.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>

#include <gridfuse/plugin/api.hpp>

#include "ros1_messages.hpp"

namespace gridfuse::plugins {

namespace {

using Json = nlohmann::json;

bool isLoopback(const std::string& host) { return host.rfind("127.", 0) == 0 || host == "::1"; }

const char* const kMeasuresSchema = R"({
  "title": "gridfuse.Measures",
  "description": "One fusion cycle: per fusion instance and logical sensor the Type I rates (tt, ff, tf, ft), the united measure um, the Type II measure and the weight the algorithm used",
  "type": "object",
  "properties": {
    "cycle": {"type": "integer"},
    "time_s": {"type": "number"},
    "fusion": {
      "type": "object",
      "additionalProperties": {
        "type": "object",
        "additionalProperties": {
          "type": "object",
          "properties": {
            "tt": {"type": "number"}, "ff": {"type": "number"}, "tf": {"type": "number"},
            "ft": {"type": "number"}, "um": {"type": "number"}, "type2": {"type": "number"},
            "weight": {"type": ["number", "null"]}
          }
        }
      }
    }
  }
})";

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

std::vector<foxglove::Channel> liveChannels(const PluginContext& context) {
  std::vector<foxglove::Channel> out;
  std::uint32_t id = 1;
  const auto map = [&](const std::string& topic) {
    out.push_back({id++, topic, "ros1", "nav_msgs/OccupancyGrid", ros1::occupancyGridDefinition(),
                   "ros1msg"});
  };
  for (const std::string& f : context.fusions) map("/gridfuse/" + f + "/map");
  for (const std::string& s : context.sensors) map("/gridfuse/ls/" + s + "/map");
  out.push_back(
      {id++, "/tf", "ros1", "tf2_msgs/TFMessage", ros1::tfMessageDefinition(), "ros1msg"});
  out.push_back(
      {id++, "/gridfuse/measures", "json", "gridfuse.Measures", kMeasuresSchema, "jsonschema"});
  return out;
}

std::string measuresMessage(const SinkFrame& frame) {
  Json fusion = Json::object();
  for (const SinkMeasure& m : frame.measures) {
    fusion[m.fusion][m.sensor] = {{"tt", number(m.type1.tt)},   {"ff", number(m.type1.ff)},
                                  {"tf", number(m.type1.tf)},   {"ft", number(m.type1.ft)},
                                  {"um", number(m.type1.um())}, {"type2", number(m.type2)},
                                  {"weight", number(m.weight)}};
  }
  return Json{{"cycle", frame.cycle}, {"time_s", frame.time_s}, {"fusion", fusion}}.dump();
}

FoxgloveSink::~FoxgloveSink() = default;

void FoxgloveSink::onConfigure(const Params& params) {
  options_.host = params.text("host");
  options_.port = static_cast<int>(params.integer("port"));
  options_.max_rate_hz = params.number("max_rate_hz");
  options_.wait_for_client_s = params.number("wait_for_client_s");
  options_.linger_s = params.number("linger_s");
  options_.map_frame = params.text("map_frame");
  options_.robot_frame = params.text("robot_frame");
  options_.client_queue = static_cast<int>(params.integer("client_queue"));
  rate_ = RateLimit(options_.max_rate_hz);
  if (options_.map_frame.empty()) params.fail("map_frame", "expected a frame name");
  if (options_.robot_frame.empty()) params.fail("robot_frame", "expected a frame name");
}

void FoxgloveSink::start() {
  server_ = std::make_unique<foxglove::Server>(
      options_.host, static_cast<std::uint16_t>(options_.port), "gridfuse " + context().instance,
      liveChannels(context()), static_cast<std::size_t>(options_.client_queue));
  const std::string url =
      "ws://" +
      (options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host) +
      ":" + std::to_string(server_->port());
  std::fprintf(stderr, "live view '%s': %s (Foxglove: Open connection, Foxglove WebSocket)%s\n",
               context().instance.c_str(), url.c_str(),
               isLoopback(options_.host) ? "" : " — reachable from other machines");
  if (options_.wait_for_client_s > 0 && !server_->subscribed()) {
    std::fprintf(stderr, "live view '%s': waiting up to %g s for a client to subscribe\n",
                 context().instance.c_str(), options_.wait_for_client_s);
    server_->waitForSubscriber(std::chrono::duration<double>(options_.wait_for_client_s));
  }
}

bool FoxgloveSink::wants(int /*cycle*/, double /*time_s*/) const {
  return server_ && server_->subscribed() && rate_.take();
}

bool FoxgloveSink::wantsFinal() const {
  return server_ && (server_->subscribed() || options_.linger_s > 0);
}

void FoxgloveSink::consume(const SinkFrame& frame) {
  if (!server_) return;
  ++seq_;
  const ros1::Time stamp = ros1::toTime(frame.time_s);
  const auto n_maps = static_cast<std::uint32_t>(frame.maps.size());
  const std::uint32_t seq = seq_;
  const auto ns = static_cast<std::uint64_t>(stamp.sec) * 1000000000ull + stamp.nsec;
  server_->publish(ns, [&](std::uint32_t id) -> std::shared_ptr<const std::string> {
    // Channel ids follow liveChannels(): the maps in frame order, then /tf, then the measures.
    if (id >= 1 && id <= n_maps) {
      return std::make_shared<const std::string>(
          ros1::serialize(ros1::occupancyGrid(frame.maps[id - 1], stamp, seq, options_.map_frame)));
    }
    if (id == n_maps + 1) {
      return std::make_shared<const std::string>(ros1::serializeTransform(
          frame.pose, stamp, seq, options_.map_frame, options_.robot_frame));
    }
    if (id == n_maps + 2) return std::make_shared<const std::string>(measuresMessage(frame));
    return nullptr;
  });
}

void FoxgloveSink::finish(const SinkSummary& /*summary*/) { finished_ = true; }

void FoxgloveSink::stop() {
  if (!server_) return;
  if (finished_ && options_.linger_s > 0) {
    std::fprintf(stderr, "live view '%s': serving the final maps for %g s\n",
                 context().instance.c_str(), options_.linger_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(options_.linger_s));
  }
  server_->close(std::chrono::seconds(2));
}

std::vector<std::pair<std::string, std::uint64_t>> FoxgloveSink::counters() const {
  if (!server_) return {};
  const foxglove::ServerStats s = server_->stats();
  return {{"clients", s.clients},
          {"messages_sent", s.messages},
          {"messages_dropped", s.dropped},
          {"requests_rejected", s.rejected_requests},
          {"frames", seq_}};
}

PluginInfo foxgloveInfo() {
  return {
      .name = "foxglove",
      .version = "1.0.0",
      .summary =
          "Live view: serves the maps, the robot pose and the measures over the Foxglove "
          "WebSocket protocol",
      .params = {
          {.name = "host",
           .type = ParamType::kString,
           .default_value = "127.0.0.1",
           .description = "address to listen on; other than loopback only when you want other "
                          "machines to connect"},
          {.name = "port",
           .type = ParamType::kInt,
           .default_value = "8765",
           .min = 0,
           .max = 65535,
           .description = "TCP port; 0 picks a free one (printed on start)"},
          {.name = "max_rate_hz",
           .type = ParamType::kNumber,
           .unit = "Hz",
           .default_value = "10",
           .min = 0,
           .description = "frames sent per wall-clock second at most (0: every cycle); the final "
                          "maps are sent beyond it"},
          {.name = "wait_for_client_s",
           .type = ParamType::kNumber,
           .unit = "s",
           .default_value = "0",
           .min = 0,
           .description = "before the first cycle, wait up to this long for a client to subscribe"},
          {.name = "linger_s",
           .type = ParamType::kNumber,
           .unit = "s",
           .default_value = "0",
           .min = 0,
           .description = "after the session's files are written, keep serving the final maps "
                          "this long"},
          {.name = "map_frame",
           .type = ParamType::kString,
           .default_value = "map",
           .description = "frame of the maps and parent frame of the robot transform"},
          {.name = "robot_frame",
           .type = ParamType::kString,
           .default_value = "base_link",
           .description = "child frame of the robot transform on /tf"},
          {.name = "client_queue",
           .type = ParamType::kInt,
           .unit = "messages",
           .default_value = "64",
           .min = 1,
           .max = 100000,
           .description = "messages queued per client; a slower client loses the newer ones"}}};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::FoxgloveSink, gridfuse::plugins::foxgloveInfo)
