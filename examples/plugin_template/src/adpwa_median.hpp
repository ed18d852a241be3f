#pragma once

#include <deque>
#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace example {

/// An AdpWA variant: each sensor's weight is the median of its last `window` Type I united
/// measures (instead of the two-cycle mean), so one bad cycle does not swing the weights.
/// Fusion rule as AdpWA's default (SPEC 6.3): keep the integer mean of the non-zero values where
/// Σ wᵢ·uᵢ ≥ that mean.
class AdpWaMedian final : public gridfuse::FusionAlgorithm {
 public:
  gridfuse::FusionOutput fuse(const gridfuse::FusionInput& input) override;

 protected:
  void onConfigure(const gridfuse::Params& params) override;

 private:
  std::size_t window_ = 5;
  std::vector<std::deque<double>> history_;  // per sensor, newest last
};

gridfuse::PluginInfo adpwaMedianInfo();

/// Median of a non-empty sequence.
double median(std::vector<double> v);

}  // namespace example
