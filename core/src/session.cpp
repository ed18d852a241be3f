#include "gridfuse/session/session.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "gridfuse/error.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/io/image_io.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/world/world.hpp"

#ifndef GRIDFUSE_VERSION
#define GRIDFUSE_VERSION "0.0.0"
#endif

namespace gridfuse {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* version() { return GRIDFUSE_VERSION; }

std::uint64_t instanceSeed(std::uint64_t session_seed, const std::string& instance) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : instance) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ULL;
  }
  std::uint64_t z = session_seed ^ h;
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

// Runs a plugin call; any exception becomes a host-owned error naming the instance. This runs
// while the plugin's library is mapped (the instance holds it), so the exception object's code
// is still there when it is inspected and destroyed.
template <typename F>
auto guarded(const InstanceConfig& inst, const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ConfigError&) {
    throw;  // already located at the offending key
  } catch (const std::exception& e) {
    throw PluginError("instance '" + inst.name + "' (plugin '" + inst.plugin + "') failed in " +
                      what + ": " + e.what());
  } catch (...) {
    throw PluginError("instance '" + inst.name + "' (plugin '" + inst.plugin + "') failed in " +
                      what + ": unknown exception");
  }
}

std::string fmtNumber(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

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

class Publisher final : public DriverOutput {
 public:
  Publisher(Blackboard& bb, std::string instance, std::set<std::string> channels)
      : bb_(bb), instance_(std::move(instance)), channels_(std::move(channels)) {}
  void publish(const std::string& channel, ChannelValue value) override {
    if (!channels_.count(channel)) {
      throw Error("published on undeclared channel '" + channel + "'");
    }
    bb_.write(instance_ + "/" + channel, std::move(value), time);
    ++published;
  }
  double time = 0.0;
  std::uint64_t published = 0;

 private:
  Blackboard& bb_;
  std::string instance_;
  std::set<std::string> channels_;
};

}  // namespace

struct Session::Impl {
  struct DriverSlot {
    InstanceConfig cfg;
    PluginInfo info;
    std::shared_ptr<Driver> plugin;
    std::unique_ptr<Publisher> out;
    Json params;
  };
  struct SensorSlot {
    InstanceConfig cfg;
    PluginInfo info;
    std::shared_ptr<LogicalSensor> plugin;
    std::uint64_t seen = 0;
    std::optional<LocalGrid> latest;
    Grid global;
    Json params;
  };
  struct FusionSlot {
    InstanceConfig cfg;
    PluginInfo info;
    std::shared_ptr<FusionAlgorithm> plugin;
    Grid global;
    Grid last;  // fused grid of the latest cycle
    std::vector<MeasureRow> rows;
    Json params;
  };
  Blackboard board;
  std::vector<DriverSlot> drivers;
  std::vector<SensorSlot> sensors;
  std::vector<FusionSlot> fusions;
};

namespace {

Json resolvedParams(const Params& p) {
  Json o = Json::object();
  for (const ParamSpec& s : p.specs()) {
    const ConfigNode n = p.node(s.name);
    o[s.name] = n.defined() ? yamlToJson(n.yaml()) : Json(nullptr);
  }
  return o;
}

}  // namespace

