// Session construction: every instance made by one factory, then wired through the blackboard.

#include <charconv>

#include "session_impl.hpp"

namespace gridfuse {

namespace detail {

Json yamlToJson(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsMap()) {
    Json o = Json::object();
    for (const auto& kv : n) o[kv.first.Scalar()] = yamlToJson(kv.second);
    return o;
  }
  if (n.IsSequence()) {
    Json a = Json::array();
    for (const auto& e : n) a.push_back(yamlToJson(e));
    return a;
  }
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted in the file: keep as text
  long iv = 0;
  const auto ri = std::from_chars(s.data(), s.data() + s.size(), iv);
  if (ri.ec == std::errc() && ri.ptr == s.data() + s.size()) return iv;
  double dv = 0;
  const auto rd = std::from_chars(s.data(), s.data() + s.size(), dv);
  if (rd.ec == std::errc() && rd.ptr == s.data() + s.size()) return dv;
  if (s == "true") return true;
  if (s == "false") return false;
  return s;
}

Json resolvedParams(const Params& p) {
  Json o = Json::object();
  for (const ParamSpec& s : p.specs()) {
    if (s.type == ParamType::kPath) {
      const std::filesystem::path path = p.path(s.name);
      o[s.name] = path.empty() ? Json(nullptr) : Json(path.string());
      continue;
    }
    const ConfigNode n = p.node(s.name);
    o[s.name] = n.defined() ? yamlToJson(n.yaml()) : Json(nullptr);
  }
  return o;
}

void Publisher::publishReading(const std::string& channel, Reading reading) {
  if (!channels_.count(channel)) throw Error("published on undeclared channel '" + channel + "'");
  reading.retain(owner_);
  board_.write(instance_ + "/" + channel, std::move(reading), time);
  ++published;
}

namespace {

// The one instance factory: finds the plugin (load errors located at the `plugin:` key), creates
// it, validates its parameters against its schema and configures it behind the plugin boundary.
template <typename Interface>
Instance<Interface> makeInstance(PluginRegistry& registry, const InstanceConfig& cfg,
                                 PluginContext context) {
  Instance<Interface> inst{cfg, {}, nullptr, {}};
  try {
    inst.info = registry.find(kindOf<Interface>(), cfg.plugin).info;
    inst.plugin = registry.create<Interface>(cfg.plugin);
  } catch (const PluginLoadError& e) {
    const ConfigNode at = cfg.node["plugin"];
    const std::string where = at.location() + ": " + at.path() + ": " + e.what();
    if (dynamic_cast<const ApiVersionMismatch*>(&e)) throw ApiVersionMismatch(where);
    throw PluginLoadError(where);
  }
  const Params params(cfg.params, inst.info.params, context.session_dir);
  inst.params = resolvedParams(params);
  context.instance = cfg.name;
  inst.call("configure", [&](Interface& p) { p.configure(context, params); });
  return inst;
}

std::string joined(const std::vector<std::string>& items) {
  std::string list;
  for (const auto& c : items) list += (list.empty() ? "" : ", ") + c;
  return list.empty() ? "(none)" : list;
}

}  // namespace

}  // namespace detail

using detail::joined;
using detail::makeInstance;

void Session::Impl::wireDrivers(const SessionConfig& config, PluginRegistry& registry,
                                const PluginContext& base, ConfigErrorList& errors,
                                std::set<std::string>& failed) {
  for (const InstanceConfig& cfg : config.drivers) {
    if (!errors.attempt([&] { wireDriver(config, registry, base, cfg); })) failed.insert(cfg.name);
  }
}

void Session::Impl::wireDriver(const SessionConfig& config, PluginRegistry& registry,
                               const PluginContext& base, const InstanceConfig& cfg) {
  PluginContext ctx = base;
  ctx.seed = instanceSeed(config.seed, cfg.name);
  detail::DriverSlot d{makeInstance<Driver>(registry, cfg, ctx), nullptr};
  std::set<std::string> names;
  for (const ChannelSpec& ch : d.inst.call("channels", [](Driver& p) { return p.channels(); })) {
    board.declare(cfg.name + "/" + ch.name, ch.type);
    names.insert(ch.name);
  }
  d.out = std::make_unique<detail::Publisher>(board, cfg.name, std::move(names), d.inst.plugin);
  drivers.push_back(std::move(d));
}

