// Contract-test fusion: cell-wise maximum of the inputs, as an occupied-only grid or (evidence)
// as one that carries free and unknown cells itself. Throws on request, in configure or in a given
// cycle, so the host's error handling at the plugin boundary can be tested.
#include <gridfuse/plugin/api.hpp>
#include <stdexcept>

namespace {

class FakeFusion final : public gridfuse::FusionAlgorithm {
 public:
  gridfuse::FusionOutput fuse(const gridfuse::FusionInput& in) override {
    if (in.cycle == throw_at_)
      throw std::runtime_error("deliberate failure at cycle " + std::to_string(in.cycle));
    gridfuse::Grid out(context().local_grid);
    std::vector<gridfuse::SensorReport> reports;
    for (const auto& g : in.grids) {
      out.data() = out.data().max(g.data());
      gridfuse::SensorReport r;
      r.weight = 0.5;
      r.values = {{"sum", static_cast<double>(g.data().sum())}};
      reports.push_back(r);
    }
    return {out, reports, {}, evidence_};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    if (p.boolean("throw_in_configure"))
      throw std::runtime_error("deliberate failure in configure");
    throw_at_ = p.integer("throw_at_cycle");
    evidence_ = p.boolean("evidence");
  }

 private:
  long throw_at_ = -1;
  bool evidence_ = false;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {.name = "test_fake_fusion",
          .version = "1.0.0",
          .summary = "cell-wise max",
          .params = {{.name = "throw_in_configure",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "fail in configure"},
                     {.name = "throw_at_cycle",
                      .type = ParamType::kInt,
                      .default_value = "-1",
                      .min = -1,
                      .description = "fail in this cycle"},
                     {.name = "evidence",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "say the fused grid carries free and unknown cells itself"},
                     {.name = "mode",
                      .type = ParamType::kChoice,
                      .default_value = "max",
                      .choices = {"max", "min"},
                      .description = "unused choice"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeFusion, info)
