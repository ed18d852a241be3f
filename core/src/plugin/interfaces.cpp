#include "gridfuse/error.hpp"
#include "gridfuse/plugin/driver.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/plugin/logical_sensor.hpp"
#include "gridfuse/plugin/params.hpp"
#include "gridfuse/plugin/sink.hpp"

namespace gridfuse {

// Key functions: the interfaces' vtables and typeinfo live once, in the core.
Driver::~Driver() = default;
DriverOutput::~DriverOutput() = default;
LogicalSensor::~LogicalSensor() = default;
FusionAlgorithm::~FusionAlgorithm() = default;
Sink::~Sink() = default;

void FusionAlgorithm::accumulate(const FusionInput& /*input*/, const FusionOutput& /*local*/,
                                 GlobalMap& /*global*/) {
  throw PluginError("this fusion algorithm cannot accumulate a global map");
}

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::kDriver:
      return "driver";
    case PluginKind::kLogicalSensor:
      return "logical-sensor";
    case PluginKind::kFusion:
      return "fusion";
    case PluginKind::kSink:
      return "sink";
  }
  return "?";
}

}  // namespace gridfuse
