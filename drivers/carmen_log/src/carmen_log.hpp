#pragma once

#include <filesystem>
#include <gridfuse/plugin/driver.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gridfuse::drivers {

/// One laser message of a CARMEN log, in GridFuse units.
struct CarmenScan {
  double t = 0;             ///< ipc timestamp [s]
  Pose2D laser_pose;        ///< x y theta of the message [cm, rad]
  Pose2D odom_pose;         ///< odom_x odom_y odom_theta fields (FLASER/RLASER) [cm, rad]
  double start_angle = 0;   ///< [rad], relative to the laser heading
  double increment = 0;     ///< [rad]
  double max_range_cm = 0;  ///< 0 = not given by the message
  std::vector<float> ranges_cm;
  long line = 0;
  std::string type;  ///< FLASER, RLASER, ROBOTLASER1, RAWLASERn
};

/// A timestamped pose message (ODOM or TRUEPOS).
struct CarmenPose {
  double t = 0;
  Pose2D pose;
};

/// Parse result of a CARMEN log: laser messages, pose messages, parameters and line counters.
struct CarmenLog {
  std::vector<CarmenScan> scans;
  std::vector<CarmenPose> odom, truepos;
  std::vector<std::pair<std::string, std::string>> params;
  std::uint64_t skipped = 0;  ///< malformed lines
  std::uint64_t ignored = 0;  ///< well-formed lines of other message types (NEFF, SYNC, comments)
  std::uint64_t crlf = 0;     ///< lines that ended in CRLF (accepted)
  std::vector<std::string> warnings;  ///< `file:line: why`, first 20
};

/// Parses a CARMEN log. Laser types: FLASER, RLASER (180° fov, beams at −90° + i·180°/n),
/// ROBOTLASER1 and RAWLASER1..4 (geometry from the message). `types` selects which laser
/// messages become scans. Malformed lines — wrong field count, non-numeric fields, a truncated
/// last line, NaN or negative ranges — are skipped and counted; with `strict` the first one
/// throws DataError naming `file:line`. @throws DriverError if the file cannot be read.
CarmenLog parseCarmenLog(const std::string& path, const std::vector<std::string>& types,
                         bool strict, double fov_deg);

/// Pose at time t interpolated linearly (yaw on the circle) between the two messages around t;
/// clamped to the first / last message outside their span. @pre `poses` sorted by time, non-empty.
Pose2D interpolatePose(const std::vector<CarmenPose>& poses, double t);

/// Where the robot pose of each scan comes from.
enum class CarmenPoseSource { kLaser, kOdomFields, kOdom, kTruePos };

/// What the replay needs, in the session file's units.
struct CarmenLogOptions {
  std::filesystem::path file;  ///< the log (absolute)
  CarmenPoseSource pose = CarmenPoseSource::kLaser;
  std::vector<std::string> laser_types{"FLASER"};
  double fov_deg = 180;                   ///< [deg] of FLASER / RLASER messages
  bool fov_from_log = true;               ///< prefer the log's PARAM laser_*_fov
  double max_range_cm = 8000;             ///< [cm] when a message does not say
  std::optional<double> laser_offset_cm;  ///< [cm]; unset: PARAM robot_frontlaser_offset
};

/// @throws ConfigError located at the offending parameter (the file must exist).
[[nodiscard]] CarmenLogOptions parseCarmenLogOptions(const Params& params);

/// Replays a CARMEN log as a driver: one RangeScan (and the robot pose) per laser message.
class CarmenLogDriver final : public Driver {
 public:
  CarmenLogDriver() = default;
  /// Loads the log. @throws DriverError, DataError or ParamError if it cannot be used.
  CarmenLogDriver(PluginContext context, CarmenLogOptions options) : Driver(std::move(context)) {
    load(std::move(options));
  }

  std::vector<ChannelSpec> channels() const override {
    return {{"pose", readingType<Pose2D>()}, {"laser", readingType<RangeScan>()}};
  }
  std::optional<double> nextTime() const override;
  void step(DriverOutput& out) override;
  DriverStats stats() const override { return {published_, log_.skipped, log_.ignored}; }
  std::optional<double> progress() const override {
    return static_cast<double>(next_) / static_cast<double>(log_.scans.size());
  }
  std::string where() const override {
    return options_.file.string() + ":" + std::to_string(where_);
  }
  /// Every scan's robot pose, in order: the log is read whole when the driver is configured.
  std::vector<Pose2D> plannedPoses() const override;

 protected:
  void onConfigure(const Params& params) override { load(parseCarmenLogOptions(params)); }

 private:
  void load(CarmenLogOptions options);
  /// The robot pose of scan `s`, from the configured source.
  [[nodiscard]] Pose2D robotPose(const CarmenScan& s) const;

  CarmenLogOptions options_;
  CarmenLog log_;
  double laser_offset_cm_ = 0, t0_ = 0;
  std::size_t next_ = 0;
  std::uint64_t published_ = 0;
  long where_ = 0;  ///< line of the last published scan
};

PluginInfo carmenLogInfo();

}  // namespace gridfuse::drivers
