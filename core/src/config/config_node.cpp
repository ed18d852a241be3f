#include "gridfuse/config/config_node.hpp"

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "gridfuse/io/atomic_file.hpp"

namespace gridfuse {

namespace {

std::string joinQuoted(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

const char* describeKind(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return "a scalar";
}

}  // namespace

std::string closestName(std::string_view word, const std::vector<std::string>& candidates,
                        std::size_t max_distance) {
  const auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      for (std::size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min(
            {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
    return d[a.size()][b.size()];
  };
  std::string best;
  std::size_t best_d = max_distance + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = !word.empty() && c.starts_with(word) ? 1 : distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

ConfigNode::ConfigNode(const YAML::Node& node, std::string path, std::shared_ptr<Source> source,
                       YAML::Mark mark)
    : node_(node), path_(std::move(path)), source_(std::move(source)), mark_(mark) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  if (this != &other) {
    node_.reset(other.node_);
    path_ = other.path_;
    source_ = other.source_;
    mark_ = other.mark_;
  }
  return *this;
}

namespace {

std::string at(const std::string& source, const YAML::Mark& m) {
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// yaml-cpp accepts a map with a key twice and keeps the first; refuse it. Also bounds the nesting
// that later code walks recursively.
void checkKeys(const YAML::Node& n, const std::string& source, int depth) {
  constexpr int kMaxDepth = 64;
  if (depth > kMaxDepth) {
    throw ConfigError(at(source, n.Mark()) + ": nested deeper than " + std::to_string(kMaxDepth) +
                      " levels");
  }
  if (n.IsSequence()) {
    for (const auto& e : n) checkKeys(e, source, depth + 1);
  } else if (n.IsMap()) {
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const std::string& k = kv.first.Scalar();
        for (const auto& [name, mark] : seen) {
          if (name == k) {
            throw ConfigError(at(source, kv.first.Mark()) + ": duplicate key '" + k +
                              "' (first given at line " + std::to_string(mark.line + 1) + ")");
          }
        }
        seen.emplace_back(k, kv.first.Mark());
      }
      checkKeys(kv.second, source, depth + 1);
    }
  }
}

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    checkKeys(root, source, 0);
    return root;
  } catch (const YAML::ParserException& e) {
    // yaml-cpp 0.7 reports its recursion limit as "bad file".
    const std::string what = e.msg == "bad file" ? "nested too deeply" : e.msg;
    throw ConfigError(at(source, e.mark) + ": malformed YAML: " + what);
  }
}

}  // namespace

ConfigNode ConfigNode::loadFile(const std::filesystem::path& file) {
  auto source = std::make_shared<Source>(Source{file, {}});
  std::string text;
  try {
    text = readWholeFile(file, "YAML file");
  } catch (const DataError& e) {
    throw ConfigError(e.what());
  }
  const YAML::Node root = parse(text, file.string());
  return ConfigNode(root, "", source, root.Mark());
}

ConfigNode ConfigNode::loadString(const std::string& text, const std::string& source_name) {
  auto source = std::make_shared<Source>(Source{source_name, {}});
  const YAML::Node root = parse(text, source_name);
  return ConfigNode(root, "", source, root.Mark());
}

std::filesystem::path ConfigNode::file() const { return source_ ? source_->file : ""; }

std::string ConfigNode::location() const {
  if (source_) {
    // The most specific override wins: `--set sinks[live].params.port=…` inside `--live`'s entry.
    const std::string* best = nullptr;
    std::size_t best_length = 0;
    for (const auto& [p, given] : source_->overridden) {
      const bool inside = path_ == p || path_.starts_with(p + ".") || path_.starts_with(p + "[");
      if (inside && (!best || p.size() > best_length)) {
        best = &given;
        best_length = p.size();
      }
    }
    if (best) return *best;
  }
  std::string file = source_ ? source_->file.string() : "<config>";
  if (mark_.is_null()) return file;
  return file + ":" + std::to_string(mark_.line + 1) + ":" + std::to_string(mark_.column + 1);
}

void ConfigErrorList::record(Kind kind, const std::string& message) {
  if (empty()) first_ = kind;
  std::size_t from = 0;
  while (from <= message.size()) {
    std::size_t end = message.find('\n', from);
    if (end == std::string::npos) end = message.size();
    std::string line = message.substr(from, end - from);
    if (line.starts_with("... and ")) {  // a nested list's count of what it left out
      dropped_ += std::strtoul(line.c_str() + 8, nullptr, 10);
    } else if (!line.empty()) {
      if (lines_.size() < limit_)
        lines_.push_back(std::move(line));
      else
        ++dropped_;
    }
    from = end + 1;
  }
}

void ConfigErrorList::throwIfAny() const {
  if (empty()) return;
  std::string message;
  for (const std::string& l : lines_) message += (message.empty() ? "" : "\n") + l;
  if (dropped_ > 0) message += "\n... and " + std::to_string(dropped_) + " more errors";
  switch (first_) {
    case Kind::kApiMismatch:
      throw ApiVersionMismatch(message);
    case Kind::kPluginLoad:
      throw PluginLoadError(message);
    case Kind::kConfig:
      break;
  }
  throw ConfigError(message);
}

void ConfigNode::fail(const std::string& message) const {
  std::string prefix = location() + ": ";
  if (!path_.empty()) prefix += path_ + ": ";
  throw ConfigError(prefix + message);
}

std::string ConfigNode::childPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  const std::string p = childPath(key);
  if (!node_.IsMap()) return ConfigNode(YAML::Node(YAML::NodeType::Undefined), p, source_, mark_);
  const YAML::Node& self = node_;
  YAML::Node child = self[key];
  // A missing key yields an invalid yaml-cpp node that throws on most calls: replace it.
  if (!child.IsDefined())
    return ConfigNode(YAML::Node(YAML::NodeType::Undefined), p, source_, mark_);
  const YAML::Mark m = child.Mark();
  return ConfigNode(child, p, source_, m.is_null() ? mark_ : m);
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
  const std::string p = path_ + "[" + std::to_string(index) + "]";
  if (!node_.IsSequence() || index >= node_.size()) {
    return ConfigNode(YAML::Node(YAML::NodeType::Undefined), p, source_, mark_);
  }
  const YAML::Node& self = node_;
  YAML::Node child = self[index];
  return ConfigNode(child, p, source_, child.Mark().is_null() ? mark_ : child.Mark());
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

ConfigNode ConfigNode::requireChild(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with key '" + key + "', got " + describeKind(node_));
  ConfigNode child = (*this)[key];
  if (!child.defined()) {
    ConfigNode(YAML::Node(), childPath(key), source_, mark_).fail("required key is missing");
  }
  return child;
}

void ConfigNode::expectMap(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail(std::string("expected a map, got ") + describeKind(node_));
  ConfigErrorList errors;  // every unknown key, not only the first
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      const std::string hint = closestName(key, allowed);
      errors.attempt([&] {
        ConfigNode(kv.second, childPath(key), source_, kv.first.Mark())
            .fail("unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                  "; allowed keys: " + joinQuoted(allowed));
      });
    }
  }
  errors.throwIfAny();
}