Session::Session(SessionConfig config, PluginRegistry& registry, bool strict)
    : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
  for (const auto& ls : config_.logical_sensors) sensor_names_.push_back(ls.name);
  auto context = [&](const InstanceConfig& inst) {
    PluginContext c;
    c.instance = inst.name;
    c.seed = instanceSeed(config_.seed, inst.name);
    c.local_grid = config_.local_grid;
    c.sensors = sensor_names_;
    c.session_dir = config_.dir();
    c.strict = strict;
    return c;
  };
  // Plugin lookups and construction; load errors are reported at the `plugin:` key.
  auto create = [&](const InstanceConfig& inst, auto&& make) {
    try {
      return make(inst.plugin);
    } catch (const PluginLoadError& e) {
      const std::string where = inst.node["plugin"].location() + ": " + inst.node["plugin"].path();
      if (dynamic_cast<const ApiVersionMismatch*>(&e))
        throw ApiVersionMismatch(where + ": " + e.what());
      throw PluginLoadError(where + ": " + e.what());
    }
  };

  Blackboard& bb = impl_->board;
  for (const InstanceConfig& inst : config_.drivers) {
    Impl::DriverSlot d;
    d.cfg = inst;
    d.info = create(
        inst, [&](const std::string& n) { return registry.find(PluginKind::kDriver, n).info; });
    d.plugin = create(inst, [&](const std::string& n) { return registry.createDriver(n); });
    const Params params(inst.params, d.info.params);
    d.params = resolvedParams(params);
    guarded(inst, "configure", [&] { d.plugin->configure(context(inst), params); });
    std::set<std::string> names;
    for (const ChannelSpec& ch : guarded(inst, "channels", [&] { return d.plugin->channels(); })) {
      bb.declare(inst.name + "/" + ch.name, ch.type);
      names.insert(ch.name);
    }
    d.out = std::make_unique<Publisher>(bb, inst.name, std::move(names));
    impl_->drivers.push_back(std::move(d));
  }

  // The robot pose: the configured channel, or the only Pose2D channel any driver publishes.
  std::vector<std::string> pose_channels;
  for (const auto& ch : bb.channels()) {
    if (bb.typeOf(ch) == ChannelType::kPose) pose_channels.push_back(ch);
  }
  const ConfigNode pose_node = config_.root["session"]["pose"];
  if (!config_.pose_channel.empty()) {
    if (bb.typeOf(config_.pose_channel) != ChannelType::kPose) {
      std::string list;
      for (const auto& c : pose_channels) list += (list.empty() ? "" : ", ") + c;
      pose_node.fail("'" + config_.pose_channel + "' is not a Pose2D channel; pose channels: " +
                     (list.empty() ? "(none)" : list));
    }
    pose_channel_ = config_.pose_channel;
  } else if (pose_channels.size() == 1) {
    pose_channel_ = pose_channels.front();
  } else if (pose_channels.empty()) {
    config_.root["drivers"].fail(
        "no driver publishes a Pose2D channel; the session needs the robot pose");
  } else {
    std::string list;
    for (const auto& c : pose_channels) list += (list.empty() ? "" : ", ") + c;
    config_.root["session"].fail("several pose channels (" + list + "); set session.pose");
  }

  for (const InstanceConfig& inst : config_.logical_sensors) {
    Impl::SensorSlot s{inst, {}, nullptr, 0, std::nullopt, Grid(config_.global_grid), {}};
    s.info = create(inst, [&](const std::string& n) {
      return registry.find(PluginKind::kLogicalSensor, n).info;
    });
    s.plugin = create(inst, [&](const std::string& n) { return registry.createLogicalSensor(n); });
    const Params params(inst.params, s.info.params);
    s.params = resolvedParams(params);
    guarded(inst, "configure", [&] { s.plugin->configure(context(inst), params); });
    const ChannelType wants = guarded(inst, "inputType", [&] { return s.plugin->inputType(); });
    const auto has = bb.typeOf(inst.input);
    if (!has) {
      std::string list;
      for (const auto& c : bb.channels()) {
        if (bb.typeOf(c) == wants) list += (list.empty() ? "" : ", ") + c;
      }
      inst.node["input"].fail("no channel '" + inst.input + "'; " + std::string(toString(wants)) +
                              " channels: " + (list.empty() ? "(none)" : list));
    }
    if (*has != wants) {
      inst.node["input"].fail("channel '" + inst.input + "' carries " +
                              std::string(toString(*has)) + " but plugin '" + inst.plugin +
                              "' reads " + std::string(toString(wants)));
    }
    bb.declare("ls/" + inst.name, ChannelType::kLocalGrid);
    impl_->sensors.push_back(std::move(s));
  }

  for (const InstanceConfig& inst : config_.fusion) {
    Impl::FusionSlot f{inst, {}, nullptr, Grid(config_.global_grid), Grid(config_.local_grid),
                       {},   {}};
    f.info = create(
        inst, [&](const std::string& n) { return registry.find(PluginKind::kFusion, n).info; });
    f.plugin = create(inst, [&](const std::string& n) { return registry.createFusion(n); });
    const Params params(inst.params, f.info.params);
    f.params = resolvedParams(params);
    guarded(inst, "configure", [&] { f.plugin->configure(context(inst), params); });
    impl_->fusions.push_back(std::move(f));
  }
}

