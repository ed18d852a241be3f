// Contract-test sink: writes one line per frame and one at the end to `log`, so tests can see what
// the host delivered. Sleeps, declines cycles or the final maps, or throws on request, to test the
// host's queue and its handling of failing sinks.
#include <gridfuse/plugin/api.hpp>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace {

class FakeSink final : public gridfuse::Sink {
 public:
  void start() override {
    if (throw_in_start_) throw std::runtime_error("deliberate failure in start");
    out_.open(log_);
    if (!out_) throw std::runtime_error("cannot write " + log_);
  }
  [[nodiscard]] bool wants(int cycle, double /*time_s*/) const override {
    return cycle % take_every_ == 0;
  }
  [[nodiscard]] bool wantsFinal() const override { return take_final_; }
  void consume(const gridfuse::SinkFrame& f) override {
    if (f.cycle == throw_at_)
      throw std::runtime_error("deliberate failure at cycle " + std::to_string(f.cycle));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms_));
    out_ << "cycle " << f.cycle << " t " << f.time_s << " x " << f.pose.x << " maps";
    for (const auto& m : f.maps) {
      out_ << " " << m.name << (m.source == gridfuse::SinkMap::Source::kFusion ? "/f" : "/s") << ":"
           << m.decision.rows() << "x" << m.decision.cols() << ":" << m.decision.data().sum()
           << (m.probability ? ":p" : "");
    }
    out_ << " measures";
    for (const auto& m : f.measures) out_ << " " << m.fusion << "/" << m.sensor << "=" << m.weight;
    out_ << "\n" << std::flush;
  }
  void finish(const gridfuse::SinkSummary& s) override {
    out_ << "end " << s.cycles << " " << s.end_reason << "\n" << std::flush;
  }
  [[nodiscard]] std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"probe", 42}};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    log_ = p.path("log").string();
    delay_ms_ = p.integer("delay_ms");
    take_every_ = static_cast<int>(p.integer("take_every"));
    throw_at_ = p.integer("throw_at_cycle");
    throw_in_start_ = p.boolean("throw_in_start");
    take_final_ = p.boolean("take_final");
  }

 private:
  std::string log_;
  std::ofstream out_;
  long delay_ms_ = 0, throw_at_ = -1;
  int take_every_ = 1;
  bool throw_in_start_ = false;
  bool take_final_ = true;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {.name = "test_fake_sink",
          .version = "1.0.0",
          .summary = "writes what it receives to a file",
          .params = {{.name = "log", .type = ParamType::kPath, .description = "where to write"},
                     {.name = "delay_ms",
                      .type = ParamType::kInt,
                      .unit = "ms",
                      .default_value = "0",
                      .min = 0,
                      .description = "sleep per frame"},
                     {.name = "take_every",
                      .type = ParamType::kInt,
                      .default_value = "1",
                      .min = 1,
                      .description = "take cycles that are multiples of this"},
                     {.name = "throw_at_cycle",
                      .type = ParamType::kInt,
                      .default_value = "-1",
                      .min = -1,
                      .description = "fail on this frame"},
                     {.name = "throw_in_start",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "fail in start"},
                     {.name = "take_final",
                      .type = ParamType::kBool,
                      .default_value = "true",
                      .description = "take the final maps"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeSink, info)