void ConfigNode::expectMap(std::initializer_list<std::string_view> allowed) const {
  std::vector<std::string> v;
  for (auto a : allowed) v.emplace_back(a);
  expectMap(v);
}

void ConfigNode::expectSequence() const {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsSequence()) {
    fail(std::string("expected a list, got ") + describeKind(node_));
  }
}

namespace {

template <typename T>
T convertScalar(const ConfigNode& n, const char* what) {
  if (!n.yaml().IsScalar())
    n.fail(std::string("expected ") + what + ", got " + describeKind(n.yaml()));
  try {
    return n.yaml().as<T>();
  } catch (const YAML::Exception&) {
    n.fail(std::string("expected ") + what + ", got '" + n.yaml().Scalar() + "'");
  }
}

}  // namespace

template <>
bool ConfigNode::as<bool>() const {
  return convertScalar<bool>(*this, "true or false");
}
template <>
int ConfigNode::as<int>() const {
  return convertScalar<int>(*this, "an integer");
}
template <>
long ConfigNode::as<long>() const {
  return convertScalar<long>(*this, "an integer");
}
template <>
unsigned long ConfigNode::as<unsigned long>() const {
  if (isScalar() && !node_.Scalar().empty() && node_.Scalar()[0] == '-') {
    fail("expected a non-negative integer, got '" + node_.Scalar() + "'");
  }
  return convertScalar<unsigned long>(*this, "a non-negative integer");
}
template <>
double ConfigNode::as<double>() const {
  const double v = convertScalar<double>(*this, "a number");
  if (!std::isfinite(v)) fail("expected a finite number, got '" + node_.Scalar() + "'");
  return v;
}
template <>
std::string ConfigNode::as<std::string>() const {
  return convertScalar<std::string>(*this, "a string");
}

