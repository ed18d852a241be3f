#include "gridfuse/measures/map_quality.hpp"

#include "gridfuse/error.hpp"
#include "gridfuse/grid/ops.hpp"

namespace gridfuse {

namespace {

using Mask = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The map-quality measures (Kapach & Edan 2007; docs/evaluation.md) on binarised maps `g` (map) and
// `t` (truth), over the cells where `w` is 1.
MapQuality qualityOver(const Mask& g, const Mask& t, const Mask& w) {
  const double s = w.sum();
  const double o_t = (t * w).sum(), e_t = s - o_t;
  const double o_g = (g * w).sum(), e_g = s - o_g;
  double oo = 0, ee = 0, oe = 0, eo = 0;
  if (o_t > 0) {
    oo = (g * t * w).sum() / o_t;
    eo = ((1 - g) * t * w).sum() / o_t;
  }
  if (e_t > 0) {
    ee = ((1 - g) * (1 - t) * w).sum() / e_t;
    oe = (g * (1 - t) * w).sum() / e_t;
  }
  if (o_t == 0) {
    oo = ee;
    eo = 1 - ee;
  }
  if (e_t == 0) {
    ee = oo;
    oe = 1 - oo;
  }
  // Occupancy / empty coefficients penalise maps with too many or too few marks.
  double c_o = 0;
  if (o_t > 0 || o_g > 0) c_o = (o_t > 0 && o_g / o_t <= 1) ? o_g / o_t : o_t / o_g;
  double c_e;
  if (e_t == s && e_g == s) {
    c_e = c_o;
  } else {
    c_e = (e_t > 0 && e_g / e_t <= 1) ? e_g / e_t : (e_g > 0 ? e_t / e_g : 0.0);
  }
  return {c_o * oo, c_e * ee, (1 - c_e) * oe, (1 - c_o) * eo};
}

}  // namespace

MapQuality mapQuality(const Grid::Array& map, const Grid::Array& truth) {
  if (map.rows() < truth.rows() || map.cols() < truth.cols()) {
    throw DataError("map of " + std::to_string(map.rows()) + " x " + std::to_string(map.cols()) +
                    " cells is smaller than the truth map (" + std::to_string(truth.rows()) +
                    " x " + std::to_string(truth.cols()) + ")");
  }
  const Mask g = (map.topLeftCorner(truth.rows(), truth.cols()) > 0).cast<double>();
  const Mask t = (truth > 0).cast<double>();
  return qualityOver(g, t, Mask::Ones(truth.rows(), truth.cols()));
}

MapQuality mapQualityOverKnown(const Grid& map, const Grid& reference) {
  const Grid m = resample(map, reference.geometry());
  const Mask g = (m.data() > 0).cast<double>();
  const Mask t = (reference.data() > 0).cast<double>();
  const Mask w = (reference.data() != kUnknown).cast<double>();
  return qualityOver(g, t, w);
}

double* measureField(MapQuality& q, std::string_view n) {
  if (n == "OO") return &q.oo;
  if (n == "EE") return &q.ee;
  if (n == "OE") return &q.oe;
  if (n == "EO") return &q.eo;
  if (n == "cell_accuracy") return &q.cell_accuracy;
  if (n == "brier") return &q.brier;
  if (n == "log_loss") return &q.log_loss;
  if (n == "auc") return &q.auc;
  if (n == "boundary_sharpness") return &q.boundary_sharpness;
  if (n == "scored_cells") return &q.scored_cells;
  return nullptr;
}

const double* measureField(const MapQuality& q, std::string_view n) {
  return measureField(const_cast<MapQuality&>(q),
                      n);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
}

}  // namespace gridfuse
