#include "gridfuse/stats/stats.hpp"

#include <algorithm>
#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "gridfuse/error.hpp"

namespace gridfuse {

FriedmanResult friedman(const std::vector<std::vector<double>>& scores, bool lower_is_better) {
  FriedmanResult r;
  r.blocks = static_cast<int>(scores.size());
  if (r.blocks < 1) throw DataError("Friedman test needs at least one block (row of scores)");
  r.treatments = static_cast<int>(scores.front().size());
  const int k = r.treatments, n = r.blocks;
  if (k < 2) throw DataError("Friedman test needs at least two treatments");
  r.rank_sums.assign(static_cast<std::size_t>(k), 0.0);
  double tie_sum = 0;  // Σ (t³ − t) over tie groups
  for (const auto& row : scores) {
    if (static_cast<int>(row.size()) != k)
      throw DataError("Friedman test: every block needs one score per treatment");
    const std::size_t kk = row.size();
    std::vector<std::size_t> order(kk);
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto better = [&](std::size_t a, std::size_t b) {
      return lower_is_better ? row[a] > row[b] : row[a] < row[b];
    };
    std::sort(order.begin(), order.end(), better);  // worst first → rank 1
    for (std::size_t i = 0; i < kk;) {
      std::size_t j = i;
      while (j + 1 < kk && row[order[j + 1]] == row[order[i]]) ++j;
      const double mid = static_cast<double>(i + j) / 2.0 + 1.0;  // mid-rank of positions i..j
      for (std::size_t m = i; m <= j; ++m) r.rank_sums[order[m]] += mid;
      const auto t = static_cast<double>(j - i + 1);
      tie_sum += t * t * t - t;
      i = j + 1;
    }
  }
  double sq = 0;
  for (const double R : r.rank_sums) sq += R * R;
  const double s = 12.0 / (n * k * (k + 1.0)) * sq - 3.0 * n * (k + 1.0);
  const double correction = 1.0 - tie_sum / (n * (static_cast<double>(k) * k * k - k));
  if (correction <= 0) {  // every block entirely tied: no evidence at all
    r.statistic = 0;
    r.p_value = 1;
    return r;
  }
  r.statistic = std::max(0.0, s / correction);
  const boost::math::chi_squared chi(k - 1.0);
  r.p_value = boost::math::cdf(boost::math::complement(chi, r.statistic));
  return r;
}

std::vector<double> exactRangeTail(int k, int n) {
  if (k < 2 || n < 1) return {};
  // State: rank sums of treatments 1..k−1 (the last follows from the total). Each in [n, n·k].
  const int span = n * (k - 1) + 1;
  double states = 1;
  for (int i = 0; i < k - 1; ++i) states *= span;
  std::vector<int> perm(static_cast<std::size_t>(k));
  std::iota(perm.begin(), perm.end(), 1);
  double fact = 1;
  for (int i = 2; i <= k; ++i) fact *= i;
  if (states > 4e6 || states * fact * n > 3e9) return {};
  const auto S = static_cast<std::size_t>(states);
  std::vector<std::vector<int>> perms;
  do {
    perms.push_back(perm);
  } while (std::next_permutation(perm.begin(), perm.end()));
  // Offsets: index = Σ (R_i − b) · span^i, where b = blocks so far (the minimum rank sum).
  std::vector<std::size_t> stride(static_cast<std::size_t>(k - 1));
  std::size_t st = 1;
  for (int i = 0; i < k - 1; ++i) {
    stride[static_cast<std::size_t>(i)] = st;
    st *= static_cast<std::size_t>(span);
  }
  std::vector<long> delta(perms.size());  // index shift of each permutation (ranks − 1)
  for (std::size_t p = 0; p < perms.size(); ++p) {
    long d = 0;
    for (int i = 0; i < k - 1; ++i)
      d += (perms[p][static_cast<std::size_t>(i)] - 1) *
           static_cast<long>(stride[static_cast<std::size_t>(i)]);
    delta[p] = d;
  }
  std::vector<double> cur(S, 0.0), next(S, 0.0);
  cur[0] = 1.0;  // zero blocks, offsets 0
  for (int b = 0; b < n; ++b) {
    std::fill(next.begin(), next.end(), 0.0);
    for (std::size_t s = 0; s < S; ++s) {
      const double w = cur[s];
      if (w == 0) continue;
      for (std::size_t p = 0; p < perms.size(); ++p)
        next[s + static_cast<std::size_t>(delta[p])] += w / fact;
    }
    std::swap(cur, next);
  }
  // Distribution of the range max R − min R over final states.
  const int max_d = n * (k - 1);
  std::vector<double> pmf(static_cast<std::size_t>(max_d) + 1, 0.0);
  const long total = static_cast<long>(n) * k * (k + 1) / 2;
  std::vector<int> r(static_cast<std::size_t>(k));
  for (std::size_t s = 0; s < S; ++s) {
    if (cur[s] == 0) continue;
    std::size_t rest = s;
    long sum = 0;
    for (int i = 0; i < k - 1; ++i) {
      r[static_cast<std::size_t>(i)] = static_cast<int>(rest % static_cast<std::size_t>(span)) + n;
      rest /= static_cast<std::size_t>(span);
      sum += r[static_cast<std::size_t>(i)];
    }
    r[static_cast<std::size_t>(k - 1)] = static_cast<int>(total - sum);
    const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
    pmf[static_cast<std::size_t>(*hi - *lo)] += cur[s];
  }
  std::vector<double> tail(pmf.size(), 0.0);
  double acc = 0;
  for (int d = max_d; d >= 0; --d) {
    acc += pmf[static_cast<std::size_t>(d)];
    tail[static_cast<std::size_t>(d)] = std::min(1.0, acc);
  }
  return tail;
}

namespace {

double phi(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); }
double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

double studentizedRangeCdfInf(double q, int k) {
  if (q <= 0) return 0;
  // Composite Gauss–Legendre (5 points) on [−9, 9]: the integrand is smooth and negligible outside.
  static constexpr std::array<double, 5> x{-0.9061798459386640, -0.5384693101056831, 0.0,
                                           0.5384693101056831, 0.9061798459386640};
  static constexpr std::array<double, 5> w{0.2369268850561891, 0.4786286704993665,
                                           0.5688888888888889, 0.4786286704993665,
                                           0.2369268850561891};
  const int panels = 360;
  const double a = -9, b = 9, h = (b - a) / panels;
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (std::size_t i = 0; i < 5; ++i) {
      const double z = mid + 0.5 * h * x[i];
      sum += w[i] * 0.5 * h * phi(z) * std::pow(Phi(z) - Phi(z - q), k - 1);
    }
  }
  return std::min(1.0, k * sum);
}

