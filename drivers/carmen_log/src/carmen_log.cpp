#include "carmen_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gridfuse/error.hpp>
#include <gridfuse/io/atomic_file.hpp>
#include <gridfuse/plugin/api.hpp>
#include <sstream>

namespace gridfuse::drivers {

PluginInfo carmenLogInfo() {
  return {
      .name = "carmen_log",
      .version = "1.0.0",
      .summary =
          "replays CARMEN logs (FLASER, RLASER, ROBOTLASER1, RAWLASER1..4, ODOM, TRUEPOS, PARAM)",
      .params = {
          {.name = "file",
           .type = ParamType::kPath,
           .description = "log file (relative to the session file)"},
          {.name = "pose",
           .type = ParamType::kChoice,
           .default_value = "laser",
           .choices = {"laser", "odom_fields", "odom", "truepos"},
           .description = "robot pose: the laser message's x y theta, its odom fields, ODOM or "
                          "TRUEPOS messages "
                          "interpolated in time"},
          {.name = "laser_types",
           .type = ParamType::kTable,
           .default_value = "[FLASER]",
           .description =
               "laser message types replayed as scans (FLASER, RLASER, ROBOTLASER1, RAWLASER1..4)"},
          {.name = "fov_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "180",
           .min = 1,
           .max = 360,
           .description = "field of view of FLASER/RLASER messages (unset: the log's PARAM "
                          "laser_front_laser_fov / "
                          "laser_rear_laser_fov if present)"},
          {.name = "max_range_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "8000",
           .min = 1,
           .description =
               "readings at or beyond this are no return (when the message does not say)"},
          {.name = "laser_offset_cm",
           .type = ParamType::kNumber,
           .unit = "cm",
           .default_value = "-1",
           .description = "laser offset along the heading; -1: the log's PARAM "
                          "robot_frontlaser_offset (else 0)"}}};
}

namespace {

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
  return out;
}

bool number(std::string_view f, double& v) {
  if (f == "nan" || f == "-nan" || f == "NaN") {
    v = std::nan("");
    return true;
  }
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

struct LineError {
  std::string why;
};

double num(const std::vector<std::string_view>& f, std::size_t i, const char* what) {
  double v = 0;
  if (i >= f.size()) throw LineError{std::string("missing field '") + what + "'"};
  if (!number(f[i], v) || !std::isfinite(v)) {
    throw LineError{"field " + std::to_string(i + 1) + " ('" + what + "') is not a number: '" +
                    std::string(f[i]) + "'"};
  }
  return v;
}

int count(const std::vector<std::string_view>& f, std::size_t i, const char* what) {
  const double v = num(f, i, what);
  if (v < 0 || v != std::floor(v) || v > 100000) {
    throw LineError{std::string("field '") + what + "' is not a valid count: '" +
                    std::string(f[i]) + "'"};
  }
  return static_cast<int>(v);
}

void ranges(const std::vector<std::string_view>& f, std::size_t first, int n, CarmenScan& s) {
  s.ranges_cm.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double r = 0;
    const std::size_t k = first + static_cast<std::size_t>(i);
    if (k >= f.size()) throw LineError{"expected " + std::to_string(n) + " ranges"};
    if (!number(f[k], r))
      throw LineError{"range " + std::to_string(i) + " is not a number: '" + std::string(f[k]) +
                      "'"};
    if (std::isnan(r) || r < 0)
      throw LineError{"range " + std::to_string(i) + " is NaN or negative"};
    s.ranges_cm[static_cast<std::size_t>(i)] = static_cast<float>(r * 100.0);
  }
}

// A coordinate [m] in centimetres; beyond 1000 km it is taken for a corrupt field.
double metres(const std::vector<std::string_view>& f, std::size_t i, const char* what) {
  const double v = num(f, i, what);
  if (std::abs(v) > 1e6) {
    throw LineError{"field " + std::to_string(i + 1) + " ('" + what + "') is out of range: '" +
                    std::string(f[i]) + "' m"};
  }
  return v * 100.0;
}

Pose2D pose(const std::vector<std::string_view>& f, std::size_t i) {
  return {metres(f, i, "x"), metres(f, i + 1, "y"), num(f, i + 2, "theta")};
}

// The part ROBOTLASER1 and RAWLASERn share: type start_angle fov resolution max_range accuracy
// remission_mode n r_1 … r_n (angles in the message, radians; ranges in metres).
CarmenScan rawLaser(const std::vector<std::string_view>& f, std::string_view type, long line) {
  CarmenScan s;
  s.line = line;
  s.type = std::string(type);
  s.start_angle = num(f, 2, "start_angle");
  s.increment = num(f, 4, "angular_resolution");
  s.max_range_cm = num(f, 5, "maximum_range") * 100.0;
  ranges(f, 9, count(f, 8, "num_readings"), s);
  return s;
}

// Index of the first field after `nr rem_1 … rem_nr`, which follows the ranges.
std::size_t afterRemissions(const std::vector<std::string_view>& f, const CarmenScan& s) {
  const std::size_t k = 9 + s.ranges_cm.size();
  return k + 1 + static_cast<std::size_t>(count(f, k, "num_remissions"));
}

// Fields after the payload: ipc_timestamp host logger_timestamp.
double timestamp(const std::vector<std::string_view>& f, std::size_t i) {
  if (f.size() != i + 3) {
    throw LineError{"expected " + std::to_string(i + 3) + " fields, found " +
                    std::to_string(f.size())};
  }
  return num(f, i, "ipc_timestamp");
}

}  // namespace

