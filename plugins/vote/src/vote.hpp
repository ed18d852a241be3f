#pragma once

#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// What the vote needs: the number of logical sensors that must mark a cell.
struct VoteOptions {
  int votes_needed = 1;
};

/// Parses `min_votes` (`1`…N, `majority`, `all`) against the session's N logical sensors.
/// @throws ConfigError located at `min_votes`.
[[nodiscard]] VoteOptions parseVoteOptions(const Params& params, const PluginContext& context);

/// Vote family (thesis OR / MOST / AND): a cell is occupied iff at least `votes_needed` logical
/// sensors mark it.
class Vote final : public FusionAlgorithm {
 public:
  Vote() = default;
  Vote(PluginContext context, VoteOptions options)
      : FusionAlgorithm(std::move(context)), options_(options) {}

  FusionOutput fuse(const FusionInput& input) override;
  [[nodiscard]] const VoteOptions& options() const { return options_; }

 protected:
  void onConfigure(const Params& params) override {
    options_ = parseVoteOptions(params, context());
  }

 private:
  VoteOptions options_;
};

PluginInfo voteInfo();

}  // namespace gridfuse::plugins
