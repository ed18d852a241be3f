#pragma once

#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// Map enhancement of algorithms.md §6.4: an occupied cell with n in-grid neighbours, m of them
/// occupied, becomes v + ⌈mean of the m occupied neighbours⌉ if 2m ≥ n, else 0; empty cells stay 0.
[[nodiscard]] Grid enhance(const Grid& grid);
/// `enhance` into `out`, every cell overwritten (reallocated only if its geometry differs).
void enhanceInto(const Grid& grid, Grid& out);

/// The variant (performance measure, enhancement), the thesis's readings of the keep rule, of
/// the divisor, of the smoothing and of the first cycle, and every sensor's initial weight.
struct AdpWaOptions {
  enum class Measure { kType1, kType2, kAgreement };
  enum class Keep { kWeightedAtLeastAverage, kAverageAboveWeighted };
  enum class Normalize { kNone, kAllSensors };
  enum class Type2ZeroError { kKeepPrevious, kZero };
  enum class FirstCycle { kSame, kStrict, kWeightSumDivisor };
  Measure measure = Measure::kType1;
  Keep keep = Keep::kWeightedAtLeastAverage;
  Normalize normalize = Normalize::kNone;
  bool enhancement = false;
  Smoothing smoothing = Smoothing::kTwoPoint;
  Type2ZeroError type2_zero_error = Type2ZeroError::kKeepPrevious;
  FirstCycle first_cycle = FirstCycle::kSame;
  std::vector<double> initial_weights;  ///< per logical sensor, session order, in [0, 1]
};

/// @throws ConfigError located at the offending parameter (every sensor needs a weight).
[[nodiscard]] AdpWaOptions parseAdpWaOptions(const Params& params, const PluginContext& context);

/// AdpWA — adaptive weighted average (Kapach 2007).
class AdpWa final : public FusionAlgorithm {
 public:
  using Measure = AdpWaOptions::Measure;
  using Keep = AdpWaOptions::Keep;
  using Normalize = AdpWaOptions::Normalize;
  using Type2ZeroError = AdpWaOptions::Type2ZeroError;
  using FirstCycle = AdpWaOptions::FirstCycle;

  AdpWa() = default;
  AdpWa(PluginContext context, AdpWaOptions options) : FusionAlgorithm(std::move(context)) {
    setOptions(std::move(options));
  }

  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseAdpWaOptions(params, context()));
  }

 private:
  void setOptions(AdpWaOptions options);
  /// Records this cycle's Type II sums; returns the measure of every sensor.
  std::vector<double> pushTypeII(const std::vector<double>& raw);

  AdpWaOptions options_;
  std::vector<SmoothedMeasure> weights_;  // per sensor, session order
  std::vector<Grid> enhanced_;            // per sensor: this cycle's enhanced grid (reused)
  int cycles_ = 0;                        // fusions so far
};

PluginInfo adpwaInfo();

}  // namespace gridfuse::plugins
