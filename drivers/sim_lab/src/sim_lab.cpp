#include "sim_lab.hpp"

#include <cmath>
#include <gridfuse/error.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::drivers {

PluginInfo simLabInfo() {
  using T = ParamType;
  return {
      "sim_lab",
      PluginKind::kDriver,
      "1.0.0",
      "simulated thesis lab: Pioneer 2-AT with sonar ring, SICK-class laser and pan-tilt camera",
      {{"world",
        T::kString,
        "path",
        "",
        std::nullopt,
        std::nullopt,
        {},
        "world file (relative to the session file)"},
       {"speed_cm_s", T::kNumber, "cm/s", "10", 0.1, 200.0, {}, "forward speed along the path"},
       {"start_x_cm",
        T::kNumber,
        "cm",
        "0",
        std::nullopt,
        std::nullopt,
        {},
        "start position along the path"},
       {"odom_sigma_cm_per_m",
        T::kNumber,
        "cm/√m",
        "0.5",
        0.0,
        100.0,
        {},
        "odometry random-walk error in x and y"},
       {"odom_yaw_sigma_deg_per_m",
        T::kNumber,
        "deg/√m",
        "0",
        0.0,
        45.0,
        {},
        "odometry random-walk heading error"},
       {"sonar_s",
        T::kNumber,
        "s",
        "0.35",
        0.0,
        60.0,
        {},
        "duration of a sonar acquisition (0 disables the sonar)"},
       {"laser_s",
        T::kNumber,
        "s",
        "0.35",
        0.0,
        60.0,
        {},
        "duration of a laser acquisition (0 disables the laser)"},
       {"camera_pan_s",
        T::kNumber,
        "s",
        "0.6",
        0.0,
        60.0,
        {},
        "duration of one pan step + image (0 disables the camera)"},
       {"sonar_mounts",
        T::kTable,
        "[cm, cm, deg]",
        "[[-54.5, 11.5, 50], [-51, 8, 30], [-49, 2.5, 10], [-49, -2.5, -10], [-51, -8, -30], "
        "[-54.5, -11.5, -50]]",
        std::nullopt,
        std::nullopt,
        {},
        "transducer poses relative to the robot reference point"},
       {"sonar_lobe_deg", T::kNumber, "deg", "15", 0.0, 90.0, {}, "full width of the main lobe"},
       {"sonar_rays", T::kInt, "", "15", 1.0, 361.0, {}, "rays sampled across the lobe"},
       {"sonar_sigma_cm", T::kNumber, "cm", "1.0", 0.0, 100.0, {}, "Gaussian range noise"},
       {"sonar_specular_prob",
        T::kNumber,
        "probability",
        "0.05",
        0.0,
        1.0,
        {},
        "chance of a specular miss (max range)"},
       {"sonar_max_range_cm", T::kNumber, "cm", "500", 1.0, std::nullopt, {}, "maximum range"},
       {"laser_beams", T::kInt, "", "181", 1.0, 10000.0, {}, "beams per scan"},
       {"laser_start_deg", T::kNumber, "deg", "-90", -360.0, 360.0, {}, "bearing of beam 0"},
       {"laser_increment_deg", T::kNumber, "deg", "1", -360.0, 360.0, {}, "angle between beams"},
       {"laser_sigma_cm", T::kNumber, "cm", "0.5", 0.0, 100.0, {}, "statistical range error"},
       {"laser_systematic_cm",
        T::kNumber,
        "cm",
        "1.5",
        0.0,
        100.0,
        {},
        "per-scan systematic error, uniform in ±value"},
       {"laser_max_range_cm",
        T::kNumber,
        "cm",
        "800",
        1.0,
        std::nullopt,
        {},
        "maximum range (returned on a miss)"},
       {"laser_mount",
        T::kNumberList,
        "[cm, cm, deg]",
        "[-60, 0, 0]",
        std::nullopt,
        std::nullopt,
        {},
        "laser pose"},
       {"camera_pans_deg",
        T::kNumberList,
        "deg",
        "[-50.1, -16.7, 16.7, 50.1]",
        -180.0,
        180.0,
        {},
        "pan angles; even camera cycles use this order, odd cycles the reverse"},
       {"camera_tilt_deg",
        T::kNumber,
        "deg",
        "-25",
        -90.0,
        90.0,
        {},
        "tilt recorded in the images"},
       {"camera_width_px", T::kInt, "px", "768", 16.0, 8192.0, {}, "image width"},
       {"camera_height_px", T::kInt, "px", "576", 16.0, 8192.0, {}, "image height"},
       {"camera_noise_sigma", T::kNumber, "grey levels", "3", 0.0, 100.0, {}, "sensor noise"},
       {"camera_calibration",
        T::kTable,
        "",
        "{}",
        std::nullopt,
        std::nullopt,
        {},
        "pixel → floor calibration used for rendering (as camera_blobs' `calibration`)"},
       {"camera_pivot_cm",
        T::kNumberList,
        "cm",
        "[0, 0]",
        std::nullopt,
        std::nullopt,
        {},
        "camera pivot position"},
       {"lights_off_from_cycle",
        T::kInt,
        "cycle",
        "-1",
        -1.0,
        std::nullopt,
        {},
        "images are dark from this reading (= fusion cycle) on; -1: the world file's setting"}}};
}