std::string Session::Impl::findPoseChannel(const SessionConfig& config) const {
  // The robot pose: the configured channel, or the only Pose2D channel any driver publishes.
  const ReadingType pose_type = readingType<Pose2D>();
  std::vector<std::string> pose_channels;
  for (const auto& ch : board.channels()) {
    if (board.typeOf(ch) == pose_type) pose_channels.push_back(ch);
  }
  if (!config.pose_channel.empty()) {
    if (board.typeOf(config.pose_channel) != pose_type) {
      config.root["session"]["pose"].fail(
          "'" + config.pose_channel +
          "' is not a Pose2D channel; pose channels: " + joined(pose_channels));
    }
    return config.pose_channel;
  }
  if (pose_channels.size() == 1) return pose_channels.front();
  if (pose_channels.empty()) {
    config.root["drivers"].fail(
        "no driver publishes a Pose2D channel; the session needs the robot pose");
  }
  config.root["session"].fail("several pose channels (" + joined(pose_channels) +
                              "); set session.pose");
}

void Session::Impl::wireSensors(const SessionConfig& config, PluginRegistry& registry,
                                const PluginContext& base, ConfigErrorList& errors,
                                const std::set<std::string>& failed_drivers) {
  for (const InstanceConfig& cfg : config.logical_sensors) {
    const bool from_failed = failed_drivers.count(cfg.input.substr(0, cfg.input.find('/'))) > 0;
    errors.attempt([&] { wireSensor(config, registry, base, cfg, !from_failed); });
  }
  for (const detail::SensorSlot& a : sensors) {
    for (const detail::SensorSlot& b : sensors)
      chained_sensors = chained_sensors || a.inst.cfg.input == b.channel;
  }
}

void Session::Impl::wireSensor(const SessionConfig& config, PluginRegistry& registry,
                               const PluginContext& base, const InstanceConfig& cfg,
                               bool check_input) {
  PluginContext ctx = base;
  ctx.seed = instanceSeed(config.seed, cfg.name);
  detail::SensorSlot s{makeInstance<LogicalSensor>(registry, cfg, ctx),
                       "ls/" + cfg.name,
                       0,
                       0,
                       {},
                       Grid(config.global_grid)};
  const ReadingType wants =
      s.inst.call("inputType", [](LogicalSensor& p) { return p.inputType(); });
  const auto has = board.typeOf(cfg.input);
  if (!check_input) return;  // its driver failed: its channels are unknown
  if (!has) {
    std::vector<std::string> same_type;
    for (const auto& c : board.channels()) {
      if (board.typeOf(c) == wants) same_type.push_back(c);
    }
    cfg.node["input"].fail("no channel '" + cfg.input + "'; " + wants.name +
                           " channels: " + joined(same_type));
  }
  if (*has != wants) {
    const bool same_name = has->name == wants.name;
    cfg.node["input"].fail("channel '" + cfg.input + "' carries " +
                           (same_name ? has->str() : has->name) + " but plugin '" + cfg.plugin +
                           "' reads " + (same_name ? wants.str() : wants.name));
  }
  for (const ScanFilter& f : config.scan_filters) {
    if (f.sensor != cfg.name) continue;
    if (wants != readingType<RangeScan>()) {
      cfg.node["plugin"].fail("plugin '" + cfg.plugin + "' reads " + wants.name +
                              "; scan selections and real-sensor faults need a RangeScan input");
    }
    s.filter.emplace(f, instanceSeed(config.seed, cfg.name + "/scans"));
  }
  board.declare(s.channel, readingType<LocalGrid>());
  sensors.push_back(std::move(s));
}

void Session::Impl::wireFusions(const SessionConfig& config, PluginRegistry& registry,
                                const PluginContext& base, ConfigErrorList& errors) {
  for (const InstanceConfig& cfg : config.fusion)
    errors.attempt([&] { wireFusion(config, registry, base, cfg); });
}

