#include "gridfuse/session/session_config.hpp"

#include <set>
#include <utility>

#include "gridfuse/io/output_dir.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {

namespace {

void checkCells(const ConfigNode& n, const GridGeometry& g, std::int64_t max, const char* limit) {
  const std::int64_t cells = std::int64_t{g.rows()} * g.cols();
  if (cells > max) {
    n.fail(std::to_string(g.rows()) + " x " + std::to_string(g.cols()) + " = " +
           std::to_string(cells) + " cells is more than session.limits." + limit + " (" +
           std::to_string(max) + ")");
  }
}

// `update:` of global_grid or of a fusion entry.
UpdateRule parseUpdate(const ConfigNode& n) {
  const std::string text = n.as<std::string>();
  if (text == "accumulate") return {true, PasteRule::kOverwriteNonzero};
  const auto rule = parsePasteRule(text);
  if (!rule) {
    n.fail(
        "expected 'overwrite_nonzero', 'max', 'overwrite', 'overwrite_observed' or "
        "'accumulate', got '" +
        text + "'");
  }
  return {false, *rule};
}

enum class EntryKind { kDriver, kSensor, kFusion, kSink };

// `plugins: dir/x.so` names a library relative to the session file's folder.
std::string resolvePlugin(const std::string& plugin, const std::filesystem::path& dir) {
  const bool is_path = plugin.find('/') != std::string::npos || plugin.ends_with(".so");
  const std::filesystem::path p(plugin);
  if (!is_path || p.is_absolute()) return plugin;
  return (dir / p).lexically_normal().string();
}

InstanceConfig parseInstance(const ConfigNode& e, EntryKind kind, std::set<std::string>& names,
                             const std::filesystem::path& dir);

std::vector<InstanceConfig> parseInstances(const ConfigNode& list, EntryKind kind,
                                           std::set<std::string>& names,
                                           const std::filesystem::path& dir) {
  list.expectSequence();
  std::vector<InstanceConfig> out;
  ConfigErrorList errors;  // every entry on its own: one run reports them all
  for (std::size_t i = 0; i < list.size(); ++i) {
    errors.attempt([&] { out.push_back(parseInstance(list[i], kind, names, dir)); });
  }
  errors.throwIfAny();
  return out;
}

InstanceConfig parseInstance(const ConfigNode& e, EntryKind kind, std::set<std::string>& names,
                             const std::filesystem::path& dir) {
  const bool with_input = kind == EntryKind::kSensor;
  if (kind == EntryKind::kSensor) {
    e.expectMap({"name", "plugin", "input", "params"});
  } else if (kind == EntryKind::kFusion) {
    e.expectMap({"name", "plugin", "params", "update"});
  } else if (kind == EntryKind::kSink) {
    e.expectMap({"name", "plugin", "params", "queue", "when_full"});
  } else {
    e.expectMap({"name", "plugin", "params"});
  }
  InstanceConfig c;
  c.node = e;
  c.name = e.require<std::string>("name");
  if (!isPortableName(c.name))
    e["name"].fail(std::string("'") + c.name + "': " + kPortableNameRule);
  if (!names.insert(c.name).second) e["name"].fail("duplicate instance name '" + c.name + "'");
  c.plugin = resolvePlugin(e.require<std::string>("plugin"), dir);
  if (with_input) {
    c.input = e.require<std::string>("input");
    if (c.input.find('/') == std::string::npos) {
      e["input"].fail("expected '<driver>/<channel>', e.g. 'lab/sonar'");
    }
  }
  c.params = e["params"];
  if (c.params.defined() && !c.params.isMap()) c.params.fail("expected a map of parameters");
  if (kind == EntryKind::kFusion && e["update"].defined()) c.update = parseUpdate(e["update"]);
  return c;
}

SinkConfig parseSink(const ConfigNode& e, std::set<std::string>& names,
                     const std::filesystem::path& dir) {
  SinkConfig c;
  c.inst = parseInstance(e, EntryKind::kSink, names, dir);
  if (e["queue"].defined()) {
    c.queue = e["queue"].as<int>();
    if (c.queue < 1 || c.queue > 1024) e["queue"].fail("expected 1 to 1024 frames");
  }
  if (e["when_full"].defined()) {
    const std::string w = e["when_full"].as<std::string>();
    if (w == "drop_oldest") {
      c.when_full = SinkConfig::WhenFull::kDropOldest;
    } else if (w == "drop_newest") {
      c.when_full = SinkConfig::WhenFull::kDropNewest;
    } else if (w == "wait") {
      c.when_full = SinkConfig::WhenFull::kWait;
    } else {
      e["when_full"].fail("expected 'drop_oldest', 'drop_newest' or 'wait', got '" + w + "'");
    }
  }
  return c;
}

GridGeometry parseGrid(const ConfigNode& n, bool global, double local_cell) {
  if (global) {
    n.expectMap({"size_x_cm", "size_y_cm", "cell_cm", "origin_x_cm", "origin_y_cm", "update"});
  } else {
    n.expectMap({"size_x_cm", "size_y_cm", "cell_cm", "origin_x_cm", "heading"});
  }
  const double sx = n.require<double>("size_x_cm");
  const double sy = n.require<double>("size_y_cm");
  const double cell = global ? n.get<double>("cell_cm", local_cell) : n.require<double>("cell_cm");
  const double ox = n.get<double>("origin_x_cm", 0.0);  // local: < 0 reaches behind the robot
  const double oy = global ? n.get<double>("origin_y_cm", -sy / 2.0) : -sy / 2.0;
  try {
    return GridGeometry::fromExtent(sx, sy, cell, {ox, oy});
  } catch (const ConfigError& e) {
    n.fail(e.what());
  }
}

// local_grid.heading: robot (default) or map.
LocalHeading parseHeading(const ConfigNode& n) {
  if (!n.defined()) return LocalHeading::kRobot;
  const std::string h = n.as<std::string>();
  if (h != "robot" && h != "map") n.fail("expected 'robot' or 'map', got '" + h + "'");
  return h == "map" ? LocalHeading::kMap : LocalHeading::kRobot;
}

// session: {name, seed, end, pose}
void parseHeader(const ConfigNode& s, SessionConfig& cfg) {
  s.expectMap({"name", "seed", "end", "pose", "limits"});
  cfg.name = s.require<std::string>("name");
  if (!isPortableName(cfg.name)) s["name"].fail("'" + cfg.name + "': " + kPortableNameRule);
  const ConfigNode lim = s["limits"];
  if (lim.defined()) {
    lim.expectMap({"max_grid_cells", "max_map_cells"});
    for (const auto& [key, field] : {std::pair{"max_grid_cells", &SizeLimits::max_grid_cells},
                                     std::pair{"max_map_cells", &SizeLimits::max_map_cells}}) {
      if (!lim[key].defined()) continue;
      const long v = lim[key].as<long>();
      if (v <= 0) lim[key].fail("must be positive");
      cfg.limits.*field = v;
    }
  }
  cfg.seed = s.get<unsigned long>("seed", 1);
  cfg.pose_channel = s.get<std::string>("pose", "");
  const ConfigNode end = s["end"];
  if (!end.defined()) return;
  end.expectMap({"distance_cm", "cycles", "time_s"});
  if (end["distance_cm"].defined()) {
    cfg.end.distance_cm = end["distance_cm"].as<double>();
    if (*cfg.end.distance_cm <= 0) end["distance_cm"].fail("must be positive");
  }
  if (end["cycles"].defined()) {
    cfg.end.cycles = end["cycles"].as<int>();
    if (*cfg.end.cycles <= 0) end["cycles"].fail("must be positive");
  }
  if (end["time_s"].defined()) {
    cfg.end.time_s = end["time_s"].as<double>();
    if (*cfg.end.time_s <= 0) end["time_s"].fail("must be positive");
  }
}

// global_grid: a fixed extent, or `size: auto`; and the paste rule.
void parseGlobalGrid(const ConfigNode& gg, SessionConfig& cfg) {
  if (gg.isMap() && gg["size"].defined()) {
    gg.expectMap({"size", "cell_cm", "update"});
    if (gg["size"].as<std::string>() != "auto")
      gg["size"].fail("expected 'auto' (or give size_x_cm and size_y_cm)");
    cfg.global_auto = true;
    const double cell = gg.get<double>("cell_cm", cfg.local_grid.cellCm());
    try {
      cfg.global_grid = GridGeometry(1, 1, cell, {0.0, 0.0});  // grows with the first paste
    } catch (const ConfigError& e) {
      gg["cell_cm"].fail(e.what());
    }
  } else {
    cfg.global_grid = parseGrid(gg, true, cfg.local_grid.cellCm());
  }
  if (gg["update"].defined()) {
    const UpdateRule u = parseUpdate(gg["update"]);
    cfg.global_update = u.paste;
    cfg.global_accumulate = u.accumulate;
  }
}

FaultConfig parseFault(const ConfigNode& f, const std::vector<InstanceConfig>& sensors) {
  f.expectMap({"sensor", "mode", "dx_cm", "dy_cm", "from_cycle", "to_cycle"});
  FaultConfig fc;
  fc.node = f;
  fc.sensor = f.require<std::string>("sensor");
  bool known = false;
  for (const auto& ls : sensors) known = known || ls.name == fc.sensor;
  if (!known) f["sensor"].fail("no logical sensor named '" + fc.sensor + "'");
  const std::string mode = f.require<std::string>("mode");
  if (mode == "empty") {
    fc.mode = FaultConfig::Mode::kEmpty;
  } else if (mode == "full") {
    fc.mode = FaultConfig::Mode::kFull;
  } else if (mode == "shift") {
    fc.mode = FaultConfig::Mode::kShift;
  } else {
    f["mode"].fail("expected 'empty', 'full' or 'shift', got '" + mode + "'");
  }
  const bool has_d = f["dx_cm"].defined() || f["dy_cm"].defined();
  if (fc.mode == FaultConfig::Mode::kShift && !has_d)
    f.fail("mode 'shift' needs dx_cm and/or dy_cm");
  if (fc.mode != FaultConfig::Mode::kShift && has_d) {
    (f["dx_cm"].defined() ? f["dx_cm"] : f["dy_cm"]).fail("only mode 'shift' takes an offset");
  }
  fc.dx_cm = f.get<double>("dx_cm", 0.0);
  fc.dy_cm = f.get<double>("dy_cm", 0.0);
  fc.from_cycle = f.get<int>("from_cycle", 0);
  if (fc.from_cycle < 0) f["from_cycle"].fail("must be >= 0");
  if (f["to_cycle"].defined()) {
    fc.to_cycle = f["to_cycle"].as<int>();
    if (*fc.to_cycle < fc.from_cycle) f["to_cycle"].fail("must be >= from_cycle");
  }
  return fc;
}

// evaluation: {world} and outputs: {formats}.
void parseEvaluationAndOutputs(const ConfigNode& root, SessionConfig& cfg) {
  const ConfigNode ev = root["evaluation"];
  if (ev.defined()) {
    ev.expectMap({"world"});
    std::filesystem::path w = ev.require<std::string>("world");
    cfg.evaluation_world = w.is_absolute() ? w : cfg.dir() / w;
    if (!std::filesystem::exists(cfg.evaluation_world)) {
      ev["world"].fail("world file " + cfg.evaluation_world.string() + " does not exist");
    }
    const TruthSpec t = loadWorld(cfg.evaluation_world).truth;
    const GridGeometry& g = cfg.global_grid;
    if (!cfg.global_auto && (g.rows() < t.rows || g.cols() < t.cols)) {
      ev["world"].fail("the truth map of " + cfg.evaluation_world.string() + " has " +
                       std::to_string(t.rows) + " x " + std::to_string(t.cols) +
                       " cells; global_grid has only " + std::to_string(g.rows()) + " x " +
                       std::to_string(g.cols()));
    }
  }
  const ConfigNode out = root["outputs"];
  if (!out.defined()) return;
  out.expectMap({"formats"});
  const ConfigNode fm = out["formats"];
  if (!fm.defined()) return;
  fm.expectSequence();
  cfg.formats.clear();
  for (std::size_t i = 0; i < fm.size(); ++i) {
    const std::string f = fm[i].as<std::string>();
    if (f != "csv" && f != "pgm" && f != "png") {
      fm[i].fail("expected 'csv', 'pgm' or 'png', got '" + f + "'");
    }
    cfg.formats.push_back(f);
  }
}

}  // namespace

