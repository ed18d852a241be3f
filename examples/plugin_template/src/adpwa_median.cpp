#include "adpwa_median.hpp"

#include <algorithm>
#include <gridfuse/plugin/api.hpp>

namespace example {

gridfuse::PluginInfo adpwaMedianInfo() {
  using gridfuse::ParamType;
  return {
      .name = "adpwa_median",
      .version = "0.1.0",
      .summary =
          "AdpWA with each sensor weighted by the median of its recent Type I measures (example "
          "plugin)",
      .params = {{.name = "initial_weights",
                  .type = ParamType::kTable,
                  .description =
                      "initial weight per logical sensor: {NAME: 0..1} (every sensor required)"},
                 {.name = "window",
                  .type = ParamType::kInt,
                  .unit = "cycles",
                  .default_value = "5",
                  .min = 1,
                  .max = 1000,
                  .description = "how many recent measures the median uses"}}};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

AdpWaMedianOptions parseAdpWaMedianOptions(const gridfuse::Params& params,
                                           const gridfuse::PluginContext& context) {
  AdpWaMedianOptions o;
  o.window = static_cast<std::size_t>(params.integer("window"));
  const gridfuse::ConfigNode init = params.node("initial_weights");
  init.expectMap(context.sensors);
  for (const std::string& name : context.sensors) {
    const gridfuse::ConfigNode e = init[name];
    if (!e.defined()) e.fail("no initial weight for logical sensor '" + name + "'");
    const double w = e.as<double>();
    if (w < 0 || w > 1) e.fail("must be within [0, 1]");
    o.initial_weights.push_back(w);
  }
  return o;
}

void AdpWaMedian::setOptions(AdpWaMedianOptions options) {
  options_ = std::move(options);
  history_.clear();
  for (const double w : options_.initial_weights) history_.push_back({w});
}

gridfuse::FusionOutput AdpWaMedian::fuse(const gridfuse::FusionInput& input) {
  const auto& grids = input.grids;
  const gridfuse::GridGeometry& g = context().local_grid;
  std::vector<double> w(grids.size());
  for (std::size_t i = 0; i < grids.size(); ++i) {
    w[i] = std::clamp(median({history_[i].begin(), history_[i].end()}), 0.0, 1.0);
  }
  gridfuse::Grid::Array sum = gridfuse::Grid::Array::Zero(g.rows(), g.cols());
  gridfuse::Grid::Array count = sum;
  Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> weighted =
      Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Zero(g.rows(),
                                                                                  g.cols());
  for (std::size_t i = 0; i < grids.size(); ++i) {
    const auto v = grids[i].data().max(0);
    sum += v;
    count += (v > 0).cast<std::int32_t>();
    weighted += v.cast<double>() * w[i];
  }
  const gridfuse::Grid::Array avg = sum / count.max(1);
  gridfuse::Grid fused(g, ((avg > 0) && (weighted >= avg.cast<double>())).select(avg, 0));
  std::vector<gridfuse::SensorReport> reports(grids.size());
  for (std::size_t i = 0; i < grids.size(); ++i) {
    const double um = gridfuse::typeI(grids[i], fused).um();  // feedback against our own map
    history_[i].push_back(um);
    while (history_[i].size() > options_.window) history_[i].pop_front();
    reports[i].weight = w[i];
    reports[i].values = {{"um", um}};
  }
  return {std::move(fused), std::move(reports)};
}

}  // namespace example

GRIDFUSE_PLUGIN(example::AdpWaMedian, example::adpwaMedianInfo)
