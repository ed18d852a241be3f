#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gridfuse/eval/design.hpp"
#include "gridfuse/eval/runner.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/stats/stats.hpp"

namespace gridfuse {

/// The Friedman test and homogeneous subgroups of one (experiment, measure) case.
struct CaseTest {
  std::size_t experiment = 0;  ///< index into `EvaluationRuns::experiments`
  std::string measure;
  FriedmanResult friedman;
  std::vector<std::string> letters;  ///< per algorithm, "A" = the best group
};

/// One (experiment, measure) case of the sign test: in how many repetitions each of the two
/// best algorithms did better; the one with more wins the case, equal counts tie it.
struct SignTestCase {
  std::size_t experiment = 0;  ///< index into `EvaluationRuns::experiments`
  std::string measure;
  long best_better = 0, second_better = 0;
  [[nodiscard]] int winner() const {  ///< +1 best, −1 second, 0 tie
    return best_better > second_better ? 1 : best_better < second_better ? -1 : 0;
  }
};

/// The sign test between the two best algorithms. Its unit, as in the thesis, is the
/// (experiment, measure) case: wins and losses count cases, ties are dropped. The count over single
/// repetitions is kept too, labelled as such, for comparison.
struct SignTestResult {
  std::size_t best = 0, second = 0;     ///< indices into `Design::algorithms`
  long wins = 0, losses = 0, ties = 0;  ///< cases
  double p_value = 1;                   ///< exact two-sided, over cases
  std::vector<SignTestCase> cases;
  long repetition_wins = 0, repetition_losses = 0, repetition_ties = 0;
  double repetition_p_value = 1;
};

/// Are experiments different and repetitions similar? (differing cells of the logical sensors'
/// global maps, per pair of runs, maximum over sensors).
struct OverlapCheck {
  bool available = false;  ///< needs at least two experiments
  long between_min = 0, between_max = 0, within_min = 0, within_max = 0;
  std::size_t pairs_between = 0, pairs_within = 0;
  double volr = 0;
};

/// Repetitions the procedure asks for, for one measure.
struct RepetitionsCheck {
  std::string measure;
  double max_sd = 0, delta = 0;
  int needed = 0;
  bool enough = false;
};

/// One measure's ranks over every (experiment, repetition) block pooled: what the
/// critical-difference diagram draws (Demšar 2006, with this framework's critical value).
struct PooledRanks {
  std::string measure;
  FriedmanResult friedman;           ///< over experiments × repetitions blocks
  CriticalValue critical;            ///< on rank sums over those blocks
  std::vector<double> mean_rank;     ///< per algorithm, 1 = best, K = worst
  double critical_difference = 0;    ///< `critical.value` in mean-rank units
  std::vector<std::string> letters;  ///< homogeneous subgroups, "A" = the best group
};

/// The sign-test pair compared in one (experiment, measure) case of a held-out design: TOST
/// equivalence over the repetitions (when the measure has a margin) and the paired block
/// bootstrap of the first repetition's maps (per-cell measures).
struct EquivalenceCase {
  std::size_t experiment = 0;  ///< index into `EvaluationRuns::experiments`
  std::string measure;
  bool has_tost = false, has_bootstrap = false;
  double margin = 0;
  TostResult tost;            ///< differences best − second, paired by repetition
  BootstrapResult bootstrap;  ///< mean(best) − mean(second) over the scored cells
};

/// Everything the statistics say about one evaluation: plain data for stats.json and the report.
struct Analysis {
  CriticalValue critical;
  std::vector<CaseTest> tests;  ///< experiment-major, then the design's measure order
  std::vector<int> top_count;   ///< per algorithm: cases in which it is in subgroup A
  std::vector<double> total_rank;
  SignTestResult sign;
  OverlapCheck overlap;
  std::vector<RepetitionsCheck> repetitions;  ///< per measure
  std::vector<PooledRanks> pooled;            ///< per measure
  std::vector<EquivalenceCase> equivalence;   ///< held-out designs: experiment-major
  /// Algorithms tied with the best on top-subgroup count (ordered by total rank sum instead).
  std::vector<std::size_t> tied_with_best;
  std::string verdict;

  [[nodiscard]] const CaseTest& test(std::size_t experiment, std::size_t measure,
                                     std::size_t measures) const {
    return tests[experiment * measures + measure];
  }
};

/// One map-quality measure by name (OO, EE, OE or EO).
[[nodiscard]] GRIDFUSE_API double pickMeasure(const MapQuality& q, const std::string& measure);

/// Friedman tests and multiple comparisons per experiment and measure, the sign test between the
/// two best algorithms, the overlap check and the repetitions check, and a verdict.
GRIDFUSE_API Analysis analyse(const Design& design, const EvaluationRuns& runs);

}  // namespace gridfuse