std::optional<double> rayCast(const std::vector<Cylinder>& cylinders, const Eigen::Vector2d& o,
                              const Eigen::Vector2d& d) {
  std::optional<double> best;
  for (const Cylinder& c : cylinders) {
    const Eigen::Vector2d f = o - Eigen::Vector2d(c.x_cm, c.y_cm);
    const double r = c.diameter_cm / 2;
    const double b = f.dot(d), cc = f.squaredNorm() - r * r;
    const double disc = b * b - cc;
    if (disc < 0) continue;
    double t = -b - std::sqrt(disc);
    if (t < 0) t = cc <= 0 ? 0.0 : -b + std::sqrt(disc);  // inside: distance 0
    if (t < 0) continue;
    if (!best || t < *best) best = t;
  }
  return best;
}

namespace {

// Interval of c where lo ≤ q + s·c ≤ hi (may be empty: first > second).
std::pair<double, double> slab(double q, double s, double lo, double hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (s == 0) return (q >= lo && q <= hi) ? std::pair{-kInf, kInf} : std::pair{kInf, -kInf};
  double a = (lo - q) / s, b = (hi - q) / s;
  if (a > b) std::swap(a, b);
  return {a, b};
}

struct Noise {  // xorshift64* with an Irwin–Hall (n = 4) approximation of N(0, 1)
  std::uint64_t s;
  double gauss() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    const std::uint64_t v = s * 0x2545F4914F6CDD1DULL;
    const double u = static_cast<double>(v & 0xFFFF) + static_cast<double>((v >> 16) & 0xFFFF) +
                     static_cast<double>((v >> 32) & 0xFFFF) + static_cast<double>(v >> 48);
    return (u / 65535.0 - 2.0) * 1.7320508075688772;
  }
};

}  // namespace

