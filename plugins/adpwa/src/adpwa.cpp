#include "adpwa.hpp"

#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo adpwaInfo() {
  return {"adpwa",
          PluginKind::kFusion,
          "1.0.0",
          "adaptive weighted average (Kapach): per-sensor weights from online performance measures",
          {{"initial_weights",
            ParamType::kTable,
            "",
            "",
            std::nullopt,
            std::nullopt,
            {},
            "initial weight per logical sensor: {NAME: 0..1} (every sensor required)"},
           {"performance_measure",
            ParamType::kChoice,
            "",
            "type1",
            std::nullopt,
            std::nullopt,
            {"type1", "type2", "agreement"},
            "weight source: Type I UM, normalised Type II, or GridFuse's agreement measure"},
           {"enhancement",
            ParamType::kBool,
            "",
            "false",
            std::nullopt,
            std::nullopt,
            {},
            "apply the 8-neighbour map enhancement (SPEC 6.4) to every local grid first"},
           {"keep",
            ParamType::kChoice,
            "",
            "weighted_at_least_average",
            std::nullopt,
            std::nullopt,
            {"weighted_at_least_average", "average_above_weighted"},
            "keep a cell's average when W >= Avg (appendix code) or when Avg > W (prose)"},
           {"normalize",
            ParamType::kChoice,
            "",
            "none",
            std::nullopt,
            std::nullopt,
            {"none", "all_sensors"},
            "divide the weighted sum by 1 (none) or by the sum of all weights (all_sensors)"}}};
}

Grid enhance(const Grid& grid) {
  const int r = grid.rows(), c = grid.cols();
  using A = Grid::Array;
  // Zero-padded copies let every neighbour be a shifted block: no per-cell branches.
  A v = A::Zero(r + 2, c + 2), occ = A::Zero(r + 2, c + 2), in = A::Zero(r + 2, c + 2);
  v.block(1, 1, r, c) = grid.data().max(0);
  occ.block(1, 1, r, c) = (grid.data() > 0).cast<int>();
  in.block(1, 1, r, c).setOnes();
  A n = A::Zero(r, c), m = A::Zero(r, c), sum = A::Zero(r, c);
  for (int di = 0; di < 3; ++di) {
    for (int dj = 0; dj < 3; ++dj) {
      if (di == 1 && dj == 1) continue;
      n += in.block(di, dj, r, c);
      m += occ.block(di, dj, r, c);
      sum += v.block(di, dj, r, c);
    }
  }
  const A self = grid.data().max(0);
  const A ceil_mean = (sum + m - 1) / m.max(1);
  const A out = ((self > 0) && (2 * m >= n) && (m > 0)).select(self + ceil_mean, 0);
  return Grid(grid.geometry(), out);
}

void AdpWa::onConfigure(const Params& params) {
  const std::string pm = params.text("performance_measure");
  measure_ = pm == "type1"   ? Measure::kType1
             : pm == "type2" ? Measure::kType2
                             : Measure::kAgreement;
  keep_ = params.text("keep") == "weighted_at_least_average" ? Keep::kWeightedAtLeastAverage
                                                             : Keep::kAverageAboveWeighted;
  normalize_ = params.text("normalize") == "none" ? Normalize::kNone : Normalize::kAllSensors;
  enhancement_ = params.boolean("enhancement");
  const ConfigNode init = params.node("initial_weights");
  init.expectMap(context().sensors);
  weights_.clear();
  for (const std::string& name : context().sensors) {
    const ConfigNode e = init[name];
    if (!e.defined())
      e.fail("no initial weight for logical sensor '" + name + "' (SPEC 5.3: required)");
    const double w = e.as<double>();
    if (w < 0 || w > 1) e.fail("must be within [0, 1]");
    weights_.emplace_back(w);
  }
}

FusionOutput AdpWa::fuse(const FusionInput& input) {
  const std::size_t n = input.grids->size();
  std::vector<Grid> enhanced;
  if (enhancement_) {
    enhanced.reserve(n);
    for (const Grid& g : *input.grids) enhanced.push_back(enhance(g));
  }
  const std::vector<Grid>& u = enhancement_ ? enhanced : *input.grids;

  // Weights: smoothed measure clamped to [0, 1] (SPEC 6.3); divisor per `normalize`.
  std::vector<double> w(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += w[i] = std::clamp(weights_[i].value(), 0.0, 1.0);
  double divisor = 1.0;
  if (normalize_ == Normalize::kAllSensors) {
    if (total > 0) {
      divisor = total;
    } else {
      std::fill(w.begin(), w.end(), 1.0);  // all weights 0: equal weights
      divisor = static_cast<double>(n);
    }
  }

  const GridGeometry& g = context().local_grid;
  using Real = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Grid::Array sum = Grid::Array::Zero(g.rows(), g.cols());
  Grid::Array count = Grid::Array::Zero(g.rows(), g.cols());
  Real weighted = Real::Zero(g.rows(), g.cols());
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = u[i].data().max(0);
    sum += v;
    count += (v > 0).cast<int>();
    weighted += v.cast<double>() * (w[i] / divisor);
  }
  const Grid::Array avg = sum / count.max(1);  // integer mean of the non-zero values
  const auto avg_d = avg.cast<double>();
  const auto keep = keep_ == Keep::kWeightedAtLeastAverage
                        ? ((avg > 0) && (weighted >= avg_d)).eval()
                        : ((avg > 0) && (avg_d > weighted)).eval();
  Grid fused(g, keep.select(avg, 0));

  // Feedback against this algorithm's own fused map (SPEC 3 step 3).
  std::vector<double> p(n);
  if (measure_ == Measure::kType2) {
    for (std::size_t i = 0; i < n; ++i) p[i] = typeIIRaw(u[i], fused);
    p = typeIINormalized(p);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = measure_ == Measure::kType1 ? typeI(u[i], fused).um() : agreement(u[i], fused);
    }
  }
  std::vector<SensorReport> reports(n);
  for (std::size_t i = 0; i < n; ++i) {
    weights_[i].push(p[i]);
    reports[i].weight = w[i] / divisor;
    reports[i].values = {{"measure", p[i]}};
  }
  return {std::move(fused), std::move(reports)};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(Fusion, gridfuse::plugins::AdpWa, gridfuse::plugins::adpwaInfo)