Session::~Session() = default;

std::vector<std::string> Session::fusionNames() const {
  std::vector<std::string> out;
  for (const auto& f : impl_->fusions) out.push_back(f.cfg.name);
  return out;
}

const Grid& Session::fusedGlobal(const std::string& fusion) const {
  for (const auto& f : impl_->fusions) {
    if (f.cfg.name == fusion) return f.global;
  }
  throw Error("no fusion instance '" + fusion + "'");
}

const Grid& Session::sensorGlobal(const std::string& sensor) const {
  for (const auto& s : impl_->sensors) {
    if (s.cfg.name == sensor) return s.global;
  }
  throw Error("no logical sensor '" + sensor + "'");
}

const std::vector<MeasureRow>& Session::measures(const std::string& fusion) const {
  for (const auto& f : impl_->fusions) {
    if (f.cfg.name == fusion) return f.rows;
  }
  throw Error("no fusion instance '" + fusion + "'");
}

namespace {

Grid applyFault(const Grid& g, const FaultConfig& f) {
  switch (f.mode) {
    case FaultConfig::Mode::kEmpty:
      return Grid(g.geometry(), 0);
    case FaultConfig::Mode::kFull:
      return Grid(g.geometry(), 1);
    case FaultConfig::Mode::kShift: {
      const double c = g.geometry().cellCm();
      return translateCells(g, static_cast<int>(std::trunc(f.dx_cm / c)),
                            static_cast<int>(std::trunc(f.dy_cm / c)));
    }
  }
  return g;
}

std::string measuresCsv(const std::vector<MeasureRow>& rows,
                        const std::vector<std::string>& sensors) {
  std::vector<std::string> extra;
  for (const auto& r : rows) {
    for (const auto& [name, v] : r.report.values) {
      if (std::find(extra.begin(), extra.end(), name) == extra.end()) extra.push_back(name);
    }
  }
  std::string out = "cycle,sensor,TT,FF,TF,FT,UM,type2,weight";
  for (const auto& e : extra) out += "," + e;
  out += "\n";
  for (const auto& r : rows) {
    out += std::to_string(r.cycle) + "," + sensors[static_cast<std::size_t>(r.sensor)] + "," +
           fmtNumber(r.type1.tt) + "," + fmtNumber(r.type1.ff) + "," + fmtNumber(r.type1.tf) + "," +
           fmtNumber(r.type1.ft) + "," + fmtNumber(r.type1.um()) + "," + fmtNumber(r.type2) + "," +
           fmtNumber(r.report.weight);
    for (const auto& e : extra) {
      out += ",";
      for (const auto& [name, v] : r.report.values) {
        if (name == e) {
          out += fmtNumber(v);
          break;
        }
      }
    }
    out += "\n";
  }
  return out;
}

std::string gridCsv(const Grid& g) {
  std::ostringstream s;
  writeCsv(s, g);
  return s.str();
}

}  // namespace

