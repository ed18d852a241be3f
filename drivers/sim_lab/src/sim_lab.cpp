#include "sim_lab.hpp"

#include <cmath>
#include <gridfuse/error.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::drivers {

PluginInfo simLabInfo() {
  return {
      .name = "sim_lab",
      .version = "1.0.0",
      .summary =
          "simulated thesis lab: Pioneer 2-AT with sonar ring, SICK-class laser and pan-tilt "
          "camera",
      .params = {
          {.name = "world",
           .type = ParamType::kPath,
           .description = "world file (relative to the session file)"},
          {.name = "speed_cm_s",
           .type = ParamType::kNumber,
           .unit = "cm/s",
           .default_value = "10",
           .min = 0.1,
           .max = 200,
           .description = "forward speed along the path"},
          {.name = "start_x_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "0",
           .description = "start position along the path"},
          {.name = "odom_sigma_cm_per_m",
           .type = ParamType::kNumber,
           .unit = "cm/√m",
           .default_value = "0.5",
           .min = 0,
           .max = 100,
           .description = "odometry random-walk error in x and y"},
          {.name = "odom_yaw_sigma_deg_per_m",
           .type = ParamType::kNumber,
           .unit = "deg/√m",
           .default_value = "0",
           .min = 0,
           .max = 45,
           .description = "odometry random-walk heading error"},
          {.name = "sonar_s",
           .type = ParamType::kNumber,
           .unit = "s",
           .default_value = "0.35",
           .min = 0,
           .max = 60,
           .description = "duration of a sonar acquisition (0 disables the sonar)"},
          {.name = "laser_s",
           .type = ParamType::kNumber,
           .unit = "s",
           .default_value = "0.35",
           .min = 0,
           .max = 60,
           .description = "duration of a laser acquisition (0 disables the laser)"},
          {.name = "camera_pan_s",
           .type = ParamType::kNumber,
           .unit = "s",
           .default_value = "0.6",
           .min = 0,
           .max = 60,
           .description = "duration of one pan step + image (0 disables the camera)"},
          {.name = "sonar_mounts",
           .type = ParamType::kTable,
           .unit = "[cm, cm, deg]",
           .default_value = "[[-54.5, 11.5, 50], [-51, 8, 30], [-49, 2.5, 10], [-49, -2.5, -10], "
                            "[-51, -8, -30], "
                            "[-54.5, -11.5, -50]]",
           .description = "transducer poses relative to the robot reference point"},
          {.name = "sonar_lobe_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "15",
           .min = 0,
           .max = 90,
           .description = "full width of the main lobe"},
          {.name = "sonar_rays",
           .type = ParamType::kInt,
           .default_value = "15",
           .min = 1,
           .max = 361,
           .description = "rays sampled across the lobe"},
          {.name = "sonar_sigma_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "1.0",
           .min = 0,
           .max = 100,
           .description = "Gaussian range noise"},
          {.name = "sonar_critical_angle_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "40",
           .min = 0,
           .max = 90,
           .description = "rays meeting a surface more obliquely than this are reflected away "
                          "(specular) and return no echo"},
          {.name = "sonar_crosstalk_prob",
           .type = ParamType::kNumber,
           .unit = "probability",
           .default_value = "0.05",
           .min = 0,
           .max = 1,
           .description = "chance that a transducer reports the echo of a neighbour's ping"},
          {.name = "sonar_specular_prob",
           .type = ParamType::kNumber,
           .unit = "probability",
           .default_value = "0.05",
           .min = 0,
           .max = 1,
           .description = "chance of a specular miss (max range)"},
          {.name = "sonar_max_range_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "500",
           .min = 1,
           .description = "maximum range"},
          {.name = "laser_beams",
           .type = ParamType::kInt,
           .default_value = "181",
           .min = 1,
           .max = 10000,
           .description = "beams per scan"},
          {.name = "laser_start_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "-90",
           .min = -360,
           .max = 360,
           .description = "bearing of beam 0"},
          {.name = "laser_increment_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "1",
           .min = -360,
           .max = 360,
           .description = "angle between beams"},
          {.name = "laser_sigma_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "0.5",
           .min = 0,
           .max = 100,
           .description = "statistical range error"},
          {.name = "laser_systematic_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "1.5",
           .min = 0,
           .max = 100,
           .description = "per-scan systematic error, uniform in ±value"},
          {.name = "laser_max_range_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "800",
           .min = 1,
           .description = "maximum range (returned on a miss)"},
          {.name = "laser_mount",
           .type = ParamType::kNumberList,
           .unit = "[cm, cm, deg]",
           .default_value = "[-60, 0, 0]",
           .description = "laser pose"},
          {.name = "camera_pans_deg",
           .type = ParamType::kNumberList,
           .unit = "deg",
           .default_value = "[-50.1, -16.7, 16.7, 50.1]",
           .min = -180,
           .max = 180,
           .description = "pan angles; even camera cycles use this order, odd cycles the reverse"},
          {.name = "camera_tilt_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "-25",
           .min = -90,
           .max = 90,
           .description = "tilt recorded in the images"},
          {.name = "camera_width_px",
           .type = ParamType::kInt,
           .unit = "px",
           .default_value = "768",
           .min = 16,
           .max = 8192,
           .description = "image width"},
          {.name = "camera_height_px",
           .type = ParamType::kInt,
           .unit = "px",
           .default_value = "576",
           .min = 16,
           .max = 8192,
           .description = "image height"},
          {.name = "camera_noise_sigma",
           .type = ParamType::kNumber,
           .unit = "grey levels",
           .default_value = "3",
           .min = 0,
           .max = 100,
           .description = "sensor noise"},
          {.name = "camera_calibration",
           .type = ParamType::kTable,
           .default_value = "{}",
           .description =
               "pixel → floor calibration used for rendering (as camera_blobs' `calibration`)"},
          {.name = "camera_pivot_cm",
           .type = ParamType::kNumberList,
           .unit = "cm",
           .default_value = "[0, 0]",
           .description = "camera pivot position"},
          {.name = "lights_off_from_cycle",
           .type = ParamType::kInt,
           .unit = "cycle",
           .default_value = "-1",
           .min = -1,
           .description = "images are dark from this reading (= fusion cycle) on; -1: the world "
                          "file's setting"}}};
}

