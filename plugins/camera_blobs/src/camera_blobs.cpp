#include "camera_blobs.hpp"

#include <gridfuse/error.hpp>
#include <gridfuse/kernels/stamp.hpp>
#include <gridfuse/plugin/api.hpp>
#include <opencv2/imgproc.hpp>

namespace gridfuse::plugins {

PluginInfo cameraBlobsInfo() {
  return {
      .name = "camera_blobs",
      .version = "1.0.0",
      .summary =
          "camera blob detection (threshold, morphology, contour areas) mapped to the floor by "
          "calibration",
      .params = {
          {.name = "threshold",
           .type = ParamType::kInt,
           .unit = "grey level",
           .default_value = "120",
           .min = 0,
           .max = 255,
           .description = "pixels brighter than this are foreground"},
          {.name = "erode_iterations",
           .type = ParamType::kInt,
           .default_value = "0",
           .min = 0,
           .max = 50,
           .description = "erosions with the kernel"},
          {.name = "dilate_iterations",
           .type = ParamType::kInt,
           .default_value = "0",
           .min = 0,
           .max = 50,
           .description = "dilations after eroding"},
          {.name = "kernel_px",
           .type = ParamType::kInt,
           .unit = "px",
           .default_value = "3",
           .min = 1,
           .max = 31,
           .description = "side of the square structuring element"},
          {.name = "area_windows",
           .type = ParamType::kTable,
           .unit = "px²",
           .default_value = "[[15000, 47000]]",
           .description = "accepted contour areas, a list of [min, max]"},
          {.name = "border_px",
           .type = ParamType::kNumberList,
           .unit = "px",
           .default_value = "[50, 566, 10, 758]",
           .min = 0,
           .description = "accepted centroid rows [min, max] and columns [min, max]"},
          {.name = "calibration",
           .type = ParamType::kTable,
           .default_value = "{}",
           .description =
               "{x_poly: [c0..c5] (X(ρ) = Σ cₖρᵏ cm), lateral_gain, lateral_col0, lateral_row0, "
               "lateral_offset}"},
          {.name = "pivot_cm",
           .type = ParamType::kNumberList,
           .unit = "cm",
           .default_value = "[0, 0]",
           .description = "camera pivot position relative to the local-grid origin"},
          {.name = "stamp_radii_cm",
           .type = ParamType::kNumberList,
           .unit = "cm",
           .default_value = "[0, 2, 4, 6, 8, 10, 12, 14]",
           .min = 0,
           .description = "radii of the disc stamped at each detection"},
          {.name = "stamp_angle_step_deg",
           .type = ParamType::kNumber,
           .unit = "deg",
           .default_value = "30",
           .min = 1,
           .max = 360,
           .description = "angle step around each radius"},
          {.name = "motion_compensation",
           .type = ParamType::kBool,
           .default_value = "true",
           .description = "re-express detections in the pose of the cycle's last image"},
          {.name = "free_space",
           .type = ParamType::kChoice,
           .default_value = "floor",
           .choices = {"floor", "none"},
           .description = "'floor': the calibrated floor seen inside border_px is observed free "
                          "(-1) where no detection is stamped; 'none': detections only"}}};
}

std::vector<Blob> BlobDetector::detect(const Image& image) const {
  if (image.width <= 0 || image.height <= 0 ||
      image.bytes.size() != static_cast<std::size_t>(image.width) * image.height * image.channels ||
      (image.channels != 1 && image.channels != 3)) {
    throw DataError("camera image is not a valid grey or RGB buffer (" +
                    std::to_string(image.width) + " x " + std::to_string(image.height) + " x " +
                    std::to_string(image.channels) + ")");
  }
  // OpenCV only wraps the buffer: no copy of the input.
  const cv::Mat raw(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                    const_cast<std::uint8_t*>(image.bytes.data()));
  cv::Mat grey;
  if (image.channels == 3) {
    cv::cvtColor(raw, grey, cv::COLOR_RGB2GRAY);
  } else {
    grey = raw;
  }
  cv::Mat bin;
  cv::threshold(grey, bin, threshold, 255, cv::THRESH_BINARY);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {kernel, kernel});
  if (erode_iterations > 0) cv::erode(bin, bin, k, {-1, -1}, erode_iterations);
  if (dilate_iterations > 0) cv::dilate(bin, bin, k, {-1, -1}, dilate_iterations);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<Blob> blobs;
  for (const auto& c : contours) {
    const cv::Moments m = cv::moments(c);
    if (m.m00 <= 0) continue;
    bool accepted = false;
    for (const auto& w : area_windows) accepted = accepted || (m.m00 >= w[0] && m.m00 <= w[1]);
    if (!accepted) continue;
    const Blob b{m.m01 / m.m00, m.m10 / m.m00, m.m00};
    if (b.row < border[0] || b.row > border[1] || b.col < border[2] || b.col > border[3]) continue;
    blobs.push_back(b);
  }
  // Deterministic order regardless of OpenCV's contour order.
  std::sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  return blobs;
}