SessionConfig parseSession(const ConfigNode& root) {
  SessionConfig cfg;
  cfg.root = root;
  cfg.file = root.file();
  // Each section (and each list entry) is parsed on its own so that one run reports every
  // error of the file; a section that needs another one is skipped when that one failed.
  ConfigErrorList errors;
  if (!root.isMap()) root.fail("expected a map of sections (session, local_grid, ...)");
  errors.attempt([&] {
    root.expectMap({"session", "local_grid", "global_grid", "plugin_paths", "drivers",
                    "logical_sensors", "fusion", "sinks", "faults", "outputs", "evaluation"});
  });
  const bool header = errors.attempt([&] { parseHeader(root.requireChild("session"), cfg); });
  const bool local = errors.attempt([&] {
    cfg.local_grid = parseGrid(root.requireChild("local_grid"), false, 0.0);
    cfg.local_heading = parseHeading(root["local_grid"]["heading"]);
    if (header)
      checkCells(root["local_grid"], cfg.local_grid, cfg.limits.max_grid_cells, "max_grid_cells");
  });
  const bool global = local && errors.attempt([&] {
    parseGlobalGrid(root.requireChild("global_grid"), cfg);
    if (header)
      checkCells(root["global_grid"], cfg.global_grid, cfg.limits.max_map_cells, "max_map_cells");
  });
  errors.attempt([&] {
    const ConfigNode pp = root["plugin_paths"];
    pp.expectSequence();
    for (std::size_t i = 0; i < pp.size(); ++i) {
      std::filesystem::path p = pp[i].as<std::string>();
      cfg.plugin_paths.push_back(p.is_absolute() ? p : cfg.dir() / p);
    }
  });

  std::set<std::string> names;
  errors.attempt([&] {
    cfg.drivers =
        parseInstances(root.requireChild("drivers"), EntryKind::kDriver, names, cfg.dir());
    if (cfg.drivers.empty()) root["drivers"].fail("a session needs at least one driver");
  });
  const bool sensors = errors.attempt([&] {
    cfg.logical_sensors =
        parseInstances(root.requireChild("logical_sensors"), EntryKind::kSensor, names, cfg.dir());
    if (cfg.logical_sensors.empty()) {
      root["logical_sensors"].fail("a session needs at least one logical sensor");
    }
  });
  errors.attempt(
      [&] { cfg.fusion = parseInstances(root["fusion"], EntryKind::kFusion, names, cfg.dir()); });
  errors.attempt([&] {
    const ConfigNode list = root["sinks"];
    list.expectSequence();
    ConfigErrorList each;
    for (std::size_t i = 0; i < list.size(); ++i)
      each.attempt([&] { cfg.sinks.push_back(parseSink(list[i], names, cfg.dir())); });
    each.throwIfAny();
  });

  if (sensors) {  // faults name logical sensors
    errors.attempt([&] {
      const ConfigNode faults = root["faults"];
      faults.expectSequence();
      ConfigErrorList each;
      for (std::size_t i = 0; i < faults.size(); ++i)
        each.attempt([&] { cfg.faults.push_back(parseFault(faults[i], cfg.logical_sensors)); });
      each.throwIfAny();
    });
  }
  if (global) errors.attempt([&] { parseEvaluationAndOutputs(root, cfg); });
  errors.throwIfAny();
  return cfg;
}

SessionConfig loadSession(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides,
                          const std::vector<std::pair<YAML::Node, std::string>>& extra_sinks) {
  ConfigNode root = ConfigNode::loadFile(file);
  for (const auto& [entry, origin] : extra_sinks) root.append("sinks", entry, origin);
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError("--set " + o + ": expected key.path=value");
    }
    root.override(o.substr(0, eq), o.substr(eq + 1));
  }
  return parseSession(root);
}

}  // namespace gridfuse
