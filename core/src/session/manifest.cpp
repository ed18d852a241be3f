// manifest.json: what a run used and did (configuration, plugins, counters, timings).

#include <sys/resource.h>

#include "gridfuse/version.hpp"
#include "session_impl.hpp"

namespace gridfuse {

std::string Session::manifest(const RunResult& result) const {
  using detail::Json;
  const Impl& im = *impl_;
  Json m;
  m["status"] = "ok";
  m["gridfuse_version"] = version();
  m["session"] = config_.name;
  m["config_file"] = config_.file.string();
  m["seed"] = config_.seed;
  m["cycles"] = result.cycles;
  m["distance_cm"] = result.distance_cm;
  m["sim_time_s"] = result.sim_time_s;
  m["end_reason"] = result.end_reason;
  m["skipped_lines"] = result.skipped_lines;
  // Only for maps that grow with the robot, so that a session of fixed-size maps keeps its
  // manifest.
  if (config_.global_auto) {
    m["growing_maps"] = {{"storage_allocations", im.storage_allocations},
                         {"largest_storage_cells", im.storage_cells}};
  }
  Json plugins = Json::array();
  auto addPlugin = [&](const auto& inst) {
    plugins.push_back({{"instance", inst.cfg.name},
                       {"kind", toString(inst.info.kind)},
                       {"plugin", inst.info.name},
                       {"version", inst.info.version},
                       {"params", inst.params}});
  };
  Json drivers = Json::array();
  for (const auto& d : im.drivers) {
    addPlugin(d.inst);
    const DriverStats st = d.inst.call("stats", [](Driver& p) { return p.stats(); });
    drivers.push_back({{"name", d.inst.cfg.name},
                       {"readings", d.out->published},
                       {"skipped_lines", st.skipped_lines},
                       {"ignored_lines", st.ignored_lines}});
  }
  Json sensors = Json::array();
  for (const auto& s : im.sensors) {
    addPlugin(s.inst);
    Json counters = Json::object();
    for (const auto& [name, value] :
         s.inst.call("counters", [](LogicalSensor& p) { return p.counters(); }))
      counters[name] = value;
    sensors.push_back({{"name", s.inst.cfg.name}, {"counters", counters}});
  }
  Json fusions = Json::array();
  for (const auto& f : im.fusions) {
    addPlugin(f.inst);
    Json layers = Json::array();
    for (const Layer& l : f.global.layers) layers.push_back(l.name);
    fusions.push_back(
        {{"name", f.inst.cfg.name},
         {"update", f.update.accumulate ? "accumulate" : std::string(toString(f.update.paste))},
         {"layers", layers}});
  }
  // Sinks are listed only when the session has some, so a session without them keeps its manifest.
  // Their counters depend on timing (how far each fell behind), like the wall times.
  Json sinks = Json::array();
  for (const auto& s : im.sinks) {
    addPlugin(s->instance());
    Json j = {{"name", s->instance().cfg.name}};
    j.update(s->stats());
    Json counters = Json::object();
    for (const auto& [name, value] :
         s->instance().call("counters", [](const Sink& p) { return p.counters(); }))
      counters[name] = value;
    j["counters"] = counters;
    sinks.push_back(std::move(j));
  }
  m["plugins"] = plugins;
  m["drivers"] = drivers;
  m["logical_sensors"] = sensors;
  m["fusion"] = fusions;
  if (!sinks.empty()) m["sinks"] = sinks;
  m["config"] = detail::yamlToJson(config_.root.yaml());
  // Wall times and memory are the only non-deterministic fields; they are kept apart so tests can
  // ignore them.
  m["wall_time_s"] = result.wall_s + result.output_s;
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  m["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  m["timing_s"] = {{"drivers", result.drivers_s},
                   {"logical_sensors", result.sensors_s},
                   {"fusion", result.fusion_s},
                   {"outputs", result.output_s}};
  return m.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace gridfuse
