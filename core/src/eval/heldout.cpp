#include "gridfuse/eval/heldout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gridfuse/error.hpp"
#include "gridfuse/grid/ops.hpp"

namespace gridfuse {

std::vector<std::uint8_t> heldOutScans(std::size_t scans, const HeldOutProtocol& p) {
  std::vector<std::uint8_t> out(scans, 0);
  if (p.kind == HeldOutProtocol::Kind::kEvery) {
    const auto every = static_cast<std::size_t>(std::max(p.every, 1));
    for (std::size_t k = every - 1; k < scans; k += every) out[k] = 1;
  } else {
    const auto train = static_cast<std::size_t>(std::floor(p.split * static_cast<double>(scans)));
    for (std::size_t k = std::min(train, scans); k < scans; ++k) out[k] = 1;
  }
  return out;
}

namespace {

// One beam of a scan in the world frame: where it starts and ends [cm] and whether it ends on an
// obstacle (a hit) or only passes through everything it crosses. False: the beam is not used.
struct Beam {
  Eigen::Vector2d from, to;
  bool hit = false;
};

template <typename F>
void forEachBeam(const RangeScan& scan, const HeldOutProtocol& p, F&& use) {
  const Pose2D sensor = scan.pose.compose(scan.mount);
  const Eigen::Vector2d o(sensor.x, sensor.y);
  const double max = scan.max_range_cm;
  const double cut = p.max_range_cm;
  for (std::size_t b = 0; b < scan.ranges_cm.size(); ++b) {
    const double r = scan.ranges_cm[b];
    if (!(std::isfinite(r) && r >= 0)) continue;
    const bool no_return = max > 0 && r >= max;
    if (!no_return && cut > 0 && r >= cut) continue;  // beyond the cut-off: dropped
    const double len = no_return ? (cut > 0 ? std::min(max, cut) : max) : r;
    const double a = sensor.yaw + scan.start_angle + static_cast<double>(b) * scan.increment;
    use(Beam{o, o + len * Eigen::Vector2d(std::cos(a), std::sin(a)), !no_return});
  }
}

// The cells from the one containing `a` to the one containing `b` (cell units), in order:
// Amanatides & Woo's traversal.
template <typename F>
void traverse(const Eigen::Vector2d& a, const Eigen::Vector2d& b, F&& visit) {
  int i = static_cast<int>(std::floor(a.x())), j = static_cast<int>(std::floor(a.y()));
  const int ie = static_cast<int>(std::floor(b.x())), je = static_cast<int>(std::floor(b.y()));
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const int si = ie > i ? 1 : ie < i ? -1 : 0, sj = je > j ? 1 : je < j ? -1 : 0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double tdx = si != 0 ? std::abs(1.0 / dx) : kInf, tdy = sj != 0 ? std::abs(1.0 / dy) : kInf;
  double tx = si > 0 ? (i + 1 - a.x()) / dx : si < 0 ? (i - a.x()) / dx : kInf;
  double ty = sj > 0 ? (j + 1 - a.y()) / dy : sj < 0 ? (j - a.y()) / dy : kInf;
  const int steps = std::abs(ie - i) + std::abs(je - j);
  visit(i, j);
  for (int k = 0; k < steps; ++k) {
    if ((tx < ty && i != ie) || j == je) {
      i += si;
      tx += tdx;
    } else {
      j += sj;
      ty += tdy;
    }
    visit(i, j);
  }
}

}  // namespace

ReferenceCounts countHeldOut(const std::vector<RangeScan>& scans,
                             const std::vector<std::uint8_t>& held_out, const HeldOutProtocol& p,
                             double cell_cm) {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  bool any = false;
  const auto extend = [&](const Eigen::Vector2d& q) {
    x0 = any ? std::min(x0, q.x()) : q.x();
    x1 = any ? std::max(x1, q.x()) : q.x();
    y0 = any ? std::min(y0, q.y()) : q.y();
    y1 = any ? std::max(y1, q.y()) : q.y();
    any = true;
  };
  for (std::size_t k = 0; k < scans.size() && k < held_out.size(); ++k) {
    if (held_out[k] == 0) continue;
    forEachBeam(scans[k], p, [&](const Beam& b) {
      extend(b.from);
      extend(b.to);
    });
  }
  if (!any) throw DataError("the held-out scans have no usable beam; nothing to score against");
  const double gx = std::floor(x0 / cell_cm) * cell_cm, gy = std::floor(y0 / cell_cm) * cell_cm;
  const double rows = std::floor((x1 - gx) / cell_cm) + 1,
               cols = std::floor((y1 - gy) / cell_cm) + 1;
  if (rows * cols > static_cast<double>(std::int64_t{1} << 26)) {
    throw DataError("the held-out scans span " + std::to_string(static_cast<long>(rows)) + " x " +
                    std::to_string(static_cast<long>(cols)) + " cells of " +
                    std::to_string(cell_cm) + " cm; at most 2^26 cells are allowed");
  }
  ReferenceCounts c;
  c.geometry = GridGeometry(static_cast<int>(rows), static_cast<int>(cols), cell_cm, {gx, gy});
  c.hits.setZero(c.geometry.rows(), c.geometry.cols());
  c.passes.setZero(c.geometry.rows(), c.geometry.cols());
  const Eigen::Vector2d origin = c.geometry.origin();
  const auto inside = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < c.geometry.rows() && j < c.geometry.cols();
  };
  for (std::size_t k = 0; k < scans.size() && k < held_out.size(); ++k) {
    if (held_out[k] == 0) continue;
    forEachBeam(scans[k], p, [&](const Beam& b) {
      const Eigen::Vector2d a = (b.from - origin) / cell_cm, e = (b.to - origin) / cell_cm;
      const int ie = static_cast<int>(std::floor(e.x())), je = static_cast<int>(std::floor(e.y()));
      traverse(a, e, [&](int i, int j) {
        if (!inside(i, j)) return;
        if (b.hit && i == ie && j == je) {
          ++c.hits(i, j);
        } else {
          ++c.passes(i, j);
        }
      });
    });
  }
  return c;
}