Image CameraRender::render(const World& world, const std::vector<Decoy>& decoys, const Pose2D& pose,
                           double pan, bool lights_off, std::uint64_t noise_seed) const {
  Image im;
  im.width = width;
  im.height = height;
  im.channels = 3;
  im.bytes.resize(static_cast<std::size_t>(width) * height * 3);
  im.pan = pan;
  Noise noise{noise_seed | 1};
  const Lighting& L = world.lighting;
  const double f2 = L.falloff_cm * L.falloff_cm;
  const double gain_scale = lights_off ? L.off_gain : 1.0;
  const Rgb off_floor{50, 50, 50};
  const Eigen::Vector2d robot(pose.x, pose.y);
  const Pose2D cam{pivot.x(), pivot.y(), pan};
  std::vector<const Rgb*> colour(static_cast<std::size_t>(width));
  std::vector<bool> on_floor(static_cast<std::size_t>(width));
  for (int row = 0; row < height; ++row) {
    // Floor points of this row are affine in the column: P(c) = A + c·B (world frame).
    const double x = calibration.forward(row);
    const double k = calibration.lateral_gain / (row + calibration.lateral_row0);
    const Eigen::Vector2d p0(x, -calibration.lateral_offset + k * calibration.lateral_col0);
    const Eigen::Vector2d A = pose.apply(cam.apply(p0));
    const double yaw = pose.yaw + pan;
    const Eigen::Vector2d B = Eigen::Vector2d(std::sin(yaw) * k, -std::cos(yaw) * k);
    std::fill(colour.begin(), colour.end(), &off_floor);
    std::fill(on_floor.begin(), on_floor.end(), false);
    auto paint = [&](std::pair<double, double> iv, const Rgb* c, bool floor) {
      const int lo = std::max(0, static_cast<int>(std::ceil(iv.first)));
      const int hi = std::min(width - 1, static_cast<int>(std::floor(iv.second)));
      for (int col = lo; col <= hi; ++col) {
        colour[static_cast<std::size_t>(col)] = c;
        on_floor[static_cast<std::size_t>(col)] = floor;
      }
    };
    {
      const auto sx = slab(A.x(), B.x(), 0, world.length_cm);
      const auto sy = slab(A.y(), B.y(), -world.width_cm / 2, world.width_cm / 2);
      paint({std::max(sx.first, sy.first), std::min(sx.second, sy.second)}, &world.floor_colour,
            true);
    }
    for (const Decoy& d : decoys) {
      const double cy = std::cos(d.yaw), sy = std::sin(d.yaw), h = d.size_cm / 2;
      const Eigen::Vector2d q = A - Eigen::Vector2d(d.x_cm, d.y_cm);
      const auto u = slab(cy * q.x() + sy * q.y(), cy * B.x() + sy * B.y(), -h, h);
      const auto v = slab(-sy * q.x() + cy * q.y(), -sy * B.x() + cy * B.y(), -h, h);
      paint({std::max(u.first, v.first), std::min(u.second, v.second)}, &d.colour, false);
    }
    for (const Cylinder& c : world.cylinders) {
      const Eigen::Vector2d q = A - Eigen::Vector2d(c.x_cm, c.y_cm);
      const double a2 = B.squaredNorm(), b1 = B.dot(q),
                   c0 = q.squaredNorm() - c.diameter_cm * c.diameter_cm / 4;
      const double disc = b1 * b1 - a2 * c0;
      if (disc < 0) continue;
      const double s = std::sqrt(disc);
      paint({(-b1 - s) / a2, (-b1 + s) / a2}, &c.colour, false);
    }
    // Lighting: gain(c) = ambient + spot·exp(−|P(c) − robot|² / f²), by a multiplicative
    // recurrence.
    const Eigen::Vector2d r0 = A - robot;
    const double qa = r0.squaredNorm(), qb = 2 * r0.dot(B), qc = B.squaredNorm();
    double e = std::exp(-qa / f2), ratio = std::exp(-(qb + qc) / f2);
    const double ratio_step = std::exp(-2 * qc / f2);
    const double tex = world.floor_texture_sigma;
    const double sigma_floor = std::sqrt(tex * tex + noise_sigma * noise_sigma);
    std::uint8_t* out = im.bytes.data() + static_cast<std::size_t>(row) * width * 3;
    for (int col = 0; col < width; ++col) {
      const double gain = gain_scale * (L.ambient + L.spot * e);
      e *= ratio;
      ratio *= ratio_step;
      const double n =
          noise.gauss() * (on_floor[static_cast<std::size_t>(col)] ? sigma_floor : noise_sigma);
      const Rgb& c = *colour[static_cast<std::size_t>(col)];
      for (int ch = 0; ch < 3; ++ch) {
        out[col * 3 + ch] =
            static_cast<std::uint8_t>(std::clamp(std::lround(c[ch] * gain + n), 0L, 255L));
      }
    }
  }
  return im;
}

