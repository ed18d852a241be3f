// The interpreter-facing half of the `python` fusion plugin (python_fusion.cpp explains the
// split): imports the rule, hands it each cycle's local grids as NumPy arrays and turns what it
// returns back into a fused grid. Every call into Python holds the GIL; nothing else does.

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <cstring>
#include <gridfuse/error.hpp>
#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>
#include <mutex>
#include <optional>

namespace py = pybind11;

namespace gridfuse::plugins {

namespace {

// In a program without Python (the gridfuse CLI) the first rule starts an interpreter, once, and
// hands the GIL back so that any thread may take it. It is never finalised: the process ends it.
void ensureInterpreter() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized() != 0) return;
    py::initialize_interpreter(/*init_signal_handlers=*/false);
    PyEval_SaveThread();
  });
}

// A YAML value as Python would read it: maps, lists, None, booleans, integers, floats, text.
py::object toPython(const YAML::Node& n) {
  if (n.IsMap()) {
    py::dict d;
    for (const auto& kv : n) d[py::str(kv.first.Scalar())] = toPython(kv.second);
    return d;
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto& v : n) l.append(toPython(v));
    return l;
  }
  if (!n.IsDefined() || n.IsNull()) return py::none();
  if (n.Tag() != "!") {  // plain (unquoted) scalars are typed
    long long i = 0;
    double x = 0;
    bool b = false;
    if (YAML::convert<long long>::decode(n, i)) return py::int_(i);
    if (YAML::convert<double>::decode(n, x)) return py::float_(x);
    if (YAML::convert<bool>::decode(n, b)) return py::bool_(b);
  }
  return py::str(n.Scalar());
}

// "Traceback (most recent call last): ..." of the Python exception being handled.
std::string traceback(py::error_already_set& e) {
  try {
    const py::object format = py::module_::import("traceback").attr("format_exception");
    std::string text;
    for (const auto& line : format(e.type(), e.value(), e.trace()))
      text += line.cast<std::string>();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  } catch (const std::exception&) {
    return e.what();
  }
}

class PythonRule final : public FusionAlgorithm {
 public:
  PythonRule() = default;
  PythonRule(const PythonRule&) = delete;
  PythonRule& operator=(const PythonRule&) = delete;
  ~PythonRule() override {
    if (Py_IsInitialized() == 0) return;
    const py::gil_scoped_acquire gil;
    // Every Python reference is released while the GIL is held.
    for (py::object* o : {&function_, &args_, &state_, &namespace_}) *o = py::object();
  }

  FusionOutput fuse(const FusionInput& input) override {
    const GridGeometry& local = context().local_grid;
    const py::gil_scoped_acquire gil;
    const auto& names = context().sensors;
    py::list grids, sensors, fresh, rates;
    for (std::size_t k = 0; k < input.grids.size(); ++k) {
      grids.append(toArray(input.grids[k]));
      sensors.append(names[k]);
      fresh.append(input.isFresh(k));
      if (rates_.size() == input.grids.size()) {
        const TypeIRates& r = rates_[k];
        py::dict d;
        d["TT"] = r.tt;
        d["FF"] = r.ff;
        d["TF"] = r.tf;
        d["FT"] = r.ft;
        d["UM"] = r.um();
        rates.append(d);
      } else {
        rates.append(py::none());
      }
    }
    const py::object cycle = namespace_(
        py::arg("index") = input.cycle, py::arg("sensors") = sensors, py::arg("fresh") = fresh,
        py::arg("rates") = rates,
        py::arg("pose") = py::make_tuple(input.pose.x, input.pose.y, input.pose.yaw),
        py::arg("cell_cm") = local.cellCm(), py::arg("args") = args_, py::arg("state") = state_);
    py::object result;
    try {
      result = function_(grids, cycle);
    } catch (py::error_already_set& e) {
      throw PluginError("the rule " + where_ + " raised an exception at cycle " +
                        std::to_string(input.cycle) + ":\n" + traceback(e));
    }
    FusionOutput out = fromPython(result, input.grids.size());
    rates_.clear();
    for (const Grid& g : input.grids) rates_.push_back(typeI(g, out.fused));
    return out;
  }

