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
/// The inverse sensor models and the update rule, in log-odds (converted once from the
/// probabilities of the session file).
struct LogOddsOptions {
  struct Sensor {
    float hit = 0, miss = 0;  ///< log-odds added where the sensor marks / does not mark a cell
    double weight = 1.0;      ///< initial reliability in [0, 1]
  };
  std::vector<Sensor> sensors;  ///< per logical sensor, session order
  float lmin = 0, lmax = 0, lthreshold = 0;
  bool online = false;  ///< reliability learnt from the Type I UM against the fused map
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] LogOddsOptions parseLogOddsOptions(const Params& params,
                                                 const PluginContext& context);

class LogOdds final : public FusionAlgorithm {
 public:
  LogOdds() = default;
  LogOdds(PluginContext context, LogOddsOptions options) : FusionAlgorithm(std::move(context)) {
    setOptions(std::move(options));
  }

  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseLogOddsOptions(params, context()));
  }

 private:
  void setOptions(LogOddsOptions options);

  LogOddsOptions options_;
  std::vector<SmoothedMeasure> reliability_;  // per sensor
};

PluginInfo logOddsInfo();

/// log(p / (1 − p)).
[[nodiscard]] inline double logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace gridfuse::plugins