CarmenLog parseCarmenLog(const std::string& path, const std::vector<std::string>& types,
                         bool strict, double fov_deg) {
  std::string content;
  try {
    content = readWholeFile(path, "log file");
  } catch (const DataError& e) {
    throw DriverError(e.what());
  }
  CarmenLog log;
  auto wanted = [&](std::string_view t) {
    return std::find(types.begin(), types.end(), t) != types.end();
  };
  const double fov = fov_deg * M_PI / 180.0;
  std::size_t pos = 0;
  long line_no = 0;
  while (pos < content.size()) {
    const std::size_t nl = content.find('\n', pos);
    const bool truncated = nl == std::string::npos;
    std::string_view line(content.data() + pos, (truncated ? content.size() : nl) - pos);
    pos = truncated ? content.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
      ++log.crlf;
    }
    const auto f = split(line);
    if (f.empty() || f[0].front() == '#') {
      ++log.ignored;
      continue;
    }
    const std::string_view type = f[0];
    try {
      if (type == "PARAM") {
        if (f.size() < 3) throw LineError{"PARAM needs a name and a value"};
        log.params.emplace_back(std::string(f[1]), std::string(f[2]));
      } else if (type == "ODOM" || type == "TRUEPOS") {
        // ODOM x y theta tv rv accel t host t;  TRUEPOS true_x true_y true_theta odom_x odom_y
        // odom_theta t host t
        const std::size_t payload = 6;
        CarmenPose p{timestamp(f, 1 + payload), pose(f, 1)};
        p.pose.stamp = p.t;
        (type == "ODOM" ? log.odom : log.truepos).push_back(p);
      } else if (type == "FLASER" || type == "RLASER") {
        const int n = count(f, 1, "num_readings");
        CarmenScan s;
        s.line = line_no;
        s.type = std::string(type);
        ranges(f, 2, n, s);
        const std::size_t k = 2 + static_cast<std::size_t>(n);
        s.laser_pose = pose(f, k);
        s.odom_pose = pose(f, k + 3);
        s.t = timestamp(f, k + 6);
        s.start_angle = -fov / 2;
        s.increment = n > 0 ? fov / n : 0;
        if (wanted(type)) log.scans.push_back(std::move(s));
      } else if (type == "ROBOTLASER1") {
        // ... laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd side turn t host t
        CarmenScan s = rawLaser(f, type, line_no);
        const std::size_t k = afterRemissions(f, s);
        s.laser_pose = pose(f, k);
        s.odom_pose = pose(f, k + 3);
        s.t = timestamp(f, k + 11);
        if (wanted(type)) log.scans.push_back(std::move(s));
      } else if (type.substr(0, 8) == "RAWLASER" && type.size() == 9 && type[8] >= '1' &&
                 type[8] <= '4') {
        // ... t host t (no pose: poses come from ODOM / TRUEPOS)
        CarmenScan s = rawLaser(f, type, line_no);
        s.t = timestamp(f, afterRemissions(f, s));
        if (wanted(type)) log.scans.push_back(std::move(s));
      } else {
        ++log.ignored;
      }
    } catch (const LineError& e) {
      const std::string why = path + ":" + std::to_string(line_no) + ": " + std::string(type) +
                              ": " + e.why + (truncated ? " (truncated last line)" : "");
      if (strict) throw DataError(why);
      ++log.skipped;
      if (log.warnings.size() < 20) log.warnings.push_back(why);
    }
  }
  return log;
}

