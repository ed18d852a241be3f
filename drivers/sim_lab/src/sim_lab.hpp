#pragma once

#include <gridfuse/plugin/driver.hpp>
#include <gridfuse/sensors/camera_calibration.hpp>
#include <gridfuse/world/world.hpp>
#include <random>

namespace gridfuse::drivers {

/// Distance [cm] along the ray o + t·d (|d| = 1) to the first cylinder surface, if any.
[[nodiscard]] std::optional<double> rayCast(const std::vector<Cylinder>& cylinders,
                                            const Eigen::Vector2d& o, const Eigen::Vector2d& d);

/// Renders what the camera sees of `world` (+ `decoys`) from robot pose `pose` at pan `pan`
/// [rad]: for every pixel the calibration gives the floor point, which is shaded by what lies
/// there, times the lighting gain. Consistent with the calibration by construction (SPEC 10).
struct CameraRender {
  int width = 768, height = 576;
  CameraCalibration calibration;
  Eigen::Vector2d pivot{0, 0};
  double noise_sigma = 3;  ///< grey levels of sensor noise
  [[nodiscard]] Image render(const World& world, const std::vector<Decoy>& decoys,
                             const Pose2D& pose, double pan, bool lights_off,
                             std::uint64_t noise_seed) const;
};

/// The simulated thesis lab: a Pioneer 2-AT driving straight through the world with a sonar
/// ring, a laser and a pan-tilt camera (SPEC 3, 4, 10).
class SimLab final : public Driver {
 public:
  std::vector<ChannelSpec> channels() const override;
  std::optional<double> nextTime() const override;
  void step(DriverOutput& out) override;
  DriverStats stats() const override { return {published_, 0, 0}; }

  [[nodiscard]] const std::vector<Decoy>& decoys() const { return decoys_; }
  [[nodiscard]] const World& world() const { return world_; }

 protected:
  void onConfigure(const Params& params) override;

 private:
  enum class Phase { kSonar, kLaser, kCamera };
  struct Schedule {
    Phase phase;
    double duration;
  };
  [[nodiscard]] Pose2D truePose(double t) const { return {start_x_ + speed_ * t, 0.0, 0.0, t}; }
  Pose2D odometry(double t);
  SonarRanges sonar(const Pose2D& truth, const Pose2D& odom);
  RangeScan laser(const Pose2D& truth, const Pose2D& odom);

  World world_;
  std::vector<Decoy> decoys_;
  double speed_ = 10, start_x_ = 0;
  double odom_sigma_ = 0.5, odom_yaw_sigma_ = 0;
  std::vector<Schedule> loop_;
  std::size_t phase_index_ = 0;
  double phase_start_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t camera_cycles_ = 0;
  int lights_off_from_ = -1;

  // Sonar
  std::vector<Pose2D> sonar_mounts_;
  double sonar_lobe_ = 0, sonar_sigma_ = 1, sonar_specular_ = 0.05, sonar_max_ = 500;
  int sonar_rays_ = 15;
  // Laser
  int laser_beams_ = 181;
  double laser_start_ = 0, laser_inc_ = 0, laser_sigma_ = 0.5, laser_sys_ = 1.5, laser_max_ = 800;
  Pose2D laser_mount_;
  // Camera
  CameraRender camera_;
  std::vector<double> pans_;
  double camera_pan_s_ = 0.6, tilt_ = 0;

  std::mt19937_64 rng_sonar_, rng_laser_, rng_odom_, rng_camera_;
  Pose2D odom_error_;  // accumulated odometry error
  double odom_last_t_ = 0;
};

PluginInfo simLabInfo();

}  // namespace gridfuse::drivers
