#include <gtest/gtest.h>

#include "gridfuse/error.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {
namespace {

World oneCylinder() {
  return parseWorld(ConfigNode::loadString(
      "floor: {length_cm: 574, width_cm: 240}\ncylinders: [{x_cm: 105, y_from_right_cm: 200}]\n",
      "w.yaml"));
}

TEST(TruthMap, RasterisesLikeTheThesisAnalysis) {
  const Grid t = truthMap(oneCylinder());
  EXPECT_EQ(t.rows(), 107);
  EXPECT_EQ(t.cols(), 48);
  // Centre (105, 200): 1-based (21, 40) → 0-based (20, 39). Radius 15 reaches x ∈ [90, 120]:
  // round(90/5) − 1 = 17 … round(120/5) − 1 = 23; y ∈ [185, 215]: columns 36 … 42.
  EXPECT_EQ(t(20, 39), 1);
  int r_lo = 999, r_hi = -1, c_lo = 999, c_hi = -1;
  for (int i = 0; i < t.rows(); ++i)
    for (int j = 0; j < t.cols(); ++j)
      if (t(i, j)) {
        r_lo = std::min(r_lo, i), r_hi = std::max(r_hi, i), c_lo = std::min(c_lo, j),
        c_hi = std::max(c_hi, j);
      }
  EXPECT_EQ(r_lo, 17);
  EXPECT_EQ(r_hi, 23);
  EXPECT_EQ(c_lo, 36);
  EXPECT_EQ(c_hi, 42);
  // Round half away from zero: x = 87.5 would be row 18 − 1 = 17; nothing reaches row 16.
  EXPECT_EQ(t.data().row(16).sum(), 0);
}

TEST(TruthMap, ThesisWorldHasFiveDisjointDiscs) {
  const World w = loadWorld(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  ASSERT_EQ(w.cylinders.size(), 5u);
  EXPECT_DOUBLE_EQ(w.cylinders[2].y_cm, 55 - 120);
  const Grid t = truthMap(w);
  const long per_disc = truthMap(oneCylinder()).data().sum();
  EXPECT_EQ(t.data().sum(), 5 * per_disc);
}

TEST(Decoys, DeterministicPerSeedAndOffTheCylinders) {
  const World w = loadWorld(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  const auto a = drawDecoys(w, 1), b = drawDecoys(w, 1), c = drawDecoys(w, 2);
  ASSERT_EQ(a.size(), 12u);
  EXPECT_EQ(a[3].x_cm, b[3].x_cm);
  EXPECT_NE(a[3].x_cm, c[3].x_cm);
  for (const Decoy& d : a) {
    for (const Cylinder& k : w.cylinders)
      EXPECT_GT(std::hypot(d.x_cm - k.x_cm, d.y_cm - k.y_cm), 12.5);
    EXPECT_GE(d.x_cm, 40);
    EXPECT_LE(d.x_cm, 540);
  }
}

TEST(World, ErrorsAreLocated) {
  try {
    (void)parseWorld(ConfigNode::loadString(
        "floor: {length_cm: 574, width_cm: 240}\ncylinders: [{x: 1}]\n", "w.yaml"));
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "w.yaml:2:14: cylinders[0].x: unknown key (did you mean 'x_cm'?); allowed keys: "
                 "'x_cm', 'y_from_right_cm', "
                 "'diameter_cm', 'height_cm', 'colour'");
  }
}

Grid::Array arr(int r, int c, std::initializer_list<int> v) {
  Grid::Array a(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) a(i, j) = *it++;
  return a;
}

TEST(MapQuality, HandMadeMaps) {
  // 2 × 4 truth with 2 occupied cells (S = 8, O_T = 2, E_T = 6).
  const Grid::Array truth = arr(2, 4, {1, 1, 0, 0, 0, 0, 0, 0});
  const MapQuality exact = mapQuality(truth * 7, truth);
  EXPECT_DOUBLE_EQ(exact.oo, 1);
  EXPECT_DOUBLE_EQ(exact.ee, 1);
  EXPECT_DOUBLE_EQ(exact.oe, 0);
  EXPECT_DOUBLE_EQ(exact.eo, 0);
  // All empty: C_O = 0, C_E = E_T / E_G = 6/8: OO = 0, EE = 0.75, OE = 0.25·0 = 0, EO = 1·1.
  const MapQuality empty = mapQuality(Grid::Array::Zero(2, 4), truth);
  EXPECT_DOUBLE_EQ(empty.oo, 0);
  EXPECT_DOUBLE_EQ(empty.ee, 0.75);
  EXPECT_DOUBLE_EQ(empty.oe, 0);
  EXPECT_DOUBLE_EQ(empty.eo, 1);
  // All full: C_O = O_T / O_G = 2/8, C_E = 0: OO = 0.25, EE = 0, OE = 1·1, EO = 0.
  const MapQuality full = mapQuality(Grid::Array::Ones(2, 4), truth);
  EXPECT_DOUBLE_EQ(full.oo, 0.25);
  EXPECT_DOUBLE_EQ(full.ee, 0);
  EXPECT_DOUBLE_EQ(full.oe, 1);
  EXPECT_DOUBLE_EQ(full.eo, 0);
  // Shifted by one column: G = {(0,1), (0,2)}: OO_raw = 1/2, EE_raw = 5/6, OE_raw = 1/6,
  // EO_raw = 1/2; C_O = C_E = 1 → (0.5, 5/6, 0, 0).
  const MapQuality shifted = mapQuality(arr(2, 4, {0, 1, 1, 0, 0, 0, 0, 0}), truth);
  EXPECT_DOUBLE_EQ(shifted.oo, 0.5);
  EXPECT_DOUBLE_EQ(shifted.ee, 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(shifted.oe, 0);
  EXPECT_DOUBLE_EQ(shifted.eo, 0);
  // A larger map is read from its top-left corner (the evaluation window).
  Grid::Array big = Grid::Array::Zero(5, 9);
  big.topLeftCorner(2, 4) = truth;
  big(4, 8) = 3;
  EXPECT_DOUBLE_EQ(mapQuality(big, truth).oo, 1);
  EXPECT_THROW(mapQuality(Grid::Array::Zero(1, 4), truth), DataError);
}

}  // namespace
}  // namespace gridfuse