RunResult Session::run(const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  Impl& im = *impl_;
  RunResult result;
  const fs::path out = options.out_dir;
  if (!out.empty()) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw Error("cannot create output folder " + out.string() + ": " + ec.message());
    // A stale manifest would claim success for this run if it fails; remove it first.
    fs::remove(out / "manifest.json", ec);
  }
  const bool show_progress = options.progress && ::isatty(STDERR_FILENO);
  auto last_progress = wall0;

  std::optional<Pose2D> last_pose;
  Pose2D pose;
  std::uint64_t pose_seen = 0;
  int cycle = 0;
  const GridGeometry& lg = config_.local_grid;
  std::vector<Grid> inputs(im.sensors.size(), Grid(lg));

  while (true) {
    std::size_t best = im.drivers.size();
    double best_t = 0.0;
    for (std::size_t d = 0; d < im.drivers.size(); ++d) {
      const auto t =
          guarded(im.drivers[d].cfg, "nextTime", [&] { return im.drivers[d].plugin->nextTime(); });
      if (t && (best == im.drivers.size() || *t < best_t)) {
        best = d;
        best_t = *t;
      }
    }
    if (best == im.drivers.size()) {
      result.end_reason = "input exhausted";
      break;
    }
    if (config_.end.time_s && best_t > *config_.end.time_s) {
      result.end_reason = "time";
      break;
    }
    if (options.realtime) {
      std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(best_t));
    }
    result.sim_time_s = best_t;
    Impl::DriverSlot& drv = im.drivers[best];
    drv.out->time = best_t;
    auto t0 = Clock::now();
    guarded(drv.cfg, "step", [&] { drv.plugin->step(*drv.out); });
    auto t1 = Clock::now();
    result.drivers_s += std::chrono::duration<double>(t1 - t0).count();

    if (im.board.newerThan(pose_channel_, pose_seen)) {
      pose_seen = im.board.stamp(pose_channel_).seq;
      pose = *im.board.latest<Pose2D>(pose_channel_);
      if (last_pose) result.distance_cm += std::hypot(pose.x - last_pose->x, pose.y - last_pose->y);
      last_pose = pose;
    }
    if (config_.end.distance_cm && result.distance_cm >= *config_.end.distance_cm) {
      result.end_reason = "distance";
      break;
    }

    bool fresh = false;
    for (auto& s : im.sensors) {
      if (!im.board.newerThan(s.cfg.input, s.seen)) continue;
      s.seen = im.board.stamp(s.cfg.input).seq;
      const ChannelValue* reading = im.board.latestValue(s.cfg.input);
      auto grid = guarded(s.cfg, "update", [&] { return s.plugin->update(*reading); });
      if (!grid) continue;
      if (!(grid->grid.geometry() == lg)) {
        throw PluginError("instance '" + s.cfg.name + "' (plugin '" + s.cfg.plugin +
                          "') returned a " + std::to_string(grid->grid.rows()) + " x " +
                          std::to_string(grid->grid.cols()) + " grid; the local grid is " +
                          std::to_string(lg.rows()) + " x " + std::to_string(lg.cols()));
      }
      im.board.write("ls/" + s.cfg.name, *grid, best_t);
      s.latest = std::move(*grid);
      fresh = true;
    }
    t0 = Clock::now();
    result.sensors_s += std::chrono::duration<double>(t0 - t1).count();
    if (!fresh) continue;

    // --- one fusion cycle (SPEC 3) ---
    for (std::size_t k = 0; k < im.sensors.size(); ++k) {
      const auto& latest = im.sensors[k].latest;
      inputs[k] = latest ? rigidShift(latest->grid, latest->pose, pose) : Grid(lg);
    }
    for (const FaultConfig& f : config_.faults) {
      if (!f.activeAt(cycle)) continue;
      for (std::size_t k = 0; k < im.sensors.size(); ++k) {
        if (sensor_names_[k] == f.sensor) inputs[k] = applyFault(inputs[k], f);
      }
    }
    if (config_.global_auto) {
      // Grow every global map to cover this cycle's footprint, in steps of at least 5 m so that
      // a building-sized map is reallocated only a few times.
      auto [lo, hi] = footprint(lg, pose);
      const GridGeometry& cur = im.sensors.front().global.geometry();
      const Eigen::Vector2d end = cur.origin() + Eigen::Vector2d(cur.sizeXCm(), cur.sizeYCm());
      const bool first = cycle == 0;
      if (first || lo.x() < cur.origin().x() || lo.y() < cur.origin().y() || hi.x() > end.x() ||
          hi.y() > end.y()) {
        const Eigen::Vector2d margin(500, 500);
        if (first) {
          const double c = cur.cellCm();
          lo = (lo / c).array().floor().matrix() * c;
          const GridGeometry g0(1, 1, c, lo);
          for (auto& s : im.sensors) s.global = Grid(g0);
          for (auto& f : im.fusions) f.global = Grid(g0);
        }
        for (auto& s : im.sensors) s.global = growToInclude(s.global, lo - margin, hi + margin);
        for (auto& f : im.fusions) f.global = growToInclude(f.global, lo - margin, hi + margin);
      }
    }
    for (std::size_t k = 0; k < im.sensors.size(); ++k) {
      paste(im.sensors[k].global, inputs[k], pose, config_.global_update);
    }
    CycleView view{cycle, pose, &inputs, {}};
    const FusionInput in{cycle, &inputs, pose};
    for (auto& f : im.fusions) {
      FusionOutput fo = guarded(f.cfg, "fuse", [&] { return f.plugin->fuse(in); });
      if (!(fo.fused.geometry() == lg)) {
        throw PluginError("instance '" + f.cfg.name + "' (plugin '" + f.cfg.plugin +
                          "') returned a fused grid that does not match the local grid");
      }
      if (!fo.sensors.empty() && fo.sensors.size() != inputs.size()) {
        throw PluginError("instance '" + f.cfg.name + "' (plugin '" + f.cfg.plugin +
                          "') reported " + std::to_string(fo.sensors.size()) +
                          " sensors, the session has " + std::to_string(inputs.size()));
      }
      std::vector<double> raw2(inputs.size());
      for (std::size_t k = 0; k < inputs.size(); ++k) raw2[k] = typeIIRaw(inputs[k], fo.fused);
      const std::vector<double> t2 = typeIINormalized(raw2);
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        MeasureRow row{cycle, static_cast<int>(k), typeI(inputs[k], fo.fused), t2[k],
                       fo.sensors.empty() ? SensorReport{} : fo.sensors[k]};
        f.rows.push_back(std::move(row));
      }
      paste(f.global, fo.fused, pose, config_.global_update);
      if (options.save_cycles && !out.empty()) {
        char dir[16];
        std::snprintf(dir, sizeof dir, "%04d", cycle);
        writeFileAtomic(out / "cycles" / dir / ("fused_" + f.cfg.name + ".csv"), gridCsv(fo.fused));
      }
      f.last = std::move(fo.fused);
    }
    for (const auto& f : im.fusions) view.fused.emplace_back(f.cfg.name, &f.last);
    if (options.save_cycles && !out.empty()) {
      char dir[16];
      std::snprintf(dir, sizeof dir, "%04d", cycle);
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        writeFileAtomic(out / "cycles" / dir / ("ls_" + sensor_names_[k] + ".csv"),
                        gridCsv(inputs[k]));
      }
    }
    if (observer_) observer_(view);
    result.fusion_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++cycle;
    result.cycles = cycle;
    if (show_progress && Clock::now() - last_progress > std::chrono::milliseconds(200)) {
      last_progress = Clock::now();
      const double el = std::chrono::duration<double>(last_progress - wall0).count();
      std::fprintf(stderr, "\rcycle %d  distance %.1f cm  %.0f cycles/s   ", cycle,
                   result.distance_cm, cycle / std::max(el, 1e-9));
    }
    if (config_.end.cycles && cycle >= *config_.end.cycles) {
      result.end_reason = "cycles";
      break;
    }
  }
  if (show_progress) std::fprintf(stderr, "\n");

  for (const auto& d : im.drivers) {
    result.skipped_lines +=
        guarded(d.cfg, "stats", [&] { return d.plugin->stats(); }).skipped_lines;
  }
  const auto outputs0 = Clock::now();
  result.wall_s = std::chrono::duration<double>(outputs0 - wall0).count();
  if (out.empty()) return result;

  // --- outputs: every file atomically, the manifest last ---
  auto has = [&](const char* fmt) {
    return std::find(config_.formats.begin(), config_.formats.end(), fmt) != config_.formats.end();
  };
  auto writeMap = [&](const fs::path& base, const Grid& g, bool map_server) {
    if (has("csv")) writeFileAtomic(base.string() + ".csv", gridCsv(g));
    if (map_server && has("pgm")) {
      writeFileAtomic(base.string() + ".pgm", encodeMapPgm(g));
      writeFileAtomic(base.string() + ".yaml", mapServerYaml(g, base.filename().string() + ".pgm"));
    }
    if (has("png")) writeFileAtomic(base.string() + ".png", encodeCountPng(g, defaultPngScale(g)));
  };
  for (const auto& f : im.fusions) {
    writeMap(out / "global" / f.cfg.name, f.global, true);
    writeFileAtomic(out / "measures" / (f.cfg.name + ".csv"), measuresCsv(f.rows, sensor_names_));
  }
  for (const auto& s : im.sensors) writeMap(out / "ls" / s.cfg.name, s.global, false);

  // summary.md: cycles, pictures and, with a truth map, the SPEC 8 measures of every map.
  std::optional<Grid> truth;
  if (!config_.evaluation_world.empty()) {
    truth = truthMap(loadWorld(config_.evaluation_world));
    writeFileAtomic(out / "truth.csv", gridCsv(*truth));
    writeFileAtomic(out / "truth.png", encodeCountPng(*truth, defaultPngScale(*truth)));
  }
  std::ostringstream md;
  md << "# Session " << config_.name << "\n\n"
     << "- cycles: " << result.cycles << "\n- distance: " << fmtNumber(result.distance_cm)
     << " cm\n"
     << "- ended by: " << result.end_reason << "\n- seed: " << config_.seed << "\n"
     << "- logical sensors: " << sensor_names_.size()
     << ", fusion algorithms: " << im.fusions.size() << "\n\n";
  auto qualityRow = [&](const std::string& name, const Grid& g, const std::string& link) {
    md << "| " << name << " |";
    if (truth) {
      const MapQuality q = mapQuality(g.data(), truth->data());
      char buf[128];
      std::snprintf(buf, sizeof buf, " %.3f | %.3f | %.3f | %.3f |", q.oo, q.ee, q.oe, q.eo);
      md << buf;
    }
    md << " " << (link.empty() ? "" : "![" + name + "](" + link + ")") << " |\n";
  };
  auto header = [&](const char* what) {
    md << "| " << what << " |" << (truth ? " OO ↑ | EE ↑ | OE ↓ | EO ↓ |" : "") << " map |\n|---|"
       << (truth ? "---|---|---|---|" : "") << "---|\n";
  };
  if (truth && im.fusions.size() + im.sensors.size() > 0) {
    md << "Map quality against the truth map of " << config_.evaluation_world.filename().string()
       << " (SPEC 8, first " << truth->rows() << " x " << truth->cols() << " cells).\n\n";
  }
  const bool png = has("png");
  if (!im.fusions.empty()) {
    header("fusion");
    for (const auto& f : im.fusions)
      qualityRow(f.cfg.name, f.global, png ? "global/" + f.cfg.name + ".png" : "");
    md << "\n";
  }
  header("logical sensor");
  for (const auto& s : im.sensors)
    qualityRow(s.cfg.name, s.global, png ? "ls/" + s.cfg.name + ".png" : "");
  if (truth) md << "\nTruth map: ![truth](truth.png)\n";
  writeFileAtomic(out / "summary.md", md.str());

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
  Json plugins = Json::array();
  auto addPlugin = [&](const InstanceConfig& c, const PluginInfo& info, const Json& params) {
    plugins.push_back({{"instance", c.name},
                       {"kind", toString(info.kind)},
                       {"plugin", info.name},
                       {"version", info.version},
                       {"params", params}});
  };
  Json drivers = Json::array();
  for (const auto& d : im.drivers) {
    addPlugin(d.cfg, d.info, d.params);
    const DriverStats st = d.plugin->stats();
    drivers.push_back({{"name", d.cfg.name},
                       {"readings", d.out->published},
                       {"skipped_lines", st.skipped_lines},
                       {"ignored_lines", st.ignored_lines}});
  }
  Json sensors = Json::array();
  for (const auto& s : im.sensors) {
    addPlugin(s.cfg, s.info, s.params);
    Json counters = Json::object();
    for (const auto& [name, value] : s.plugin->counters()) counters[name] = value;
    sensors.push_back({{"name", s.cfg.name}, {"counters", counters}});
  }
  for (const auto& f : im.fusions) addPlugin(f.cfg, f.info, f.params);
  m["plugins"] = plugins;
  m["drivers"] = drivers;
  m["logical_sensors"] = sensors;
  m["config"] = yamlToJson(config_.root.yaml());
  // Wall times are the only non-deterministic fields; they are kept apart so tests can ignore them.
  result.output_s = std::chrono::duration<double>(Clock::now() - outputs0).count();
  result.wall_s += result.output_s;
  m["wall_time_s"] = result.wall_s;
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  m["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  m["timing_s"] = {{"drivers", result.drivers_s},
                   {"logical_sensors", result.sensors_s},
                   {"fusion", result.fusion_s},
                   {"outputs", result.output_s}};
  writeFileAtomic(out / "manifest.json", m.dump(2) + "\n");
  return result;
}

}  // namespace gridfuse
