// Contract-test driver: a robot driving straight at a fixed speed, publishing its pose and a
// one-beam "scan" every `period_s`, for `count` readings.
#include <gridfuse/plugin/api.hpp>

#include <algorithm>

namespace {

class FakeDriver final : public gridfuse::Driver {
 public:
  std::vector<gridfuse::ChannelSpec> channels() const override {
    return {{"pose", gridfuse::readingType<gridfuse::Pose2D>()},
            {"scan", gridfuse::readingType<gridfuse::RangeScan>()}};
  }
  std::optional<double> nextTime() const override {
    if (n_ >= count_) return std::nullopt;
    return offset_ + period_ * static_cast<double>(n_);
  }
  void step(gridfuse::DriverOutput& out) override {
    const double t = *nextTime();
    gridfuse::Pose2D pose{speed_ * t, 0.0, yaw_, t};  // as plannedPoses() has it
    out.publish("pose", pose);
    gridfuse::RangeScan scan;
    scan.pose = pose;
    scan.max_range_cm = 1000;
    scan.ranges_cm = {static_cast<float>(range_)};
    out.publish("scan", scan);
    ++n_;
  }
  gridfuse::DriverStats stats() const override { return {static_cast<std::uint64_t>(n_), 3, 0}; }
  std::vector<gridfuse::Pose2D> plannedPoses() const override {
    std::vector<gridfuse::Pose2D> poses;
    for (long k = 0; k < std::min(planned_, count_); ++k) {
      const double t = offset_ + period_ * static_cast<double>(k);
      poses.push_back({speed_ * t, 0.0, yaw_, t});
    }
    for (std::size_t k = 0; k + 1 < extra_.size(); k += 2)
      poses.push_back({extra_[k], extra_[k + 1], yaw_, 0.0});
    return poses;
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    period_ = p.number("period_s");
    offset_ = p.number("offset_s");
    speed_ = p.number("speed_cm_s");
    count_ = p.integer("count");
    range_ = p.number("range_cm");
    yaw_ = gridfuse::degToRad(p.number("yaw_deg"));
    planned_ = p.integer("planned");
    extra_ = p.numbers("planned_extra_cm");
  }

 private:
  double period_ = 1, offset_ = 0, speed_ = 10, range_ = 50, yaw_ = 0;
  long count_ = 10, n_ = 0, planned_ = 0;
  std::vector<double> extra_;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {.name = "test_fake_driver",
          .version = "1.0.0",
          .summary = "straight-line test robot",
          .params = {{.name = "period_s",
                      .type = ParamType::kNumber,
                      .unit = "s",
                      .default_value = "1.0",
                      .min = 1e-6,
                      .description = "time between readings"},
                     {.name = "offset_s",
                      .type = ParamType::kNumber,
                      .unit = "s",
                      .default_value = "0.0",
                      .min = 0,
                      .description = "time of the first reading"},
                     {.name = "speed_cm_s",
                      .type = ParamType::kNumber,
                      .unit = "cm/s",
                      .default_value = "10",
                      .description = "forward speed"},
                     {.name = "count",
                      .type = ParamType::kInt,
                      .default_value = "10",
                      .min = 0,
                      .description = "number of readings"},
                     {.name = "range_cm",
                      .type = ParamType::kNumber,
                      .unit = "cm",
                      .default_value = "50",
                      .min = 0,
                      .description = "range of the single beam"},
                     {.name = "yaw_deg",
                      .type = ParamType::kNumber,
                      .unit = "deg",
                      .default_value = "0",
                      .description = "constant heading"},
                     {.name = "planned",
                      .type = ParamType::kInt,
                      .default_value = "0",
                      .min = 0,
                      .description = "how many of its poses, from the first, plannedPoses() gives"},
                     {.name = "planned_extra_cm",
                      .type = ParamType::kNumberList,
                      .unit = "cm",
                      .default_value = "[]",
                      .description = "more poses plannedPoses() gives after those (x, y pairs, at "
                                     "the heading), poses the robot never takes"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeDriver, info)
