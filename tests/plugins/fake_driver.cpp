// Contract-test driver: a robot driving straight at a fixed speed, publishing its pose and a
// one-beam "scan" every `period_s`, for `count` readings.
#include <gridfuse/plugin/api.hpp>

namespace {

class FakeDriver final : public gridfuse::Driver {
 public:
  std::vector<gridfuse::ChannelSpec> channels() const override {
    return {{"pose", gridfuse::ChannelType::kPose}, {"scan", gridfuse::ChannelType::kRangeScan}};
  }
  std::optional<double> nextTime() const override {
    if (n_ >= count_) return std::nullopt;
    return offset_ + period_ * static_cast<double>(n_);
  }
  void step(gridfuse::DriverOutput& out) override {
    const double t = *nextTime();
    gridfuse::Pose2D pose{speed_ * t, 0.0, yaw_, t};
    out.publish("pose", pose);
    gridfuse::RangeScan scan;
    scan.pose = pose;
    scan.max_range_cm = 1000;
    scan.ranges_cm = {static_cast<float>(range_)};
    out.publish("scan", scan);
    ++n_;
  }
  gridfuse::DriverStats stats() const override { return {static_cast<std::uint64_t>(n_), 3, 0}; }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    period_ = p.number("period_s");
    offset_ = p.number("offset_s");
    speed_ = p.number("speed_cm_s");
    count_ = p.integer("count");
    range_ = p.number("range_cm");
    yaw_ = gridfuse::degToRad(p.number("yaw_deg"));
  }

 private:
  double period_ = 1, offset_ = 0, speed_ = 10, range_ = 50, yaw_ = 0;
  long count_ = 10, n_ = 0;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {"test_fake_driver",
          gridfuse::PluginKind::kDriver,
          "1.0.0",
          "straight-line test robot",
          {{"period_s",
            ParamType::kNumber,
            "s",
            "1.0",
            1e-6,
            std::nullopt,
            {},
            "time between readings"},
           {"offset_s",
            ParamType::kNumber,
            "s",
            "0.0",
            0.0,
            std::nullopt,
            {},
            "time of the first reading"},
           {"speed_cm_s",
            ParamType::kNumber,
            "cm/s",
            "10",
            std::nullopt,
            std::nullopt,
            {},
            "forward speed"},
           {"count", ParamType::kInt, "", "10", 0.0, std::nullopt, {}, "number of readings"},
           {"range_cm",
            ParamType::kNumber,
            "cm",
            "50",
            0.0,
            std::nullopt,
            {},
            "range of the single beam"},
           {"yaw_deg",
            ParamType::kNumber,
            "deg",
            "0",
            std::nullopt,
            std::nullopt,
            {},
            "constant heading"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(Driver, FakeDriver, info)
