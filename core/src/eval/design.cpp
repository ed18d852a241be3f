#include "gridfuse/eval/design.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

#include "gridfuse/io/output_dir.hpp"

namespace gridfuse {

namespace {

// One entry of `sensors:`: regular (no fault), empty, full or {shift: [dx_cm, dy_cm]}.
std::optional<FaultConfig> parseCondition(const std::string& sensor, const ConfigNode& c) {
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
      c.fail("expected regular, empty, full or {shift: [dx_cm, dy_cm]}");
    }
    return f;
  }
  c.expectMap({"shift"});
  const ConfigNode sh = c.requireChild("shift");
  if (!sh.isSequence() || sh.size() != 2) sh.fail("expected [dx_cm, dy_cm]");
  f.mode = FaultConfig::Mode::kShift;
  f.dx_cm = sh[0].as<double>();
  f.dy_cm = sh[1].as<double>();
  return f;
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

Experiment parseExperiment(const ConfigNode& e, std::size_t index, const SessionConfig& base) {
  e.expectMap({"name", "sensors", "environment"});
  Experiment x;
  x.name = e.get<std::string>("name", std::to_string(index + 1));
  if (!isPortableName(x.name)) e["name"].fail("'" + x.name + "': " + kPortableNameRule);
  const ConfigNode s = e["sensors"];
  if (s.defined()) {
    std::vector<std::string> names;
    for (const auto& ls : base.logical_sensors) names.push_back(ls.name);
    s.expectMap(names);
    for (const std::string& name : s.keys()) {
      if (auto f = parseCondition(name, s[name])) x.faults.push_back(std::move(*f));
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
               "comparison_alpha", "sign_test_pair", "beta", "delta", "seed"});
  d.name = h.require<std::string>("name");
  if (!isPortableName(d.name)) h["name"].fail("'" + d.name + "': " + kPortableNameRule);
  std::filesystem::path base = h.require<std::string>("base_session");
  d.base_session = base.is_absolute() ? base : file.parent_path() / base;
  if (!std::filesystem::exists(d.base_session)) {
    h["base_session"].fail("session file " + d.base_session.string() + " does not exist");
  }
  d.base = loadSession(d.base_session, base_overrides);
  if (d.base.evaluation_world.empty()) {
    h["base_session"].fail("the base session needs `evaluation: {world: ...}` (the truth map)");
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
      if (m != "OO" && m != "EE" && m != "OE" && m != "EO") ms[i].fail("expected OO, EE, OE or EO");
      d.measures.push_back(m);
    }
  } else {
    d.measures = {"OO", "EE", "OE", "EO"};
  }
  d.repetitions = h.get<int>("repetitions", d.repetitions);
  if (d.repetitions < 2) h["repetitions"].fail("at least 2 repetitions are needed");
  if (d.repetitions > kMaxRepetitions) {
    h["repetitions"].fail("at most " + std::to_string(kMaxRepetitions) + " repetitions");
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
    Experiment x = parseExperiment(ex[i], i, d.base);
    for (const auto& other : d.experiments) {
      if (other.name == x.name) ex[i]["name"].fail("duplicate experiment name '" + x.name + "'");
    }
    d.experiments.push_back(std::move(x));
  }
  return d;
}

SessionConfig experimentSession(const Design& design, const Experiment& experiment,
                                int repetition) {
  SessionConfig cfg = design.base;
  if (!experiment.sets.empty()) {
    // Values anywhere in the session (driver parameters, grids): applied to a copy of the parsed
    // document, which is parsed again; the base stays untouched.
    ConfigNode root = design.base.root.clone();
    for (const auto& [key, value] : experiment.sets) root.override(key, value);
    cfg = parseSession(root);
  }
  cfg.seed = design.seed + static_cast<std::uint64_t>(repetition);
  cfg.faults = experiment.faults;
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
      case FaultConfig::Mode::kShift:
        return "shift " + num(f.dx_cm) + ", " + num(f.dy_cm);
    }
  }
  return "regular";
}

}  // namespace gridfuse
