#include "gridfuse/eval/design.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>
#include <sstream>

#include "gridfuse/error.hpp"
#include "gridfuse/io/output_dir.hpp"
#include "gridfuse/session/session.hpp"

namespace gridfuse {

namespace {

double fraction(const ConfigNode& n) {
  const double v = n.as<double>();
  if (!(v >= 0 && v <= 1)) n.fail("expected a fraction within [0, 1]");
  return v;
}

// The faults of a real range sensor in one entry of `sensors:` (designs on logs), in file order.
void parseScanFaults(const std::string& sensor, const ConfigNode& c, Experiment& x) {
  for (const std::string& key : c.keys()) {
    if (key == "shift") continue;  // a fault of the local grid (parseCondition)
    const ConfigNode v = c[key];
    ScanFault f;
    if (key == "noise_cm") {
      f.kind = ScanFault::Kind::kNoise;
      f.value = v.as<double>();
      if (!(f.value >= 0)) v.fail("must be >= 0");
    } else if (key == "dropout_beams") {
      f.kind = ScanFault::Kind::kDropBeams;
      f.value = fraction(v);
    } else if (key == "dropout_scans") {
      f.kind = ScanFault::Kind::kDropScans;
      f.value = fraction(v);
    } else if (key == "mount") {
      if (!v.isSequence() || v.size() != 3) v.fail("expected [dx_cm, dy_cm, yaw_deg]");
      f.kind = ScanFault::Kind::kMount;
      f.mount = {v[0].as<double>(), v[1].as<double>(), degToRad(v[2].as<double>()), 0.0};
    } else if (key == "time_offset_s") {
      f.kind = ScanFault::Kind::kTimeOffset;
      f.value = v.as<double>();
    } else if (key == "phantom") {
      v.expectMap({"count", "radius_cm"});
      f.kind = ScanFault::Kind::kPhantom;
      f.count = v.get<int>("count", 20);
      f.value = v.get<double>("radius_cm", 30.0);
      if (f.count < 1 || f.count > 100000) v["count"].fail("expected 1 to 100000 phantoms");
      if (!(f.value > 0)) v["radius_cm"].fail("must be positive");
    }
    x.scan_faults.emplace_back(sensor, f);
  }
}

// One entry of `sensors:`: regular (no fault), empty, full, or a map of faults: {shift: [dx_cm,
// dy_cm]} and, in designs on logs, the faults of real range sensors.
std::optional<FaultConfig> parseCondition(const std::string& sensor, const ConfigNode& c,
                                          bool on_log, Experiment& x) {
  FaultConfig f;
  f.sensor = sensor;
  f.node = c;
  if (c.isScalar()) {
    const std::string mode = c.as<std::string>();
    if (mode == "regular") return std::nullopt;
    if (mode == "empty") {
      f.mode = FaultConfig::Mode::kEmpty;
    } else if (mode == "full") {
      f.mode = FaultConfig::Mode::kFull;
    } else {
      c.fail("expected regular, empty, full or a map of faults ({shift: [dx_cm, dy_cm]}" +
             std::string(on_log ? ", noise_cm, dropout_beams, dropout_scans, mount, "
                                  "time_offset_s, phantom)"
                                : ")"));
    }
    return f;
  }
  if (on_log) {
    c.expectMap({"shift", "noise_cm", "dropout_beams", "dropout_scans", "mount", "time_offset_s",
                 "phantom"});
    parseScanFaults(sensor, c, x);
  } else {
    c.expectMap({"shift"});
  }
  const ConfigNode sh = c["shift"];
  if (!sh.defined()) return std::nullopt;
  if (!sh.isSequence() || sh.size() != 2) sh.fail("expected [dx_cm, dy_cm]");
  f.mode = FaultConfig::Mode::kShift;
  f.dx_cm = sh[0].as<double>();
  f.dy_cm = sh[1].as<double>();
  return f;
}

ScanSplit parseSplit(const ConfigNode& n, ScanSplit s, const SessionConfig& base,
                     bool sensor_allowed) {
  if (sensor_allowed) {
    n.expectMap({"sensor", "parts", "by"});
    s.sensor = n.require<std::string>("sensor");
    const bool known = std::any_of(base.logical_sensors.begin(), base.logical_sensors.end(),
                                   [&](const InstanceConfig& ls) { return ls.name == s.sensor; });
    if (!known) n["sensor"].fail("no logical sensor '" + s.sensor + "' in the base session");
  } else {
    n.expectMap({"parts", "by"});
    if (s.sensor.empty()) n.fail("the design names no sensor to split (design.split.sensor)");
  }
  s.parts = n.get<int>("parts", s.parts);
  if (s.parts < 1 || s.parts > 64) n["parts"].fail("expected 1 to 64 parts");
  if (n["by"].defined()) {
    const std::string by = n["by"].as<std::string>();
    if (by == "every") {
      s.by = ScanSplit::By::kEvery;
    } else if (by == "chunks") {
      s.by = ScanSplit::By::kChunks;
    } else if (by == "beams") {
      s.by = ScanSplit::By::kBeams;
    } else if (by == "random") {
      s.by = ScanSplit::By::kRandom;
    } else {
      n["by"].fail("expected every, chunks, beams or random");
    }
  }
  return s;
}

// The logical sensors of a session of this experiment: the base session's, the split one
// replaced by its parts.
std::vector<std::string> sessionSensors(const SessionConfig& base, const ScanSplit& split) {
  std::vector<std::string> out;
  for (const auto& ls : base.logical_sensors) {
    if (ls.name != split.sensor) {
      out.push_back(ls.name);
      continue;
    }
    for (int k = 1; k <= split.parts; ++k) out.push_back(ls.name + "_" + std::to_string(k));
  }
  return out;
}

HeldOutProtocol parseHeldOut(const ConfigNode& n) {
  n.expectMap({"every", "split", "min_observations", "occupied_above", "max_range_cm"});
  HeldOutProtocol p;
  if (n["every"].defined() == n["split"].defined()) {
    n.fail(
        "expected either every: N (every N-th scan held out) or split: F (the first F of the "
        "scans map, the rest are held out)");
  }
  if (n["every"].defined()) {
    p.kind = HeldOutProtocol::Kind::kEvery;
    p.every = n["every"].as<int>();
    if (p.every < 2) n["every"].fail("expected at least 2");
  } else {
    p.kind = HeldOutProtocol::Kind::kSplit;
    p.split = n["split"].as<double>();
    if (!(p.split > 0 && p.split < 1)) n["split"].fail("expected a fraction within (0, 1)");
  }
  p.min_observations = n.get<int>("min_observations", p.min_observations);
  if (p.min_observations < 1) n["min_observations"].fail("expected at least 1");
  p.occupied_above = n.get<double>("occupied_above", p.occupied_above);
  if (!(p.occupied_above >= 0 && p.occupied_above < 1))
    n["occupied_above"].fail("expected a fraction within [0, 1)");
  p.max_range_cm = n.get<double>("max_range_cm", p.max_range_cm);
  if (!(p.max_range_cm >= 0)) n["max_range_cm"].fail("must be >= 0");
  return p;
}

// `environment:`: lights off from a cycle, and any session values to set.
void parseEnvironment(const ConfigNode& env, Experiment& x) {
  env.expectMap({"lights_off_from_cycle", "set"});
  std::ostringstream desc;
  if (env["lights_off_from_cycle"].defined()) {
    const int c = env["lights_off_from_cycle"].as<int>();
    if (c < 0) env["lights_off_from_cycle"].fail("must be >= 0");
    // The simulator driver (the first driver) takes the lights-off cycle as a parameter.
    x.sets.emplace_back("drivers[0].params.lights_off_from_cycle", YAML::Node(c));
    desc << (c == 0 ? "lights off" : "lights off from cycle " + std::to_string(c));
  }
  const ConfigNode set = env["set"];
  if (set.defined()) {
    if (!set.isMap()) set.fail("expected a map of key.path: value");
    for (const std::string& k : set.keys()) {
      x.sets.emplace_back(k, YAML::Clone(set[k].yaml()));
      desc << (desc.tellp() > 0 ? "; " : "") << k << " = " << YAML::Dump(set[k].yaml());
    }
  }
  x.environment = desc.str();
}

Experiment parseExperiment(const ConfigNode& e, std::size_t index, const Design& d) {
  const bool on_log = d.heldout.has_value();
  if (on_log) {
    e.expectMap({"name", "sensors", "environment", "split"});
  } else {
    e.expectMap({"name", "sensors", "environment"});
  }
  Experiment x;
  x.name = e.get<std::string>("name", std::to_string(index + 1));
  if (!isPortableName(x.name)) e["name"].fail("'" + x.name + "': " + kPortableNameRule);
  if (on_log) {
    x.split = e["split"].defined() ? parseSplit(e["split"], d.default_split, d.base, false)
                                   : d.default_split;
  }
  x.sensors = sessionSensors(d.base, x.split);
  const ConfigNode s = e["sensors"];
  if (s.defined()) {
    s.expectMap(x.sensors);
    for (const std::string& name : s.keys()) {
      if (auto f = parseCondition(name, s[name], on_log, x)) x.faults.push_back(std::move(*f));
    }
  }
  if (e["environment"].defined()) parseEnvironment(e["environment"], x);
  return x;
}

}  // namespace

Design loadDesign(const std::filesystem::path& file,
                  const std::vector<std::string>& base_overrides) {
  const ConfigNode root = ConfigNode::loadFile(file);
  root.expectMap({"design", "experiments"});
  Design d;
  d.file = file;
  const ConfigNode h = root.requireChild("design");
  h.expectMap({"name", "base_session", "algorithms", "measures", "repetitions", "alpha",
               "comparison_alpha", "sign_test_pair", "beta", "delta", "seed", "heldout", "split",
               "equivalence_margins", "bootstrap_resamples"});
  d.name = h.require<std::string>("name");
  if (!isPortableName(d.name)) h["name"].fail("'" + d.name + "': " + kPortableNameRule);
  std::filesystem::path base = h.require<std::string>("base_session");
  d.base_session = base.is_absolute() ? base : file.parent_path() / base;
  if (!std::filesystem::exists(d.base_session)) {
    h["base_session"].fail("session file " + d.base_session.string() + " does not exist");
  }
  d.base = loadSession(d.base_session, base_overrides);
  if (h["heldout"].defined()) {
    d.heldout = parseHeldOut(h["heldout"]);
    if (h["split"].defined()) d.default_split = parseSplit(h["split"], {}, d.base, true);
    const auto& sensors = d.base.logical_sensors;
    if (sensors.empty()) h["base_session"].fail("the base session has no logical sensor");
    const std::string split = d.default_split.sensor;
    d.scan_channel = sensors.front().input;
    for (const auto& ls : sensors) {
      if (ls.name == split) d.scan_channel = ls.input;
    }
    for (const auto& ls : sensors) {
      if (ls.input != d.scan_channel) {
        ls.node["input"].fail("in a held-out design every logical sensor maps the same scans ('" +
                              d.scan_channel + "'); the held-out scans must reach none of them");
      }
    }
  } else if (h["split"].defined()) {
    h["split"].fail("a split needs heldout: (designs on logs)");
  } else if (d.base.evaluation_world.empty()) {
    h["base_session"].fail(
        "the base session needs `evaluation: {world: ...}` (the truth map), or the design "
        "`heldout:` (a reference from withheld scans of a log)");
  }
  const ConfigNode algs = h.requireChild("algorithms");
  algs.expectSequence();
  for (std::size_t i = 0; i < algs.size(); ++i) {
    const std::string a = algs[i].as<std::string>();
    const bool known = std::any_of(d.base.fusion.begin(), d.base.fusion.end(),
                                   [&](const InstanceConfig& f) { return f.name == a; });
    if (!known) {
      std::string list;
      for (const auto& f : d.base.fusion) list += (list.empty() ? "" : ", ") + f.name;
      algs[i].fail("no fusion instance '" + a + "' in the base session; it has: " + list);
    }
    if (std::find(d.algorithms.begin(), d.algorithms.end(), a) != d.algorithms.end())
      algs[i].fail("listed twice");
    d.algorithms.push_back(a);
  }
  if (d.algorithms.size() < 2) algs.fail("compare at least two algorithms");
  const ConfigNode ms = h["measures"];
  if (ms.defined()) {
    ms.expectSequence();
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::string m = ms[i].as<std::string>();
      const bool lab = std::find(kLabMeasures.begin(), kLabMeasures.end(), m) != kLabMeasures.end();
      const bool log = std::find(kHeldOutMeasures.begin(), kHeldOutMeasures.end() - 1, m) !=
                       kHeldOutMeasures.end() - 1;
      if (!lab && !(log && d.heldout)) {
        ms[i].fail(d.heldout ? "expected OO, EE, OE, EO, cell_accuracy, brier, log_loss, auc or "
                               "boundary_sharpness"
                             : "expected OO, EE, OE or EO" +
                                   std::string(log ? " (" + m + " needs heldout:)" : ""));
      }
      if (std::find(d.measures.begin(), d.measures.end(), m) != d.measures.end())
        ms[i].fail("listed twice");
      d.measures.push_back(m);
    }
  } else {
    d.measures = {"OO", "EE", "OE", "EO"};
    if (d.heldout) d.measures = {"cell_accuracy", "brier", "log_loss", "auc", "boundary_sharpness"};
  }
  d.repetitions = h.get<int>("repetitions", d.repetitions);
  if (d.repetitions < 2) h["repetitions"].fail("at least 2 repetitions are needed");
  if (d.repetitions > kMaxRepetitions) {
    h["repetitions"].fail("at most " + std::to_string(kMaxRepetitions) + " repetitions");
  }
  if (d.heldout) {
    // The margins of the published protocol (Berlenko & Krinkin 2026) unless the design says.
    d.equivalence_margins = {
        {"cell_accuracy", 0.02}, {"boundary_sharpness", 0.03}, {"brier", 0.01}};
    if (const ConfigNode em = h["equivalence_margins"]; em.defined()) {
      if (!em.isMap()) em.fail("expected a map of measure: margin");
      d.equivalence_margins.clear();
      for (const std::string& m : em.keys()) {
        if (std::find(d.measures.begin(), d.measures.end(), m) == d.measures.end())
          em[m].fail("'" + m + "' is not one of the design's measures");
        const double v = em[m].as<double>();
        if (!(v > 0)) em[m].fail("a margin must be positive");
        d.equivalence_margins.emplace_back(m, v);
      }
    }
    d.bootstrap_resamples = h.get<int>("bootstrap_resamples", d.bootstrap_resamples);
    if (d.bootstrap_resamples < 10 || d.bootstrap_resamples > 1000000)
      h["bootstrap_resamples"].fail("expected 10 to 1000000 resamples");
  } else {
    for (const char* k : {"equivalence_margins", "bootstrap_resamples"}) {
      if (h[k].defined()) h[k].fail("needs heldout: (designs on logs)");
    }
  }
  d.alpha = h.get<double>("alpha", d.alpha);
  d.beta = h.get<double>("beta", d.beta);
  d.delta = h.get<double>("delta", d.delta);
  if (!(d.alpha > 0 && d.alpha < 1)) h["alpha"].fail("must be within (0, 1)");
  d.comparison_alpha = h.get<double>("comparison_alpha", d.alpha);
  if (!(d.comparison_alpha > 0 && d.comparison_alpha < 1))
    h["comparison_alpha"].fail("must be within (0, 1)");
  if (!(d.beta > 0 && d.beta < 1)) h["beta"].fail("must be within (0, 1)");
  if (!(d.delta > 0)) h["delta"].fail("must be positive");
  d.seed = h.get<unsigned long>("seed", d.seed);
  if (const ConfigNode pair = h["sign_test_pair"]; pair.defined()) {
    if (!pair.isSequence() || pair.size() != 2) pair.fail("expected [algorithm, algorithm]");
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string a = pair[i].as<std::string>();
      if (std::find(d.algorithms.begin(), d.algorithms.end(), a) == d.algorithms.end())
        pair[i].fail("'" + a + "' is not one of the design's algorithms");
      d.sign_test_pair.push_back(a);
    }
    if (d.sign_test_pair[0] == d.sign_test_pair[1]) pair.fail("expected two different algorithms");
  }

  const ConfigNode ex = root.requireChild("experiments");
  ex.expectSequence();
  if (ex.size() == 0) ex.fail("at least one experiment is needed");
  for (std::size_t i = 0; i < ex.size(); ++i) {
    Experiment x = parseExperiment(ex[i], i, d);
    for (const auto& other : d.experiments) {
      if (other.name == x.name) ex[i]["name"].fail("duplicate experiment name '" + x.name + "'");
    }
    d.experiments.push_back(std::move(x));
  }
  return d;
}

