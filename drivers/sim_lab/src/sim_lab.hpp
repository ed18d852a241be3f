#pragma once

#include <filesystem>
#include <gridfuse/plugin/driver.hpp>
#include <gridfuse/world/camera_calibration.hpp>
#include <gridfuse/world/world.hpp>
#include <random>

namespace gridfuse::drivers {

/// Where a ray meets a surface: the distance [cm] and the outward surface normal there.
struct RayHit {
  double distance = 0;
  Eigen::Vector2d normal{0, 0};
};

/// The first cylinder surface along the ray o + t·d (|d| = 1), if any.
[[nodiscard]] std::optional<RayHit> rayCastHit(const std::vector<Cylinder>& cylinders,
                                               const Eigen::Vector2d& o, const Eigen::Vector2d& d);

/// Distance [cm] along the ray o + t·d (|d| = 1) to the first cylinder surface, if any.
[[nodiscard]] std::optional<double> rayCast(const std::vector<Cylinder>& cylinders,
                                            const Eigen::Vector2d& o, const Eigen::Vector2d& d);

/// Renders what the camera sees of `world` (+ `decoys`) from robot pose `pose` at pan `pan`
/// [rad]: for every pixel the calibration gives the floor point, which is shaded by what lies
/// there, times the lighting gain. Consistent with the calibration by construction (algorithms.md
/// §10).
struct CameraRender {
  int width = 768, height = 576;
  CameraCalibration calibration;
  Eigen::Vector2d pivot{0, 0};
  double noise_sigma = 3;  ///< grey levels of sensor noise
  [[nodiscard]] Image render(const World& world, const std::vector<Decoy>& decoys,
                             const Pose2D& pose, double pan, bool lights_off,
                             std::uint64_t noise_seed) const;
};

/// What the simulator needs, in the session file's units (angles converted to radians).
struct SimLabOptions {
  std::filesystem::path world;  ///< world file (absolute)
  double speed_cm_s = 10, start_x_cm = 0;
  double odom_sigma_cm_per_m = 0.5;                           ///< [cm/√m] random walk in x and y
  double odom_yaw_sigma_per_m = 0;                            ///< [rad/√m] random walk in heading
  double sonar_s = 0.35, laser_s = 0.35, camera_pan_s = 0.6;  ///< [s] per acquisition, 0 = off
  std::vector<Pose2D> sonar_mounts;                           ///< [cm, rad]
  double sonar_lobe = 0;                                      ///< [rad] full width of the main lobe
  int sonar_rays = 15;
  double sonar_sigma_cm = 1, sonar_specular_prob = 0.05, sonar_max_range_cm = 500;
  double sonar_critical_angle = 0.6981;  ///< [rad] beyond this incidence a ray is mirrored away
  double sonar_crosstalk_prob = 0.05;
  int laser_beams = 181;
  double laser_start = 0, laser_increment = 0;  ///< [rad]
  double laser_sigma_cm = 0.5, laser_systematic_cm = 1.5, laser_max_range_cm = 800;
  Pose2D laser_mount;               ///< [cm, rad]
  std::vector<double> camera_pans;  ///< [rad]
  double camera_tilt = 0;           ///< [rad]
  CameraRender camera;              ///< image size, noise, calibration, pivot
  int lights_off_from_cycle = -1;   ///< −1: the world file's setting
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] SimLabOptions parseSimLabOptions(const Params& params);

/// The simulated thesis lab: a Pioneer 2-AT driving straight through the world with a sonar
/// ring, a laser and a pan-tilt camera.
class SimLab final : public Driver {
 public:
  SimLab() = default;
  /// Loads the world and draws this seed's decoys. @throws ConfigError for a bad world file.
  SimLab(PluginContext context, SimLabOptions options) : Driver(std::move(context)) {
    setOptions(std::move(options));
  }

  std::vector<ChannelSpec> channels() const override;
  std::optional<double> nextTime() const override;
  void step(DriverOutput& out) override;
  DriverStats stats() const override { return {published_, 0, 0}; }

  [[nodiscard]] const std::vector<Decoy>& decoys() const { return decoys_; }
  [[nodiscard]] const World& world() const { return world_; }

 protected:
  void onConfigure(const Params& params) override { setOptions(parseSimLabOptions(params)); }

 private:
  void setOptions(SimLabOptions options);

  enum class Phase { kSonar, kLaser, kCamera };
  struct Schedule {
    Phase phase;
    double duration;
  };
  [[nodiscard]] Pose2D truePose(double t) const {
    return {o_.start_x_cm + o_.speed_cm_s * t, 0.0, 0.0, t};
  }
  Pose2D odometry(double t);
  SonarRanges sonar(const Pose2D& truth, const Pose2D& odom);
  /// Range [cm] of the first echo that returns to a transducer at `transducer` (world frame).
  [[nodiscard]] std::optional<double> firstEcho(const Pose2D& transducer) const;
  RangeScan laser(const Pose2D& truth, const Pose2D& odom);

  SimLabOptions o_;
  World world_;
  std::vector<Decoy> decoys_;
  std::vector<Schedule> loop_;
  std::size_t phase_index_ = 0;
  double phase_start_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t camera_cycles_ = 0;
  int lights_off_from_ = -1;

  std::mt19937_64 rng_sonar_, rng_laser_, rng_odom_, rng_camera_;
  Pose2D odom_error_;  // accumulated odometry error
  double odom_last_t_ = 0;
};

PluginInfo simLabInfo();

}  // namespace gridfuse::drivers
