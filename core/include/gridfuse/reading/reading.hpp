#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "gridfuse/error.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// Identity of a kind of reading on the blackboard: a name and a version. A driver declares the
/// type of each channel it publishes and a logical sensor the type it reads; the session wires
/// the two only when both name and version agree. Bump the version whenever the struct's layout or
/// meaning changes.
struct ReadingType {
  std::string name;
  int version = 1;

  /// "RangeScan v1".
  [[nodiscard]] std::string str() const { return name + " v" + std::to_string(version); }
  friend bool operator==(const ReadingType&, const ReadingType&) = default;
};

/// Describes a reading struct to the blackboard; specialise it with `GRIDFUSE_READING_TYPE`.
template <typename T>
struct ReadingTraits;

/// The `ReadingType` of a struct declared with `GRIDFUSE_READING_TYPE`.
template <typename T>
[[nodiscard]] ReadingType readingType() {
  return {std::string(ReadingTraits<T>::kName), ReadingTraits<T>::kVersion};
}

/// An immutable, shared, type-erased reading: what a blackboard channel holds.
///
/// The payload is created once and never changed, so every reader of a channel shares it without
/// copying. A reading knows its `ReadingType` and its size; `get<T>()` hands out the payload only
/// when both match `T`, so a driver and a logical sensor compiled separately (in different plugin
/// libraries) can exchange any struct they both include from one header — the core never needs to
/// know it.
class Reading {
 public:
  Reading() = default;

  /// Any declared reading type converts implicitly (e.g. `sensor.update(scan)` in a test).
  template <typename T, typename = std::enable_if_t<!std::is_same_v<std::decay_t<T>, Reading>>,
            typename = decltype(ReadingTraits<std::decay_t<T>>::kVersion)>
  Reading(T&& value)  // NOLINT(google-explicit-constructor)
      : Reading(of(std::decay_t<T>(std::forward<T>(value)))) {}

  /// Wraps `value` (moved into shared storage).
  template <typename T>
  [[nodiscard]] static Reading of(T value) {
    Reading r;
    r.type_ = readingType<T>();
    r.size_ = sizeof(T);
    // Stored as a `T`, handed out as const: `take` may move it out once no one else holds it.
    r.data_ = std::make_shared<T>(std::move(value));
    return r;
  }

  /// Moves the payload out when it is a `T` and this is the last reading that holds it (no copy
  /// of it is left anywhere, so no one can read it any more); this reading is then empty.
  /// Otherwise nothing, and this reading is unchanged.
  template <typename T>
  [[nodiscard]] std::optional<T> take() {
    if (get<T>() == nullptr || data_.use_count() != 1) return std::nullopt;
    // Whoever released the last other copy did so before this load saw the count drop to one;
    // the fence orders their reads of the payload before the move below.
    std::atomic_thread_fence(std::memory_order_acquire);
    std::optional<T> out(std::move(*const_cast<T*>(static_cast<const T*>(data_.get()))));
    data_.reset();
    return out;
  }

  [[nodiscard]] bool empty() const { return data_ == nullptr; }
  [[nodiscard]] const ReadingType& type() const { return type_; }

  /// The payload if it is a `T` (same type name, version and size), else nullptr.
  template <typename T>
  [[nodiscard]] const T* get() const {
    if (!data_ || size_ != sizeof(T) || type_.version != ReadingTraits<T>::kVersion ||
        type_.name != ReadingTraits<T>::kName) {
      return nullptr;
    }
    return static_cast<const T*>(data_.get());
  }

  /// The payload as a `T`. @throws Error naming both types if it is something else.
  template <typename T>
  [[nodiscard]] const T& as() const {
    if (const T* p = get<T>()) return *p;
    throw Error("reading is " + (data_ ? type_.str() : std::string("empty")) + ", not " +
                readingType<T>().str());
  }

  /// Keeps `owner` (e.g. the plugin library whose code created the payload) alive for as long as
  /// the payload lives; the payload is released first.
  void retain(std::shared_ptr<const void> owner) { owner_ = std::move(owner); }

 private:
  // Declared before the payload, so destroyed after it: the payload's destructor may be code of
  // the library `owner_` keeps mapped.
  std::shared_ptr<const void> owner_;
  std::shared_ptr<const void> data_;
  ReadingType type_;
  std::size_t size_ = 0;
};

}  // namespace gridfuse

/// Declares `Type` (a fully qualified struct name) as a blackboard reading called `Name` at
/// `Version`. Use at global scope in the header that the producing and consuming plugins share:
///
///     GRIDFUSE_READING_TYPE(acme::DepthRing, "acme.DepthRing", 1)
#define GRIDFUSE_READING_TYPE(Type, Name, Version)                                          \
  template <>                                                                               \
  struct gridfuse::ReadingTraits<Type> {                                                    \
    static_assert(std::is_copy_constructible_v<Type> || std::is_move_constructible_v<Type>, \
                  "readings are stored by value");                                          \
    static constexpr std::string_view kName = Name;                                         \
    static constexpr int kVersion = Version;                                                \
  };
