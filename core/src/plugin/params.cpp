#include "gridfuse/plugin/params.hpp"
#include "gridfuse/io/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace gridfuse {

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kNumber:
      return "number";
    case ParamType::kString:
      return "string";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kNumberList:
      return "number list";
    case ParamType::kTable:
      return "table";
    case ParamType::kPath:
      return "path";
  }
  return "?";
}

namespace {

std::string formatBound(double v) { return formatNumber(v); }

void checkRange(const ParamSpec& spec, const ConfigNode& at, double v) {
  const bool low = spec.min && v < *spec.min;
  const bool high = spec.max && v > *spec.max;
  if (!low && !high) return;
  std::string range("[");
  range += spec.min ? formatBound(*spec.min) : std::string("-inf");
  range += ", ";
  range += spec.max ? formatBound(*spec.max) : std::string("inf");
  range += "]";
  at.fail("value " + formatBound(v) + " is outside the allowed range " + range +
          (spec.unit.empty() ? "" : " " + spec.unit));
}

}  // namespace

Params::Params(const ConfigNode& node, std::vector<ParamSpec> specs,
               std::filesystem::path path_base)
    : node_(node), specs_(std::move(specs)), path_base_(std::move(path_base)) {
  defaults_.reserve(specs_.size());
  for (const ParamSpec& s : specs_) {
    defaults_.push_back(s.default_value.empty()
                            ? ConfigNode()
                            : ConfigNode::loadString(s.default_value, "default of " + s.name));
  }
  // Every parameter is checked on its own, so one run reports all that are wrong.
  ConfigErrorList errors;
  if (node_.defined()) {
    std::vector<std::string> names;
    for (const ParamSpec& s : specs_) names.push_back(s.name);
    if (!node_.isMap()) node_.expectMap(names);  // not a map: nothing else to check
    if (names.empty() && node_.size() > 0) {
      node_[node_.keys().front()].fail("unknown parameter; this plugin takes no parameters");
    }
    errors.attempt([&] { node_.expectMap(names); });
  }
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    errors.attempt([&] {
      const ConfigNode v = node_[specs_[i].name];
      if (v.defined()) {
        check(specs_[i], v);
      } else if (specs_[i].default_value.empty()) {
        v.fail("required parameter is missing (" + specs_[i].description + ")");
      }
    });
  }
  errors.throwIfAny();
}

void Params::check(const ParamSpec& spec, const ConfigNode& v) const {
  switch (spec.type) {
    case ParamType::kBool:
      (void)v.as<bool>();
      break;
    case ParamType::kInt:
      checkRange(spec, v, static_cast<double>(v.as<long>()));
      break;
    case ParamType::kNumber:
      checkRange(spec, v, v.as<double>());
      break;
    case ParamType::kString:
      (void)v.as<std::string>();
      break;
    case ParamType::kPath:
      if (v.as<std::string>().empty()) v.fail("expected a path, got an empty string");
      break;
    case ParamType::kChoice: {
      const std::string s = v.as<std::string>();
      if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        std::string list;
        for (std::size_t i = 0; i < spec.choices.size(); ++i) {
          list +=
              (i ? (i + 1 == spec.choices.size() ? " or '" : ", '") : "'") + spec.choices[i] + "'";
        }
        v.fail("expected " + list + ", got '" + s + "'");
      }
      break;
    }
    case ParamType::kNumberList:
      if (!v.isSequence()) v.fail("expected a list of numbers");
      for (std::size_t i = 0; i < v.size(); ++i) checkRange(spec, v[i], v[i].as<double>());
      break;
    case ParamType::kTable:
      break;
  }
}

const ParamSpec& Params::spec(const std::string& name) const {
  for (const ParamSpec& s : specs_) {
    if (s.name == name) return s;
  }
  // A plugin asking for a parameter it did not declare is a programming error in the plugin.
  throw Error("plugin asked for undeclared parameter '" + name + "'");
}

ConfigNode Params::node(const std::string& name) const {
  const ParamSpec& s = spec(name);
  ConfigNode v = node_[name];
  if (v.defined()) return v;
  return defaults_[static_cast<std::size_t>(&s - specs_.data())];
}

bool Params::isSet(const std::string& name) const {
  (void)spec(name);
  return node_[name].defined();
}

bool Params::boolean(const std::string& name) const { return node(name).as<bool>(); }
long Params::integer(const std::string& name) const { return node(name).as<long>(); }
double Params::number(const std::string& name) const { return node(name).as<double>(); }
std::string Params::text(const std::string& name) const {
  const ConfigNode n = node(name);
  return n.defined() ? n.as<std::string>() : std::string();
}
std::vector<std::filesystem::path> dataSearchPath() {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("GRIDFUSE_DATA_PATH")) {
    std::stringstream ss(env);
    for (std::string item; std::getline(ss, item, ':');) {
      if (!item.empty()) dirs.emplace_back(item);
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed = exe.parent_path().parent_path() / "share" / "gridfuse" / "data";
  if (!ec &&
      fs::is_directory(exe.parent_path().parent_path() / GRIDFUSE_INSTALLED_PLUGIN_DIR, ec)) {
    dirs.push_back(installed);
  } else {
    dirs.emplace_back(GRIDFUSE_BUILD_DATA_DIR);
  }
  return dirs;
}

std::string Params::pathSearchNote() const {
  std::string note = "searched: " + (path_base_.empty() ? std::string(".") : path_base_.string());
  for (const auto& d : dataSearchPath()) note += ", " + d.string();
  return note + " (set GRIDFUSE_DATA_PATH to the folder holding the data)";
}

std::filesystem::path Params::path(const std::string& name) const {
  namespace fs = std::filesystem;
  const fs::path p = text(name);
  if (p.empty() || p.is_absolute()) return p.lexically_normal();
  fs::path primary = fs::absolute(path_base_ / p).lexically_normal();
  std::error_code ec;
  if (fs::exists(primary, ec)) return primary;
  for (const fs::path& dir : dataSearchPath()) {
    fs::path candidate = fs::absolute(dir / p).lexically_normal();
    if (fs::exists(candidate, ec)) return candidate;
  }
  return primary;
}

std::vector<double> Params::numbers(const std::string& name) const {
  const ConfigNode n = node(name);
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i].as<double>());
  return out;
}

void Params::fail(const std::string& name, const std::string& message) const {
  node_[name].fail(message);
}

}  // namespace gridfuse
