#include <gtest/gtest.h>

#include "adpwa_median.hpp"

namespace {

gridfuse::Grid row(std::initializer_list<int> v) {
  gridfuse::Grid g(gridfuse::GridGeometry(1, static_cast<int>(v.size()), 5, {0, 0}));
  int j = 0;
  for (const int x : v) g(0, j++) = x;
  return g;
}

example::AdpWaMedian make(const std::string& params) {
  example::AdpWaMedian a;
  gridfuse::PluginContext ctx;
  ctx.local_grid = gridfuse::GridGeometry(1, 4, 5, {0, 0});
  ctx.sensors = {"A", "B"};
  const gridfuse::ConfigNode n = gridfuse::ConfigNode::loadString("p: " + params, "test.yaml");
  a.configure(ctx, gridfuse::Params(n["p"], example::adpwaMedianInfo().params));
  return a;
}

TEST(Median, OddAndEven) {
  EXPECT_DOUBLE_EQ(example::median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(example::median({4, 1, 3, 2}), 2.5);
}

TEST(AdpWaMedian, WeightsFollowTheMedianOfRecentMeasures) {
  // A agrees with the fused map (UM = 1) every cycle, B never (UM = 0).
  const std::vector<gridfuse::Grid> in{row({5, 5, 0, 0}), row({0, 5, 5, 0})};
  gridfuse::PluginContext ctx;
  ctx.local_grid = gridfuse::GridGeometry(1, 4, 5, {0, 0});
  ctx.sensors = {"A", "B"};
  example::AdpWaMedian a(ctx, {.window = 3, .initial_weights = {1.0, 0.3}});
  const std::vector<double> expected_b{0.3, 0.15, 0.0,
                                       0.0};  // median of {0.3}, {0.3, 0}, {0.3, 0, 0}, {0, 0, 0}
  for (int c = 0; c < 4; ++c) {
    const gridfuse::FusionOutput out = a.fuse({c, in, {}});
    EXPECT_EQ(out.fused, row({5, 5, 0, 0})) << c;
    EXPECT_DOUBLE_EQ(out.sensors[0].weight, 1.0);
    EXPECT_DOUBLE_EQ(out.sensors[1].weight, expected_b[static_cast<std::size_t>(c)]) << c;
  }
}

TEST(AdpWaMedian, ParametersFromTheSessionFile) {
  example::AdpWaMedian a = make("{initial_weights: {A: 1.0, B: 0.3}, window: 3}");
  const std::vector<gridfuse::Grid> in{row({5, 5, 0, 0}), row({0, 5, 5, 0})};
  EXPECT_DOUBLE_EQ(a.fuse({0, in, {}}).sensors[1].weight, 0.3);
}

TEST(AdpWaMedian, MissingInitialWeightIsAnError) {
  EXPECT_THROW(make("{initial_weights: {A: 1.0}}"), gridfuse::ConfigError);
}

}  // namespace