namespace {

std::uint64_t mix(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

void SimLab::onConfigure(const Params& p) {
  std::filesystem::path wf = p.text("world");
  if (wf.is_relative()) wf = context().session_dir / wf;
  if (!std::filesystem::exists(wf))
    p.fail("world", "world file " + wf.string() + " does not exist");
  world_ = loadWorld(wf);
  const std::uint64_t seed = context().seed;
  decoys_ = drawDecoys(world_, mix(seed, 1));
  rng_sonar_.seed(mix(seed, 2));
  rng_laser_.seed(mix(seed, 3));
  rng_odom_.seed(mix(seed, 4));
  rng_camera_.seed(mix(seed, 5));

  speed_ = p.number("speed_cm_s");
  start_x_ = p.number("start_x_cm");
  odom_sigma_ = p.number("odom_sigma_cm_per_m");
  odom_yaw_sigma_ = degToRad(p.number("odom_yaw_sigma_deg_per_m"));

  const ConfigNode mounts = p.node("sonar_mounts");
  if (!mounts.isSequence()) mounts.fail("expected a list of [x, y, bearing] triples");
  sonar_mounts_.clear();
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    const ConfigNode m = mounts[i];
    if (!m.isSequence() || m.size() != 3) m.fail("expected [x cm, y cm, bearing deg]");
    sonar_mounts_.push_back({m[0].as<double>(), m[1].as<double>(), degToRad(m[2].as<double>())});
  }
  sonar_lobe_ = degToRad(p.number("sonar_lobe_deg"));
  sonar_rays_ = static_cast<int>(p.integer("sonar_rays"));
  sonar_sigma_ = p.number("sonar_sigma_cm");
  sonar_specular_ = p.number("sonar_specular_prob");
  sonar_max_ = p.number("sonar_max_range_cm");

  laser_beams_ = static_cast<int>(p.integer("laser_beams"));
  laser_start_ = degToRad(p.number("laser_start_deg"));
  laser_inc_ = degToRad(p.number("laser_increment_deg"));
  laser_sigma_ = p.number("laser_sigma_cm");
  laser_sys_ = p.number("laser_systematic_cm");
  laser_max_ = p.number("laser_max_range_cm");
  const auto lm = p.numbers("laser_mount");
  if (lm.size() != 3) p.fail("laser_mount", "expected [x cm, y cm, yaw deg]");
  laser_mount_ = {lm[0], lm[1], degToRad(lm[2])};

  pans_.clear();
  for (const double a : p.numbers("camera_pans_deg")) pans_.push_back(degToRad(a));
  if (pans_.empty()) p.fail("camera_pans_deg", "at least one pan angle is needed");
  tilt_ = degToRad(p.number("camera_tilt_deg"));
  camera_.width = static_cast<int>(p.integer("camera_width_px"));
  camera_.height = static_cast<int>(p.integer("camera_height_px"));
  camera_.noise_sigma = p.number("camera_noise_sigma");
  camera_.calibration = parseCameraCalibration(p.node("camera_calibration"));
  const auto pv = p.numbers("camera_pivot_cm");
  if (pv.size() != 2) p.fail("camera_pivot_cm", "expected [x cm, y cm]");
  camera_.pivot = {pv[0], pv[1]};
  camera_pan_s_ = p.number("camera_pan_s");
  const long off = p.integer("lights_off_from_cycle");
  lights_off_from_ = off >= 0 ? static_cast<int>(off) : world_.lighting.lights_off_from_cycle;

  // SPEC 3: sonar → fuse → laser → fuse → camera (all pans) → fuse.
  loop_.clear();
  if (p.number("sonar_s") > 0) loop_.push_back({Phase::kSonar, p.number("sonar_s")});
  if (p.number("laser_s") > 0) loop_.push_back({Phase::kLaser, p.number("laser_s")});
  if (camera_pan_s_ > 0)
    loop_.push_back({Phase::kCamera, camera_pan_s_ * static_cast<double>(pans_.size())});
  if (loop_.empty()) p.fail("sonar_s", "every sensor is disabled (all durations are 0)");
}

std::vector<ChannelSpec> SimLab::channels() const {
  return {{"pose", ChannelType::kPose},
          {"sonar", ChannelType::kSonarRanges},
          {"laser", ChannelType::kRangeScan},
          {"camera", ChannelType::kImageSet}};
}

std::optional<double> SimLab::nextTime() const {
  const double t = phase_start_ + loop_[phase_index_].duration;
  if (truePose(t).x > start_x_ + world_.length_cm) return std::nullopt;  // off the end of the floor
  return t;
}

Pose2D SimLab::odometry(double t) {
  // Random walk in x, y and heading, growing with the square root of the distance travelled.
  const double dd = std::max(0.0, speed_ * (t - odom_last_t_)) / 100.0;
  odom_last_t_ = std::max(odom_last_t_, t);
  std::normal_distribution<double> n(0.0, 1.0);
  odom_error_.x += odom_sigma_ * std::sqrt(dd) * n(rng_odom_);
  odom_error_.y += odom_sigma_ * std::sqrt(dd) * n(rng_odom_);
  odom_error_.yaw += odom_yaw_sigma_ * std::sqrt(dd) * n(rng_odom_);
  const Pose2D truth = truePose(t);
  return {truth.x + odom_error_.x, truth.y + odom_error_.y, truth.yaw + odom_error_.yaw, t};
}

SonarRanges SimLab::sonar(const Pose2D& truth, const Pose2D& odom) {
  SonarRanges s;
  s.pose = odom;
  s.max_range_cm = sonar_max_;
  std::normal_distribution<double> n(0.0, sonar_sigma_);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Pose2D& m : sonar_mounts_) {
    const Pose2D w = truth.compose(m);
    std::optional<double> best;
    for (int k = 0; k < sonar_rays_; ++k) {
      const double off =
          sonar_rays_ == 1 ? 0.0 : -sonar_lobe_ / 2 + sonar_lobe_ * k / (sonar_rays_ - 1);
      const auto hit =
          rayCast(world_.cylinders, {w.x, w.y}, {std::cos(w.yaw + off), std::sin(w.yaw + off)});
      if (hit && (!best || *hit < *best)) best = hit;
    }
    const double noise = n(rng_sonar_);
    const bool specular = u(rng_sonar_) < sonar_specular_;
    double r = sonar_max_;
    if (best && *best < sonar_max_ && !specular) r = std::clamp(*best + noise, 0.0, sonar_max_);
    s.transducers.push_back({m, r});
  }
  return s;
}