namespace {

// The split sensor's entry replaced by its parts (same plugin, input and parameters), and in
// every fusion parameter that is a table by sensor name (`initial_weights`, `initial`,
// `sensors`) its entry copied to each part.
void splitSensor(ConfigNode& root, const ScanSplit& split) {
  const YAML::Node sensors = root["logical_sensors"].yaml();
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const YAML::Node& ls : sensors) {
    if (ls["name"].as<std::string>() != split.sensor) {
      seq.push_back(YAML::Clone(ls));
      continue;
    }
    for (int k = 1; k <= split.parts; ++k) {
      YAML::Node part = YAML::Clone(ls);
      part["name"] = split.sensor + "_" + std::to_string(k);
      seq.push_back(part);
    }
  }
  root.override("logical_sensors", seq);
  // Collected first: an override rebinds nodes of the document being walked.
  std::vector<std::pair<std::string, YAML::Node>> tables;
  const YAML::Node fusion = root["fusion"].yaml();
  for (std::size_t i = 0; i < fusion.size(); ++i) {
    const YAML::Node params = fusion[i]["params"];
    if (!params || !params.IsMap()) continue;
    for (const auto& param : params) {
      const YAML::Node w = param.second;
      if (!w.IsMap() || !w[split.sensor]) continue;
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : w) {
        const std::string name = kv.first.as<std::string>();
        if (name != split.sensor) {
          out[name] = YAML::Clone(kv.second);
          continue;
        }
        for (int k = 1; k <= split.parts; ++k)
          out[split.sensor + "_" + std::to_string(k)] = YAML::Clone(kv.second);
      }
      tables.emplace_back(
          "fusion[" + std::to_string(i) + "].params." + param.first.as<std::string>(), out);
    }
  }
  for (const auto& [key, value] : tables) root.override(key, value);
}

