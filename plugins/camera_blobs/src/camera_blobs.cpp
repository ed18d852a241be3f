#include "camera_blobs.hpp"

#include <gridfuse/error.hpp>
#include <gridfuse/plugin/api.hpp>
#include <gridfuse/sensors/stamp.hpp>
#include <opencv2/imgproc.hpp>

namespace gridfuse::plugins {

PluginInfo cameraBlobsInfo() {
  return {
      "camera_blobs",
      PluginKind::kLogicalSensor,
      "1.0.0",
      "camera blob detection (threshold, morphology, contour areas) mapped to the floor by "
      "calibration",
      {{"threshold",
        ParamType::kInt,
        "grey level",
        "120",
        0.0,
        255.0,
        {},
        "pixels brighter than this are foreground"},
       {"erode_iterations", ParamType::kInt, "", "0", 0.0, 50.0, {}, "erosions with the kernel"},
       {"dilate_iterations", ParamType::kInt, "", "0", 0.0, 50.0, {}, "dilations after eroding"},
       {"kernel_px",
        ParamType::kInt,
        "px",
        "3",
        1.0,
        31.0,
        {},
        "side of the square structuring element"},
       {"area_windows",
        ParamType::kTable,
        "px²",
        "[[15000, 47000]]",
        std::nullopt,
        std::nullopt,
        {},
        "accepted contour areas, a list of [min, max]"},
       {"border_px",
        ParamType::kNumberList,
        "px",
        "[50, 566, 10, 758]",
        0.0,
        std::nullopt,
        {},
        "accepted centroid rows [min, max] and columns [min, max]"},
       {"calibration",
        ParamType::kTable,
        "",
        "{}",
        std::nullopt,
        std::nullopt,
        {},
        "{x_poly: [c0..c5] (X(ρ) = Σ cₖρᵏ cm), lateral_gain, lateral_col0, lateral_row0, "
        "lateral_offset}"},
       {"pivot_cm",
        ParamType::kNumberList,
        "cm",
        "[0, 0]",
        std::nullopt,
        std::nullopt,
        {},
        "camera pivot position relative to the local-grid origin"},
       {"stamp_radii_cm",
        ParamType::kNumberList,
        "cm",
        "[0, 2, 4, 6, 8, 10, 12, 14]",
        0.0,
        std::nullopt,
        {},
        "radii of the disc stamped at each detection"},
       {"stamp_angle_step_deg",
        ParamType::kNumber,
        "deg",
        "30",
        1.0,
        360.0,
        {},
        "angle step around each radius"},
       {"motion_compensation",
        ParamType::kBool,
        "",
        "true",
        std::nullopt,
        std::nullopt,
        {},
        "re-express detections in the pose of the cycle's last image"}}};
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

void CameraBlobs::onConfigure(const Params& params) {
  detector_.threshold = static_cast<int>(params.integer("threshold"));
  detector_.erode_iterations = static_cast<int>(params.integer("erode_iterations"));
  detector_.dilate_iterations = static_cast<int>(params.integer("dilate_iterations"));
  detector_.kernel = static_cast<int>(params.integer("kernel_px"));
  const ConfigNode windows = params.node("area_windows");
  if (!windows.isSequence() || windows.size() == 0)
    windows.fail("expected a list of [min, max] areas");
  detector_.area_windows.clear();
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const ConfigNode w = windows[i];
    if (!w.isSequence() || w.size() != 2) w.fail("expected [min, max]");
    const double lo = w[0].as<double>(), hi = w[1].as<double>();
    if (lo < 0 || hi < lo) w.fail("expected 0 <= min <= max");
    detector_.area_windows.push_back({lo, hi});
  }
  const std::vector<double> border = params.numbers("border_px");
  if (border.size() != 4) params.fail("border_px", "expected [row min, row max, col min, col max]");
  detector_.border = {border[0], border[1], border[2], border[3]};

  calibration_ = parseCameraCalibration(params.node("calibration"));

  const std::vector<double> pivot = params.numbers("pivot_cm");
  if (pivot.size() != 2) params.fail("pivot_cm", "expected [x cm, y cm]");
  pivot_ = {pivot[0], pivot[1]};
  stamp_ = discStamp(params.numbers("stamp_radii_cm"), params.number("stamp_angle_step_deg"));
  motion_compensation_ = params.boolean("motion_compensation");
}

std::optional<LocalGrid> CameraBlobs::update(const ChannelValue& reading) {
  const auto& set = std::get<ImageSet>(reading);
  if (set.images.empty()) return std::nullopt;
  const GridGeometry& g = context().local_grid;
  Grid out(g);
  const Pose2D& last = set.images.back().pose;  // SPEC 4.3 step 6: the cycle's last image
  for (const Image& img : set.images) {
    ++images_;
    const Pose2D to_last = motion_compensation_ ? last.between(img.pose) : Pose2D{};
    const Pose2D pan{pivot_.x(), pivot_.y(), img.pan};
    for (const Blob& b : detector_.detect(img)) {
      ++detections_;
      const Eigen::Vector2d p = to_last.apply(pan.apply(calibration_.ground(b.row, b.col)));
      if (!g.indexOf(p)) ++outside_;
      for (const Eigen::Vector2d& off : stamp_) {
        if (const auto idx = g.indexOf(p + off)) ++out.at(*idx);
      }
    }
  }
  return LocalGrid{std::move(out), last};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(LogicalSensor, gridfuse::plugins::CameraBlobs, gridfuse::plugins::cameraBlobsInfo)
