#pragma once

#include <array>
#include <gridfuse/plugin/logical_sensor.hpp>
#include <gridfuse/world/camera_calibration.hpp>

namespace gridfuse::plugins {

/// A blob accepted by the pipeline: image-moment centroid [px] and area [px²].
struct Blob {
  double row = 0, col = 0, area = 0;
};

/// Detection parameters of one camera logical sensor (the thesis's CAM1–CAM3 table).
struct BlobDetector {
  int threshold = 120;
  int erode_iterations = 0;
  int dilate_iterations = 0;
  int kernel = 3;
  std::vector<std::array<double, 2>> area_windows{{15000, 47000}};
  std::array<double, 4> border{50, 566, 10, 758};  ///< row min, row max, col min, col max [px]

  /// Threshold, erode, dilate, contours, area windows, border on one image (grey, or RGB
  /// converted to grey).
  [[nodiscard]] std::vector<Blob> detect(const Image& image) const;
};

/// What the camera mapper needs, in the session file's units.
struct CameraBlobsOptions {
  BlobDetector detector;
  CameraCalibration calibration;
  Eigen::Vector2d pivot{0, 0};  ///< [cm] camera pivot in the local-grid frame
  std::vector<double> stamp_radii_cm{0, 2, 4, 6, 8, 10, 12, 14};
  double stamp_angle_step_deg = 30;
  bool motion_compensation = true;  ///< re-express detections in the cycle's last image pose
  bool free_floor = true;           ///< the calibrated floor inside `border_px` is observed free
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] CameraBlobsOptions parseCameraBlobsOptions(const Params& params);

/// CAM1 / CAM2 / CAM3: camera images of one cycle → local grid.
class CameraBlobs final : public LogicalSensor {
 public:
  CameraBlobs() = default;
  CameraBlobs(PluginContext context, CameraBlobsOptions options)
      : LogicalSensor(std::move(context)) {
    setOptions(std::move(options));
  }

  ReadingType inputType() const override { return readingType<ImageSet>(); }
  std::optional<LocalGrid> update(const Reading& reading) override;
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"images", images_}, {"detections", detections_}, {"outside_grid", outside_}};
  }

 protected:
  void onConfigure(const Params& params) override { setOptions(parseCameraBlobsOptions(params)); }

 private:
  void setOptions(CameraBlobsOptions options);

  CameraBlobsOptions options_;
  std::vector<Eigen::Vector2d> stamp_;
  std::uint64_t images_ = 0, detections_ = 0, outside_ = 0;
};

PluginInfo cameraBlobsInfo();

}  // namespace gridfuse::plugins
