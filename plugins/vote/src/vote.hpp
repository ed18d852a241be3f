#pragma once

#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// Vote family (SPEC 6.1): a cell is occupied iff at least `n` logical sensors mark it.
class Vote final : public FusionAlgorithm {
 public:
  FusionOutput fuse(const FusionInput& input) override;
  /// Votes needed with the configured rule and this session's number of sensors.
  [[nodiscard]] int votesNeeded() const { return needed_; }

 protected:
  void onConfigure(const Params& params) override;

 private:
  int needed_ = 1;
};

PluginInfo voteInfo();

}  // namespace gridfuse::plugins
