// Contract-test fusion: cell-wise maximum of the inputs. Throws on request, in configure or
// in a given cycle, so the host's error handling at the plugin boundary can be tested.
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
    for (const auto& g : *in.grids) {
      out.data() = out.data().max(g.data());
      gridfuse::SensorReport r;
      r.weight = 0.5;
      r.values = {{"sum", static_cast<double>(g.data().sum())}};
      reports.push_back(r);
    }
    return {out, reports};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    if (p.boolean("throw_in_configure"))
      throw std::runtime_error("deliberate failure in configure");
    throw_at_ = p.integer("throw_at_cycle");
  }

 private:
  long throw_at_ = -1;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {
      "test_fake_fusion",
      gridfuse::PluginKind::kFusion,
      "1.0.0",
      "cell-wise max",
      {{"throw_in_configure",
        ParamType::kBool,
        "",
        "false",
        std::nullopt,
        std::nullopt,
        {},
        "fail in configure"},
       {"throw_at_cycle", ParamType::kInt, "", "-1", -1.0, std::nullopt, {}, "fail in this cycle"},
       {"mode",
        ParamType::kChoice,
        "",
        "max",
        std::nullopt,
        std::nullopt,
        {"max", "min"},
        "unused choice"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(Fusion, FakeFusion, info)
