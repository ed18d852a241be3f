#include "gridfuse/eval/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace gridfuse {

namespace {

std::string num(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// Friedman test and subgroups for every (experiment, measure) case; tallies of top-subgroup
// memberships and rank sums per algorithm.
void caseTests(const Design& design, const EvaluationRuns& runs, Analysis& a) {
  const std::size_t K = design.algorithms.size();
  const int R = runs.repetitions;
  a.top_count.assign(K, 0);
  a.total_rank.assign(K, 0.0);
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    for (const std::string& m : design.measures) {
      std::vector<std::vector<double>> scores(static_cast<std::size_t>(R), std::vector<double>(K));
      for (int r = 0; r < R; ++r)
        for (std::size_t k = 0; k < K; ++k)
          scores[static_cast<std::size_t>(r)][k] = pickMeasure(runs.at(e, r).quality[k], m);
      CaseTest c{e, m, friedman(scores, lowerIsBetter(m)), {}};
      c.letters = subgroupLetters(c.friedman.rank_sums, a.critical.value);
      for (std::size_t k = 0; k < K; ++k) {
        if (c.letters[k].find('A') != std::string::npos) ++a.top_count[k];
        a.total_rank[k] += c.friedman.rank_sums[k];
      }
      a.tests.push_back(std::move(c));
    }
  }
}

// The two best (most often in the top subgroup; ties: larger total rank sum), compared
// repetition by repetition over every case.
SignTestResult signTest(const Design& design, const EvaluationRuns& runs, const Analysis& a) {
  const std::size_t K = design.algorithms.size();
  std::vector<std::size_t> order(K);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return a.top_count[x] != a.top_count[y] ? a.top_count[x] > a.top_count[y]
                                            : a.total_rank[x] > a.total_rank[y];
  });
  SignTestResult s;
  s.best = order[0];
  s.second = order[1];
  if (design.sign_test_pair.size() == 2) {
    const auto index = [&](const std::string& name) {
      return static_cast<std::size_t>(
          std::find(design.algorithms.begin(), design.algorithms.end(), name) -
          design.algorithms.begin());
    };
    s.best = index(design.sign_test_pair[0]);
    s.second = index(design.sign_test_pair[1]);
  }
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    for (const std::string& m : design.measures) {
      SignTestCase c{e, m, 0, 0};
      for (int r = 0; r < runs.repetitions; ++r) {
        const double x = pickMeasure(runs.at(e, r).quality[s.best], m);
        const double y = pickMeasure(runs.at(e, r).quality[s.second], m);
        if (x == y) continue;
        ++((x > y) != lowerIsBetter(m) ? c.best_better : c.second_better);
      }
      const long reps = runs.repetitions;
      s.repetition_wins += c.best_better;
      s.repetition_losses += c.second_better;
      s.repetition_ties += reps - c.best_better - c.second_better;
      ++(c.winner() > 0 ? s.wins : c.winner() < 0 ? s.losses : s.ties);
      s.cases.push_back(std::move(c));
    }
  }
  s.p_value = signTestP(s.wins, s.losses);
  s.repetition_p_value = signTestP(s.repetition_wins, s.repetition_losses);
  return s;
}

OverlapCheck overlap(const EvaluationRuns& runs) {
  auto pairMax = [&](const RunOutcome& a, const RunOutcome& b) {
    long best = 0;
    for (std::size_t s = 0; s < runs.sensors.size(); ++s) {
      long diff = 0;
      for (std::size_t c = 0; c < a.ls_bin[s].size(); ++c) diff += a.ls_bin[s][c] != b.ls_bin[s][c];
      best = std::max(best, diff);
    }
    return best;
  };
  const std::size_t E = runs.experiments.size();
  const int R = runs.repetitions;
  std::vector<long> between, within;
  if (runs.runs.empty() || runs.runs.front().ls_bin.empty()) return {};  // scores without maps
  for (std::size_t e1 = 0; e1 < E; ++e1) {
    for (std::size_t e2 = e1 + 1; e2 < E; ++e2)
      for (int r1 = 0; r1 < R; ++r1)
        for (int r2 = 0; r2 < R; ++r2) between.push_back(pairMax(runs.at(e1, r1), runs.at(e2, r2)));
    for (int r1 = 0; r1 < R; ++r1)
      for (int r2 = r1 + 1; r2 < R; ++r2)
        within.push_back(pairMax(runs.at(e1, r1), runs.at(e1, r2)));
  }
  auto minNonZero = [](const std::vector<long>& v) {
    long m = 0;
    for (const long x : v)
      if (x > 0 && (m == 0 || x < m)) m = x;
    return m;
  };
  auto maxOf = [](const std::vector<long>& v) {
    return v.empty() ? 0L : *std::max_element(v.begin(), v.end());
  };
  OverlapCheck o;
  o.available = !between.empty() && !within.empty();
  o.between_min = minNonZero(between);
  o.between_max = maxOf(between);
  o.within_min = minNonZero(within);
  o.within_max = maxOf(within);
  o.pairs_between = between.size();
  o.pairs_within = within.size();
  if (o.available) {
    o.volr = volr(static_cast<double>(o.between_min), static_cast<double>(o.between_max),
                  static_cast<double>(o.within_min), static_cast<double>(o.within_max));
  }
  return o;
}

