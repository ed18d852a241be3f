#include "adpwa.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>
#include <optional>
#include <type_traits>
#include <utility>

namespace gridfuse::plugins {

PluginInfo adpwaInfo() {
  return {
      .name = "adpwa",
      .version = "1.0.0",
      .summary =
          "adaptive weighted average (Kapach): per-sensor weights from online performance measures",
      .params = {{.name = "initial_weights",
                  .type = ParamType::kTable,
                  .description = "initial weight per logical sensor: {NAME: 0..1} (every sensor "
                                 "required)"},
                 {.name = "performance_measure",
                  .type = ParamType::kChoice,
                  .default_value = "type1",
                  .choices = {"type1", "type2", "agreement"},
                  .description = "weight source: Type I UM, normalised Type II, or GridFuse's "
                                 "agreement measure"},
                 {.name = "enhancement",
                  .type = ParamType::kBool,
                  .default_value = "false",
                  .description = "apply the 8-neighbour map enhancement to every local grid first"},
                 {.name = "keep",
                  .type = ParamType::kChoice,
                  .default_value = "weighted_at_least_average",
                  .choices = {"weighted_at_least_average", "average_above_weighted"},
                  .description = "keep a cell's average when W >= Avg (appendix code) or when "
                                 "Avg > W (prose)"},
                 {.name = "normalize",
                  .type = ParamType::kChoice,
                  .default_value = "none",
                  .choices = {"none", "all_sensors"},
                  .description = "divide the weighted sum by 1 (none) or by the sum of all "
                                 "weights (all_sensors)"},
                 {.name = "smoothing",
                  .type = ParamType::kChoice,
                  .default_value = "two_point",
                  .choices = {"two_point", "exponential"},
                  .description = "weight used = mean of the last two measures (prose), or "
                                 "w = (measure + previous w) / 2 (appendix code)"},
                 {.name = "type2_zero_error",
                  .type = ParamType::kChoice,
                  .default_value = "keep_previous",
                  .choices = {"keep_previous", "zero"},
                  .description = "Type II of a sensor without co-occupied cells: keep its "
                                 "previous value (appendix code), or 0"},
                 {.name = "first_cycle",
                  .type = ParamType::kChoice,
                  .default_value = "same",
                  .choices = {"same", "strict", "weight_sum_divisor"},
                  .description = "first cycle as the others, with W > Avg instead of W >= Avg, "
                                 "or divided by the sum of the initial weights (appendix code)"}}};
}

namespace {

// The narrow path packs an occupied value v as (v << 4) + 1 and an empty cell as 0, so that one
// 3 × 3 sum of packed values carries both the occupied values' total (above bit 4) and how many
// there are (the low four bits, at most 9). Values up to this bound keep every such sum within
// 31 bits.
constexpr std::int32_t kNarrowMax = std::int32_t{1} << 22;
// Values up to this bound keep every neighbour total below 2^19, where the single-precision
// quotient below is exact.
constexpr std::int32_t kSingleMax = std::int32_t{1} << 16;
constexpr int kCountBits = 4;
constexpr std::int32_t kCountMask = (std::int32_t{1} << kCountBits) - 1;

// Packs one row (see kNarrowMax) and adds it to the column sums of the two rows above it:
// column[j] = above[j] + middle[j] + packed[j]. Returns the row's largest value.
GRIDFUSE_SIMD_CLONES std::int32_t packRow(const std::int32_t* __restrict__ row, int c,
                                          const std::int32_t* __restrict__ above,
                                          const std::int32_t* __restrict__ middle,
                                          std::int32_t* __restrict__ packed,
                                          std::int32_t* __restrict__ column) {
  using simd::I8;
  const auto pack = [](std::int32_t v) { return v > 0 ? (v << kCountBits) + 1 : 0; };
  const I8 zero = {}, one = zero + 1;
  I8 top8 = zero + row[0];
  int j = 0;
  for (; j + simd::kLanes <= c; j += simd::kLanes) {
    I8 x, a, b;
    std::memcpy(&x, row + j, sizeof x);
    std::memcpy(&a, above + j, sizeof a);
    std::memcpy(&b, middle + j, sizeof b);
    top8 = x > top8 ? x : top8;
    const I8 p = (x > zero) & ((x << kCountBits) + one);
    const I8 s = a + b + p;
    std::memcpy(packed + j, &p, sizeof p);
    std::memcpy(column + j, &s, sizeof s);
  }
  std::int32_t top = row[0];
  for (int k = 0; k < simd::kLanes; ++k) top = std::max(top, top8[k]);
  for (; j < c; ++j) {
    packed[j] = pack(row[j]);
    column[j] = above[j] + middle[j] + packed[j];
    top = std::max(top, row[j]);
  }
  return top;
}

// 1 / m for m = 1 … 8 at index m mod 8 (a vector shuffle reads only an index's low three bits,
// so the packed sum itself can index the table). The quotient below needs each entry not below
// 1 / m: true of the nearest floats (checked here; f · m is exact in double).
constexpr std::array<float, 8> kReciprocal = {1.0F / 8, 1.0F,     1.0F / 2, 1.0F / 3,
                                              1.0F / 4, 1.0F / 5, 1.0F / 6, 1.0F / 7};
static_assert([] {
  for (int m = 1; m <= 8; ++m) {
    if (static_cast<double>(kReciprocal[static_cast<std::size_t>(m % 8)]) * m < 1.0) return false;
  }
  return true;
}());

// One row of the enhancement from packed values and packed column sums padded with a zero at
// each end (column[j + 1] is column j): for a cell of packed value p the eight neighbours' packed
// total is column[j] + column[j + 1] + column[j + 2] − p, so m is its low bits and Σ the rest;
// `rows_in` (1 … 3) gives the in-grid neighbour count n. ⌈Σ / m⌉ = ⌊(Σ + m − 1) / m⌋ is taken
// eight cells at a time without branches:
// - in single precision (rows with no value above 2^16, Σ < 2^19) as the product with the
//   reciprocal rounded up (kReciprocal), truncated. Exact: an integer quotient k is never computed
//   below k (the product is at least the exact quotient, and rounding to nearest cannot pass the
//   float k); a quotient that is not an integer lies at least 1/m ≥ 1/8 below the next one, and for
//   m ≥ 3 (m = 1, 2, 4, 8 multiply exactly) it is below 2^18, so the reciprocal adds less than 2^-5
//   and the rounding at most 2^-7.
// - in double precision otherwise (Σ < 2^25), as a division, exact in the same way.
template <typename Real>
GRIDFUSE_SIMD_CLONES void enhanceRow(const std::int32_t* __restrict__ packed, int c, int rows_in,
                                     const std::int32_t* __restrict__ column,
                                     std::int32_t* __restrict__ out) {
  using simd::I8;
  const auto cell = [&](int j) {  // the scalar rule, for the edges and the tail
    const std::int32_t p = packed[j];
    const std::int32_t rest = column[j] + column[j + 1] + column[j + 2] - p;
    const std::int32_t m = rest & kCountMask, sum = rest >> kCountBits;
    const std::int32_t cols_in = 1 + (j > 0 ? 1 : 0) + (j + 1 < c ? 1 : 0);
    out[j] = p == 0 || m == 0 || 2 * m < rows_in * cols_in - 1
                 ? 0
                 : (p >> kCountBits) + (sum + m - 1) / m;
  };
  if (c <= 2) {
    for (int j = 0; j < c; ++j) cell(j);
    return;
  }
  cell(0);
  // 2m ≥ n, n = 3 · rows_in − 1, is m > ⌊(n − 1) / 2⌋; it implies m ≥ 1 (n ≥ 2 here)
  const I8 zero = {}, one = zero + 1, mask = zero + kCountMask,
           half_below = zero + (rows_in * 3 - 2) / 2;
  int j = 1;
  for (; j + simd::kLanes <= c - 1; j += simd::kLanes) {  // interior columns: 3 in-grid columns
    I8 p, l, x, r;
    std::memcpy(&p, packed + j, sizeof p);
    std::memcpy(&l, column + j, sizeof l);
    std::memcpy(&x, column + j + 1, sizeof x);
    std::memcpy(&r, column + j + 2, sizeof r);
    const I8 rest = l + x + r - p;
    const I8 m = rest & mask, sum = rest >> kCountBits;
    const I8 keep = (p > zero) & (m > half_below);
    const I8 numerator = sum + m - one;
    I8 q;
    if constexpr (std::is_same_v<Real, float>) {
#if defined(__clang__)  // no variable-index shuffle (clang-tidy, clang builds): the division
      const I8 safe_m = keep ? m : one;
      q = __builtin_convertvector(
          __builtin_convertvector(numerator, simd::F8) / __builtin_convertvector(safe_m, simd::F8),
          I8);
#else
      simd::F8 table;
      std::memcpy(&table, kReciprocal.data(), sizeof table);
      q = __builtin_convertvector(
          __builtin_convertvector(numerator, simd::F8) * __builtin_shuffle(table, rest), I8);
#endif
    } else {
      typedef double D8 __attribute__((vector_size(64)));
      const I8 safe_m = keep ? m : one;
      q = __builtin_convertvector(
          __builtin_convertvector(numerator, D8) / __builtin_convertvector(safe_m, D8), I8);
    }
    const I8 o = keep & ((p >> kCountBits) + q);
    std::memcpy(out + j, &o, sizeof o);
  }
  for (; j < c; ++j) cell(j);
}

// The same rule with 64-bit sums, for grids holding values too large for the narrow path.
void enhanceWide(const Grid& grid, Grid& out) {
  const int r = grid.rows(), c = grid.cols();
  out.data().setZero();
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < c; ++j) {
      const std::int32_t self = grid(i, j);
      if (self <= 0) continue;
      int n = 0, m = 0;
      std::int64_t sum = 0;
      for (int ii = std::max(i - 1, 0); ii <= std::min(i + 1, r - 1); ++ii) {
        for (int jj = std::max(j - 1, 0); jj <= std::min(j + 1, c - 1); ++jj) {
          if (ii == i && jj == j) continue;
          const std::int32_t v = grid(ii, jj);
          ++n;
          if (v > 0) {
            ++m;
            sum += v;
          }
        }
      }
      if (m > 0 && 2 * m >= n) out(i, j) = self + static_cast<std::int32_t>((sum + m - 1) / m);
    }
  }
}

}  // namespace