Pose2D interpolatePose(const std::vector<CarmenPose>& poses, double t) {
  auto it = std::lower_bound(poses.begin(), poses.end(), t,
                             [](const CarmenPose& p, double v) { return p.t < v; });
  if (it == poses.begin()) return poses.front().pose;
  if (it == poses.end()) return poses.back().pose;
  const CarmenPose& b = *it;
  const CarmenPose& a = *(it - 1);
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  Pose2D p = Pose2D::interpolate(a.pose, b.pose, u);
  p.stamp = t;
  return p;
}

CarmenLogOptions parseCarmenLogOptions(const Params& p) {
  CarmenLogOptions o;
  o.file = p.path("file");
  if (!std::filesystem::exists(o.file))
    p.fail("file", "log file " + p.text("file") + " not found; " + p.pathSearchNote());
  const std::string src = p.text("pose");
  o.pose = src == "laser"         ? CarmenPoseSource::kLaser
           : src == "odom_fields" ? CarmenPoseSource::kOdomFields
           : src == "odom"        ? CarmenPoseSource::kOdom
                                  : CarmenPoseSource::kTruePos;
  const ConfigNode tn = p.node("laser_types");
  if (!tn.isSequence() || tn.size() == 0) tn.fail("expected a list of laser message types");
  o.laser_types.clear();
  for (std::size_t i = 0; i < tn.size(); ++i) {
    const std::string t = tn[i].as<std::string>();
    const bool ok = t == "FLASER" || t == "RLASER" || t == "ROBOTLASER1" ||
                    (t.size() == 9 && t.rfind("RAWLASER", 0) == 0 && t[8] >= '1' && t[8] <= '4');
    if (!ok) tn[i].fail("expected FLASER, RLASER, ROBOTLASER1 or RAWLASER1..4");
    o.laser_types.push_back(t);
  }
  if (o.pose != CarmenPoseSource::kOdom && o.pose != CarmenPoseSource::kTruePos) {
    for (const std::string& t : o.laser_types) {
      if (t.rfind("RAWLASER", 0) == 0)
        p.fail("pose", t + " messages carry no pose: use pose: odom or truepos");
    }
  }
  o.fov_deg = p.number("fov_deg");
  o.fov_from_log = !p.isSet("fov_deg");
  o.max_range_cm = p.number("max_range_cm");
  if (p.number("laser_offset_cm") != -1) o.laser_offset_cm = p.number("laser_offset_cm");
  return o;
}

