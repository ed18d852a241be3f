#pragma once

#include <type_traits>

#include "gridfuse/plugin/driver.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/plugin/logical_sensor.hpp"
#include "gridfuse/plugin/params.hpp"
#include "gridfuse/plugin/sink.hpp"

namespace gridfuse {

namespace detail {
template <typename>
inline constexpr bool kNotAPlugin = false;
}  // namespace detail

/// The kind of a plugin class (or interface), from the interface it implements.
template <typename C>
[[nodiscard]] constexpr PluginKind kindOf() {
  if constexpr (std::is_base_of_v<Driver, C>) {
    return PluginKind::kDriver;
  } else if constexpr (std::is_base_of_v<LogicalSensor, C>) {
    return PluginKind::kLogicalSensor;
  } else if constexpr (std::is_base_of_v<Sink, C>) {
    return PluginKind::kSink;
  } else {
    static_assert(std::is_base_of_v<FusionAlgorithm, C> || detail::kNotAPlugin<C>,
                  "a plugin class implements Driver, LogicalSensor, FusionAlgorithm or Sink");
    return PluginKind::kFusion;
  }
}

/// The interface a plugin class implements.
template <typename C>
using InterfaceOf = std::conditional_t<
    std::is_base_of_v<Driver, C>, Driver,
    std::conditional_t<std::is_base_of_v<LogicalSensor, C>, LogicalSensor,
                       std::conditional_t<std::is_base_of_v<Sink, C>, Sink, FusionAlgorithm>>>;

}  // namespace gridfuse
