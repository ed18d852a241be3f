#include "gridfuse/blackboard/blackboard.hpp"

#include "gridfuse/error.hpp"

namespace gridfuse {

void Blackboard::declare(const std::string& name, ChannelType type) {
  const auto [it, inserted] = channels_.try_emplace(name, Channel{type, std::nullopt, {}});
  if (!inserted && it->second.type != type) {
    throw ConfigError("channel '" + name + "' is declared as " + std::string(toString(type)) +
                      " but already carries " + std::string(toString(it->second.type)));
  }
}

std::optional<ChannelType> Blackboard::typeOf(const std::string& name) const {
  const auto it = channels_.find(name);
  if (it == channels_.end()) return std::nullopt;
  return it->second.type;
}

std::vector<std::string> Blackboard::channels() const {
  std::vector<std::string> names;
  names.reserve(channels_.size());
  for (const auto& [name, ch] : channels_) names.push_back(name);
  return names;
}

void Blackboard::write(const std::string& name, ChannelValue value, double time) {
  const auto it = channels_.find(name);
  if (it == channels_.end()) throw Error("write to undeclared channel '" + name + "'");
  if (gridfuse::typeOf(value) != it->second.type) {
    throw Error("channel '" + name + "' carries " + std::string(toString(it->second.type)) +
                ", not " + std::string(toString(gridfuse::typeOf(value))));
  }
  it->second.value = std::move(value);
  ++it->second.stamp.seq;
  it->second.stamp.time = time;
}

ChannelStamp Blackboard::stamp(const std::string& name) const {
  const auto it = channels_.find(name);
  return it == channels_.end() ? ChannelStamp{} : it->second.stamp;
}

const ChannelValue* Blackboard::latestValue(const std::string& name) const {
  const auto it = channels_.find(name);
  if (it == channels_.end() || !it->second.value) return nullptr;
  return &*it->second.value;
}

}  // namespace gridfuse
