#include "fuzzy.hpp"

#include <algorithm>
#include <cmath>

namespace gridfuse::plugins {

namespace {

struct Line {  // y = m·x + q on [x0, x1]
  double m, q, x0, x1;
};

// The sloped pieces of a trapezoid (vertical or degenerate edges have none).
void edges(const Trapezoid& t, std::vector<Line>& out) {
  if (t.b > t.a) out.push_back({1.0 / (t.b - t.a), -t.a / (t.b - t.a), t.a, t.b});
  if (t.d > t.c) out.push_back({-1.0 / (t.d - t.c), t.d / (t.d - t.c), t.c, t.d});
}

double aggregate(std::span<const Clipped> sets, double x) {
  double m = 0.0;
  for (const Clipped& s : sets) m = std::max(m, std::min(s.level, s.set(x)));
  return m;
}

}  // namespace

AreaMoment integrate(std::span<const Clipped> sets) {
  std::vector<double> xs{0.0, 1.0};
  std::vector<Line> lines;
  for (const Clipped& s : sets) {
    if (s.level <= 0) continue;
    for (const double x : {s.set.a, s.set.b, s.set.c, s.set.d}) xs.push_back(x);
    edges(s.set, lines);
  }
  // Horizontal lines: every clip level and the plateau at 1 (and the floor at 0).
  std::vector<double> levels{0.0, 1.0};
  for (const Clipped& s : sets) levels.push_back(std::clamp(s.level, 0.0, 1.0));
  for (const Line& l : lines) {
    for (const double y : levels) {
      const double x = (y - l.q) / l.m;
      if (x >= l.x0 && x <= l.x1) xs.push_back(x);
    }
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      if (lines[i].m == lines[j].m) continue;
      const double x = (lines[j].q - lines[i].q) / (lines[i].m - lines[j].m);
      if (x >= std::max(lines[i].x0, lines[j].x0) && x <= std::min(lines[i].x1, lines[j].x1)) {
        xs.push_back(x);
      }
    }
  }
  std::sort(xs.begin(), xs.end());
  AreaMoment r;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double x0 = std::clamp(xs[k], 0.0, 1.0), x1 = std::clamp(xs[k + 1], 0.0, 1.0);
    const double h = x1 - x0;
    if (h <= 0) continue;
    // m is linear on (x0, x1); take its one-sided limits so jumps at corners do not matter.
    const double e = h * 1e-9;
    const double m0 = aggregate(sets, x0 + e), m1 = aggregate(sets, x1 - e);
    const double slope = (m1 - m0) / (h - 2 * e);
    const double y0 = m0 - slope * e, y1 = m1 + slope * e;
    r.area += 0.5 * (y0 + y1) * h;
    r.moment += h / 6.0 * (y0 * (2 * x0 + x1) + y1 * (x0 + 2 * x1));
  }
  return r;
}

double centroid(std::span<const Clipped> sets) {
  const AreaMoment am = integrate(sets);
  return am.area > 0 ? am.moment / am.area : 0.0;
}

}  // namespace gridfuse::plugins
