#pragma once

#include <deque>
#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace example {

/// The median window and every sensor's initial weight.
struct AdpWaMedianOptions {
  std::size_t window = 5;               ///< [cycles] measures the median uses
  std::vector<double> initial_weights;  ///< per logical sensor, session order, in [0, 1]
};

/// @throws gridfuse::ConfigError located at the offending parameter.
AdpWaMedianOptions parseAdpWaMedianOptions(const gridfuse::Params& params,
                                           const gridfuse::PluginContext& context);

/// An AdpWA variant: each sensor's weight is the median of its last `window` Type I united
/// measures (instead of the two-cycle mean), so one bad cycle does not swing the weights.
/// Fusion rule as AdpWA's default: keep the integer mean of the non-zero values where
/// Σ wᵢ·uᵢ ≥ that mean.
class AdpWaMedian final : public gridfuse::FusionAlgorithm {
 public:
  AdpWaMedian() = default;
  AdpWaMedian(gridfuse::PluginContext context, AdpWaMedianOptions options)
      : FusionAlgorithm(std::move(context)) {
    setOptions(std::move(options));
  }

  gridfuse::FusionOutput fuse(const gridfuse::FusionInput& input) override;

 protected:
  void onConfigure(const gridfuse::Params& params) override {
    setOptions(parseAdpWaMedianOptions(params, context()));
  }

 private:
  void setOptions(AdpWaMedianOptions options);

  AdpWaMedianOptions options_;
  std::vector<std::deque<double>> history_;  // per sensor, newest last
};

gridfuse::PluginInfo adpwaMedianInfo();

/// Median of a non-empty sequence.
double median(std::vector<double> v);

}  // namespace example
