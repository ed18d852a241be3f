// The `python` fusion plugin: a fusion rule written in Python.
//
// This library does not link libpython: inside a Python program (the gridfuse package) the
// interpreter is already in the process, and a second copy of it would break both. The rule itself
// lives in a companion library (python/libgridfuse_python_rule.so next to this one) whose Python
// symbols resolve against whichever interpreter is loaded; in the gridfuse CLI this library first
// loads Debian's libpython, globally, so that they resolve there.

#include "python_fusion.hpp"

#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <filesystem>
#include <gridfuse/error.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

namespace {

using RuleFactory = FusionAlgorithm* (*)();

// The companion library's factory. Loaded once per process and never unloaded: an interpreter
// cannot be unloaded, and neither can code that Python objects may still refer to.
RuleFactory ruleFactory() {
  static const RuleFactory factory = [] {
    if (::dlsym(RTLD_DEFAULT, "Py_IsInitialized") == nullptr &&
        ::dlopen(GRIDFUSE_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      throw Error(std::string("cannot load the Python runtime ") + GRIDFUSE_LIBPYTHON + ": " +
                  ::dlerror() + " (install Debian's libpython3-dev)");
    }
    const std::filesystem::path lib =
        std::filesystem::path(boost::dll::this_line_location().string()).parent_path() / "python" /
        "libgridfuse_python_rule.so";
    void* handle = ::dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      throw Error("cannot load the Python rule library " + lib.string() + ": " + ::dlerror());
    }
    void* create = ::dlsym(handle, "gridfuse_python_rule_create");
    if (create == nullptr) throw Error(lib.string() + " exports no gridfuse_python_rule_create");
    return reinterpret_cast<RuleFactory>(create);
  }();
  return factory;
}

}  // namespace

PluginInfo pythonInfo() {
  return {
      .name = "python",
      .version = "1.0.0",
      .summary = "A fusion rule written in Python: a function of the local grids (NumPy arrays)",
      .params = {
          {.name = "module",
           .type = ParamType::kString,
           .description = "Python module with the rule, looked for in the session file's folder, "
                          "then on sys.path"},
          {.name = "function",
           .type = ParamType::kString,
           .default_value = "fuse",
           .description = "the rule: called as function(grids, cycle) every cycle"},
          {.name = "output",
           .type = ParamType::kChoice,
           .default_value = "decision",
           .choices = {"decision", "evidence"},
           .description = "'decision': cells > 0 are occupied, the host marks observed cells "
                          "free; 'evidence': the rule also returns -1 (free) and 0 (unknown)"},
          {.name = "args",
           .type = ParamType::kTable,
           .default_value = "{}",
           .description = "a map handed to the rule as cycle.args (numbers, text, lists, maps)"},
      }};
}

Python::Python() = default;
Python::~Python() = default;

FusionOutput Python::fuse(const FusionInput& input) { return rule_->fuse(input); }

void Python::onConfigure(const Params& params) {
  rule_.reset(ruleFactory()());
  rule_->configure(context(), params);
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::Python, gridfuse::plugins::pythonInfo)
