#pragma once

#include <gridfuse/measures/performance.hpp>
#include <gridfuse/plugin/fusion_algorithm.hpp>

#include "masses.hpp"

namespace gridfuse::plugins {

/// What the evidential fusion needs, in the session file's units.
struct EvidentialOptions {
  struct Sensor {
    double m_occupied = 0.0;   ///< m(O) where the sensor marks a cell occupied
    double m_free = 0.0;       ///< m(F) where it observed the cell free
    double reliability = 1.0;  ///< initial 1 − α of Shafer's discounting
  };
  std::vector<Sensor> sensors;  ///< per logical sensor, session order
  CombinationRule rule = CombinationRule::kDempster;
  bool learn_reliability = false;  ///< reliability from the smoothed Type I UM (the thesis's idea)
  bool max_plausibility = false;   ///< decision by max plausibility instead of BetP thresholds
  double threshold = 0.5;          ///< occupied when BetP exceeds it
  double free_threshold = 0.5;     ///< free when BetP is below it
  double forgetting = 0.02;        ///< accumulate: discount of the stored masses per update
  /// accumulate: one mass map per logical sensor, combined into the fused map by the rule
  /// (map-level fusion), instead of one map every observation goes into.
  bool per_sensor = false;
};

/// @throws ConfigError located at the offending parameter.
[[nodiscard]] EvidentialOptions parseEvidentialOptions(const Params& params,
                                                       const PluginContext& context);

/// Dempster–Shafer evidence grids (beyond the thesis): per cell, every sensor that observed it is
/// a simple support function (mass on O where it marks the cell occupied, on F where it saw it
/// free, the rest on Ω), discounted by the sensor's reliability; the sources are combined by
/// Dempster's, Yager's or the PCR6 rule; the decision is by pignistic probability or maximum
/// plausibility. Layers: BetP ("probability") and the conflict mass ("conflict").
class Evidential final : public FusionAlgorithm {
 public:
  Evidential() = default;
  Evidential(PluginContext context, EvidentialOptions options)
      : FusionAlgorithm(std::move(context)) {
    setOptions(std::move(options));
  }

  FusionOutput fuse(const FusionInput& input) override;
  [[nodiscard]] bool canAccumulate() const override { return true; }
  [[nodiscard]] std::vector<Layer> globalLayers() const override;
  void accumulate(const FusionInput& input, const FusionOutput& local, GlobalMap& global) override;

  /// The decision for a combined mass: 1 occupied, `kFree`, `kUnknown`.
  [[nodiscard]] std::int32_t decide(const Mass& m) const;

  /// Whether a pass over `cells` cells with `sensors` sensors looks each cell's mass up in a table
  /// of the 3^sensors combinations of sensor states (computed once per pass) instead of combining
  /// the sensors cell by cell: always for up to `kTabulated` sensors, and for up to
  /// `kMaxTabulated` when the pass has at least `kCellsPerEntry` cells per entry. Either way
  /// gives the same bits (the table's entries are computed by the same code).
  [[nodiscard]] static bool tabulates(std::size_t sensors, long cells);
  static constexpr std::size_t kTabulated = 6;
  static constexpr std::size_t kMaxTabulated = 10;
  static constexpr long kCellsPerEntry = 8;

 protected:
  void onConfigure(const Params& params) override {
    setOptions(parseEvidentialOptions(params, context()));
  }

 private:
  void setOptions(EvidentialOptions options);
  void accumulatePerSensor(const FusionInput& input, const std::vector<std::uint8_t>& fresh,
                           GlobalMap& global);
  // The combined mass of the sensors in `use` (all when empty) on cell `c`.
  [[nodiscard]] Mass cellMass(GridSpan grids, long c, const std::vector<std::uint8_t>& use) const;
  // The same from the sensors' cell values `value(i)` (only their signs matter).
  template <typename Value>
  [[nodiscard]] Mass massOf(Value&& value, const std::vector<std::uint8_t>& use) const;
  // cellMass depends on a cell only through each sensor's state there (occupied, free,
  // unknown): the mass of every combination of states, indexed by `stateCode`, when `tabulates`
  // says the table is worth it for a pass over `cells` cells; else empty.
  [[nodiscard]] std::vector<Mass> massTable(const std::vector<std::uint8_t>& use, long cells) const;
  // cellMass(grids, c, use), from `table` (massTable(use)) when there is one.
  [[nodiscard]] Mass massAt(const std::vector<Mass>& table, GridSpan grids, long c,
                            const std::vector<std::uint8_t>& use) const;

  EvidentialOptions options_;
  std::vector<SmoothedMeasure> reliability_;  // per sensor
  std::vector<double> r_;                     // this cycle's reliabilities
};

PluginInfo evidentialInfo();

}  // namespace gridfuse::plugins
