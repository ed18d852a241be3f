#pragma once

#include <array>
#include <gridfuse/plugin/logical_sensor.hpp>
#include <gridfuse/sensors/camera_calibration.hpp>

namespace gridfuse::plugins {

/// A blob accepted by the pipeline: image-moment centroid [px] and area [px²].
struct Blob {
  double row = 0, col = 0, area = 0;
};

/// Detection parameters of one camera logical sensor (SPEC 4.3 table).
struct BlobDetector {
  int threshold = 120;
  int erode_iterations = 0;
  int dilate_iterations = 0;
  int kernel = 3;
  std::vector<std::array<double, 2>> area_windows{{15000, 47000}};
  std::array<double, 4> border{50, 566, 10, 758};  ///< row min, row max, col min, col max [px]

  /// Steps 1–4 of SPEC 4.3 on one image (grey, or RGB converted to grey).
  [[nodiscard]] std::vector<Blob> detect(const Image& image) const;
};

/// CAM1 / CAM2 / CAM3: camera images of one cycle → local grid (SPEC 4.3).
class CameraBlobs final : public LogicalSensor {
 public:
  ChannelType inputType() const override { return ChannelType::kImageSet; }
  std::optional<LocalGrid> update(const ChannelValue& reading) override;
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"images", images_}, {"detections", detections_}, {"outside_grid", outside_}};
  }

 protected:
  void onConfigure(const Params& params) override;

 private:
  BlobDetector detector_;
  CameraCalibration calibration_;
  Eigen::Vector2d pivot_{0, 0};
  std::vector<Eigen::Vector2d> stamp_;
  bool motion_compensation_ = true;
  std::uint64_t images_ = 0, detections_ = 0, outside_ = 0;
};

PluginInfo cameraBlobsInfo();

}  // namespace gridfuse::plugins
