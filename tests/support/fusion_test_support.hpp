#pragma once

// Checks shared by the fusion plugins' unit tests (GoogleTest).

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "gridfuse/grid/ops.hpp"
#include "gridfuse/measures/performance.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::testing {

/// A cell-wise fusion algorithm's first fused map must not depend on where a cell sits: cells in
/// vector lanes and in a kernel's scalar tail are decided alike. Fuses random inputs for
/// `sensors` on a 1 × 29 grid (three 8-lane steps and a 5-cell tail) and again with every input's
/// cells rotated by `shift`; the fused maps must be rotations of each other. Fixed seed.
template <typename Plugin, typename InfoFn>
void expectFusionIndependentOfCellPosition(InfoFn info, const std::vector<std::string>& sensors,
                                           const std::string& yaml, int shift = 5) {
  const GridGeometry g(1, 29, 5, {0, 0});
  std::mt19937 rng(2024);  // fixed seed
  std::vector<Grid> in, rotated;
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    Grid x(g), y(g);
    // Occupied counts, free and unknown cells.
    for (int c = 0; c < g.cols(); ++c) {
      const unsigned r = rng() % 3;
      x(0, c) = r == 0 ? static_cast<int>(rng() % 30) : (r == 1 ? kFree : kUnknown);
    }
    for (int c = 0; c < g.cols(); ++c) y(0, (c + shift) % g.cols()) = x(0, c);
    in.push_back(x);
    rotated.push_back(y);
  }
  const auto fuse = [&](const std::vector<Grid>& grids) {
    Plugin p;
    p.configure(contextFor(g, sensors), paramsFrom(info().params, yaml));
    return p.fuse({0, grids, {}}).fused;
  };
  const Grid a = fuse(in), b = fuse(rotated);
  ASSERT_GT((a.data() > 0).count(), 0) << "the inputs should fuse to something";
  for (int c = 0; c < g.cols(); ++c)
    EXPECT_EQ(a(0, c), b(0, (c + shift) % g.cols())) << "cell " << c << ", seed 2024";
}

/// Telling a fusion algorithm its inputs' observed windows (`FusionInput::observed`, as the host
/// does) must change nothing: an algorithm may then skip the cells no input observed, but its
/// fused maps, layers and reports must be bit for bit those it makes without the windows. Fuses
/// random inputs that observe only a block of a 23 × 19 grid (each sensor a different part of
/// it) for four cycles, the same on two instances, one told the windows. Fixed seed.
template <typename Plugin, typename InfoFn>
void expectObservedWindowsChangeNothing(InfoFn info, const std::vector<std::string>& sensors,
                                        const std::string& yaml) {
  const GridGeometry g(23, 19, 5, {0, 0});
  std::mt19937 rng(77);  // fixed seed
  Plugin told, untold;
  told.configure(contextFor(g, sensors), paramsFrom(info().params, yaml));
  untold.configure(contextFor(g, sensors), paramsFrom(info().params, yaml));
  for (int cycle = 0; cycle < 4; ++cycle) {
    std::vector<Grid> in;
    std::vector<CellWindow> windows;
    in.reserve(sensors.size());
    windows.reserve(sensors.size());
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      Grid x(g);
      const int r0 = 4 + static_cast<int>(k) + cycle, c0 = 3 + 2 * static_cast<int>(k);
      for (int r = r0; r < r0 + 9; ++r) {
        for (int c = c0; c < c0 + 9; ++c) {
          const unsigned v = rng() % 3;
          x(r, c) = v == 0 ? 1 + static_cast<int>(rng() % 9) : (v == 1 ? kFree : kUnknown);
        }
      }
      windows.push_back(observedWindow(x));
      in.push_back(x);
    }
    FusionInput with{cycle, in, {}};
    with.observed = windows;
    const FusionOutput a = told.fuse(with), b = untold.fuse({cycle, in, {}});
    EXPECT_TRUE(a.fused == b.fused) << "cycle " << cycle;
    // A count of the occupied cells, when the plugin gives one, is exact.
    for (const FusionOutput* o : {&a, &b}) {
      if (o->occupied >= 0) EXPECT_EQ(o->occupied, countOccupied(o->fused)) << "cycle " << cycle;
    }
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (std::size_t l = 0; l < a.layers.size(); ++l)
      EXPECT_TRUE(a.layers[l].grid == b.layers[l].grid) << "cycle " << cycle << " layer " << l;
    ASSERT_EQ(a.sensors.size(), b.sensors.size());
    for (std::size_t k = 0; k < a.sensors.size(); ++k) {
      // Bit for bit (a NaN weight, "none", equals itself).
      EXPECT_EQ(std::memcmp(&a.sensors[k].weight, &b.sensors[k].weight, sizeof(double)), 0)
          << "cycle " << cycle << " sensor " << k;
      EXPECT_EQ(a.sensors[k].values, b.sensors[k].values) << "cycle " << cycle << " sensor " << k;
    }
  }
}

}  // namespace gridfuse::testing
