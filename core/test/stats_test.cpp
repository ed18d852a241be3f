#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gridfuse/stats/stats.hpp"

namespace gridfuse {
namespace {

TEST(Friedman, HandComputedWithoutTies) {
  // Ranks equal the values: rank sums 5, 8, 11; S = 12/(4·3·4)·210 − 48 = 4.5; p = e^(−4.5/2).
  const FriedmanResult r = friedman({{1, 2, 3}, {1, 3, 2}, {1, 2, 3}, {2, 1, 3}}, false);
  EXPECT_EQ(r.rank_sums, (std::vector<double>{5, 8, 11}));
  EXPECT_NEAR(r.statistic, 4.5, 1e-12);
  EXPECT_NEAR(r.p_value, std::exp(-2.25), 1e-9);
}

TEST(Friedman, MidRanksAndTieCorrection) {
  // Block 1 ties the first two (ranks 1.5, 1.5, 3): rank sums 2.5, 3.5, 6; S = 3.25;
  // correction 1 − (2³ − 2)/(2·(3³ − 3)) = 0.875 → 3.714…
  const FriedmanResult r = friedman({{1, 1, 2}, {1, 2, 3}}, false);
  EXPECT_EQ(r.rank_sums, (std::vector<double>{2.5, 3.5, 6}));
  EXPECT_NEAR(r.statistic, 3.25 / 0.875, 1e-12);
  EXPECT_NEAR(r.p_value, std::exp(-3.25 / 0.875 / 2), 1e-9);
  // Lower is better: the order of ranks reverses.
  EXPECT_EQ(friedman({{1, 2, 3}, {1, 3, 2}}, true).rank_sums, (std::vector<double>{6, 3, 3}));
  // Everything tied: no evidence.
  EXPECT_DOUBLE_EQ(friedman({{4, 4}, {1, 1}}, false).p_value, 1.0);
}

// Brute force: every combination of within-block rank permutations.
std::vector<double> bruteTail(int k, int n) {
  std::vector<int> perm(static_cast<std::size_t>(k));
  std::iota(perm.begin(), perm.end(), 1);
  std::vector<std::vector<int>> perms;
  do perms.push_back(perm);
  while (std::next_permutation(perm.begin(), perm.end()));
  const std::size_t P = perms.size();
  std::size_t total = 1;
  for (int b = 0; b < n; ++b) total *= P;
  std::vector<double> count(static_cast<std::size_t>(n * (k - 1) + 1), 0.0);
  for (std::size_t code = 0; code < total; ++code) {
    std::vector<int> r(static_cast<std::size_t>(k), 0);
    std::size_t c = code;
    for (int b = 0; b < n; ++b, c /= P)
      for (int i = 0; i < k; ++i)
        r[static_cast<std::size_t>(i)] += perms[c % P][static_cast<std::size_t>(i)];
    const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
    count[static_cast<std::size_t>(*hi - *lo)] += 1;
  }
  std::vector<double> tail(count.size());
  double acc = 0;
  for (int d = static_cast<int>(count.size()) - 1; d >= 0; --d)
    tail[static_cast<std::size_t>(d)] =
        (acc += count[static_cast<std::size_t>(d)]) / static_cast<double>(total);
  return tail;
}

TEST(CriticalValue, ExactDistributionMatchesBruteForce) {
  for (const auto& [k, n] : {std::pair{3, 3}, std::pair{4, 2}, std::pair{3, 5}, std::pair{2, 6}}) {
    const std::vector<double> dp = exactRangeTail(k, n), bf = bruteTail(k, n);
    ASSERT_EQ(dp.size(), bf.size());
    for (std::size_t d = 0; d < dp.size(); ++d)
      EXPECT_NEAR(dp[d], bf[d], 1e-12) << k << "," << n << " d=" << d;
  }
}

TEST(CriticalValue, ThesisSizesAreExact) {
  const CriticalValue a = criticalValue(4, 7, 0.05);
  EXPECT_EQ(a.method, "exact");
  EXPECT_LE(a.achieved_alpha, 0.05);
  const std::vector<double> tail = exactRangeTail(4, 7);
  EXPECT_GT(tail[static_cast<std::size_t>(a.value) - 1], 0.05);  // the smallest such value
  const CriticalValue b = criticalValue(5, 6, 0.05);
  EXPECT_EQ(b.method, "exact");
  EXPECT_LE(b.achieved_alpha, 0.05);
  // Too large for the DP: the large-sample value.
  const CriticalValue c = criticalValue(10, 30, 0.05);
  EXPECT_EQ(c.method, "large-sample");
  EXPECT_NEAR(c.value, studentizedRangeQuantileInf(0.05, 10) * std::sqrt(30 * 10 * 11 / 12.0),
              1e-9);
}

TEST(StudentizedRange, MatchesPublishedTables) {
  // q_α(k, ∞) from standard tables (e.g. Harter 1960).
  EXPECT_NEAR(studentizedRangeQuantileInf(0.05, 2), 2.772, 2e-3);
  EXPECT_NEAR(studentizedRangeQuantileInf(0.05, 3), 3.314, 2e-3);
  EXPECT_NEAR(studentizedRangeQuantileInf(0.05, 4), 3.633, 2e-3);
  EXPECT_NEAR(studentizedRangeQuantileInf(0.05, 5), 3.858, 2e-3);
  EXPECT_NEAR(studentizedRangeQuantileInf(0.01, 3), 4.120, 2e-3);
  // k = 2: Q/√2 is |N(0,1)|, so P(Q ≤ q) = 2Φ(q/√2) − 1.
  EXPECT_NEAR(studentizedRangeCdfInf(2.0, 2), std::erf(2.0 / 2.0), 1e-9);
}

TEST(Subgroups, LettersForOverlappingGroups) {
  EXPECT_EQ(subgroupLetters({20, 18, 11, 9}, 5), (std::vector<std::string>{"A", "A", "B", "B"}));
  EXPECT_EQ(subgroupLetters({10, 8, 6}, 3), (std::vector<std::string>{"A", "AB", "B"}));
  EXPECT_EQ(subgroupLetters({6, 10, 8}, 100), (std::vector<std::string>{"A", "A", "A"}));
}

TEST(SignTest, ThesisAdpWA1VersusAfl) {
  // 13 wins, 3 losses: 2·(C(16,0) + C(16,1) + C(16,2) + C(16,3)) / 2¹⁶ = 2·697/65536.
  EXPECT_NEAR(signTestP(13, 3), 2.0 * 697 / 65536, 1e-12);
  EXPECT_DOUBLE_EQ(signTestP(5, 5), 1.0);
  EXPECT_DOUBLE_EQ(signTestP(0, 0), 1.0);
}

TEST(Volr, Formula) {
  EXPECT_NEAR(volr(2, 10, 1, 4), (4.0 - 2.0) / (10.0 - 1.0), 1e-12);
  EXPECT_LT(volr(50, 90, 3, 20), 0);  // experiments differ, repetitions agree
}

TEST(Repetitions, TBasedFormula) {
  // S = Δ: R = 10 since (t.975,9 + t.8,9)² = 9.89 ≤ 10 but (t.975,8 + t.8,8)² = 10.2 > 9.
  EXPECT_EQ(repetitionsNeeded(1, 1, 0.05, 0.2), 10);
  EXPECT_EQ(repetitionsNeeded(0, 1, 0.05, 0.2), 2);
  EXPECT_GT(repetitionsNeeded(2, 1, 0.05, 0.2), 30);
}

}  // namespace
}  // namespace gridfuse