std::optional<RayHit> rayCastHit(const std::vector<Cylinder>& cylinders, const Eigen::Vector2d& o,
                                 const Eigen::Vector2d& d) {
  std::optional<RayHit> best;
  for (const Cylinder& c : cylinders) {
    const Eigen::Vector2d centre(c.x_cm, c.y_cm);
    const Eigen::Vector2d f = o - centre;
    const double r = c.diameter_cm / 2;
    const double b = f.dot(d), cc = f.squaredNorm() - r * r;
    const double disc = b * b - cc;
    if (disc < 0) continue;
    double t = -b - std::sqrt(disc);
    if (t < 0) t = cc <= 0 ? 0.0 : -b + std::sqrt(disc);  // inside: distance 0
    if (t < 0) continue;
    if (best && t >= best->distance) continue;
    const Eigen::Vector2d at = o + t * d - centre;
    best = RayHit{t, at.norm() > 0 ? Eigen::Vector2d(at.normalized()) : Eigen::Vector2d(-d)};
  }
  return best;
}

std::optional<double> rayCast(const std::vector<Cylinder>& cylinders, const Eigen::Vector2d& o,
                              const Eigen::Vector2d& d) {
  const auto hit = rayCastHit(cylinders, o, d);
  return hit ? std::optional<double>(hit->distance) : std::nullopt;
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

SimLabOptions parseSimLabOptions(const Params& p) {
  SimLabOptions o;
  o.world = p.path("world");
  if (!std::filesystem::exists(o.world))
    p.fail("world", "world file " + o.world.string() + " does not exist");
  o.speed_cm_s = p.number("speed_cm_s");
  o.start_x_cm = p.number("start_x_cm");
  o.odom_sigma_cm_per_m = p.number("odom_sigma_cm_per_m");
  o.odom_yaw_sigma_per_m = degToRad(p.number("odom_yaw_sigma_deg_per_m"));
  o.sonar_s = p.number("sonar_s");
  o.laser_s = p.number("laser_s");
  o.camera_pan_s = p.number("camera_pan_s");
  if (o.sonar_s <= 0 && o.laser_s <= 0 && o.camera_pan_s <= 0)
    p.fail("sonar_s", "every sensor is disabled (all durations are 0)");

  const ConfigNode mounts = p.node("sonar_mounts");
  if (!mounts.isSequence()) mounts.fail("expected a list of [x, y, bearing] triples");
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    const ConfigNode m = mounts[i];
    if (!m.isSequence() || m.size() != 3) m.fail("expected [x cm, y cm, bearing deg]");
    o.sonar_mounts.push_back({m[0].as<double>(), m[1].as<double>(), degToRad(m[2].as<double>())});
  }
  o.sonar_lobe = degToRad(p.number("sonar_lobe_deg"));
  o.sonar_rays = static_cast<int>(p.integer("sonar_rays"));
  o.sonar_sigma_cm = p.number("sonar_sigma_cm");
  o.sonar_specular_prob = p.number("sonar_specular_prob");
  o.sonar_critical_angle = degToRad(p.number("sonar_critical_angle_deg"));
  o.sonar_crosstalk_prob = p.number("sonar_crosstalk_prob");
  o.sonar_max_range_cm = p.number("sonar_max_range_cm");

  o.laser_beams = static_cast<int>(p.integer("laser_beams"));
  o.laser_start = degToRad(p.number("laser_start_deg"));
  o.laser_increment = degToRad(p.number("laser_increment_deg"));
  o.laser_sigma_cm = p.number("laser_sigma_cm");
  o.laser_systematic_cm = p.number("laser_systematic_cm");
  o.laser_max_range_cm = p.number("laser_max_range_cm");
  const auto lm = p.numbers("laser_mount");
  if (lm.size() != 3) p.fail("laser_mount", "expected [x cm, y cm, yaw deg]");
  o.laser_mount = {lm[0], lm[1], degToRad(lm[2])};

  for (const double a : p.numbers("camera_pans_deg")) o.camera_pans.push_back(degToRad(a));
  if (o.camera_pans.empty()) p.fail("camera_pans_deg", "at least one pan angle is needed");
  o.camera_tilt = degToRad(p.number("camera_tilt_deg"));
  o.camera.width = static_cast<int>(p.integer("camera_width_px"));
  o.camera.height = static_cast<int>(p.integer("camera_height_px"));
  o.camera.noise_sigma = p.number("camera_noise_sigma");
  o.camera.calibration = parseCameraCalibration(p.node("camera_calibration"));
  const auto pv = p.numbers("camera_pivot_cm");
  if (pv.size() != 2) p.fail("camera_pivot_cm", "expected [x cm, y cm]");
  o.camera.pivot = {pv[0], pv[1]};
  o.lights_off_from_cycle = static_cast<int>(p.integer("lights_off_from_cycle"));
  return o;
}