Grid enhance(const Grid& grid) {
  Grid out(grid.geometry());
  enhanceInto(grid, out);
  return out;
}

void enhanceInto(const Grid& grid, Grid& out) {
  if (!(out.geometry() == grid.geometry())) out = Grid(grid.geometry());
  const int r = grid.rows(), c = grid.cols();
  const std::int32_t* const in = grid.data().data();
  std::int32_t* const o = out.data().data();
  // A rolling window of three packed rows; each row is packed once, as the row below the one
  // being enhanced, while the window's column sums are formed. A row beyond the grid packs to
  // zeros. A value beyond the narrow path's bound sends the grid to the wide path.
  const auto w = static_cast<std::size_t>(c);
  const std::vector<std::int32_t> zeros(w, 0);
  std::array<std::vector<std::int32_t>, 3> packed;
  for (auto& p : packed) p.assign(w, 0);
  std::vector<std::int32_t> column(w + 2, 0);  // padded: column[j + 1] is column j
  const auto slot = [](int i) { return static_cast<std::size_t>(i % 3); };
  std::array<std::int32_t, 3> top{};  // per slot: the row's largest value
  top[0] = packRow(in, c, zeros.data(), zeros.data(), packed[0].data(), column.data() + 1);
  if (top[0] > kNarrowMax) {
    enhanceWide(grid, out);
    return;
  }
  for (int i = 0; i < r; ++i) {
    const bool up = i > 0, down = i + 1 < r;
    const std::int32_t* const above = up ? packed[slot(i + 2)].data() : zeros.data();  // row i − 1
    top[slot(i + 1)] =
        packRow(down ? in + static_cast<long>(i + 1) * c : zeros.data(), c, above,
                packed[slot(i)].data(), packed[slot(i + 1)].data(), column.data() + 1);
    if (top[slot(i + 1)] > kNarrowMax) {
      enhanceWide(grid, out);
      return;
    }
    const std::int32_t near = std::max({top[slot(i)], up ? top[slot(i + 2)] : 0, top[slot(i + 1)]});
    (near <= kSingleMax ? enhanceRow<float> : enhanceRow<double>)(packed[slot(i)].data(), c,
                                                                  1 + (up ? 1 : 0) + (down ? 1 : 0),
                                                                  column.data(),
                                                                  o + static_cast<long>(i) * c);
  }
}