Grid referenceMap(const ReferenceCounts& c, const HeldOutProtocol& p) {
  Grid out(c.geometry, kUnknown);
  for (int i = 0; i < c.geometry.rows(); ++i) {
    for (int j = 0; j < c.geometry.cols(); ++j) {
      const std::int64_t n = std::int64_t{c.hits(i, j)} + c.passes(i, j);
      if (n < p.min_observations || n == 0) continue;
      out(i, j) =
          static_cast<double>(c.hits(i, j)) / static_cast<double>(n) > p.occupied_above ? 1 : kFree;
    }
  }
  return out;
}

WeightGrid mapProbability(const Grid& decision, const std::vector<Layer>& layers,
                          const GridGeometry& geometry) {
  const Layer* layer = nullptr;
  for (const Layer& l : layers) {
    if (l.kind == Layer::Kind::kProbability) {
      layer = &l;
      break;
    }
  }
  if (layer == nullptr) {
    for (const Layer& l : layers) {
      if (l.kind == Layer::Kind::kLogOdds) {
        layer = &l;
        break;
      }
    }
  }
  WeightGrid out(geometry, 0.5f);
  const GridGeometry& src = decision.geometry();
  for (int i = 0; i < geometry.rows(); ++i) {
    for (int j = 0; j < geometry.cols(); ++j) {
      const auto at = src.indexOf(geometry.cellCenter({i, j}));
      if (!at) continue;
      float p;
      if (layer == nullptr) {
        const std::int32_t d = decision(at->row, at->col);
        p = d > 0 ? 1.0f : d == kFree ? 0.0f : 0.5f;
      } else {
        const float v = layer->grid(at->row, at->col);
        p = layer->kind == Layer::Kind::kLogOdds ? static_cast<float>(1.0 / (1.0 + std::exp(-v)))
                                                 : v;
      }
      out(i, j) = p;
    }
  }
  return out;
}