void SimLab::setOptions(SimLabOptions options) {
  o_ = std::move(options);
  world_ = loadWorld(o_.world);
  const std::uint64_t seed = context().seed;
  decoys_ = drawDecoys(world_, mix(seed, 1));
  rng_sonar_.seed(mix(seed, 2));
  rng_laser_.seed(mix(seed, 3));
  rng_odom_.seed(mix(seed, 4));
  rng_camera_.seed(mix(seed, 5));
  lights_off_from_ = o_.lights_off_from_cycle >= 0 ? o_.lights_off_from_cycle
                                                   : world_.lighting.lights_off_from_cycle;
  // The thesis's loop: sonar → fuse → laser → fuse → camera (all pans) → fuse.
  loop_.clear();
  if (o_.sonar_s > 0) loop_.push_back({Phase::kSonar, o_.sonar_s});
  if (o_.laser_s > 0) loop_.push_back({Phase::kLaser, o_.laser_s});
  if (o_.camera_pan_s > 0)
    loop_.push_back({Phase::kCamera, o_.camera_pan_s * static_cast<double>(o_.camera_pans.size())});
}

std::vector<ChannelSpec> SimLab::channels() const {
  return {{"pose", readingType<Pose2D>()},
          {"sonar", readingType<SonarRanges>()},
          {"laser", readingType<RangeScan>()},
          {"camera", readingType<ImageSet>()}};
}

std::optional<double> SimLab::nextTime() const {
  const double t = phase_start_ + loop_[phase_index_].duration;
  if (truePose(t).x > o_.start_x_cm + world_.length_cm)
    return std::nullopt;  // off the end of the floor
  return t;
}

Pose2D SimLab::odometry(double t) {
  // Random walk in x, y and heading, growing with the square root of the distance travelled.
  const double dd = std::max(0.0, o_.speed_cm_s * (t - odom_last_t_)) / 100.0;
  odom_last_t_ = std::max(odom_last_t_, t);
  std::normal_distribution<double> n(0.0, 1.0);
  odom_error_.x += o_.odom_sigma_cm_per_m * std::sqrt(dd) * n(rng_odom_);
  odom_error_.y += o_.odom_sigma_cm_per_m * std::sqrt(dd) * n(rng_odom_);
  odom_error_.yaw += o_.odom_yaw_sigma_per_m * std::sqrt(dd) * n(rng_odom_);
  const Pose2D truth = truePose(t);
  return {truth.x + odom_error_.x, truth.y + odom_error_.y, truth.yaw + odom_error_.yaw, t};
}