double studentizedRangeQuantileInf(double alpha, int k) {
  double lo = 0, hi = 20;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (1 - studentizedRangeCdfInf(mid, k) > alpha) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

CriticalValue criticalValue(int k, int n, double alpha, bool allow_exact) {
  if (k < 2 || n < 1) throw DataError("critical value needs k >= 2 and n >= 1");
  if (!(alpha > 0 && alpha < 1)) throw DataError("alpha must be within (0, 1)");
  if (allow_exact) {
    const std::vector<double> tail = exactRangeTail(k, n);
    if (!tail.empty()) {
      for (std::size_t d = 0; d < tail.size(); ++d) {
        if (tail[d] <= alpha + 1e-12) return {static_cast<double>(d), tail[d], "exact"};
      }
      // Even the largest possible difference is more likely than α: no pair can be declared
      // different.
      return {static_cast<double>(tail.size()), 0.0, "exact"};
    }
  }
  const double q = studentizedRangeQuantileInf(alpha, k);
  const double kd = k;
  return {q * std::sqrt(n * kd * (kd + 1) / 12.0), alpha, "large-sample"};
}

std::vector<std::string> subgroupLetters(const std::vector<double>& rank_sums, double critical) {
  const std::size_t k = rank_sums.size();
  std::vector<std::size_t> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rank_sums[a] > rank_sums[b]; });
  std::vector<std::string> letters(k);
  std::size_t last_end = 0;  // end (exclusive) of the previous group, to keep groups maximal
  char letter = 'A';
  for (std::size_t i = 0; i < k; ++i) {
    std::size_t j = i;
    while (j + 1 < k && rank_sums[order[i]] - rank_sums[order[j + 1]] < critical) ++j;
    if (j + 1 > last_end) {  // not contained in the previous group
      for (std::size_t m = i; m <= j; ++m) letters[order[m]].push_back(letter);
      ++letter;
      last_end = j + 1;
    }
  }
  return letters;
}

double signTestP(long wins, long losses) {
  if (wins < 0 || losses < 0) throw DataError("sign test needs non-negative counts");
  // Doubles, so that the sum of two huge counts cannot overflow.
  const double m = static_cast<double>(std::min(wins, losses));
  const double n = static_cast<double>(wins) + static_cast<double>(losses);
  if (n == 0) return 1.0;
  double tail = 0;  // P(X <= m) for X ~ Bin(n, 1/2)
  if (m <= 100000) {
    // Term by term in log space (the values every evaluation prints).
    for (double i = 0; i <= m; ++i) {
      tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                       n * std::log(2.0));
    }
  } else if (n < 1e15) {
    tail = boost::math::ibeta(n - m, m + 1, 0.5);  // the same tail without a loop over m
  } else {
    // Beyond, counts are not exact in doubles: the normal approximation (continuity-corrected)
    // is as good as the data.
    tail = 0.5 * std::erfc(-(m + 0.5 - n / 2) / std::sqrt(n / 2));
  }
  return std::min(1.0, 2 * tail);
}

double volr(double exp_min, double exp_max, double rep_min, double rep_max) {
  for (const double v : {exp_min, exp_max, rep_min, rep_max}) {
    if (!std::isfinite(v)) throw DataError("VOLR needs finite differences");
  }
  const double den = std::max(exp_max, rep_max) - std::min(exp_min, rep_min);
  if (den == 0) return 0;
  return (std::min(exp_max, rep_max) - std::max(exp_min, rep_min)) / den;
}