void ConfigNode::override(const std::string& key_path, const std::string& value) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::ParserException& e) {
    throw ConfigError("--set " + key_path + ": value is not valid YAML: " + e.msg);
  }
  override(key_path, parsed);
}

ConfigNode ConfigNode::clone() const {
  auto source = std::make_shared<Source>(source_ ? *source_ : Source{});
  return ConfigNode(YAML::Clone(node_), path_, std::move(source), mark_);
}

namespace {

// One step of a --set key path: a map key, a list index `[2]`, or a list element by name `[OR]`
// (the element whose `name:` is OR).
struct PathStep {
  std::string key;
  long index = -1;
  std::string element;
};

std::vector<PathStep> parseKeyPath(const std::string& key_path) {
  auto bad = [&](const std::string& why) { throw ConfigError("--set " + key_path + ": " + why); };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < key_path.size()) {
    if (key_path[i] == '[') {
      const std::size_t close = key_path.find(']', i);
      if (close == std::string::npos) bad("unclosed '['");
      const std::string inside = key_path.substr(i + 1, close - i - 1);
      if (inside.empty()) bad("empty '[]'");
      PathStep step;
      if (inside.find_first_not_of("0123456789") == std::string::npos) {
        step.index = std::stol(inside);
      } else {
        step.element = inside;
      }
      steps.push_back(step);
      i = close + 1;
      if (i < key_path.size() && key_path[i] == '.') ++i;
    } else {
      const std::size_t end = key_path.find_first_of(".[", i);
      const std::string key = key_path.substr(i, end == std::string::npos ? end : end - i);
      if (key.empty()) bad("empty key");
      steps.push_back({key, -1, {}});
      i = end == std::string::npos ? key_path.size() : end;
      if (i < key_path.size() && key_path[i] == '.') ++i;
    }
  }
  if (steps.empty()) bad("empty key path");
  return steps;
}

}  // namespace

void ConfigNode::override(const std::string& key_path, const YAML::Node& parsed) {
  auto bad = [&](const std::string& why) { throw ConfigError("--set " + key_path + ": " + why); };
  const std::vector<PathStep> steps = parseKeyPath(key_path);
  // yaml-cpp nodes are handles: walking with operator[] on non-const nodes creates map entries.
  YAML::Node cur = node_;
  std::string resolved;  // the path with names turned into indices, as error locations use it
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const bool last = s + 1 == steps.size();
    PathStep step = steps[s];
    if (!step.element.empty()) {
      if (!cur.IsSequence()) bad("'[" + step.element + "]' is not inside a list");
      for (std::size_t k = 0; k < cur.size(); ++k) {
        const YAML::Node e = cur[k];
        if (e.IsMap() && e["name"] && e["name"].IsScalar() && e["name"].Scalar() == step.element)
          step.index = static_cast<long>(k);
      }
      if (step.index < 0) {
        std::string names;
        for (std::size_t k = 0; k < cur.size(); ++k) {
          const YAML::Node e = cur[k];
          if (e.IsMap() && e["name"] && e["name"].IsScalar())
            names.append(names.empty() ? "" : ", ").append(e["name"].Scalar());
        }
        bad("no list element named '" + step.element + "'" +
            (names.empty() ? std::string() : "; the list has: " + names));
      }
    }
    if (step.index >= 0) {
      if (!cur.IsSequence() || step.index >= static_cast<long>(cur.size())) {
        bad("no list element [" + std::to_string(step.index) + "]");
      }
      resolved.append("[").append(std::to_string(step.index)).append("]");
      if (last) {
        cur[static_cast<std::size_t>(step.index)] = parsed;
      } else {
        cur.reset(cur[static_cast<std::size_t>(step.index)]);
      }
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
        bad("'" + step.key + "' is not inside a map");
      resolved += (resolved.empty() ? "" : ".") + step.key;
      if (last) {
        cur[step.key] = parsed;
      } else {
        YAML::Node next = cur[step.key];
        cur.reset(next);
      }
    }
  }
  source_->overridden[resolved] = "--set " + key_path;
}

void ConfigNode::append(const std::string& key, const YAML::Node& value,
                        const std::string& origin) {
  YAML::Node list = node_[key];
  if (list.IsDefined() && !list.IsNull() && !list.IsSequence()) {
    throw ConfigError(origin + ": '" + key + "' is not a list");
  }
  if (!list.IsSequence()) {
    list = YAML::Node(YAML::NodeType::Sequence);
    node_[key] = list;
  }
  list.push_back(value);
  source_->overridden[key + "[" + std::to_string(list.size() - 1) + "]"] = origin;
}

}  // namespace gridfuse
