// Contract-test fusion: cell-wise maximum of the inputs, as an occupied-only grid or (evidence)
// as one that carries free and unknown cells itself; with `spare`, over the inputs' observed
// window only, on the storage the host hands back (`fusedGridFor`). Throws on request, in configure
// or in a given cycle, so the host's error handling at the plugin boundary can be tested.
#include <algorithm>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/plugin/api.hpp>
#include <stdexcept>

namespace {

class FakeFusion final : public gridfuse::FusionAlgorithm {
 public:
  gridfuse::FusionOutput fuse(const gridfuse::FusionInput& in) override {
    if (in.cycle == throw_at_)
      throw std::runtime_error("deliberate failure at cycle " + std::to_string(in.cycle));
    std::vector<gridfuse::SensorReport> reports;
    if (spare_) {
      // Whether the host handed storage back, as a reported value (the measures show it).
      const double handed = in.spare != nullptr && in.spare->grid ? 1.0 : 0.0;
      for (std::size_t k = 0; k < in.grids.size(); ++k)
        reports.push_back({0.5, {{"spare", handed}}});
      const gridfuse::CellWindow w = in.unitedObservedWindow();
      gridfuse::Grid out = gridfuse::fusedGridFor(context().local_grid, w, 0, in.spare);
      for (int i = w.row0; !w.empty() && i < w.row1; ++i) {
        for (int j = w.col0; j < w.col1; ++j) {
          out(i, j) = 0;
          for (const auto& g : in.grids) out(i, j) = std::max(out(i, j), g(i, j));
        }
      }
      return {std::move(out), reports, {}, evidence_};
    }
    gridfuse::Grid out(context().local_grid);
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
    spare_ = p.boolean("spare");
  }

 private:
  long throw_at_ = -1;
  bool evidence_ = false;
  bool spare_ = false;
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
                     {.name = "spare",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "fuse the observed window on the host's spare storage"},
                     {.name = "mode",
                      .type = ParamType::kChoice,
                      .default_value = "max",
                      .choices = {"max", "min"},
                      .description = "unused choice"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeFusion, info)
