#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/reading/reading.hpp"

namespace gridfuse {

/// When a channel was last written: a per-channel sequence number (0 = never) and the
/// simulated time of the write.
struct ChannelStamp {
  std::uint64_t seq = 0;
  double time = 0.0;  ///< [s]
};

/// Named, typed channels shared by drivers, logical sensors and fusion algorithms: drivers
/// publish raw readings (`<driver>/<channel>`), logical sensors local grids (`ls/<name>`), fusion
/// algorithms fused grids (`fusion/<name>`).
///
/// Channels are declared with their reading type before the session starts (so wiring mistakes
/// are configuration errors); every write bumps the channel's sequence number. Readings are
/// immutable and shared: reading a channel never copies its payload.
class GRIDFUSE_API Blackboard {
 public:
  /// Declares a channel. Re-declaring with the same type is a no-op.
  /// @throws ConfigError if the channel exists with another type.
  void declare(const std::string& name, const ReadingType& type);

  [[nodiscard]] std::optional<ReadingType> typeOf(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> channels() const;

  /// Stores `value` as the latest value of `name` at simulated time `time` [s]; returns the value
  /// it replaces (empty the first time), e.g. for its storage (`Reading::take`).
  /// @throws Error if the channel is undeclared or `value` has another type.
  Reading write(const std::string& name, Reading value, double time);

  [[nodiscard]] ChannelStamp stamp(const std::string& name) const;
  /// True if `name` was written after the reader saw sequence number `seen`.
  [[nodiscard]] bool newerThan(const std::string& name, std::uint64_t seen) const {
    return stamp(name).seq > seen;
  }

  /// Latest value, or nullptr if never written.
  [[nodiscard]] const Reading* latest(const std::string& name) const;
  /// Latest value as a `T`, or nullptr if never written (or of another type).
  template <typename T>
  [[nodiscard]] const T* latestAs(const std::string& name) const {
    const Reading* r = latest(name);
    return r ? r->get<T>() : nullptr;
  }

 private:
  struct Channel {
    ReadingType type;
    Reading value;
    ChannelStamp stamp;
  };
  std::map<std::string, Channel> channels_;
};

}  // namespace gridfuse
