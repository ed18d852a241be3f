#include "gridfuse/blackboard/blackboard.hpp"

#include <utility>

#include "gridfuse/error.hpp"

namespace gridfuse {

void Blackboard::declare(const std::string& name, const ReadingType& type) {
  const auto [it, inserted] = channels_.try_emplace(name, Channel{type, {}, {}});
  if (!inserted && it->second.type != type) {
    throw ConfigError("channel '" + name + "' is declared as " + type.str() +
                      " but already carries " + it->second.type.str());
  }
}

std::optional<ReadingType> Blackboard::typeOf(const std::string& name) const {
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

Reading Blackboard::write(const std::string& name, Reading value, double time) {
  const auto it = channels_.find(name);
  if (it == channels_.end()) throw Error("write to undeclared channel '" + name + "'");
  if (value.type() != it->second.type) {
    throw Error("channel '" + name + "' carries " + it->second.type.str() + ", not " +
                (value.empty() ? std::string("an empty reading") : value.type().str()));
  }
  Reading replaced = std::exchange(it->second.value, std::move(value));
  ++it->second.stamp.seq;
  it->second.stamp.time = time;
  return replaced;
}

ChannelStamp Blackboard::stamp(const std::string& name) const {
  const auto it = channels_.find(name);
  return it == channels_.end() ? ChannelStamp{} : it->second.stamp;
}

const Reading* Blackboard::latest(const std::string& name) const {
  const auto it = channels_.find(name);
  if (it == channels_.end() || it->second.value.empty()) return nullptr;
  return &it->second.value;
}

}  // namespace gridfuse