void Session::Impl::wireFusion(const SessionConfig& config, PluginRegistry& registry,
                               const PluginContext& base, const InstanceConfig& cfg) {
  PluginContext ctx = base;
  ctx.seed = instanceSeed(config.seed, cfg.name);
  detail::FusionSlot f{
      makeInstance<FusionAlgorithm>(registry, cfg, ctx),
      "fusion/" + cfg.name,
      cfg.update.value_or(UpdateRule{config.global_accumulate, config.global_update}),
      {Grid(config.global_grid), {}},
      {}};
  if (f.update.accumulate) {
    const bool can =
        f.inst.call("canAccumulate", [](FusionAlgorithm& p) { return p.canAccumulate(); });
    if (!can && cfg.update) {
      cfg.node["update"].fail("plugin '" + cfg.plugin +
                              "' cannot accumulate a global map; expected 'overwrite_nonzero', "
                              "'max', 'overwrite' or 'overwrite_observed'");
    }
    f.update.accumulate = can;  // global_grid.update: accumulate → overwrite_nonzero otherwise
  }
  if (f.update.accumulate) {
    f.global.layers =
        f.inst.call("globalLayers", [](FusionAlgorithm& p) { return p.globalLayers(); });
    for (Layer& l : f.global.layers) {
      detail::checkLayerName(cfg, l.name);
      l.grid = WeightGrid(config.global_grid, l.neutral);
    }
  }
  board.declare(f.channel, readingType<LocalGrid>());
  fusions.push_back(std::move(f));
}

void Session::Impl::wireSinks(const SessionConfig& config, PluginRegistry& registry,
                              const PluginContext& base, ConfigErrorList& errors) {
  for (const SinkConfig& cfg : config.sinks) {
    errors.attempt([&] {
      PluginContext ctx = base;
      ctx.seed = instanceSeed(config.seed, cfg.inst.name);
      sinks.push_back(std::make_unique<detail::SinkWorker>(
          makeInstance<Sink>(registry, cfg.inst, ctx), cfg.queue, cfg.when_full));
    });
  }
}

Session::Session(SessionConfig config, PluginRegistry& registry, bool strict)
    : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
  for (const auto& ls : config_.logical_sensors) sensor_names_.push_back(ls.name);
  PluginContext base;
  base.local_grid = config_.local_grid;
  base.local_heading = config_.local_heading;
  base.sensors = sensor_names_;
  for (const auto& f : config_.fusion) base.fusions.push_back(f.name);
  base.session_dir = config_.dir();
  base.strict = strict;
  // Every instance is wired even when an earlier one failed, so one run reports all errors.
  ConfigErrorList errors;
  std::set<std::string> failed_drivers;
  impl_->wireDrivers(config_, registry, base, errors, failed_drivers);
  if (failed_drivers.empty())
    errors.attempt([&] { pose_channel_ = impl_->findPoseChannel(config_); });
  impl_->wireSensors(config_, registry, base, errors, failed_drivers);
  impl_->wireFusions(config_, registry, base, errors);
  impl_->wireSinks(config_, registry, base, errors);
  errors.throwIfAny();
}

Session::~Session() = default;

}  // namespace gridfuse

namespace gridfuse {

ScanLog collectScans(const SessionConfig& config, PluginRegistry& registry,
                     const std::string& channel) {
  Session::Impl im;
  PluginContext base;
  base.local_grid = config.local_grid;
  base.local_heading = config.local_heading;
  for (const auto& ls : config.logical_sensors) base.sensors.push_back(ls.name);
  base.session_dir = config.dir();
  for (const InstanceConfig& cfg : config.drivers) im.wireDriver(config, registry, base, cfg);
  const auto type = im.board.typeOf(channel);
  if (!type || *type != readingType<RangeScan>()) {
    throw ConfigError("no RangeScan channel '" + channel + "' among the session's drivers");
  }
  ScanLog log;
  std::uint64_t seen = 0;
  RunResult result;
  while (const auto next = im.nextDriver()) {
    im.stepDriver(next->first, next->second, result);
    if (!im.board.newerThan(channel, seen)) continue;
    seen = im.board.stamp(channel).seq;
    const RangeScan& scan = *im.board.latestAs<RangeScan>(channel);
    log.scans.push_back(scan);
    log.track.time_s.push_back(next->second);
    log.track.pose.push_back(scan.pose);
  }
  return log;
}

}  // namespace gridfuse
