#pragma once

#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// Bayesian log-odds fusion (SPEC 6.5; beyond the thesis): the field-standard baseline.
///
/// Per cell, starting from the prior 0.5 (log-odds 0), each sensor in session order adds
/// w_i · logit(p_hit_i) where it marks the cell and w_i · logit(p_miss_i) where it does not; the
/// sum is clamped to [logit(clamp_min), logit(clamp_max)] after every addition (OctoMap's
/// update order). The fused cell is 1 when the result exceeds logit(threshold).
class LogOdds final : public FusionAlgorithm {
 public:
  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override;

 private:
  struct Sensor {
    float hit = 0, miss = 0;  // log-odds, converted once from the configured probabilities
    SmoothedMeasure reliability{1.0};
  };
  std::vector<Sensor> sensors_;
  float lmin_ = 0, lmax_ = 0, lthreshold_ = 0;
  bool online_ = false;  // reliability from the Type I UM against the fused map
};

PluginInfo logOddsInfo();

/// log(p / (1 − p)).
[[nodiscard]] inline double logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace gridfuse::plugins
