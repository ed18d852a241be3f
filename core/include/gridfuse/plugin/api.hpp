#pragma once

// The only header a plugin source needs besides its interface: the ABI version and the
// GRIDFUSE_PLUGIN export macro.

#include <Eigen/Core>
#include <boost/dll/alias.hpp>

#include "gridfuse/plugin/driver.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/plugin/logical_sensor.hpp"
#include "gridfuse/plugin/params.hpp"

namespace gridfuse {

/// Version of the plugin ABI: bumped whenever an interface, a reading struct, `PluginInfo` or
/// any other type that crosses the host/plugin boundary changes layout or meaning.
inline constexpr int kPluginApiVersion = 1;

#define GRIDFUSE_DETAIL_STR2(x) #x
#define GRIDFUSE_DETAIL_STR(x) GRIDFUSE_DETAIL_STR2(x)
#ifdef NDEBUG
#define GRIDFUSE_DETAIL_NDEBUG "release"
#else
#define GRIDFUSE_DETAIL_NDEBUG "debug"
#endif

/// Build fingerprint: what must match between host and plugin beyond the API version
/// (compiler, Eigen version, assertions on/off — Eigen's layout depends on the last two).
inline constexpr const char* kBuildFingerprint =
    "gcc-" GRIDFUSE_DETAIL_STR(__GNUC__) "." GRIDFUSE_DETAIL_STR(__GNUC_MINOR__) ";eigen-" GRIDFUSE_DETAIL_STR(
        EIGEN_WORLD_VERSION) "." GRIDFUSE_DETAIL_STR(EIGEN_MAJOR_VERSION) "." GRIDFUSE_DETAIL_STR(EIGEN_MINOR_VERSION) ";" GRIDFUSE_DETAIL_NDEBUG;

namespace detail {
template <PluginKind K>
struct KindBase;
template <>
struct KindBase<PluginKind::kDriver> {
  using type = Driver;
};
template <>
struct KindBase<PluginKind::kLogicalSensor> {
  using type = LogicalSensor;
};
template <>
struct KindBase<PluginKind::kFusion> {
  using type = FusionAlgorithm;
};
}  // namespace detail

/// Names of the symbols every plugin exports into the `gridfuse` section.
inline constexpr const char* kSection = "gridfuse";
inline constexpr const char* kApiVersionSymbol = "gridfuse_api_version";
inline constexpr const char* kFingerprintSymbol = "gridfuse_build_fingerprint";
inline constexpr const char* kInfoSymbol = "gridfuse_info";
inline constexpr const char* kCreateSymbol = "gridfuse_create";

}  // namespace gridfuse

/// Exports plugin class `Class` of kind `Kind` (Driver, LogicalSensor or Fusion) whose
/// description comes from the free function `InfoFunction` (returning `gridfuse::PluginInfo`).
/// Use once per plugin library, at namespace scope:
///
///     GRIDFUSE_PLUGIN(Fusion, gridfuse::plugins::Vote, gridfuse::plugins::voteInfo)
///
/// The host reads the API version and fingerprint first and calls nothing else if they differ.
#define GRIDFUSE_PLUGIN(Kind, Class, InfoFunction)                                            \
  namespace gridfuse_plugin_export {                                                          \
  namespace {                                                                                 \
  using Base = ::gridfuse::detail::KindBase<::gridfuse::PluginKind::k##Kind>::type;           \
  int exportedApiVersion() { return ::gridfuse::kPluginApiVersion; }                          \
  const char* exportedFingerprint() { return ::gridfuse::kBuildFingerprint; }                 \
  ::gridfuse::PluginInfo exportedInfo() {                                                     \
    ::gridfuse::PluginInfo i = InfoFunction();                                                \
    i.kind = ::gridfuse::PluginKind::k##Kind;                                                 \
    return i;                                                                                 \
  }                                                                                           \
  Base* exportedCreate() { return new Class(); }                                              \
  }                                                                                           \
  }                                                                                           \
  BOOST_DLL_ALIAS_SECTIONED(gridfuse_plugin_export::exportedApiVersion, gridfuse_api_version, \
                            gridfuse)                                                         \
  BOOST_DLL_ALIAS_SECTIONED(gridfuse_plugin_export::exportedFingerprint,                      \
                            gridfuse_build_fingerprint, gridfuse)                             \
  BOOST_DLL_ALIAS_SECTIONED(gridfuse_plugin_export::exportedInfo, gridfuse_info, gridfuse)    \
  BOOST_DLL_ALIAS_SECTIONED(gridfuse_plugin_export::exportedCreate, gridfuse_create, gridfuse)
