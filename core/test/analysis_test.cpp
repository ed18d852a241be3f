// The evaluation's statistics on the thesis's own raw data (docs/data/thesis-raw): the same code
// that analyses GridFuse's runs must reproduce the thesis's published tests.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "gridfuse/eval/analysis.hpp"
#include "gridfuse/eval/outputs.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigs = GRIDFUSE_CONFIG_DIR;
const fs::path kRaw = fs::path(GRIDFUSE_CONFIG_DIR) / ".." / "docs" / "data" / "thesis-raw";

// A copy of a shipped design in a temporary folder without its line containing `drop` (`add`
// in its place), and the base session by absolute path.
fs::path designWithout(const std::string& name, const std::string& drop,
                       const std::string& add = "") {
  std::ifstream in(kConfigs / "experiments" / (name + ".yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string base = "base_session: ../thesis_lab.yaml";
  text.replace(text.find(base), base.size(),
               "base_session: " + (kConfigs / "thesis_lab.yaml").string());
  const std::size_t at = text.find(drop);
  if (at != std::string::npos) {
    const std::size_t start = text.rfind('\n', at) + 1;
    text.erase(start, text.find('\n', at) + 1 - start);
    text.insert(start, add);
  }
  fs::path out = fs::temp_directory_path() /
                 ("gridfuse_analysis_" + std::to_string(::getpid()) + "_" + name + ".yaml");
  std::ofstream(out) << text;
  return out;
}

TEST(ThesisRawData, ExtendedFrameworkSignTestIsTable20) {
  const Design d = loadDesign(kConfigs / "experiments" / "extended_framework.yaml");
  const Analysis a = analyse(d, readEvaluationMeasures(d, kRaw / "extended_framework.csv"));
  // Multiple comparisons at the thesis's α ≈ 0.02: k = 4, n = 7 → 14.
  EXPECT_EQ(a.critical.value, 14);
  EXPECT_EQ(a.critical.method, "exact");
  EXPECT_NEAR(a.critical.achieved_alpha, 0.019, 0.001);
  // MOST and AFL are the two best; per (experiment, measure) case: AFL 12, MOST 4, 12 ties.
  const std::string best = d.algorithms[a.sign.best], second = d.algorithms[a.sign.second];
  EXPECT_EQ((std::set<std::string>{best, second}), (std::set<std::string>{"MOST", "AFL"}));
  const long afl = best == "AFL" ? a.sign.wins : a.sign.losses;
  const long most = best == "AFL" ? a.sign.losses : a.sign.wins;
  EXPECT_EQ(afl, 12);
  EXPECT_EQ(most, 4);
  EXPECT_EQ(a.sign.ties, 12);
  EXPECT_EQ(a.sign.cases.size(), 28u);
  EXPECT_NEAR(a.sign.p_value, 0.0768, 5e-5);
  // The thesis's table: experiments 1, 4, 6 tied on every measure; 2, 3 and 7 AFL on every
  // measure; 5 MOST on every measure.
  for (const SignTestCase& c : a.sign.cases) {
    const std::string& e =
        readEvaluationMeasures(d, kRaw / "extended_framework.csv").experiments[c.experiment]->name;
    const int afl_wins = best == "AFL" ? c.winner() : -c.winner();
    if (e == "1" || e == "4" || e == "6") EXPECT_EQ(afl_wins, 0) << e << " " << c.measure;
    if (e == "2" || e == "3" || e == "7") EXPECT_EQ(afl_wins, 1) << e << " " << c.measure;
    if (e == "5") EXPECT_EQ(afl_wins, -1) << e << " " << c.measure;
  }
}

TEST(ThesisRawData, AdpWaSetSignTestIsTable31AndSubgroupsAreAppendixXIV) {
  // The shipped design names the thesis's pair, AdpWA1 and AFL.
  const Design d = loadDesign(kConfigs / "experiments" / "adpwa.yaml");
  const EvaluationRuns runs = readEvaluationMeasures(d, kRaw / "adpwa.csv");
  const Analysis a = analyse(d, runs);
  EXPECT_EQ(a.critical.value, 15);  // k = 5, n = 6 at α ≈ 0.049
  EXPECT_NEAR(a.critical.achieved_alpha, 0.049, 0.001);
  EXPECT_EQ(a.sign.wins, 13);
  EXPECT_EQ(a.sign.losses, 3);
  EXPECT_EQ(a.sign.ties, 0);
  EXPECT_NEAR(a.sign.p_value, 0.0213, 5e-5);
  // Appendix XIV, experiment 1, OO: AdpWA4 29 A, AdpWA2 23 AB, AdpWA1 20 ABC, AFL 12 BC,
  // AdpWA3 6 C (design order AdpWA1..4, AFL).
  const CaseTest& oo1 = a.test(0, 0, d.measures.size());
  EXPECT_EQ(oo1.friedman.rank_sums, (std::vector<double>{20, 23, 6, 29, 12}));
  EXPECT_EQ(oo1.letters, (std::vector<std::string>{"ABC", "AB", "C", "A", "BC"}));
  // Without a named pair the rule picks the two most often in the top subgroup: AdpWA1 (16 of
  // 16) and AdpWA3 (10), not the thesis's AdpWA1 and AFL (9).
  const fs::path file = designWithout("adpwa", "sign_test_pair");
  const Design plain = loadDesign(file);
  fs::remove(file);
  const Analysis b = analyse(plain, readEvaluationMeasures(plain, kRaw / "adpwa.csv"));
  EXPECT_EQ(b.top_count, (std::vector<int>{16, 6, 10, 7, 9}));
  EXPECT_EQ(plain.algorithms[b.sign.second], "AdpWA3");
}

TEST(ExperimentSession, LeavesOutTheBaseSessionsSinks) {
  Design d = loadDesign(kConfigs / "experiments" / "adpwa.yaml");
  SinkConfig live;
  live.inst.name = "live";
  live.inst.plugin = "foxglove";
  d.base.sinks.push_back(live);
  EXPECT_TRUE(experimentSession(d, d.experiments.front(), 0).sinks.empty());
}

TEST(Verdict, FollowsTheDesignsOwnChecks) {
  // The thesis's AdpWA runs: p = 0.0213 with enough repetitions for every measure.
  const Design d = loadDesign(kConfigs / "experiments" / "adpwa.yaml");
  const Analysis a = analyse(d, readEvaluationMeasures(d, kRaw / "adpwa.csv"));
  EXPECT_NE(a.verdict.find("Significant at α = 0.05, with enough repetitions"), std::string::npos)
      << a.verdict;
  // The same p with a detectable difference ten times smaller: the procedure asks for more
  // repetitions than were run, so the verdict must not call it significant.
  const fs::path file = designWithout("adpwa", "delta: 0.2", "  delta: 0.02\n");
  const Design strict = loadDesign(file);
  fs::remove(file);
  const Analysis b = analyse(strict, readEvaluationMeasures(strict, kRaw / "adpwa.csv"));
  EXPECT_NEAR(b.sign.p_value, 0.0213, 5e-5);
  EXPECT_EQ(b.verdict.find("Significant"), std::string::npos) << b.verdict;
  EXPECT_NE(b.verdict.find("do not support a conclusion"), std::string::npos) << b.verdict;
  EXPECT_NE(b.verdict.find("repetitions (6 run) for OO"), std::string::npos) << b.verdict;
}

TEST(PooledRanks, MeanRanksOverEveryBlock) {
  const Design d = loadDesign(kConfigs / "experiments" / "adpwa.yaml");
  const Analysis a = analyse(d, readEvaluationMeasures(d, kRaw / "adpwa.csv"));
  ASSERT_EQ(a.pooled.size(), d.measures.size());
  for (const PooledRanks& p : a.pooled) {
    EXPECT_EQ(p.friedman.blocks, 4 * 6);
    double sum = 0;
    for (const double r : p.mean_rank) sum += r;
    EXPECT_NEAR(sum, 5 * 6 / 2.0, 1e-9) << "mean ranks of 5 algorithms sum to 15";
    EXPECT_DOUBLE_EQ(p.critical_difference, p.critical.value / 24);
  }
  // OO: AdpWA1 best in the thesis's runs (rank 1.479 = 5 + 1 − its rank sum / 24).
  EXPECT_NEAR(a.pooled[0].mean_rank[0], 1.479, 5e-4);
  EXPECT_EQ(a.pooled[0].letters[0].front(), 'A');
}

TEST(Verdict, NamesATieOnTopSubgroupCounts) {
  // The extended design's thesis runs on OO and EE: AFL and MOST are both in the top subgroup
  // of 13 of the 14 cases; AFL's larger total rank sum breaks the tie, and the verdict says so.
  const fs::path file = designWithout("extended_framework", "measures:", "  measures: [OO, EE]\n");
  const Design d = loadDesign(file);
  fs::remove(file);
  const Analysis a = analyse(d, readEvaluationMeasures(d, kRaw / "extended_framework.csv"));
  const auto& algs = d.algorithms;
  ASSERT_EQ(a.tied_with_best.size(), 1u);
  EXPECT_EQ(algs[a.sign.best], "AFL");
  EXPECT_EQ(algs[a.tied_with_best[0]], "MOST");
  for (const std::size_t k : a.tied_with_best) {
    EXPECT_EQ(a.top_count[k], a.top_count[a.sign.best]);
    EXPECT_NE(a.verdict.find("tied on that count with"), std::string::npos) << a.verdict;
    EXPECT_NE(a.verdict.find(algs[k]), std::string::npos);
  }
}

}  // namespace
}  // namespace gridfuse
