#pragma once

// The only header a plugin source needs besides its interface: the ABI version, the build
// fingerprint and the GRIDFUSE_PLUGIN export macro.

#include <Eigen/Core>
#include <boost/dll/alias.hpp>
#include <boost/version.hpp>

#include "gridfuse/plugin/kind.hpp"

namespace gridfuse {

/// Version of the plugin ABI: bumped whenever an interface, a built-in reading struct,
/// `PluginInfo` or any other type that crosses the host/plugin boundary changes layout or meaning.
inline constexpr int kPluginApiVersion = 14;

#define GRIDFUSE_DETAIL_STR2(x) #x
#define GRIDFUSE_DETAIL_STR(x) GRIDFUSE_DETAIL_STR2(x)
#ifdef NDEBUG
#define GRIDFUSE_DETAIL_NDEBUG "release"
#else
#define GRIDFUSE_DETAIL_NDEBUG "debug"
#endif
#if defined(__clang__)
#define GRIDFUSE_DETAIL_COMPILER \
  "clang-" GRIDFUSE_DETAIL_STR(__clang_major__) "." GRIDFUSE_DETAIL_STR(__clang_minor__)
#else
#define GRIDFUSE_DETAIL_COMPILER \
  "gcc-" GRIDFUSE_DETAIL_STR(__GNUC__) "." GRIDFUSE_DETAIL_STR(__GNUC_MINOR__)
#endif
#ifdef _GLIBCXX_USE_CXX11_ABI
#define GRIDFUSE_DETAIL_STDLIB "libstdc++-cxx11abi-" GRIDFUSE_DETAIL_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define GRIDFUSE_DETAIL_STDLIB "stdlib-other"
#endif
// yaml-cpp 0.7 has no version macro: gridfuse_add_plugin() passes the version CMake found.
#ifndef GRIDFUSE_YAML_CPP_VERSION
#define GRIDFUSE_YAML_CPP_VERSION "unknown"
#endif

/// Build fingerprint: what must match between host and plugin beyond the API version. The
/// compiler and standard-library ABI decide the layout of std::string and friends; Eigen's layout
/// depends on its version and on assertions; `ConfigNode` holds yaml-cpp nodes and the loader
/// Boost.DLL's types.
inline constexpr const char* kBuildFingerprint =
    GRIDFUSE_DETAIL_COMPILER ";" GRIDFUSE_DETAIL_STDLIB ";eigen-" GRIDFUSE_DETAIL_STR(
        EIGEN_WORLD_VERSION) "." GRIDFUSE_DETAIL_STR(EIGEN_MAJOR_VERSION) "." GRIDFUSE_DETAIL_STR(EIGEN_MINOR_VERSION) ";boost-" GRIDFUSE_DETAIL_STR(BOOST_VERSION) ";yaml-cpp-" GRIDFUSE_YAML_CPP_VERSION
        ";" GRIDFUSE_DETAIL_NDEBUG;

/// Names of the symbols every plugin exports into the `gridfuse` section.
inline constexpr const char* kSection = "gridfuse";
inline constexpr const char* kApiVersionSymbol = "gridfuse_api_version";
inline constexpr const char* kFingerprintSymbol = "gridfuse_build_fingerprint";
inline constexpr const char* kInfoSymbol = "gridfuse_info";
inline constexpr const char* kCreateSymbol = "gridfuse_create";

}  // namespace gridfuse

/// Exports plugin class `Class` (which implements Driver, LogicalSensor, FusionAlgorithm or Sink;
/// the kind follows from that) described by the free function `InfoFunction` (returning
/// `gridfuse::PluginInfo`). Use once per plugin library, at namespace scope:
///
///     GRIDFUSE_PLUGIN(gridfuse::plugins::Vote, gridfuse::plugins::voteInfo)
///
/// The host reads the API version and fingerprint first and calls nothing else if they differ.
#define GRIDFUSE_PLUGIN(Class, InfoFunction)                                                  \
  namespace gridfuse_plugin_export {                                                          \
  namespace {                                                                                 \
  using Base = ::gridfuse::InterfaceOf<Class>;                                                \
  int exportedApiVersion() { return ::gridfuse::kPluginApiVersion; }                          \
  const char* exportedFingerprint() { return ::gridfuse::kBuildFingerprint; }                 \
  ::gridfuse::PluginInfo exportedInfo() {                                                     \
    ::gridfuse::PluginInfo i = InfoFunction();                                                \
    i.kind = ::gridfuse::kindOf<Class>();                                                     \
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