double rocAuc(const std::vector<float>& score, const std::vector<std::uint8_t>& positive) {
  std::vector<std::size_t> order(score.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  double rank_sum = 0, pos = 0;
  for (std::size_t k = 0; k < order.size();) {
    std::size_t e = k;
    while (e < order.size() && score[order[e]] == score[order[k]]) ++e;
    const double mid = 0.5 * static_cast<double>(k + 1 + e);  // mean of ranks k+1 .. e
    for (std::size_t m = k; m < e; ++m) {
      if (positive[order[m]] != 0) {
        rank_sum += mid;
        pos += 1;
      }
    }
    k = e;
  }
  const double neg = static_cast<double>(score.size()) - pos;
  if (pos == 0 || neg == 0) return std::numeric_limits<double>::quiet_NaN();
  return (rank_sum - pos * (pos + 1) / 2) / (pos * neg);
}

MapQuality heldOutQuality(const Grid& decision, const WeightGrid& probability,
                          const Grid& reference, HeldOutCells* cells) {
  const auto keep = [cells](std::size_t measure, int i, int j, double v) {
    if (cells == nullptr) return;
    HeldOutCells::Values& m = cells->measures[measure];
    m.rows.push_back(i);
    m.cols.push_back(j);
    m.value.push_back(v);
  };
  const GridGeometry& g = reference.geometry();
  if (!(probability.geometry() == g))
    throw Error("heldOutQuality: probability not on the reference");
  MapQuality q = mapQualityOverKnown(decision, reference);
  const Grid d = resample(decision, g);
  std::vector<float> score;
  std::vector<std::uint8_t> positive;
  double correct = 0, brier = 0, loss = 0, sharp = 0, walls = 0;
  constexpr double kEps = 1e-6;
  const auto at = [&](int i, int j) {
    return static_cast<double>(
        probability(std::clamp(i, 0, g.rows() - 1), std::clamp(j, 0, g.cols() - 1)));
  };
  for (int i = 0; i < g.rows(); ++i) {
    for (int j = 0; j < g.cols(); ++j) {
      const std::int32_t r = reference(i, j);
      if (r == kUnknown) continue;
      const bool occ = r > 0;
      const double p = probability(i, j);
      const std::int32_t m = d(i, j);
      const double hit = occ ? (m > 0 ? 1 : 0) : (m == kFree ? 1 : 0);
      const double sq = (p - (occ ? 1.0 : 0.0)) * (p - (occ ? 1.0 : 0.0));
      const double nll = -std::log(std::clamp(occ ? p : 1.0 - p, kEps, 1.0 - kEps));
      correct += hit;
      brier += sq;
      loss += nll;
      keep(0, i, j, hit);
      keep(1, i, j, sq);
      keep(2, i, j, nll);
      score.push_back(static_cast<float>(p));
      positive.push_back(occ ? 1 : 0);
      if (occ) {
        // Central differences (one-sided at the border), per cell.
        const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, g.rows() - 1);
        const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, g.cols() - 1);
        const double gx = i1 > i0 ? (at(i1, j) - at(i0, j)) / (i1 - i0) : 0.0;
        const double gy = j1 > j0 ? (at(i, j1) - at(i, j0)) / (j1 - j0) : 0.0;
        sharp += std::hypot(gx, gy);
        walls += 1;
        keep(3, i, j, std::hypot(gx, gy));
      }
    }
  }
  const auto n = static_cast<double>(score.size());
  q.scored_cells = n;
  if (n > 0) {
    q.cell_accuracy = correct / n;
    q.brier = brier / n;
    q.log_loss = loss / n;
  }
  q.auc = rocAuc(score, positive);
  if (walls > 0) q.boundary_sharpness = sharp / walls;
  return q;
}

}  // namespace gridfuse