 protected:
  void onConfigure(const Params& params) override {
    ensureInterpreter();
    const py::gil_scoped_acquire gil;
    evidence_ = params.text("output") == "evidence";
    const std::string module_name = params.text("module");
    const std::string function_name = params.text("function");
    where_ = "'" + module_name + "." + function_name + "'";
    args_ = toPython(params.node("args").yaml());
    if (!py::isinstance<py::dict>(args_)) params.fail("args", "must be a map");
    state_ = py::dict();
    namespace_ = py::module_::import("types").attr("SimpleNamespace");

    // The session file's folder first, so a rule next to its session is found.
    py::list path = py::module_::import("sys").attr("path");
    const py::str dir(context().session_dir.string());
    if (!context().session_dir.empty() && !path.contains(dir)) path.insert(0, dir);
    py::module_ module;
    try {
      module = py::module_::import(module_name.c_str());
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_ModuleNotFoundError)) {
        params.fail("module", "no Python module '" + module_name + "' in " +
                                  context().session_dir.string() + " or on sys.path (" +
                                  py::repr(path).cast<std::string>() + ")");
      }
      params.fail("module", "importing '" + module_name + "' failed:\n" + traceback(e));
    }
    if (!py::hasattr(module, function_name.c_str())) {
      params.fail("function", "module '" + module_name + "' (" +
                                  py::str(module.attr("__file__")).cast<std::string>() +
                                  ") has no function '" + function_name + "'");
    }
    function_ = module.attr(function_name.c_str());
    if (!PyCallable_Check(function_.ptr())) {
      params.fail("function", "'" + module_name + "." + function_name + "' is not callable");
    }
  }

 private:
  [[nodiscard]] py::array toArray(const Grid& g) const {
    py::array_t<std::int32_t> a({g.rows(), g.cols()});
    std::memcpy(a.mutable_data(), g.data().data(),
                sizeof(std::int32_t) * static_cast<std::size_t>(g.data().size()));
    a.attr("setflags")(py::arg("write") = false);
    return a;
  }

  // Checks a 2-D array of the local grid's shape and of a fitting kind; `what` names it.
  [[nodiscard]] py::array checkedArray(const py::object& value, const char* what, bool real) const {
    const GridGeometry& local = context().local_grid;
    if (!py::isinstance<py::array>(value)) {
      throw PluginError("the rule " + where_ + " returned " + what + " of type " +
                        py::str(py::type::of(value).attr("__name__")).cast<std::string>() +
                        "; expected a NumPy array of shape (" + std::to_string(local.rows()) +
                        ", " + std::to_string(local.cols()) + ")");
    }
    auto a = py::reinterpret_borrow<py::array>(value);
    const bool shape_ok = a.ndim() == 2 && a.shape(0) == local.rows() && a.shape(1) == local.cols();
    if (!shape_ok) {
      std::string shape;
      for (py::ssize_t d = 0; d < a.ndim(); ++d) {
        shape += (d ? ", " : "") + std::to_string(a.shape(d));
      }
      throw PluginError("the rule " + where_ + " returned " + what + " of shape (" + shape +
                        "); the local grid is (" + std::to_string(local.rows()) + ", " +
                        std::to_string(local.cols()) + ")");
    }
    const char kind = a.dtype().kind();
    const bool kind_ok = real ? (kind == 'f' || kind == 'i' || kind == 'u')
                              : (kind == 'b' || kind == 'i' || kind == 'u');
    if (!kind_ok) {
      throw PluginError("the rule " + where_ + " returned " + what + " of dtype " +
                        py::str(a.dtype()).cast<std::string>() + "; expected " +
                        (real ? "real numbers in [0, 1]"
                              : "booleans or integers (> 0 occupied, -1 free, 0 unknown)"));
    }
    return a;
  }

  [[nodiscard]] FusionOutput fromPython(const py::object& result, std::size_t sensors) const {
    const GridGeometry& local = context().local_grid;
    py::object fused = result, weights = py::none(), probability = py::none();
    if (py::isinstance<py::dict>(result)) {
      const auto d = py::reinterpret_borrow<py::dict>(result);
      for (const auto& [key, value] : d) {
        const std::string k = py::str(key);
        if (k == "fused") {
          fused = py::reinterpret_borrow<py::object>(value);
        } else if (k == "weights") {
          weights = py::reinterpret_borrow<py::object>(value);
        } else if (k == "probability") {
          probability = py::reinterpret_borrow<py::object>(value);
        } else {
          throw PluginError("the rule " + where_ + " returned a dict with key '" + k +
                            "'; the keys are 'fused', 'weights' and 'probability'");
        }
      }
      if (!d.contains("fused")) {
        throw PluginError("the rule " + where_ + " returned a dict without 'fused'");
      }
    }
    FusionOutput out{.fused = Grid(local), .evidence = evidence_};
    const py::array a = checkedArray(fused, "a grid", false);
    const auto cells =
        py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(a);
    std::memcpy(out.fused.data().data(), cells.data(),
                sizeof(std::int32_t) * static_cast<std::size_t>(local.cells()));
    if (!weights.is_none()) {
      std::vector<double> w;
      try {
        w = weights.cast<std::vector<double>>();
      } catch (const py::cast_error&) {
        throw PluginError("the rule " + where_ + " returned 'weights' that are not numbers");
      }
      if (w.size() != sensors) {
        throw PluginError("the rule " + where_ + " returned " + std::to_string(w.size()) +
                          " weights for " + std::to_string(sensors) + " logical sensors");
      }
      for (const double x : w) out.sensors.push_back({.weight = x, .values = {}});
    }
    if (!probability.is_none()) {
      const py::array p = checkedArray(probability, "a probability", true);
      const auto values = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(p);
      Layer layer{.name = "probability",
                  .kind = Layer::Kind::kProbability,
                  .neutral = 0.5f,
                  .grid = WeightGrid(local)};
      std::memcpy(layer.grid.data().data(), values.data(),
                  sizeof(float) * static_cast<std::size_t>(local.cells()));
      out.layers.push_back(std::move(layer));
    }
    return out;
  }

  bool evidence_ = false;
  std::string where_;
  py::object function_, args_, state_, namespace_;  // released in the destructor, under the GIL
  std::vector<TypeIRates> rates_;  // per sensor, against the previous cycle's fused grid
};

}  // namespace

}  // namespace gridfuse::plugins

extern "C" __attribute__((visibility("default"))) gridfuse::FusionAlgorithm*
gridfuse_python_rule_create() {
  return new gridfuse::plugins::PythonRule();
}
