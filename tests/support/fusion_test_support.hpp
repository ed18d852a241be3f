#pragma once

// Checks shared by the fusion plugins' unit tests (GoogleTest).

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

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

}  // namespace gridfuse::testing