CameraBlobsOptions parseCameraBlobsOptions(const Params& params) {
  CameraBlobsOptions o;
  BlobDetector& d = o.detector;
  d.threshold = static_cast<int>(params.integer("threshold"));
  d.erode_iterations = static_cast<int>(params.integer("erode_iterations"));
  d.dilate_iterations = static_cast<int>(params.integer("dilate_iterations"));
  d.kernel = static_cast<int>(params.integer("kernel_px"));
  const ConfigNode windows = params.node("area_windows");
  if (!windows.isSequence() || windows.size() == 0)
    windows.fail("expected a list of [min, max] areas");
  d.area_windows.clear();
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const ConfigNode w = windows[i];
    if (!w.isSequence() || w.size() != 2) w.fail("expected [min, max]");
    const double lo = w[0].as<double>(), hi = w[1].as<double>();
    if (lo < 0 || hi < lo) w.fail("expected 0 <= min <= max");
    d.area_windows.push_back({lo, hi});
  }
  const std::vector<double> border = params.numbers("border_px");
  if (border.size() != 4) params.fail("border_px", "expected [row min, row max, col min, col max]");
  d.border = {border[0], border[1], border[2], border[3]};

  o.calibration = parseCameraCalibration(params.node("calibration"));

  const std::vector<double> pivot = params.numbers("pivot_cm");
  if (pivot.size() != 2) params.fail("pivot_cm", "expected [x cm, y cm]");
  o.pivot = {pivot[0], pivot[1]};
  o.stamp_radii_cm = params.numbers("stamp_radii_cm");
  o.stamp_angle_step_deg = params.number("stamp_angle_step_deg");
  o.motion_compensation = params.boolean("motion_compensation");
  o.free_floor = params.text("free_space") == "floor";
  return o;
}

void CameraBlobs::setOptions(CameraBlobsOptions options) {
  options_ = std::move(options);
  stamp_ = discStamp(options_.stamp_radii_cm, options_.stamp_angle_step_deg);
}

namespace {

// Marks the floor an image sees as free where the grid knows nothing yet: every image row of the
// border window is a straight floor segment (constant forward distance, lateral distance linear
// in the column), and `to_grid` is rigid, so each row is sampled along a straight line at half a
// cell.
void markFloor(Grid& out, const CameraCalibration& cal, const std::array<double, 4>& border,
               const Pose2D& to_grid) {
  const GridGeometry& g = out.geometry();
  const double inv_cell = 1.0 / g.cellCm(), rows = g.rows(), cols = g.cols();
  std::int32_t* const cells = out.data().data();
  for (double row = std::ceil(border[0]); row <= border[1]; row += 1.0) {
    const Eigen::Vector2d a = (to_grid.apply(cal.ground(row, border[2])) - g.origin()) * inv_cell;
    const Eigen::Vector2d b = (to_grid.apply(cal.ground(row, border[3])) - g.origin()) * inv_cell;
    const int n = static_cast<int>(std::ceil(2.0 * (b - a).norm())) + 1;
    const Eigen::Vector2d step = (b - a) / n;
    Eigen::Vector2d p = a;
    for (int k = 0; k <= n; ++k, p += step) {
      if (p.x() >= 0 && p.y() >= 0 && p.x() < rows && p.y() < cols) {
        std::int32_t& cell = cells[static_cast<long>(p.x()) * g.cols() + static_cast<long>(p.y())];
        if (cell == kUnknown) cell = kFree;
      }
    }
  }
}

}  // namespace

std::optional<LocalGrid> CameraBlobs::update(const Reading& reading) {
  const auto& set = reading.as<ImageSet>();
  if (set.images.empty()) return std::nullopt;
  const GridGeometry& g = context().local_grid;
  Grid out(g);
  const Pose2D& last = set.images.back().pose;  // motion compensation: the cycle's last image
  for (const Image& img : set.images) {
    ++images_;
    const Pose2D to_last = options_.motion_compensation ? last.between(img.pose) : Pose2D{};
    const Pose2D pan{options_.pivot.x(), options_.pivot.y(), img.pan};
    if (options_.free_floor)
      markFloor(out, options_.calibration, options_.detector.border, to_last.compose(pan));
    for (const Blob& b : options_.detector.detect(img)) {
      ++detections_;
      const Eigen::Vector2d p = to_last.apply(pan.apply(options_.calibration.ground(b.row, b.col)));
      if (!g.indexOf(p)) ++outside_;
      for (const Eigen::Vector2d& off : stamp_) {
        if (const auto idx = g.indexOf(p + off)) {
          std::int32_t& cell = out.at(*idx);
          cell = std::max(cell, 0) + 1;  // a stamp lifts free floor to its count
        }
      }
    }
  }
  return LocalGrid{std::move(out), last};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::CameraBlobs, gridfuse::plugins::cameraBlobsInfo)
