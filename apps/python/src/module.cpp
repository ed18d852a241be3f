// gridfuse._core: the C++ side of the Python package. Sessions, maps as NumPy arrays, designs.
// The Pythonic surface (argument conversion, docs) is gridfuse/__init__.py.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <memory>
#include <optional>

#include "gridfuse/error.hpp"
#include "gridfuse/eval/analysis.hpp"
#include "gridfuse/eval/outputs.hpp"
#include "gridfuse/io/output_dir.hpp"
#include "gridfuse/registry/registry.hpp"
#include "gridfuse/report/evaluation_report.hpp"
#include "gridfuse/report/session_report.hpp"
#include "gridfuse/session/outputs.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace gridfuse::python {

namespace {

// A session with the registry its plugins came from (destroyed after it).
class PySession {
 public:
  PySession(const fs::path& file, std::optional<std::uint64_t> seed,
            const std::vector<std::string>& overrides, const std::vector<fs::path>& plugin_path,
            bool strict, bool progress, int threads)
      : config_(load(file, seed, overrides)),
        registry_(SearchPath{plugin_path, config_.plugin_paths}.resolve()),
        session_(std::make_unique<Session>(config_, registry_, strict)) {
    if (threads < 0)
      throw Error("threads must be 0 (one per core) or more, got " + std::to_string(threads));
    options_.progress = progress;
    options_.threads = threads;
  }

  bool step() {
    py::gil_scoped_release release;
    return session_->step(options_);
  }

