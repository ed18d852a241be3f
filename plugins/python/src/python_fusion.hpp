#pragma once

#include <gridfuse/plugin/fusion_algorithm.hpp>
#include <memory>

namespace gridfuse::plugins {

[[nodiscard]] PluginInfo pythonInfo();

/// A fusion rule written in Python (README.md). Forwards to the rule object of the companion
/// library, which holds the interpreter-facing code.
class Python final : public FusionAlgorithm {
 public:
  Python();
  ~Python() override;
  Python(const Python&) = delete;
  Python& operator=(const Python&) = delete;

  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override;

 private:
  std::unique_ptr<FusionAlgorithm> rule_;
};

}  // namespace gridfuse::plugins