int repetitionsNeeded(double sd, double delta, double alpha, double beta) {
  if (sd <= 0) return 2;
  if (delta <= 0) return -1;  // undefined: no detectable difference configured
  for (int r = 2; r < 100000; ++r) {
    const boost::math::students_t t(r - 1.0);
    const double need = std::pow(
        (boost::math::quantile(t, 1 - alpha / 2) + boost::math::quantile(t, 1 - beta)) * sd / delta,
        2);
    if (r >= need) return r;
  }
  return 100000;
}

TostResult tost(const std::vector<double>& d, double margin, double alpha) {
  if (d.size() < 2) throw Error("TOST needs at least 2 paired differences");
  if (!(margin > 0) || !std::isfinite(margin)) throw Error("TOST needs a positive margin");
  if (!(alpha > 0 && alpha < 0.5)) throw Error("TOST needs alpha within (0, 0.5)");
  TostResult r;
  r.n = d.size();
  const auto n = static_cast<double>(r.n);
  for (const double x : d) {
    if (!std::isfinite(x)) throw Error("TOST: a difference is not a finite number");
    r.mean += x / n;
  }
  double ss = 0;
  for (const double x : d) ss += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(ss / (n - 1));
  const double se = r.sd / std::sqrt(n);
  const boost::math::students_t t(n - 1);
  if (se > 0) {
    r.t_lower = (r.mean + margin) / se;
    r.t_upper = (r.mean - margin) / se;
    r.p_lower = boost::math::cdf(boost::math::complement(t, r.t_lower));
    r.p_upper = boost::math::cdf(t, r.t_upper);
    const double q = boost::math::quantile(t, 1 - alpha);
    r.ci_low = r.mean - q * se;
    r.ci_high = r.mean + q * se;
  } else {  // every difference equal: certain on which side of each margin the mean lies
    const double inf = std::numeric_limits<double>::infinity();
    r.t_lower = r.mean + margin > 0 ? inf : -inf;
    r.t_upper = r.mean - margin < 0 ? -inf : inf;
    r.p_lower = r.mean + margin > 0 ? 0.0 : 1.0;
    r.p_upper = r.mean - margin < 0 ? 0.0 : 1.0;
    r.ci_low = r.ci_high = r.mean;
  }
  r.p_value = std::max(r.p_lower, r.p_upper);
  r.equivalent = r.p_value < alpha;
  return r;
}

std::vector<BlockSum> blockSums(const std::vector<int>& rows, const std::vector<int>& cols,
                                const std::vector<double>& a, const std::vector<double>& b,
                                int block) {
  if (rows.size() != cols.size() || rows.size() != a.size() || rows.size() != b.size())
    throw Error("blockSums: rows, columns and values differ in length");
  if (block < 1) throw Error("blockSums: the block size must be at least 1 cell");
  std::map<std::pair<int, int>, BlockSum> by;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto floorDiv = [block](int v) { return v >= 0 ? v / block : -((-v - 1) / block) - 1; };
    BlockSum& s = by[{floorDiv(rows[k]), floorDiv(cols[k])}];
    s.cells += 1;
    s.a += a[k];
    s.b += b[k];
  }
  std::vector<BlockSum> out;
  out.reserve(by.size());
  for (const auto& [key, s] : by) out.push_back(s);
  return out;
}

BootstrapResult blockBootstrap(const std::vector<BlockSum>& blocks, int resamples,
                               double confidence, std::uint64_t seed) {
  if (blocks.empty()) throw Error("bootstrap: no cells to resample");
  if (resamples < 10) throw Error("bootstrap: at least 10 resamples are needed");
  if (!(confidence > 0 && confidence < 1)) throw Error("bootstrap: confidence within (0, 1)");
  const auto diff = [](double n, double a, double b) { return n > 0 ? (a - b) / n : 0.0; };
  BootstrapResult r;
  r.resamples = resamples;
  r.confidence = confidence;
  r.blocks = blocks.size();
  double n = 0, a = 0, b = 0;
  for (const BlockSum& s : blocks) {
    n += s.cells;
    a += s.a;
    b += s.b;
  }
  r.estimate = diff(n, a, b);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, blocks.size() - 1);
  std::vector<double> stats(static_cast<std::size_t>(resamples));
  for (double& v : stats) {
    n = a = b = 0;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const BlockSum& s = blocks[pick(rng)];
      n += s.cells;
      a += s.a;
      b += s.b;
    }
    v = diff(n, a, b);
  }
  std::sort(stats.begin(), stats.end());
  // Percentiles by linear interpolation between order statistics (type 7).
  const auto quantile = [&](double q) {
    const double h = q * static_cast<double>(stats.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, stats.size() - 1);
    return stats[lo] + (h - static_cast<double>(lo)) * (stats[hi] - stats[lo]);
  };
  r.ci_low = quantile((1 - confidence) / 2);
  r.ci_high = quantile(1 - (1 - confidence) / 2);
  return r;
}

}  // namespace gridfuse
