#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

using Rgb = std::array<std::uint8_t, 3>;

/// A vertical cylinder standing on the floor (algorithms.md §7, 10). Positions are global [cm]: X
/// along the path from its start, Y to the left of the path centre line.
struct Cylinder {
  double x_cm = 0, y_cm = 0, diameter_cm = 25, height_cm = 50;
  Rgb colour{230, 70, 50};
};

/// A flat square decoy lying on the floor (visible to the camera only).
struct Decoy {
  double x_cm = 0, y_cm = 0, size_cm = 5, yaw = 0;  ///< centre, side length, rotation [rad]
  Rgb colour{215, 175, 125};
  std::string population;
};

/// A population of decoys re-drawn from the seed for every repetition.
struct DecoyPopulation {
  std::string name;
  int count = 0;
  std::array<double, 2> size_cm{3, 6};  ///< side length range
  std::array<double, 2> x_cm{0, 574};   ///< where centres may lie
  std::array<double, 2> y_cm{-120, 120};
  Rgb colour{215, 175, 125};
};

/// How the truth map is rasterised (algorithms.md §7).
struct TruthSpec {
  int rows = 107, cols = 48;
  double cell_cm = 5;
  double radius_cm = 15, radius_step_cm = 1, angle_step_deg = 20;
};

/// Lighting of the simulated camera (algorithms.md §10): gain = ambient + spot·exp(−(d / falloff)²)
/// at floor distance d from the robot; "lights off" multiplies the gain by `off_gain`.
struct Lighting {
  double ambient = 0.75, spot = 0.6, falloff_cm = 150, off_gain = 0.2;
  int lights_off_from_cycle = -1;  ///< −1: never
};

/// The simulated lab (algorithms.md §7, 10), loaded from a world file.
struct World {
  double length_cm = 574, width_cm = 240;  ///< floor; Y ∈ [−width/2, width/2]
  Rgb floor_colour{35, 35, 35};
  double floor_texture_sigma = 6;  ///< grey levels
  std::vector<Cylinder> cylinders;
  std::vector<DecoyPopulation> decoys;
  TruthSpec truth;
  Lighting lighting;
  std::filesystem::path file;
};

/// @throws ConfigError (`file:line:col: key.path: ...`).
GRIDFUSE_API World parseWorld(const ConfigNode& root);
GRIDFUSE_API World loadWorld(const std::filesystem::path& file);

/// Draws every decoy population uniformly in its region (size uniform in its range, random
/// rotation), rejecting decoys that would touch a cylinder footprint. Deterministic in `seed`.
GRIDFUSE_API std::vector<Decoy> drawDecoys(const World& world, std::uint64_t seed);

/// The truth map of algorithms.md §7: for radii k = step, 2·step, … ≤ radius and angles 0, Δθ, …,
/// 360° around each cylinder centre, the point (x, y_r) — y_r measured from the column-0 edge —
/// marks 1-based cell (round(x / c), round(y_r / c)) with round-half-away-from-zero, stored
/// 0-based.
GRIDFUSE_API Grid truthMap(const World& world);

}  // namespace gridfuse
