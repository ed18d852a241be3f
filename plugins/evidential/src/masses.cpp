#include "masses.hpp"

namespace gridfuse::plugins {

Mass combineSources(std::span<const Source> sources, CombinationRule rule) {
  // Conjunctive combination, one simple support source after the other.
  Mass m;
  bool any_o = false, any_f = false;
  for (const Source& s : sources) {
    conjoin(m, s.a, s.occupied);
    (s.occupied ? any_o : any_f) |= s.a > 0;
  }
  if (rule != CombinationRule::kPcr6) return resolveConflict(m, rule);
  if (!(any_o && any_f)) return m;  // no conflict: PCR6 is the conjunctive rule

  // PCR6: every product of one focal element per source (the source's A or Ω). Products whose
  // intersection is empty (some O and some F committed) go back to the elements in them, each in
  // proportion to its mass in the product.
  Mass p{0.0, 0.0, 0.0, 0.0};
  const auto n = static_cast<int>(sources.size());
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    double prod = 1.0, denom = 0.0;
    bool has_o = false, has_f = false;
    for (int i = 0; i < n; ++i) {
      const bool committed = (mask >> i) & 1u;
      const double v = committed ? sources[i].a : 1.0 - sources[i].a;
      prod *= v;
      denom += v;
      if (committed) (sources[i].occupied ? has_o : has_f) = true;
    }
    if (prod == 0.0) continue;
    if (!(has_o && has_f)) {
      (has_o ? p.o : (has_f ? p.f : p.u)) += prod;
      continue;
    }
    p.k += prod;
    for (int i = 0; i < n; ++i) {
      const bool committed = (mask >> i) & 1u;
      const double v = committed ? sources[i].a : 1.0 - sources[i].a;
      const double share = prod * v / denom;
      if (!committed) {
        p.u += share;
      } else if (sources[i].occupied) {
        p.o += share;
      } else {
        p.f += share;
      }
    }
  }
  return p;
}

Mass combineMaps(std::span<const Mass> maps, CombinationRule rule) {
  if (maps.empty()) return {};
  if (rule == CombinationRule::kPcr6) {
    Mass m = maps.front();
    for (std::size_t i = 1; i < maps.size(); ++i) m = combinePair(m, maps[i], rule);
    return m;
  }
  Mass m;  // vacuous; the empty set's mass accumulates in k
  for (const Mass& b : maps) {
    const Mass a = m;
    m.o = a.o * (b.o + b.u) + a.u * b.o;
    m.f = a.f * (b.f + b.u) + a.u * b.f;
    m.u = a.u * b.u;
    m.k = a.k + a.o * b.f + a.f * b.o;
  }
  return resolveConflict(m, rule);
}

}  // namespace gridfuse::plugins