AdpWaOptions parseAdpWaOptions(const Params& params, const PluginContext& context) {
  using O = AdpWaOptions;
  O o;
  const std::string pm = params.text("performance_measure");
  o.measure = pm == "type1"   ? O::Measure::kType1
              : pm == "type2" ? O::Measure::kType2
                              : O::Measure::kAgreement;
  o.keep = params.text("keep") == "weighted_at_least_average" ? O::Keep::kWeightedAtLeastAverage
                                                              : O::Keep::kAverageAboveWeighted;
  o.normalize =
      params.text("normalize") == "none" ? O::Normalize::kNone : O::Normalize::kAllSensors;
  o.enhancement = params.boolean("enhancement");
  o.smoothing = *parseSmoothing(params.text("smoothing"));
  o.type2_zero_error = params.text("type2_zero_error") == "keep_previous"
                           ? O::Type2ZeroError::kKeepPrevious
                           : O::Type2ZeroError::kZero;
  const std::string fc = params.text("first_cycle");
  o.first_cycle = fc == "same"     ? O::FirstCycle::kSame
                  : fc == "strict" ? O::FirstCycle::kStrict
                                   : O::FirstCycle::kWeightSumDivisor;
  const ConfigNode init = params.node("initial_weights");
  init.expectMap(context.sensors);
  for (const std::string& name : context.sensors) {
    const ConfigNode e = init[name];
    if (!e.defined()) e.fail("no initial weight for logical sensor '" + name + "' (required)");
    const double w = e.as<double>();
    if (w < 0 || w > 1) e.fail("must be within [0, 1]");
    o.initial_weights.push_back(w);
  }
  return o;
}

