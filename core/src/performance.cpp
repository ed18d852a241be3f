#include "gridfuse/measures/performance.hpp"

#include <algorithm>
#include <cassert>

namespace gridfuse {

TypeIRates typeI(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const auto s = (sensor.data() > 0);
  const auto f = (fused.data() > 0);
  const double tt = static_cast<double>((s && f).count());
  const double ft = static_cast<double>((!s && f).count());
  const double ff = static_cast<double>((!s && !f).count());
  const double tf = static_cast<double>((s && !f).count());
  const bool has_occupied = tt + ft > 0;
  const bool has_empty = ff + tf > 0;
  // Rates of the classes the fused map has; the other class borrows (SPEC 5.1).
  TypeIRates r;
  if (has_occupied) {
    r.tt = tt / (tt + ft);
    r.ft = ft / (tt + ft);
  }
  if (has_empty) {
    r.ff = ff / (ff + tf);
    r.tf = tf / (ff + tf);
  }
  if (!has_occupied) {
    r.tt = r.ff;
    r.ft = 1.0 - r.tt;
  }
  if (!has_empty) {
    r.ff = r.tt;
    r.tf = 1.0 - r.ff;
  }
  return r;
}

double typeIIRaw(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const auto s = sensor.data().cast<double>();
  const auto f = fused.data().cast<double>();
  const auto both = (sensor.data() > 0) && (fused.data() > 0);
  // Cells where F = 0 are masked out before the division can matter.
  return both.select(((s - f) / f.max(1.0)).square(), 0.0).sum();
}

std::vector<double> typeIINormalized(const std::vector<double>& raw) {
  std::vector<double> out(raw.size(), 0.0);
  const double mx = raw.empty() ? 0.0 : *std::max_element(raw.begin(), raw.end());
  if (mx > 0.0) {
    for (std::size_t i = 0; i < raw.size(); ++i) out[i] = raw[i] / mx;
  }
  return out;
}

double agreement(const Grid& sensor, const Grid& fused) {
  assert(sensor.rows() == fused.rows() && sensor.cols() == fused.cols());
  const auto l = sensor.data().max(0).cast<double>();
  const auto f = fused.data().max(0).cast<double>();
  const auto union_mask = (l > 0) || (f > 0);
  const double n_union = static_cast<double>(union_mask.count());
  const double value_sum = ((l > 0) && (f > 0)).select(l.min(f) / l.max(f).max(1.0), 0.0).sum();
  const double a_occ = n_union > 0 ? value_sum / n_union : 1.0;
  const auto fused_empty = (f <= 0);
  const double n_empty = static_cast<double>(fused_empty.count());
  const double a_emp =
      n_empty > 0 ? static_cast<double>((fused_empty && (l <= 0)).count()) / n_empty : a_occ;
  return 0.5 * (a_occ + a_emp);
}

}  // namespace gridfuse
