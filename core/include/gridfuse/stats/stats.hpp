#pragma once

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

}  // namespace gridfuse