void AdpWa::setOptions(AdpWaOptions options) {
  options_ = std::move(options);
  weights_.clear();
  for (const double w : options_.initial_weights) weights_.emplace_back(w, options_.smoothing);
  cycles_ = 0;
}

namespace {

// Tile kernels on raw, non-aliasing pointers in 32-bit lanes (int32 counts, float weights),
// cloned for AVX2 (gridfuse/kernels/simd.hpp). The element-wise loops are written with plain
// conditionals so that GCC vectorises them (std::max on references and short-circuit && defeat
// the vectoriser); float sums run in 8 explicit lanes, reduced in a fixed order, so results are
// the same on every CPU. Kept out of line: inlined into the tile loop, GCC loses the restrict
// guarantees and stays scalar.
#define GRIDFUSE_KERNEL __attribute__((noinline)) GRIDFUSE_SIMD_CLONES

using simd::F8;
using simd::I8;
constexpr int kLanes = simd::kLanes;

// W and Avg equal up to float rounding count as equal (relative tolerance).
constexpr float kTieEps = 1e-5f;

// Unaligned loads into an out-parameter: returning a 32-byte vector would tie the helper to the
// AVX calling convention.
template <typename V, typename T>
void load(V& v, const T* p) {
  std::memcpy(&v, p, sizeof v);
}

template <typename T, typename V>
T laneSum(const V& v) {
  T s = 0;
  for (int i = 0; i < kLanes; ++i) s += v[i];
  return s;
}

GRIDFUSE_KERNEL void accumulateCells(const std::int32_t* __restrict__ p, long m, float wi,
                                     std::int32_t* __restrict__ sum,
                                     std::int32_t* __restrict__ count,
                                     float* __restrict__ weighted) {
  for (long c = 0; c < m; ++c) {
    const std::int32_t x = p[c];
    const std::int32_t v = x > 0 ? x : 0;
    sum[c] += v;
    count[c] += x > 0 ? 1 : 0;
    weighted[c] += wi * static_cast<float>(v);
  }
}

// The keep rules, as kernel template arguments.
enum KeepRule : int { kWeightedAtLeast = 0, kAverageAbove = 1, kWeightedAbove = 2 };

// W and Avg equal up to float rounding count as equal: each rule decides on W vs Avg ± tol.
// (The result is an out-parameter: returning a 32-byte vector would tie the helper to the AVX
// calling convention.)
template <typename B, typename F>
void keepBy(int rule, const F& weighted, const F& a, const F& tol, B& keep) {
  if (rule == kWeightedAtLeast) {
    keep = weighted >= a - tol;
  } else if (rule == kAverageAbove) {
    keep = a > weighted + tol;
  } else {
    keep = weighted > a + tol;
  }
}

GRIDFUSE_KERNEL long decide(const std::int32_t* __restrict__ sum,
                            const std::int32_t* __restrict__ count,
                            const float* __restrict__ weighted, long m, int rule,
                            std::int32_t* __restrict__ out) {
  int occupied = 0;
  for (long c = 0; c < m; ++c) {
    // Integer mean of the non-zero values. The float quotient truncates exactly for sums below
    // 2^21 (the next integer is at least 1/count away) and, unlike integer division, vectorises.
    const std::int32_t k = count[c] > 0 ? count[c] : 1;
    const auto avg = static_cast<std::int32_t>(static_cast<float>(sum[c]) / static_cast<float>(k));
    const float a = static_cast<float>(avg), tol = kTieEps * a;
    bool by_rule = false;
    keepBy(rule, weighted[c], a, tol, by_rule);
    const bool keep = (avg > 0) & by_rule;
    out[c] = keep ? avg : 0;
    occupied += keep ? 1 : 0;
  }
  return occupied;
}

// Fused kernel for up to 8 sensors, 8 cells per step: the per-cell sums stay in registers while
// the tile's inputs stream through once, and with Type1 each sensor's Type I counts against the
// decided cells are accumulated in the same pass.
template <int N, int Rule, bool Type1>
GRIDFUSE_KERNEL long fuseCells(const std::int32_t* const* __restrict__ in, long m,
                               const float* __restrict__ w, std::int32_t* __restrict__ out,
                               long* __restrict__ both, long* __restrict__ marked) {
  const I8 zero = {}, one = zero + 1;
  I8 occ = zero, b[N], l[N];  // per sensor: marked and kept, marked
  for (int k = 0; k < N; ++k) b[k] = l[k] = zero;
  long c = 0;
  for (; c + kLanes <= m; c += kLanes) {
    I8 sum = zero, count = zero;
    F8 weighted = {};
    for (int k = 0; k < N; ++k) {
      I8 x;
      load(x, in[k] + c);
      const I8 pos = x > zero;  // all ones where marked
      const I8 v = x & pos;
      sum += v;
      count -= pos;
      weighted += w[k] * __builtin_convertvector(v, F8);
    }
    const I8 k1 = count > zero ? count : one;
    const I8 avg = __builtin_convertvector(
        __builtin_convertvector(sum, F8) / __builtin_convertvector(k1, F8), I8);
    const F8 a = __builtin_convertvector(avg, F8), tol = kTieEps * a;
    I8 by_rule;
    keepBy(Rule, weighted, a, tol, by_rule);
    const I8 keep = (avg > zero) & by_rule;
    const I8 o = avg & keep;
    std::memcpy(out + c, &o, sizeof o);
    occ -= keep;
    if constexpr (Type1) {
      for (int k = 0; k < N; ++k) {  // reloaded from L1: keeping N vectors live spills them
        I8 x;
        load(x, in[k] + c);
        const I8 pos = x > zero;
        b[k] -= pos & keep;
        l[k] -= pos;
      }
    }
  }
  long occupied = laneSum<long>(occ);
  if constexpr (Type1) {
    for (int k = 0; k < N; ++k) {
      both[k] += laneSum<long>(b[k]);
      marked[k] += laneSum<long>(l[k]);
    }
  }
  for (; c < m; ++c) {  // tail
    std::int32_t sum = 0, count = 0;
    float weighted = 0;
    for (int k = 0; k < N; ++k) {
      const std::int32_t v = in[k][c] > 0 ? in[k][c] : 0;
      sum += v;
      count += v > 0 ? 1 : 0;
      weighted += w[k] * static_cast<float>(v);
    }
    const auto avg = static_cast<std::int32_t>(static_cast<float>(sum) /
                                               static_cast<float>(count > 0 ? count : 1));
    const float a = static_cast<float>(avg), tol = kTieEps * a;
    bool by_rule = false;
    keepBy(Rule, weighted, a, tol, by_rule);
    const bool keep = (avg > 0) & by_rule;
    out[c] = keep ? avg : 0;
    occupied += keep ? 1 : 0;
    if constexpr (Type1) {
      for (int k = 0; k < N; ++k) {
        const int x = in[k][c] > 0 ? 1 : 0;
        both[k] += keep ? x : 0;
        marked[k] += x;
      }
    }
  }
  return occupied;
}

using FuseCellsFn = long (*)(const std::int32_t* const*, long, const float*, std::int32_t*, long*,
                             long*);
template <int Rule, bool Type1, int... Ns>
constexpr std::array<FuseCellsFn, sizeof...(Ns)> fuseCellsTable(std::integer_sequence<int, Ns...>) {
  return {&fuseCells<Ns + 1, Rule, Type1>...};
}
template <int Rule>
constexpr std::array<std::array<FuseCellsFn, 8>, 2> fuseCellsTables() {
  return {fuseCellsTable<Rule, false>(std::make_integer_sequence<int, 8>{}),
          fuseCellsTable<Rule, true>(std::make_integer_sequence<int, 8>{})};
}
// Indexed [keep rule][type1][n − 1].
constexpr std::array<std::array<std::array<FuseCellsFn, 8>, 2>, 3> kFuseCells{
    fuseCellsTables<kWeightedAtLeast>(), fuseCellsTables<kAverageAbove>(),
    fuseCellsTables<kWeightedAbove>()};

// The fused tile as floats, and 1 / F where F > 0 (0 elsewhere, which drops those cells from the
// Type II sums): shared by every sensor's pass over the tile.
GRIDFUSE_KERNEL void fusedAndInverse(const std::int32_t* __restrict__ f, long m,
                                     float* __restrict__ f_f, float* __restrict__ inv) {
  const I8 zero = {}, one = zero + 1;
  long c = 0;
  for (; c + kLanes <= m; c += kLanes) {
    I8 fc;
    load(fc, f + c);
    const F8 ff = __builtin_convertvector(fc, F8);
    const F8 r = 1.0f / __builtin_convertvector(fc > one ? fc : one, F8);
    const F8 i = __builtin_bit_cast(F8, __builtin_bit_cast(I8, r) & (fc > zero));
    std::memcpy(f_f + c, &ff, sizeof ff);
    std::memcpy(inv + c, &i, sizeof i);
  }
  for (; c < m; ++c) {
    f_f[c] = static_cast<float>(f[c]);
    inv[c] = f[c] > 0 ? 1.0f / static_cast<float>(f[c]) : 0.0f;
  }
}

// Σ over cells occupied in both maps of ((LS − F) / F)², in 8 lanes. LS − F is exact in float
// (counts are far below 2^24), so subtracting converted values equals converting the difference.
GRIDFUSE_KERNEL double type2Sum(const std::int32_t* __restrict__ p, const float* __restrict__ f_f,
                                const float* __restrict__ inv_f, long m) {
  const I8 zero = {};
  F8 raw = {};
  long c = 0;
  for (; c + kLanes <= m; c += kLanes) {
    I8 pc;
    F8 fc, inv;
    load(pc, p + c);
    load(fc, f_f + c);
    load(inv, inv_f + c);
    const F8 d = (__builtin_convertvector(pc, F8) - fc) * inv;
    raw += __builtin_bit_cast(F8, __builtin_bit_cast(I8, d * d) & (pc > zero));
  }
  float sum = laneSum<float>(raw);
  for (; c < m; ++c) {
    const float d = (static_cast<float>(p[c]) - f_f[c]) * inv_f[c];
    if (p[c] > 0) sum += d * d;
  }
  return sum;
}

// The agreement measure's sums (algorithms.md §6.5, ours), in 8 lanes.
GRIDFUSE_KERNEL void agreementSums(const std::int32_t* __restrict__ p,
                                   const std::int32_t* __restrict__ f, long m, AgreementSums& a) {
  const I8 zero = {};
  const F8 fone = {1, 1, 1, 1, 1, 1, 1, 1};
  I8 union_occupied = zero, fused_empty = zero, both_empty = zero;
  F8 ratio = {};
  long c = 0;
  for (; c + kLanes <= m; c += kLanes) {
    I8 pc, v;
    load(pc, p + c);
    load(v, f + c);
    const I8 lo = pc > zero, vo = v > zero;
    const I8 l = pc & lo;
    union_occupied -= lo | vo;
    const F8 lf = __builtin_convertvector(l, F8), vf = __builtin_convertvector(v, F8);
    const F8 mn = lf < vf ? lf : vf, mx = lf > vf ? lf : vf;
    const F8 q = mn / (mx > fone ? mx : fone);
    ratio += __builtin_bit_cast(F8, __builtin_bit_cast(I8, q) & (lo & vo));
    fused_empty -= ~vo;
    both_empty -= ~vo & ~lo;
  }
  long u = laneSum<long>(union_occupied), fe = laneSum<long>(fused_empty);
  long be = laneSum<long>(both_empty);
  float r = laneSum<float>(ratio);
  for (; c < m; ++c) {
    const std::int32_t l = p[c] > 0 ? p[c] : 0, v = f[c];
    const bool lo = l > 0, vo = v > 0;
    u += (lo || vo) ? 1 : 0;
    const float lf = static_cast<float>(l), vf = static_cast<float>(v);
    if (lo && vo) r += std::min(lf, vf) / std::max(std::max(lf, vf), 1.0f);
    fe += vo ? 0 : 1;
    be += (!vo && !lo) ? 1 : 0;
  }
  a.union_occupied += u;
  a.value_ratio_sum += r;
  a.fused_empty += fe;
  a.both_empty += be;
}

}  // namespace

