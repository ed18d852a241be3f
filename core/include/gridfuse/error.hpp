#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Root of every error a user can cause (bad configuration, bad plugin, bad data).
class GRIDFUSE_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

/// A configuration problem; the message reads `file:line:col: key.path: what is wrong`.
class GRIDFUSE_API ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

/// A plugin's parameters do not fit what it found while configuring (a log without the selected
/// messages, a calibration that does not fit the grid): thrown from a plugin's set-up code, which
/// has no configuration node at hand; the host reports it as a ConfigError located at
/// `params.<param>` of the instance.
class GRIDFUSE_API ParamError : public Error {
 public:
  ParamError(std::string param, const std::string& message)
      : Error(message), param_(std::move(param)) {}
  ~ParamError() override;
  [[nodiscard]] const std::string& param() const { return param_; }

 private:
  std::string param_;
};

/// A plugin library could not be found, loaded, or does not fit this host.
class GRIDFUSE_API PluginLoadError : public Error {
 public:
  using Error::Error;
  ~PluginLoadError() override;
};

/// A plugin was built against another plugin API version or build fingerprint.
class GRIDFUSE_API ApiVersionMismatch : public PluginLoadError {
 public:
  using PluginLoadError::PluginLoadError;
  ~ApiVersionMismatch() override;
};

/// A plugin instance failed while the session ran; the message names the instance.
class GRIDFUSE_API PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// A driver could not produce readings (missing log file, device failure, ...).
class GRIDFUSE_API DriverError : public Error {
 public:
  using Error::Error;
  ~DriverError() override;
};

/// Input data is malformed (a grid CSV with ragged rows, a corrupt log line, ...).
class GRIDFUSE_API DataError : public Error {
 public:
  using Error::Error;
  ~DataError() override;
};

}  // namespace gridfuse