std::vector<RepetitionsCheck> repetitionsChecks(const Design& design, const EvaluationRuns& runs) {
  const int R = runs.repetitions;
  std::vector<RepetitionsCheck> out;
  for (const std::string& m : design.measures) {
    double s_max = 0, mean_max = 0;
    for (std::size_t e = 0; e < runs.experiments.size(); ++e)
      for (std::size_t k = 0; k < design.algorithms.size(); ++k) {
        double mean = 0, sq = 0;
        for (int r = 0; r < R; ++r) mean += pickMeasure(runs.at(e, r).quality[k], m) / R;
        for (int r = 0; r < R; ++r)
          sq += std::pow(pickMeasure(runs.at(e, r).quality[k], m) - mean, 2);
        s_max = std::max(s_max, std::sqrt(sq / (R - 1)));
        mean_max = std::max(mean_max, mean);
      }
    const int need = repetitionsNeeded(s_max, design.delta * mean_max, design.alpha, design.beta);
    out.push_back({m, s_max, design.delta * mean_max, need, need >= 0 && need <= R});
  }
  return out;
}

// Every (experiment, repetition) of one measure as a block of a Friedman test.
PooledRanks pooledRanks(const Design& design, const EvaluationRuns& runs, const std::string& m) {
  const std::size_t K = design.algorithms.size();
  std::vector<std::vector<double>> scores;
  for (std::size_t e = 0; e < runs.experiments.size(); ++e)
    for (int r = 0; r < runs.repetitions; ++r) {
      std::vector<double> row(K);
      for (std::size_t k = 0; k < K; ++k) row[k] = pickMeasure(runs.at(e, r).quality[k], m);
      scores.push_back(std::move(row));
    }
  PooledRanks p;
  p.measure = m;
  p.friedman = friedman(scores, lowerIsBetter(m));
  const int n = p.friedman.blocks;
  p.critical = criticalValue(static_cast<int>(K), n, design.comparison_alpha);
  p.critical_difference = p.critical.value / n;
  // friedman()'s ranks give K to the best; the diagram's convention is 1 = best.
  for (const double r : p.friedman.rank_sums)
    p.mean_rank.push_back(static_cast<double>(K) + 1 - r / n);
  p.letters = subgroupLetters(p.friedman.rank_sums, p.critical.value);
  return p;
}

// Held-out designs: how far apart the sign-test pair is, case by case.
std::vector<EquivalenceCase> equivalence(const Design& design, const EvaluationRuns& runs,
                                         const SignTestResult& sign) {
  std::vector<EquivalenceCase> out;
  const std::size_t A = design.algorithms.size();
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    for (const std::string& m : design.measures) {
      EquivalenceCase c;
      c.experiment = e;
      c.measure = m;
      for (const auto& [name, margin] : design.equivalence_margins) {
        if (name != m) continue;
        std::vector<double> d;
        for (int r = 0; r < runs.repetitions; ++r) {
          const RunOutcome& o = runs.at(e, r);
          d.push_back(pickMeasure(o.quality[sign.best], m) -
                      pickMeasure(o.quality[sign.second], m));
        }
        if (std::all_of(d.begin(), d.end(), [](double x) { return std::isfinite(x); })) {
          c.has_tost = true;
          c.margin = margin;
          c.tost = tost(d, margin, design.alpha);
        }
      }
      const auto pm = std::find(kPerCellMeasures.begin(), kPerCellMeasures.end(), m);
      const RunOutcome& first = runs.at(e, 0);
      if (pm != kPerCellMeasures.end() && first.blocks.size() == A * kPerCellMeasures.size()) {
        const auto k = static_cast<std::size_t>(pm - kPerCellMeasures.begin());
        const auto& x = first.blocks[sign.best * kPerCellMeasures.size() + k];
        const auto& y = first.blocks[sign.second * kPerCellMeasures.size() + k];
        std::vector<BlockSum> pairs(x.size());
        for (std::size_t b = 0; b < x.size() && b < y.size(); ++b)
          pairs[b] = {x[b].cells, x[b].a, y[b].a};
        if (!pairs.empty()) {
          c.has_bootstrap = true;
          c.bootstrap =
              blockBootstrap(pairs, design.bootstrap_resamples, 1 - design.alpha, design.seed);
        }
      }
      if (c.has_tost || c.has_bootstrap) out.push_back(std::move(c));
    }
  }
  return out;
}