std::optional<double> SimLab::firstEcho(const Pose2D& transducer) const {
  // The nearest surface across the main lobe that reflects back: a ray meeting a cylinder more
  // obliquely than the critical angle is mirrored away and returns nothing.
  const int rays = o_.sonar_rays;
  const double lobe = o_.sonar_lobe, cos_critical = std::cos(o_.sonar_critical_angle);
  std::optional<double> best;
  for (int k = 0; k < rays; ++k) {
    const double off = rays == 1 ? 0.0 : -lobe / 2 + lobe * k / (rays - 1);
    const Eigen::Vector2d o(transducer.x, transducer.y);
    const Eigen::Vector2d d(std::cos(transducer.yaw + off), std::sin(transducer.yaw + off));
    const auto hit = rayCastHit(world_.cylinders, o, d);
    if (!hit || -d.dot(hit->normal) < cos_critical) continue;
    if (!best || hit->distance < *best) best = hit->distance;
  }
  return best;
}

SonarRanges SimLab::sonar(const Pose2D& truth, const Pose2D& odom) {
  SonarRanges s;
  s.pose = odom;
  s.max_range_cm = o_.sonar_max_range_cm;
  std::normal_distribution<double> n(0.0, o_.sonar_sigma_cm);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double max_range = o_.sonar_max_range_cm;
  const std::size_t count = o_.sonar_mounts.size();
  std::vector<std::optional<double>> echo(count);
  for (std::size_t i = 0; i < count; ++i) echo[i] = firstEcho(truth.compose(o_.sonar_mounts[i]));
  for (std::size_t i = 0; i < count; ++i) {
    std::optional<double> best = echo[i];
    // Crosstalk: the transducer hears the echo of a neighbour's ping (the ring fires in
    // sequence), and reports half that ping's round trip from the neighbour.
    if (count > 1 && u(rng_sonar_) < o_.sonar_crosstalk_prob) {
      const std::size_t j = i == 0           ? 1
                            : i + 1 == count ? i - 1
                                             : (u(rng_sonar_) < 0.5 ? i - 1 : i + 1);
      if (echo[j] && (!best || *echo[j] < *best)) best = echo[j];
    }
    const double noise = n(rng_sonar_);
    const bool dropout = u(rng_sonar_) < o_.sonar_specular_prob;
    double r = max_range;
    if (best && *best < max_range && !dropout) r = std::clamp(*best + noise, 0.0, max_range);
    s.transducers.push_back({o_.sonar_mounts[i], r});
  }
  return s;
}

RangeScan SimLab::laser(const Pose2D& truth, const Pose2D& odom) {
  RangeScan s;
  s.pose = odom;
  s.mount = o_.laser_mount;
  s.start_angle = o_.laser_start;
  s.increment = o_.laser_increment;
  s.max_range_cm = o_.laser_max_range_cm;
  const double sys_cm = o_.laser_systematic_cm, max_range = o_.laser_max_range_cm;
  std::uniform_real_distribution<double> sys(-sys_cm, sys_cm);
  std::normal_distribution<double> n(0.0, o_.laser_sigma_cm);
  const double offset = sys_cm > 0 ? sys(rng_laser_) : 0.0;
  const Pose2D w = truth.compose(o_.laser_mount);
  s.ranges_cm.resize(static_cast<std::size_t>(o_.laser_beams));
  for (int b = 0; b < o_.laser_beams; ++b) {
    const double a = w.yaw + o_.laser_start + b * o_.laser_increment;
    const auto hit = rayCast(world_.cylinders, {w.x, w.y}, {std::cos(a), std::sin(a)});
    const double noise = n(rng_laser_);
    s.ranges_cm[static_cast<std::size_t>(b)] = static_cast<float>(
        hit && *hit < max_range ? std::clamp(*hit + offset + noise, 0.0, max_range) : max_range);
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
      // The thesis alternates the pan order between camera cycles to save pan travel.
      ImageSet set;
      const bool reverse = camera_cycles_ % 2 == 1;
      const std::vector<double>& pans = o_.camera_pans;
      for (std::size_t k = 0; k < pans.size(); ++k) {
        const double pan = pans[reverse ? pans.size() - 1 - k : k];
        const double tk = phase_start_ + o_.camera_pan_s * static_cast<double>(k + 1);
        const Pose2D odom = odometry(tk);
        Image im = o_.camera.render(world_, decoys_, truePose(tk), pan, dark, rng_camera_());
        im.pose = odom;
        im.tilt = o_.camera_tilt;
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

GRIDFUSE_PLUGIN(gridfuse::drivers::SimLab, gridfuse::drivers::simLabInfo)
