#pragma once

// Mass functions on the frame {O (occupied), F (free)} and the combination rules of the
// evidential plugin. A mass function is m(O), m(F), m(Ω) = m({O, F}) with m(O) + m(F) + m(Ω) = 1;
// the conflict K is the mass the conjunctive combination gives to the empty set before a rule
// redistributes it.

#include <algorithm>
#include <cstdint>
#include <span>

namespace gridfuse::plugins {

struct Mass {
  double o = 0.0;  ///< m(O)
  double f = 0.0;  ///< m(F)
  double u = 1.0;  ///< m(Ω): ignorance
  double k = 0.0;  ///< conflict mass of the combination that produced it
  [[nodiscard]] double betP() const { return o + 0.5 * u; }  ///< pignistic P(occupied)
};

/// How conflicting mass is handled.
enum class CombinationRule {
  kDempster,  ///< normalised conjunctive rule (Shafer); total conflict → vacuous, K = 1
  kYager,     ///< conflict goes to ignorance Ω (Yager 1987)
  kPcr6,      ///< each conflicting product back to the elements that made it, in proportion
              ///< to their masses (Martin & Osswald's PCR6)
};

/// One sensor's evidence on a cell: a simple support function, mass `a` on O (`occupied`) or F
/// and 1 − a on Ω (the sensor's reliability already applied).
struct Source {
  double a = 0.0;
  bool occupied = true;
};

/// Conjunctive combination of `m` with one simple support source (a on O if `occupied`, else on
/// F): the step `combineSources` repeats. The empty set's mass accumulates in `m.k`.
inline void conjoin(Mass& m, double a, bool occupied) {
  const double c = 1.0 - a;
  if (occupied) {
    m.k += m.f * a;
    m.o += m.u * a;
    m.f *= c;
  } else {
    m.k += m.o * a;
    m.f += m.u * a;
    m.o *= c;
  }
  m.u *= c;
}

/// Below this the mass left after the conflict is taken as zero (total conflict).
inline constexpr double kTotalConflict = 1e-12;

/// Applies Dempster's or Yager's rule to a conjunctive result (PCR6: returns `m` unchanged).
/// Inline, as are the pairwise rules below: the accumulating map applies them to every observed
/// cell of every cycle.
[[nodiscard]] inline Mass resolveConflict(const Mass& in, CombinationRule rule) {
  Mass m = in;
  if (rule == CombinationRule::kPcr6) return m;
  if (rule == CombinationRule::kYager) {
    m.u += m.k;
    return m;
  }
  // Dempster.
  const double rest = 1.0 - m.k;
  if (rest <= kTotalConflict) return {0.0, 0.0, 1.0, 1.0};  // nothing left to normalise
  return {m.o / rest, m.f / rest, m.u / rest, m.k};
}

/// Combines any number of simple support sources on one cell with `rule` (n-source rules: the
/// conjunctive part is associative; PCR6 enumerates the 2^n products on cells where occupied
/// and free sources meet, so `sources` must hold at most `kMaxPcr6Sources`).
[[nodiscard]] Mass combineSources(std::span<const Source> sources, CombinationRule rule);
inline constexpr int kMaxPcr6Sources = 16;

/// Combines two general mass functions (the accumulated map and a cycle's evidence) with `rule`.
[[nodiscard]] inline Mass combinePair(const Mass& a, const Mass& b, CombinationRule rule) {
  Mass m;
  m.o = a.o * b.o + a.o * b.u + a.u * b.o;
  m.f = a.f * b.f + a.f * b.u + a.u * b.f;
  m.u = a.u * b.u;
  const double of = a.o * b.f, fo = a.f * b.o;
  m.k = of + fo;
  if (rule != CombinationRule::kPcr6) return resolveConflict(m, rule);
  // PCR5 = PCR6 for two sources: each partial conflict back to its two elements.
  if (of > 0) {
    m.o += a.o * of / (a.o + b.f);
    m.f += b.f * of / (a.o + b.f);
  }
  if (fo > 0) {
    m.f += a.f * fo / (a.f + b.o);
    m.o += b.o * fo / (a.f + b.o);
  }
  return m;
}

/// Combines general mass functions (one per sensor's map) with `rule`: Dempster and Yager take the
/// conjunctive combination of all of them and resolve its conflict once; PCR6 combines them
/// pairwise in order (PCR5 at each step).
[[nodiscard]] Mass combineMaps(std::span<const Mass> maps, CombinationRule rule);

/// Shafer's discounting of `m` by reliability r ∈ [0, 1]: every focal mass scaled by r, the rest
/// to Ω.
[[nodiscard]] inline Mass discount(const Mass& m, double reliability) {
  const double r = std::clamp(reliability, 0.0, 1.0);
  return {r * m.o, r * m.f, 1.0 - r * (m.o + m.f), m.k};
}

}  // namespace gridfuse::plugins
