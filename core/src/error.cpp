#include "gridfuse/error.hpp"

namespace gridfuse {

// Out-of-line destructors make the core the single home of these types' vtables and typeinfo.
Error::~Error() = default;
ConfigError::~ConfigError() = default;
ParamError::~ParamError() = default;
PluginLoadError::~PluginLoadError() = default;
ApiVersionMismatch::~ApiVersionMismatch() = default;
PluginError::~PluginError() = default;
DriverError::~DriverError() = default;
DataError::~DataError() = default;

}  // namespace gridfuse
