#include "log_odds.hpp"

#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo logOddsInfo() {
  constexpr double kEps = 1e-6;
  return {
      "log_odds",
      PluginKind::kFusion,
      "1.0.0",
      "Bayesian log-odds occupancy fusion with clamping (beyond the thesis)",
      {{"p_hit",
        ParamType::kNumber,
        "probability",
        "0.7",
        0.5 + kEps,
        1 - kEps,
        {},
        "P(occupied) when a sensor marks a cell (default for every sensor)"},
       {"p_miss",
        ParamType::kNumber,
        "probability",
        "0.4",
        kEps,
        0.5,
        {},
        "P(occupied) when a sensor leaves a cell empty (default for every sensor)"},
       {"clamp_min",
        ParamType::kNumber,
        "probability",
        "0.1192",
        kEps,
        0.5,
        {},
        "lower clamping bound"},
       {"clamp_max",
        ParamType::kNumber,
        "probability",
        "0.971",
        0.5,
        1 - kEps,
        {},
        "upper clamping bound"},
       {"threshold",
        ParamType::kNumber,
        "probability",
        "0.5",
        kEps,
        1 - kEps,
        {},
        "a fused cell is occupied when its probability exceeds this"},
       {"sensors",
        ParamType::kTable,
        "",
        "{}",
        std::nullopt,
        std::nullopt,
        {},
        "per logical sensor overrides: {NAME: {p_hit, p_miss, weight}} (weight 0..1, default 1)"},
       {"reliability",
        ParamType::kChoice,
        "",
        "fixed",
        std::nullopt,
        std::nullopt,
        {"fixed", "type1_um"},
        "weights fixed, or learnt online from each sensor's Type I UM against the fused map"}}};
}

void LogOdds::onConfigure(const Params& params) {
  lmin_ = static_cast<float>(logit(params.number("clamp_min")));
  lmax_ = static_cast<float>(logit(params.number("clamp_max")));
  lthreshold_ = static_cast<float>(logit(params.number("threshold")));
  online_ = params.text("reliability") == "type1_um";
  const ConfigNode table = params.node("sensors");
  table.expectMap(context().sensors);
  sensors_.clear();
  for (const std::string& name : context().sensors) {
    const ConfigNode e = table[name];
    double hit = params.number("p_hit"), miss = params.number("p_miss"), weight = 1.0;
    if (e.defined()) {
      e.expectMap({"p_hit", "p_miss", "weight"});
      hit = e.get<double>("p_hit", hit);
      miss = e.get<double>("p_miss", miss);
      weight = e.get<double>("weight", weight);
      if (!(hit > 0.5 && hit < 1)) e["p_hit"].fail("must be within (0.5, 1)");
      if (!(miss > 0 && miss <= 0.5)) e["p_miss"].fail("must be within (0, 0.5]");
      if (weight < 0 || weight > 1) e["weight"].fail("must be within [0, 1]");
    }
    sensors_.push_back(
        {static_cast<float>(logit(hit)), static_cast<float>(logit(miss)), SmoothedMeasure(weight)});
  }
}

FusionOutput LogOdds::fuse(const FusionInput& input) {
  const std::vector<Grid>& grids = *input.grids;
  const GridGeometry& g = context().local_grid;
  WeightGrid::Array l = WeightGrid::Array::Zero(g.rows(), g.cols());
  std::vector<SensorReport> reports(grids.size());
  for (std::size_t i = 0; i < grids.size(); ++i) {
    const float w = static_cast<float>(std::clamp(sensors_[i].reliability.value(), 0.0, 1.0));
    const Sensor& s = sensors_[i];
    const auto marked = (grids[i].data() > 0).cast<float>();
    l = (l + w * s.miss + marked * (w * (s.hit - s.miss))).max(lmin_).min(lmax_);
    reports[i].weight = w;
  }
  Grid fused(g, (l > lthreshold_).cast<std::int32_t>());
  if (online_) {
    for (std::size_t i = 0; i < grids.size(); ++i)
      sensors_[i].reliability.push(typeI(grids[i], fused).um());
  }
  return {std::move(fused), std::move(reports)};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(Fusion, gridfuse::plugins::LogOdds, gridfuse::plugins::logOddsInfo)