RangeScan SimLab::laser(const Pose2D& truth, const Pose2D& odom) {
  RangeScan s;
  s.pose = odom;
  s.mount = laser_mount_;
  s.start_angle = laser_start_;
  s.increment = laser_inc_;
  s.max_range_cm = laser_max_;
  std::uniform_real_distribution<double> sys(-laser_sys_, laser_sys_);
  std::normal_distribution<double> n(0.0, laser_sigma_);
  const double offset = laser_sys_ > 0 ? sys(rng_laser_) : 0.0;
  const Pose2D w = truth.compose(laser_mount_);
  s.ranges_cm.resize(static_cast<std::size_t>(laser_beams_));
  for (int b = 0; b < laser_beams_; ++b) {
    const double a = w.yaw + laser_start_ + b * laser_inc_;
    const auto hit = rayCast(world_.cylinders, {w.x, w.y}, {std::cos(a), std::sin(a)});
    const double noise = n(rng_laser_);
    s.ranges_cm[static_cast<std::size_t>(b)] = static_cast<float>(
        hit && *hit < laser_max_ ? std::clamp(*hit + offset + noise, 0.0, laser_max_) : laser_max_);
  }
  return s;
}

void SimLab::step(DriverOutput& out) {
  const Schedule& ph = loop_[phase_index_];
  const double t = phase_start_ + ph.duration;
  const bool dark =
      lights_off_from_ >= 0 && published_ >= static_cast<std::uint64_t>(lights_off_from_);
  switch (ph.phase) {
    case Phase::kSonar: {
      const Pose2D odom = odometry(t);
      out.publish("pose", odom);
      out.publish("sonar", sonar(truePose(t), odom));
      break;
    }
    case Phase::kLaser: {
      const Pose2D odom = odometry(t);
      out.publish("pose", odom);
      out.publish("laser", laser(truePose(t), odom));
      break;
    }
    case Phase::kCamera: {
      // SPEC 3: pan order alternates between camera cycles to save pan travel.
      ImageSet set;
      const bool reverse = camera_cycles_ % 2 == 1;
      for (std::size_t k = 0; k < pans_.size(); ++k) {
        const double pan = pans_[reverse ? pans_.size() - 1 - k : k];
        const double tk = phase_start_ + camera_pan_s_ * static_cast<double>(k + 1);
        const Pose2D odom = odometry(tk);
        Image im = camera_.render(world_, decoys_, truePose(tk), pan, dark, rng_camera_());
        im.pose = odom;
        im.tilt = tilt_;
        set.images.push_back(std::move(im));
      }
      out.publish("pose", set.images.back().pose);
      out.publish("camera", std::move(set));
      ++camera_cycles_;
      break;
    }
  }
  ++published_;
  phase_start_ = t;
  phase_index_ = (phase_index_ + 1) % loop_.size();
}

}  // namespace gridfuse::drivers

GRIDFUSE_PLUGIN(Driver, gridfuse::drivers::SimLab, gridfuse::drivers::simLabInfo)
