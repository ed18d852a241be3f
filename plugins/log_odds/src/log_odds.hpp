#pragma once

#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// Bayesian log-odds fusion (beyond the thesis): the field-standard baseline.
///
/// Per cell, starting from the prior 0.5 (log-odds 0), each sensor in session order adds
/// w_i · logit(p_hit_i) where it marks the cell occupied, w_i · logit(p_miss_i) where it observed
/// it free, and nothing where it did not observe it (or the miss, with `unknown_as: miss`); the
/// sum is clamped to [logit(clamp_min), logit(clamp_max)] after every addition (OctoMap's update
/// order). The fused cell is occupied above logit(threshold), free below logit(free_threshold),
/// unknown otherwise. With `update: accumulate` the same additions go into one persistent global
/// log-odds map, once per fresh local grid.
/// The inverse sensor models and the update rule, in log-odds (converted once from the
/// probabilities of the session file).
struct LogOddsOptions {
  struct Sensor {
    float hit = 0, miss = 0;  ///< log-odds added where the sensor marks / does not mark a cell
    double weight = 1.0;      ///< initial reliability in [0, 1]
  };
  std::vector<Sensor> sensors;  ///< per logical sensor, session order
  float lmin = 0, lmax = 0, lthreshold = 0, lfree_threshold = 0;
  bool unknown_is_miss = false;  ///< unobserved cells count as misses (binary-grid practice)
  bool online = false;           ///< reliability learnt from the Type I UM against the fused map
  /// update: accumulate: one map per logical sensor, summed into the fused map (map-level
  /// fusion), instead of one map every observation goes into.
  bool per_sensor = false;
};

/// Clamping bounds and decision thresholds, in log-odds.
struct Thresholds {
  float lmin, lmax, occupied, free;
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
  [[nodiscard]] bool canAccumulate() const override { return true; }
  [[nodiscard]] std::vector<Layer> globalLayers() const override;
  void accumulate(const FusionInput& input, const FusionOutput& local, GlobalMap& global) override;

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseLogOddsOptions(params, context()));
  }

 private:
  void setOptions(LogOddsOptions options);
  [[nodiscard]] Thresholds thresholds() const {
    return {options_.lmin, options_.lmax, options_.lthreshold, options_.lfree_threshold};
  }

  LogOddsOptions options_;
  std::vector<SmoothedMeasure> reliability_;  // per sensor
  std::vector<float> hit_, miss_, unknown_;   // this cycle's weighted contributions, per sensor
};

PluginInfo logOddsInfo();

/// log(p / (1 − p)).
[[nodiscard]] inline double logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace gridfuse::plugins
