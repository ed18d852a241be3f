#pragma once

#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace gridfuse::plugins {

/// Map enhancement of SPEC 6.4: an occupied cell with n in-grid neighbours, m of them occupied,
/// becomes v + ⌈mean of the m occupied neighbours⌉ if 2m ≥ n, else 0; empty cells stay 0.
[[nodiscard]] Grid enhance(const Grid& grid);

/// AdpWA — adaptive weighted average (Kapach, SPEC 6.3).
class AdpWa final : public FusionAlgorithm {
 public:
  enum class Measure { kType1, kType2, kAgreement };
  enum class Keep { kWeightedAtLeastAverage, kAverageAboveWeighted };
  enum class Normalize { kNone, kAllSensors };

  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override;

 private:
  Measure measure_ = Measure::kType1;
  Keep keep_ = Keep::kWeightedAtLeastAverage;
  Normalize normalize_ = Normalize::kNone;
  bool enhancement_ = false;
  std::vector<SmoothedMeasure> weights_;  // per sensor, session order
};

PluginInfo adpwaInfo();

}  // namespace gridfuse::plugins