void CarmenLogDriver::load(CarmenLogOptions options) {
  options_ = std::move(options);
  const std::filesystem::path& file = options_.file;
  log_ = parseCarmenLog(file.string(), options_.laser_types, context().strict, options_.fov_deg);
  for (const std::string& w : log_.warnings)
    std::fprintf(stderr, "warning: %s (line skipped)\n", w.c_str());
  if (log_.skipped > log_.warnings.size()) {
    std::fprintf(stderr, "warning: %s: %llu more malformed lines skipped\n", file.c_str(),
                 static_cast<unsigned long long>(log_.skipped - log_.warnings.size()));
  }
  if (log_.crlf > 0)
    std::fprintf(stderr, "warning: %s: %llu lines end in CRLF (accepted)\n", file.c_str(),
                 static_cast<unsigned long long>(log_.crlf));
  if (log_.scans.empty()) {
    std::string types;
    for (const std::string& t : options_.laser_types) types += (types.empty() ? "" : ", ") + t;
    throw DataError(file.string() + ": no usable laser messages of the selected types (" + types +
                    "; " + std::to_string(log_.skipped) + " malformed lines skipped)");
  }
  if (options_.pose == CarmenPoseSource::kOdom && log_.odom.empty())
    throw ParamError("pose", "the log has no ODOM messages");
  if (options_.pose == CarmenPoseSource::kTruePos && log_.truepos.empty())
    throw ParamError("pose", "the log has no TRUEPOS messages");
  // FLASER/RLASER carry no angles: unless fov_deg is set, take the field of view from the log's
  // PARAM laser_front_laser_fov / laser_rear_laser_fov (degrees) when present.
  if (options_.fov_from_log) {
    for (const auto& [name, value] : log_.params) {
      const bool front = name == "laser_front_laser_fov", rear = name == "laser_rear_laser_fov";
      if (!front && !rear) continue;
      const double fov = std::atof(value.c_str()) * M_PI / 180.0;
      if (!(fov > 0)) continue;
      for (CarmenScan& s : log_.scans) {
        if ((front && s.type == "FLASER") || (rear && s.type == "RLASER")) {
          s.start_angle = -fov / 2;
          s.increment = s.ranges_cm.empty() ? 0 : fov / static_cast<double>(s.ranges_cm.size());
        }
      }
    }
  }
  laser_offset_cm_ = 0;
  if (options_.laser_offset_cm) {
    laser_offset_cm_ = *options_.laser_offset_cm;
  } else {
    for (const auto& [name, value] : log_.params) {
      if (name == "robot_frontlaser_offset") laser_offset_cm_ = std::atof(value.c_str()) * 100.0;
    }
  }
  std::stable_sort(log_.scans.begin(), log_.scans.end(),
                   [](const CarmenScan& a, const CarmenScan& b) { return a.t < b.t; });
  std::stable_sort(log_.odom.begin(), log_.odom.end(),
                   [](const CarmenPose& a, const CarmenPose& b) { return a.t < b.t; });
  std::stable_sort(log_.truepos.begin(), log_.truepos.end(),
                   [](const CarmenPose& a, const CarmenPose& b) { return a.t < b.t; });
  t0_ = log_.scans.front().t;
}

std::optional<double> CarmenLogDriver::nextTime() const {
  if (next_ >= log_.scans.size()) return std::nullopt;
  return log_.scans[next_].t - t0_;
}

Pose2D CarmenLogDriver::robotPose(const CarmenScan& s) const {
  switch (options_.pose) {
    case CarmenPoseSource::kLaser:
      return s.laser_pose;
    case CarmenPoseSource::kOdomFields:
      return s.odom_pose;
    case CarmenPoseSource::kOdom:
      return interpolatePose(log_.odom, s.t);
    case CarmenPoseSource::kTruePos:
      return interpolatePose(log_.truepos, s.t);
  }
  return s.laser_pose;
}

std::vector<Pose2D> CarmenLogDriver::plannedPoses() const {
  std::vector<Pose2D> poses;
  poses.reserve(log_.scans.size());
  for (const CarmenScan& s : log_.scans) poses.push_back(robotPose(s));
  return poses;
}

void CarmenLogDriver::step(DriverOutput& out) {
  const CarmenScan& s = log_.scans[next_++];
  Pose2D robot = robotPose(s);
  robot.stamp = s.t - t0_;
  RangeScan scan;
  scan.pose = robot;
  scan.mount = {laser_offset_cm_, 0, 0};
  scan.start_angle = s.start_angle;
  scan.increment = s.increment;
  const double max_range = options_.max_range_cm;
  scan.max_range_cm = s.max_range_cm > 0 ? std::min(s.max_range_cm, max_range) : max_range;
  scan.ranges_cm = s.ranges_cm;
  where_ = s.line;
  out.publish("pose", robot);
  out.publish("laser", std::move(scan));
  ++published_;
}

}  // namespace gridfuse::drivers

GRIDFUSE_PLUGIN(gridfuse::drivers::CarmenLogDriver, gridfuse::drivers::carmenLogInfo)
