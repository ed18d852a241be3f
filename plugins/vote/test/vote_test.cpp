#include <gtest/gtest.h>

#include <random>

#include "fusion_test_support.hpp"
#include "plugin_test_support.hpp"
#include "vote.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::gridOf;
using testing::paramsFrom;

std::vector<std::string> names(int n) {
  std::vector<std::string> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v.push_back("S" + std::to_string(i));
  return v;
}

Vote make(const std::string& yaml, int sensors, const GridGeometry& g) {
  Vote v;
  v.configure(contextFor(g, names(sensors)), paramsFrom(voteInfo().params, yaml));
  return v;
}

int votesNeeded(const std::string& yaml, int sensors) {
  return parseVoteOptions(paramsFrom(voteInfo().params, yaml),
                          contextFor(GridGeometry(1, 1, 5, {0, 0}), names(sensors)))
      .votes_needed;
}

TEST(Vote, RulesGiveTheThesisThresholds) {
  EXPECT_EQ(votesNeeded("{min_votes: 1}", 7), 1);
  EXPECT_EQ(votesNeeded("{min_votes: majority}", 7), 4);
  EXPECT_EQ(votesNeeded("{min_votes: all}", 7), 7);
  EXPECT_EQ(votesNeeded("{min_votes: 3}", 7), 3);
  // Even N: strictly more than half (the thesis text): 6 sensors → 4, 4 sensors → 3.
  EXPECT_EQ(votesNeeded("{min_votes: majority}", 6), 4);
  EXPECT_EQ(votesNeeded("{min_votes: majority}", 4), 3);
}

TEST(Vote, ConfiguredFromOptionsDirectly) {
  const std::vector<Grid> in{gridOf(1, 2, {1, 0}), gridOf(1, 2, {1, 1})};
  Vote v(contextFor(in[0].geometry(), names(2)), {.votes_needed = 2});
  EXPECT_EQ(v.fuse({0, in, {}}).fused, gridOf(1, 2, {1, 0}));
}

TEST(Vote, BadRulesAreConfigErrors) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), names(7));
  EXPECT_EQ(
      testing::configureError<Vote>(voteInfo, ctx, "{min_votes: most}"),
      "test.yaml:1:21: params.min_votes: expected 'majority', 'all' or an integer, got 'most'");
  EXPECT_EQ(testing::configureError<Vote>(voteInfo, ctx, "{min_votes: 8}"),
            "test.yaml:1:21: params.min_votes: must be between 1 and the number of logical sensors "
            "(7), got 8");
}

TEST(Vote, FusesCellByCell) {
  const std::vector<Grid> in{gridOf(1, 4, {3, 0, 1, 0}), gridOf(1, 4, {1, 2, 0, 0}),
                             gridOf(1, 4, {9, 0, 0, 0})};
  const GridGeometry g = in[0].geometry();
  const FusionInput fi{0, in, {}};
  EXPECT_EQ(make("{min_votes: '1'}", 3, g).fuse(fi).fused, gridOf(1, 4, {1, 1, 1, 0}));
  EXPECT_EQ(make("{min_votes: majority}", 3, g).fuse(fi).fused, gridOf(1, 4, {1, 0, 0, 0}));
  EXPECT_EQ(make("{min_votes: all}", 3, g).fuse(fi).fused, gridOf(1, 4, {1, 0, 0, 0}));
}

TEST(Vote, OrContainsMostContainsAnd) {
  const unsigned seed = 20071;  // fixed, printed on failure
  std::mt19937 rng(seed);
  const GridGeometry g(28, 48, 5, {0, -120});
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Grid> in;
    for (int k = 0; k < 7; ++k) {
      Grid x(g);
      for (long c = 0; c < g.cells(); ++c)
        x.data()(c) = static_cast<int>(rng() % 4 == 0) * static_cast<int>(rng() % 20);
      in.push_back(x);
    }
    const FusionInput fi{trial, in, {}};
    const Grid o = make("{min_votes: '1'}", 7, g).fuse(fi).fused;
    const Grid m = make("{min_votes: majority}", 7, g).fuse(fi).fused;
    const Grid a = make("{min_votes: all}", 7, g).fuse(fi).fused;
    ASSERT_TRUE((o.data() >= m.data()).all()) << "seed " << seed << " trial " << trial;
    ASSERT_TRUE((m.data() >= a.data()).all()) << "seed " << seed << " trial " << trial;
    ASSERT_TRUE(((o.data() == 0) || (o.data() == 1)).all());
  }
}

TEST(Vote, VectorLanesAndTailDecideAlike) {
  testing::expectFusionIndependentOfCellPosition<Vote>(voteInfo, names(7), "{min_votes: 2}");
  testing::expectFusionIndependentOfCellPosition<Vote>(voteInfo, names(3), "{min_votes: 1}");
}

TEST(Vote, ObservedWindowsChangeNothing) {
  testing::expectObservedWindowsChangeNothing<Vote>(voteInfo, {"A", "B", "C"}, "{min_votes: 1}");
  testing::expectObservedWindowsChangeNothing<Vote>(voteInfo, {"A", "B", "C"}, "{min_votes: 2}");
}

}  // namespace
}  // namespace gridfuse::plugins
