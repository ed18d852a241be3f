#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Friedman test (algorithms.md §9.4 (1)): rows = blocks (repetitions), columns = treatments
/// (algorithms).
struct FriedmanResult {
  double statistic = 0;           ///< tie-corrected χ² statistic
  double p_value = 1;             ///< from χ²(k − 1)
  std::vector<double> rank_sums;  ///< per treatment (higher = better)
  int blocks = 0, treatments = 0;
};

/// Ranks within each block with mid-ranks for ties; the larger value gets the larger rank unless
/// `lower_is_better`. @throws DataError for fewer than 2 treatments or 1 block, or ragged rows.
GRIDFUSE_API FriedmanResult friedman(const std::vector<std::vector<double>>& scores,
                                     bool lower_is_better);

/// Critical rank-sum difference r_α for k treatments and n blocks (algorithms.md §9.4 (2)).
struct CriticalValue {
  double value = 0;           ///< two treatments differ if |R_u − R_v| ≥ value
  double achieved_alpha = 0;  ///< P(max |R_u − R_v| ≥ value) under H0 (exact) or α (large sample)
  std::string method;         ///< "exact" or "large-sample"
};

/// Exact from the permutation distribution of max_{u,v} |R_u − R_v| (dynamic programming over
/// blocks) when the state space is small enough, otherwise q_α(k, ∞)·√(n k (k+1) / 12).
GRIDFUSE_API CriticalValue criticalValue(int k, int n, double alpha, bool allow_exact = true);

/// Exact P(max_{u,v} |R_u − R_v| ≥ d) for d = 0 … n(k−1), by DP over blocks; empty if infeasible.
GRIDFUSE_API std::vector<double> exactRangeTail(int k, int n);

/// Studentized range distribution with infinitely many degrees of freedom:
/// P(Q ≤ q) = k ∫ φ(z) [Φ(z) − Φ(z − q)]^{k−1} dz, by Gauss–Legendre quadrature.
GRIDFUSE_API double studentizedRangeCdfInf(double q, int k);
/// Upper-α quantile q_α(k, ∞) by bisection on the CDF.
GRIDFUSE_API double studentizedRangeQuantileInf(double alpha, int k);

/// Homogeneous subgroups (Hollander & Wolfe): treatments sorted by rank sum (best first); every
/// maximal run whose rank-sum range is below `critical` is one group. Returns, per treatment
/// (input order), its letters ("A", "AB", …).
GRIDFUSE_API std::vector<std::string> subgroupLetters(const std::vector<double>& rank_sums,
                                                      double critical);

/// Exact two-sided sign test: p = min(1, 2·P(X ≤ min(w, l))), X ~ Bin(w + l, ½). Ties are dropped
/// by the caller.
GRIDFUSE_API double signTestP(long wins, long losses);

/// Volume of overlap region (algorithms.md §9.2).
GRIDFUSE_API double volr(double exp_min, double exp_max, double rep_min, double rep_max);

/// Repetitions needed (algorithms.md §9.3): smallest R ≥ 2 with R ≥ ((t_{1−α/2,R−1} +
/// t_{1−β,R−1})·S/Δ)².
GRIDFUSE_API int repetitionsNeeded(double sd, double delta, double alpha, double beta);

/// Two one-sided tests of equivalence on paired differences (Schuirmann 1987): are the means of
/// two treatments within ±`margin` of each other? H0: |μ_d| ≥ margin, rejected when both
/// one-sided t tests (n − 1 degrees of freedom) reject at `alpha`.
struct TostResult {
  std::size_t n = 0;
  double mean = 0, sd = 0;          ///< of the differences
  double t_lower = 0, t_upper = 0;  ///< (mean + margin) / se and (mean − margin) / se
  double p_lower = 1, p_upper = 1;  ///< P(T ≥ t_lower), P(T ≤ t_upper)
  double p_value = 1;               ///< the larger of the two
  double ci_low = 0, ci_high = 0;   ///< the (1 − 2α) confidence interval of the mean difference
  bool equivalent = false;          ///< p_value < alpha
};
/// @throws Error with fewer than 2 differences, a non-finite one or a margin that is not positive.
GRIDFUSE_API TostResult tost(const std::vector<double>& differences, double margin, double alpha);

/// One block of cells in a paired spatial bootstrap: how many cells it holds and the sums of the
/// two maps' per-cell values over them.
struct BlockSum {
  double cells = 0, a = 0, b = 0;
};

/// The blocks of `block` × `block` cells that hold any of the cells (row, col) with per-cell
/// values a and b, in row-major block order.
GRIDFUSE_API std::vector<BlockSum> blockSums(const std::vector<int>& rows,
                                             const std::vector<int>& cols,
                                             const std::vector<double>& a,
                                             const std::vector<double>& b, int block);

/// Percentile confidence interval of mean(a) − mean(b) from a paired block bootstrap: blocks are
/// drawn with replacement (as many as there are), both maps keep the same draw.
struct BootstrapResult {
  double estimate = 0;  ///< on the data as they are
  double ci_low = 0, ci_high = 0;
  double confidence = 0.95;
  int resamples = 0;
  std::size_t blocks = 0;
};
/// @throws Error without blocks, or with fewer than 10 resamples.
GRIDFUSE_API BootstrapResult blockBootstrap(const std::vector<BlockSum>& blocks, int resamples,
                                            double confidence, std::uint64_t seed);

}  // namespace gridfuse
