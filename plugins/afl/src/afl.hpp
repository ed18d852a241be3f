#pragma once

#include <array>
#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

#include "fuzzy.hpp"

namespace gridfuse::plugins {

/// The three fuzzy sets shared by every input and output of AFL (algorithms.md §6.2).
struct FuzzySets {
  Trapezoid low{0, 0, 0.3, 0.45};
  Trapezoid average{0.4, 0.45, 0.55, 0.6};
  Trapezoid high{0.55, 0.7, 1, 1};
};

enum class Defuzzify { kCentroid, kAreaWeightedSum };

/// Crisp outputs of the twelve rules for one logical sensor.
struct AflCrisp {
  double occupy = 0;
  double empty = 0;
};

/// Mamdani inference of algorithms.md §6.2 for one sensor's Type I rates.
///   Occupy: TT Low/Avg/High → Low/Avg/High, TF Low/Avg/High → High/Avg/Low;
///   Empty:  FF Low/Avg/High → Low/Avg/High, FT Low/Avg/High → High/Avg/Low.
[[nodiscard]] AflCrisp aflInfer(const FuzzySets& sets, const TypeIRates& rates, Defuzzify how);

/// AFL — adaptive fuzzy logic fusion (Cohen's "1010" variant, algorithms.md §6.2).
///
/// Per cycle: each sensor's smoothed TT/FF/TF/FT give crisp Occupy_i and Empty_i; a cell is
/// occupied iff Σ_{u_i > 0} Occupy_i > Σ_{u_i = 0} Empty_i (ties → empty, algorithms.md §11.5).
/// Then the rates are recomputed against the fused map and smoothed over two cycles (algorithms.md
/// §5.3). The fuzzy sets, the defuzzification and every sensor's initial Type I rates.
struct AflOptions {
  FuzzySets sets;
  Defuzzify defuzzify = Defuzzify::kCentroid;
  Smoothing smoothing = Smoothing::kTwoPoint;
  /// Per logical sensor, session order (TF = 1 − FF, FT = 1 − TT).
  std::vector<TypeIRates> initial;
};

/// @throws ConfigError located at the offending parameter (every sensor needs initial rates).
[[nodiscard]] AflOptions parseAflOptions(const Params& params, const PluginContext& context);

class Afl final : public FusionAlgorithm {
 public:
  Afl() = default;
  Afl(PluginContext context, AflOptions options) : FusionAlgorithm(std::move(context)) {
    setOptions(std::move(options));
  }

  FusionOutput fuse(const FusionInput& input) override;

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseAflOptions(params, context()));
  }

 private:
  void setOptions(AflOptions options);

  struct Rates {
    SmoothedMeasure tt, ff, tf, ft;
  };
  AflOptions options_;
  std::vector<Rates> rates_;  // per sensor, session order
};

PluginInfo aflInfo();

}  // namespace gridfuse::plugins