  void run() {
    // One cycle at a time, so that Ctrl-C (a pending Python signal) stops between cycles.
    while (step()) {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  [[nodiscard]] const Session& session() const { return *session_; }
  [[nodiscard]] const SessionConfig& config() const { return config_; }

  void write(const fs::path& out, bool force) const {
    RunResult result = session_->result();
    py::gil_scoped_release release;
    OutputDir dir(out, "run", force);
    report::writeSessionOutputs(*session_, result, dir.staging(), options_.threads);
    dir.commit();
  }

 private:
  static SessionConfig load(const fs::path& file, std::optional<std::uint64_t> seed,
                            const std::vector<std::string>& overrides) {
    SessionConfig c = loadSession(file, overrides);
    if (seed) c.seed = *seed;
    return c;
  }

  SessionConfig config_;
  PluginRegistry registry_;
  std::unique_ptr<Session> session_;
  RunOptions options_;
};

// A grid as a 2-D array [row = X index, column = Y index]. Once the run has ended the session's
// maps no longer change, so the array is a read-only view kept alive with the session; before,
// maps grow and are replaced every cycle, so it is a copy.
template <typename T>
py::array gridArray(const BasicGrid<T>& grid, const py::object& owner, bool view) {
  const std::vector<py::ssize_t> shape{grid.rows(), grid.cols()};
  if (view) {
    py::array_t<T> a(shape, {}, grid.data().data(), owner);
    a.attr("setflags")(py::arg("write") = false);
    return a;
  }
  py::array_t<T> a(shape);
  std::memcpy(a.mutable_data(), grid.data().data(),
              sizeof(T) * static_cast<std::size_t>(grid.data().size()));
  return a;
}

py::dict geometryDict(const GridGeometry& g) {
  py::dict d;
  d["shape"] = py::make_tuple(g.rows(), g.cols());
  d["cell_cm"] = g.cellCm();
  d["origin_cm"] = py::make_tuple(g.origin().x(), g.origin().y());
  return d;
}

const Layer& probabilityLayer(const Session& s, const std::string& fusion) {
  for (const Layer& l : s.fusedLayers(fusion)) {
    if (l.kind == Layer::Kind::kProbability || l.kind == Layer::Kind::kLogOdds) return l;
  }
  throw Error("fusion instance '" + fusion + "' keeps no probability layer (its layers: " + [&] {
    std::string names;
    for (const Layer& l : s.fusedLayers(fusion)) {
      names += (names.empty() ? "" : ", ") + l.name;
    }
    return names.empty() ? std::string("none") : names;
  }() + ")");
}

py::list measureRows(const Session& s, const std::string& fusion) {
  py::list rows;
  for (const MeasureRow& r : s.measures(fusion)) {
    py::dict d;
    d["cycle"] = r.cycle;
    d["sensor"] = s.sensorNames()[static_cast<std::size_t>(r.sensor)];
    d["TT"] = r.type1.tt;
    d["FF"] = r.type1.ff;
    d["TF"] = r.type1.tf;
    d["FT"] = r.type1.ft;
    d["UM"] = r.type1.um();
    d["type2"] = r.type2;
    d["weight"] = r.report.weight;
    for (const auto& [name, v] : r.report.values) d[py::str(name)] = v;
    rows.append(d);
  }
  return rows;
}

py::dict resultDict(const RunResult& r) {
  py::dict d;
  d["cycles"] = r.cycles;
  d["distance_cm"] = r.distance_cm;
  d["sim_time_s"] = r.sim_time_s;
  d["wall_s"] = r.wall_s;
  d["end_reason"] = r.end_reason;
  d["skipped_lines"] = r.skipped_lines;
  return d;
}

// Runs a design (as `gridfuse evaluate`), writes its outputs when `out` is given; returns
// (stats.json text, measures.csv text).
std::pair<std::string, std::string> evaluate(const fs::path& file, std::optional<fs::path> out,
                                             int repetitions, int jobs,
                                             const std::vector<std::string>& overrides,
                                             const std::vector<std::string>& experiments,
                                             const std::vector<fs::path>& plugin_path, bool force,
                                             bool progress) {
  py::gil_scoped_release release;
  const Design d = loadDesign(file, overrides);
  EvaluateOptions eo;
  eo.jobs = jobs;
  eo.repetitions = repetitions;
  eo.experiments = experiments;
  eo.plugin_paths = plugin_path;
  eo.progress = progress;
  const EvaluationRuns runs = runDesign(d, eo);
  const Analysis analysis = analyse(d, runs);
  if (out) {
    OutputDir dir(*out, "evaluate", force);
    report::writeEvaluationOutputs(d, runs, analysis, dir.staging());
    dir.commit();
  }
  return {statsJson(d, runs, analysis), evaluationMeasuresCsv(d, runs)};
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of the gridfuse package (use the gridfuse module itself).";
  m.attr("__version__") = version();

  // gridfuse.Error and its kinds; every message is the CLI's (file:line:col: key.path: what).
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<PluginLoadError> load_error(m, "PluginLoadError", error.ptr());
  static py::exception<PluginError> plugin_error(m, "PluginError", error.ptr());
  static py::exception<DataError> data_error(m, "DataError", error.ptr());
  // NOLINTNEXTLINE(performance-unnecessary-value-param): the signature pybind11 requires
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const PluginLoadError& e) {
      load_error(e.what());
    } catch (const PluginError& e) {
      plugin_error(e.what());
    } catch (const DataError& e) {
      data_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  m.def(
      "plugins_json",
      [](const std::vector<fs::path>& plugin_path) {
        const PluginRegistry registry(SearchPath{plugin_path, {}}.resolve());
        return registryJson(registry);
      },
      py::arg("plugin_path"));

  py::class_<PySession>(m, "Session")
      .def(py::init<const fs::path&, std::optional<std::uint64_t>, const std::vector<std::string>&,
                    const std::vector<fs::path>&, bool, bool, int>(),
           py::arg("config_path"), py::arg("seed"), py::arg("overrides"), py::arg("plugin_path"),
           py::arg("strict"), py::arg("progress"), py::arg("threads"),
           py::call_guard<py::gil_scoped_release>())
      .def("step", &PySession::step)
      .def("run", &PySession::run)
      .def("write", &PySession::write, py::arg("out"), py::arg("force"))
      .def_property_readonly("cycle", [](const PySession& s) { return s.session().cycle(); })
      .def_property_readonly("finished", [](const PySession& s) { return s.session().finished(); })
      .def_property_readonly("name", [](const PySession& s) { return s.config().name; })
      .def_property_readonly("seed", [](const PySession& s) { return s.config().seed; })
      .def_property_readonly("sensors",
                             [](const PySession& s) { return s.session().sensorNames(); })
      .def_property_readonly("fusions",
                             [](const PySession& s) { return s.session().fusionNames(); })
      .def_property_readonly("result",
                             [](const PySession& s) { return resultDict(s.session().result()); })
      .def("global_map",
           [](const py::object& self, const std::string& name) {
             const Session& s = self.cast<const PySession&>().session();
             return gridArray(s.fusedGlobal(name), self, s.finished());
           })
      .def("sensor_map",
           [](const py::object& self, const std::string& name) {
             const Session& s = self.cast<const PySession&>().session();
             return gridArray(s.sensorGlobal(name), self, s.finished());
           })
      .def("local_map",
           [](const py::object& self, const std::string& name) {
             const Session& s = self.cast<const PySession&>().session();
             return gridArray(s.sensorLocal(name), self, false);
           })
      .def("probability",
           [](const PySession& self, const std::string& name) {
             return gridArray(layerProbability(probabilityLayer(self.session(), name)), py::none(),
                              false);
           })
      .def("layers",
           [](const PySession& self, const std::string& name) {
             std::vector<std::string> names;
             for (const Layer& l : self.session().fusedLayers(name)) names.push_back(l.name);
             return names;
           })
      .def("geometry",
           [](const PySession& self, const std::string& name) {
             const Session& s = self.session();
             for (const auto& f : s.fusionNames()) {
               if (f == name) return geometryDict(s.fusedGlobal(name).geometry());
             }
             for (const auto& l : s.sensorNames()) {
               if (l == name) return geometryDict(s.sensorGlobal(name).geometry());
             }
             throw Error("no fusion instance or logical sensor '" + name + "'");
           })
      .def_property_readonly("local_geometry",
                             [](const PySession& s) { return geometryDict(s.config().local_grid); })
      .def_property_readonly("local_heading",
                             [](const PySession& s) {
                               return s.config().local_heading == LocalHeading::kMap ? "map"
                                                                                     : "robot";
                             })
      .def("measures", [](const PySession& self,
                          const std::string& name) { return measureRows(self.session(), name); })
      .def("path",
           [](const PySession& self) {
             py::list out;
             for (const Pose2D& p : self.session().path())
               out.append(py::make_tuple(p.x, p.y, p.yaw));
             return out;
           })
      .def("manifest_json",
           [](const PySession& self) { return self.session().manifest(self.session().result()); });

  m.def("evaluate", &evaluate, py::arg("design_path"), py::arg("out"), py::arg("repetitions"),
        py::arg("jobs"), py::arg("overrides"), py::arg("experiments"), py::arg("plugin_path"),
        py::arg("force"), py::arg("progress"));
}

}  // namespace gridfuse::python