FusionOutput AdpWa::fuse(const FusionInput& input) {
  const std::size_t n = input.grids.size();
  if (options_.enhancement) {  // into the previous cycle's buffers: every cell is overwritten
    while (enhanced_.size() < n) enhanced_.emplace_back(context().local_grid);
    for (std::size_t i = 0; i < n; ++i) enhanceInto(input.grids[i], enhanced_[i]);
  }
  const GridSpan u = options_.enhancement ? GridSpan(enhanced_) : input.grids;

  // Weights: smoothed measure clamped to [0, 1]; divisor per `normalize`, and in the first cycle
  // per `first_cycle` (the thesis code divides by the sum of the initial weights there).
  const bool first = cycles_++ == 0;
  std::vector<double> w(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += w[i] = std::clamp(weights_[i].value(), 0.0, 1.0);
  double divisor = 1.0;
  const bool by_sum = options_.normalize == Normalize::kAllSensors ||
                      (first && options_.first_cycle == FirstCycle::kWeightSumDivisor);
  if (by_sum) {
    if (total > 0) {
      divisor = total;
    } else {
      std::fill(w.begin(), w.end(), 1.0);  // all weights 0: equal weights
      divisor = static_cast<double>(n);
    }
  }

  std::vector<float> scaled(n);
  for (std::size_t i = 0; i < n; ++i) scaled[i] = static_cast<float>(w[i] / divisor);

  // One tiled pass: per tile, accumulate sum / count / weighted sum over the sensors (algorithms.md
  // §6.3), decide the tile's cells, then accumulate each sensor's feedback against them. Every
  // input is read once from memory; the tile's accumulators stay in L1. A cell no input marks is
  // left unoccupied by every rule and adds nothing to Type I counts: with that measure, without
  // enhancement and with the host's observed windows, only the cells of their box are fused (the
  // rest stays 0; Type II and agreement sums group their float additions by tile, so they take
  // every cell).
  const Measure measure = options_.measure;
  std::optional<CellWindow> window;
  if (measure == Measure::kType1 && !options_.enhancement) window = input.knownObservedWindow();
  Grid fused = fusedGridFor(context().local_grid, window, 0, input.spare);
  std::int32_t* out = fused.data().data();
  const long cells = fused.data().size();
  std::vector<TypeICounts> t1(n);
  std::vector<double> t2(n, 0.0);
  std::vector<AgreementSums> ag(n);
  long fused_occupied = 0;
  int rule = options_.keep == Keep::kWeightedAtLeastAverage ? kWeightedAtLeast : kAverageAbove;
  if (first && rule == kWeightedAtLeast && options_.first_cycle == FirstCycle::kStrict)
    rule = kWeightedAbove;
  forEachRun(window, fused.cols(), cells, [&](long base, long m) {
    alignas(64) float fused_f[kTileCells], inv_f[kTileCells];
    const bool fused_type1 = measure == Measure::kType1 && n >= 1 && n <= 8;
    if (n >= 1 && n <= 8) {
      const std::int32_t* in[8];
      long both[8] = {}, marked[8] = {};
      for (std::size_t i = 0; i < n; ++i) in[i] = u[i].data().data() + base;
      fused_occupied +=
          kFuseCells[rule][fused_type1][n - 1](in, m, scaled.data(), out + base, both, marked);
      for (std::size_t i = 0; fused_type1 && i < n; ++i) {
        t1[i].both += both[i];
        t1[i].ls_occupied += marked[i];
      }
    } else {
      alignas(64) std::int32_t sum[kTileCells] = {}, count[kTileCells] = {};
      alignas(64) float weighted[kTileCells] = {};
      for (std::size_t i = 0; i < n; ++i)
        accumulateCells(u[i].data().data() + base, m, scaled[i], sum, count, weighted);
      fused_occupied += decide(sum, count, weighted, m, rule, out + base);
    }
    if (measure == Measure::kType2) fusedAndInverse(out + base, m, fused_f, inv_f);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t* p = u[i].data().data() + base;
      if (measure == Measure::kType1) {
        if (!fused_type1) accumulateTypeI(p, out + base, m, t1[i]);
      } else if (measure == Measure::kType2) {
        t2[i] += type2Sum(p, fused_f, inv_f, m);
      } else {
        agreementSums(p, out + base, m, ag[i]);
      }
    }
  });

  // Feedback against this algorithm's own fused map.
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (measure == Measure::kType1) {
      t1[i].fused_occupied = fused_occupied;
      t1[i].cells = cells;
      p[i] = typeIFromCounts(t1[i]).um();
    } else if (measure == Measure::kAgreement) {
      p[i] = agreementFromSums(ag[i]);
    }
  }
  if (measure == Measure::kType2) {
    p = pushTypeII(t2);
  } else {
    for (std::size_t i = 0; i < n; ++i) weights_[i].push(p[i]);
  }
  std::vector<SensorReport> reports(n);
  for (std::size_t i = 0; i < n; ++i) {
    reports[i].weight = w[i] / divisor;
    reports[i].values = {{"measure", p[i]}};
  }
  return {std::move(fused), std::move(reports)};
}

std::vector<double> AdpWa::pushTypeII(const std::vector<double>& raw) {
  const std::size_t n = raw.size();
  const bool keep = options_.type2_zero_error == Type2ZeroError::kKeepPrevious;
  std::vector<double> p(n);
  if (options_.smoothing == Smoothing::kExponential) {
    // The appendix code: a sensor's new value is its raw error sum, or its previous value where
    // the sum is 0; it is averaged with the previous value, and all are divided by their maximum.
    double mx = 0;
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = raw[i] > 0 || !keep ? raw[i] : weights_[i].value();
      weights_[i].push(p[i]);
      mx = std::max(mx, weights_[i].value());
    }
    if (mx > 0) {
      for (SmoothedMeasure& m : weights_) m.rescale(1.0 / mx);
    }
    return p;
  }
  // Two-point: the measure is the raw sum over the largest one; a sensor without co-occupied
  // cells keeps its previous measure (or drops to 0 with `type2_zero_error: zero`).
  p = typeIINormalized(raw);
  for (std::size_t i = 0; i < n; ++i) {
    if (keep && raw[i] == 0) p[i] = weights_[i].last();
    weights_[i].push(p[i]);
  }
  return p;
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::AdpWa, gridfuse::plugins::adpwaInfo)
