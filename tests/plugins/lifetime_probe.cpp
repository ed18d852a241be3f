// Contract test: a fusion plugin whose destructor records whether its own library is still
// mapped. Built with -fno-gnu-unique so that dlclose really unmaps it.
#include <dlfcn.h>

#include <fstream>
#include <gridfuse/plugin/api.hpp>

namespace {

bool selfMapped() {
  Dl_info info{};
  return dladdr(reinterpret_cast<void*>(&selfMapped), &info) != 0 && info.dli_fname != nullptr;
}

class LifetimeProbe final : public gridfuse::FusionAlgorithm {
 public:
  ~LifetimeProbe() override {
    if (!log_.empty())
      std::ofstream(log_, std::ios::app) << "destructor mapped=" << selfMapped() << "\n";
  }
  gridfuse::FusionOutput fuse(const gridfuse::FusionInput&) override {
    return {gridfuse::Grid(context().local_grid), {}};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override { log_ = p.text("log_file"); }

 private:
  std::string log_;
};

gridfuse::PluginInfo info() {
  return {.name = "test_lifetime_probe",
          .version = "1.0.0",
          .summary = "records its destructor",
          .params = {{.name = "log_file",
                      .type = gridfuse::ParamType::kString,
                      .default_value = "''",
                      .description = "where to record"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(LifetimeProbe, info)
