#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace gridfuse {

/// At most `hz` events per wall-clock second (0: no limit). `take()` is thread-safe and lock-free:
/// what a sink's `wants()` needs, called on the session's thread while the sink works on its own.
class RateLimit {
 public:
  explicit RateLimit(double hz = 0.0) : hz_(hz) {}
  RateLimit(const RateLimit& other) : hz_(other.hz_) {}
  RateLimit& operator=(const RateLimit& other) {
    hz_ = other.hz_;
    return *this;
  }

  /// True (and the period restarts) when a period has passed since the last event taken.
  [[nodiscard]] bool take() const {
    if (hz_ <= 0) return true;
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count();
    const auto period = static_cast<std::int64_t>(1e9 / hz_);
    std::int64_t last = last_ns_.load();
    if (taken_.load() && now - last < period) return false;
    taken_.store(true);
    last_ns_.store(now);
    return true;
  }

 private:
  double hz_;
  mutable std::atomic<std::int64_t> last_ns_{0};
  mutable std::atomic<bool> taken_{false};
};

}  // namespace gridfuse