// What the evidence supports: the sign test's result, qualified by the design's own checks
// (enough repetitions for every measure, experiments distinct from repetitions).
std::string verdict(const Design& design, const EvaluationRuns& runs, const Analysis& a) {
  const auto& algs = design.algorithms;
  const SignTestResult& s = a.sign;
  std::ostringstream v;
  v << "Best: " << algs[s.best] << " (top subgroup in " << a.top_count[s.best] << " of "
    << runs.experiments.size() * design.measures.size() << " experiment × measure cases";
  if (!a.tied_with_best.empty()) {
    v << "; tied on that count with";
    for (const std::size_t k : a.tied_with_best) v << " " << algs[k];
    v << ", ordered by total rank sum";
  }
  v << "), then " << algs[s.second] << " (" << a.top_count[s.second] << "). Sign test "
    << algs[s.best] << " vs " << algs[s.second]
    << (design.sign_test_pair.empty() ? "" : " (the design's pair)") << " over the "
    << s.cases.size() << " experiment × measure cases: " << s.wins << " wins, " << s.losses
    << " losses, " << s.ties << " ties, two-sided p = " << num(s.p_value, 3) << ".";
  std::vector<std::string> short_of;
  int most = 0;
  for (const RepetitionsCheck& r : a.repetitions) {
    if (r.enough) continue;
    short_of.push_back(r.measure);
    most = std::max(most, r.needed);
  }
  const bool overlap = a.overlap.available && a.overlap.volr >= 0;
  const bool below = s.p_value <= design.alpha;
  if (!below) {
    v << " Not significant at α = " << num(design.alpha) << ".";
  } else if (short_of.empty() && !overlap) {
    v << " Significant at α = " << num(design.alpha)
      << ", with enough repetitions for every measure"
      << (a.overlap.available ? " and experiments distinct from repetitions (VOLR < 0)."
                              : "; the overlap check needs the maps and was not run.");
  } else {
    v << " p is below α = " << num(design.alpha)
      << ", but the design's own checks do not support a conclusion yet:";
    if (!short_of.empty()) {
      v << " the repetitions procedure asks for "
        << (most < 0 ? std::string("more") : "up to " + std::to_string(most)) << " repetitions ("
        << runs.repetitions << " run) for";
      for (const std::string& m : short_of) v << " " << m;
      v << (overlap ? ";" : ".");
    }
    if (overlap)
      v << " experiments overlap with repetitions (VOLR = " << num(a.overlap.volr, 3) << " ≥ 0).";
    v << " Treat the ranking as indicative.";
  }
  return v.str();
}

}  // namespace

double pickMeasure(const MapQuality& q, const std::string& m) {
  const double* v = measureField(q, m);
  return v != nullptr ? *v : MapQuality::kNone;
}

Analysis analyse(const Design& design, const EvaluationRuns& runs) {
  Analysis a;
  a.critical = criticalValue(static_cast<int>(design.algorithms.size()), runs.repetitions,
                             design.comparison_alpha);
  caseTests(design, runs, a);
  a.sign = signTest(design, runs, a);
  a.overlap = overlap(runs);
  a.repetitions = repetitionsChecks(design, runs);
  for (const std::string& m : design.measures) a.pooled.push_back(pooledRanks(design, runs, m));
  if (design.sign_test_pair.empty()) {
    for (std::size_t k = 0; k < design.algorithms.size(); ++k)
      if (k != a.sign.best && a.top_count[k] == a.top_count[a.sign.best])
        a.tied_with_best.push_back(k);
  }
  if (design.heldout) a.equivalence = equivalence(design, runs, a.sign);
  a.verdict = verdict(design, runs, a);
  return a;
}

}  // namespace gridfuse