// Which training scans each logical sensor of the session maps, and its real-sensor faults.
std::vector<ScanFilter> scanFilters(const Design& design, const Experiment& x, int repetition,
                                    const SessionConfig& cfg, const LogPlan& log) {
  const std::vector<std::uint8_t>& held = log.held_out;
  std::vector<std::size_t> train;
  for (std::size_t i = 0; i < held.size(); ++i) {
    if (held[i] == 0) train.push_back(i);
  }
  const ScanSplit& split = x.split;
  const auto K = static_cast<std::size_t>(std::max(split.parts, 1));
  std::vector<std::size_t> owner(train.size(), 0);  // part of each training scan
  if (split.by == ScanSplit::By::kRandom) {
    std::mt19937_64 rng(
        instanceSeed(design.seed + static_cast<std::uint64_t>(repetition), "split"));
    std::uniform_int_distribution<std::size_t> pick(0, K - 1);
    for (std::size_t& o : owner) o = pick(rng);
  }
  for (std::size_t t = 0; t < train.size(); ++t) {
    if (split.by == ScanSplit::By::kEvery) owner[t] = t % K;
    if (split.by == ScanSplit::By::kChunks) owner[t] = t * K / train.size();
  }
  const auto all = std::make_shared<std::vector<std::uint8_t>>(held.size());
  for (std::size_t i = 0; i < held.size(); ++i) (*all)[i] = held[i] == 0 ? 1 : 0;
  std::vector<ScanFilter> out;
  for (const InstanceConfig& ls : cfg.logical_sensors) {
    ScanFilter f;
    f.sensor = ls.name;
    f.scans = all;
    f.track = log.track;
    f.max_range_cm = design.heldout->max_range_cm;
    for (std::size_t k = 0; k < K && !split.sensor.empty(); ++k) {
      if (ls.name != split.sensor + "_" + std::to_string(k + 1)) continue;
      if (split.by == ScanSplit::By::kBeams) {
        f.beam_every = static_cast<int>(K);
        f.beam_phase = static_cast<int>(k);
      } else {
        auto mine = std::make_shared<std::vector<std::uint8_t>>(held.size(), 0);
        for (std::size_t t = 0; t < train.size(); ++t) {
          if (owner[t] == k) (*mine)[train[t]] = 1;
        }
        f.scans = std::move(mine);
      }
    }
    for (const auto& [sensor, fault] : x.scan_faults) {
      if (sensor == ls.name) f.faults.push_back(fault);
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

SessionConfig experimentSession(const Design& design, const Experiment& experiment, int repetition,
                                const LogPlan* log) {
  SessionConfig cfg = design.base;
  const bool split = design.heldout && !experiment.split.sensor.empty();
  if (!experiment.sets.empty() || split) {
    // Values anywhere in the session (driver parameters, grids): applied to a copy of the parsed
    // document, which is parsed again; the base stays untouched.
    ConfigNode root = design.base.root.clone();
    for (const auto& [key, value] : experiment.sets) root.override(key, value);
    if (split) splitSensor(root, experiment.split);
    cfg = parseSession(root);
  }
  cfg.seed = design.seed + static_cast<std::uint64_t>(repetition);
  cfg.faults = experiment.faults;
  // A design runs its sessions offline and several at once: a base session's live views and
  // bridges (one port, one ROS node name) are for watching that session, not its repetitions.
  cfg.sinks.clear();
  if (design.heldout) {
    if (log == nullptr) throw Error("the sessions of a held-out design need its log plan");
    cfg.scan_filters = scanFilters(design, experiment, repetition, cfg, *log);
  }
  std::vector<InstanceConfig> fusion;
  for (const std::string& a : design.algorithms) {
    for (const InstanceConfig& f : cfg.fusion) {
      if (f.name == a) fusion.push_back(f);
    }
  }
  cfg.fusion = std::move(fusion);
  return cfg;
}

std::string conditionText(const Experiment& e, const std::string& sensor) {
  if (std::find(e.sensors.begin(), e.sensors.end(), sensor) == e.sensors.end()) return "absent";
  std::string real;
  for (const auto& [name, f] : e.scan_faults) {
    if (name != sensor) continue;
    char b[96];
    switch (f.kind) {
      case ScanFault::Kind::kNoise:
        std::snprintf(b, sizeof b, "noise %.4g cm", f.value);
        break;
      case ScanFault::Kind::kDropBeams:
        std::snprintf(b, sizeof b, "beam dropout %.4g", f.value);
        break;
      case ScanFault::Kind::kDropScans:
        std::snprintf(b, sizeof b, "scan dropout %.4g", f.value);
        break;
      case ScanFault::Kind::kMount:
        std::snprintf(b, sizeof b, "mount off %.4g, %.4g cm, %.4g deg", f.mount.x, f.mount.y,
                      radToDeg(f.mount.yaw));
        break;
      case ScanFault::Kind::kTimeOffset:
        std::snprintf(b, sizeof b, "time offset %.4g s", f.value);
        break;
      case ScanFault::Kind::kPhantom:
        std::snprintf(b, sizeof b, "%d phantoms of %.4g cm", f.count, f.value);
        break;
    }
    real += (real.empty() ? "" : "; ") + std::string(b);
  }
  const auto num = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  for (const FaultConfig& f : e.faults) {
    if (f.sensor != sensor) continue;
    switch (f.mode) {
      case FaultConfig::Mode::kEmpty:
        return "empty";
      case FaultConfig::Mode::kFull:
        return "full";
      case FaultConfig::Mode::kShift: {
        std::string text = "shift " + num(f.dx_cm) + ", " + num(f.dy_cm);
        return real.empty() ? text : text.append("; ").append(real);
      }
    }
  }
  return real.empty() ? "regular" : real;
}

}  // namespace gridfuse
