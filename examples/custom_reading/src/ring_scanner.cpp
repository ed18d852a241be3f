// Driver: a robot driving straight along a corridor whose walls are sampled as a point cloud
// every period (a stand-in for a depth camera or a radar), published as example.PointCloud2D.

#include <cmath>
#include <example/point_cloud.hpp>
#include <gridfuse/plugin/api.hpp>

namespace example {

struct RingScannerOptions {
  double period_s = 0.5, speed_cm_s = 20, half_width_cm = 60, reach_cm = 150;
  long count = 20;
};

class RingScanner final : public gridfuse::Driver {
 public:
  std::vector<gridfuse::ChannelSpec> channels() const override {
    return {{"pose", gridfuse::readingType<gridfuse::Pose2D>()},
            {"cloud", gridfuse::readingType<PointCloud2D>()}};
  }
  std::optional<double> nextTime() const override {
    if (n_ >= o_.count) return std::nullopt;
    return o_.period_s * static_cast<double>(n_);
  }
  void step(gridfuse::DriverOutput& out) override {
    const double t = *nextTime();
    const gridfuse::Pose2D pose{o_.speed_cm_s * t, 0, 0, t};
    PointCloud2D cloud;
    cloud.pose = pose;
    // Both walls, every 5 cm ahead of the robot up to the reach.
    for (double x = 0; x <= o_.reach_cm; x += 5) {
      for (const double side : {-1.0, 1.0}) {
        cloud.x_cm.push_back(static_cast<float>(x));
        cloud.y_cm.push_back(static_cast<float>(side * o_.half_width_cm));
      }
    }
    out.publish("pose", pose);
    out.publish("cloud", std::move(cloud));
    ++n_;
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    o_ = {p.number("period_s"), p.number("speed_cm_s"), p.number("half_width_cm"),
          p.number("reach_cm"), p.integer("count")};
  }

 private:
  RingScannerOptions o_;
  long n_ = 0;
};

gridfuse::PluginInfo ringScannerInfo() {
  using gridfuse::ParamType;
  return {.name = "example_ring_scanner",
          .version = "0.1.0",
          .summary = "straight corridor sampled as a point cloud (example.PointCloud2D)",
          .params = {{.name = "period_s",
                      .type = ParamType::kNumber,
                      .unit = "s",
                      .default_value = "0.5",
                      .min = 1e-3,
                      .description = "time between clouds"},
                     {.name = "speed_cm_s",
                      .type = ParamType::kNumber,
                      .unit = "cm/s",
                      .default_value = "20",
                      .description = "forward speed"},
                     {.name = "half_width_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "60",
                      .min = 0,
                      .description = "corridor half-width"},
                     {.name = "reach_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "150",
                      .min = 0,
                      .description = "how far ahead the walls are sampled"},
                     {.name = "count",
                      .type = ParamType::kInt,
                      .default_value = "20",
                      .min = 0,
                      .description = "number of clouds"}}};
}

}  // namespace example

GRIDFUSE_PLUGIN(example::RingScanner, example::ringScannerInfo)
