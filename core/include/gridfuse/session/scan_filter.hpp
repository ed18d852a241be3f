#pragma once

// Scans of a real range sensor as one logical sensor sees them: which scans of its input it maps
// (a held-out protocol withholds some, a split shares the rest among several logical sensors) and
// the faults a real sensor can have, each seeded. Evaluation designs on logs set these; a session
// file does not.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/pose.hpp"
#include "gridfuse/reading/builtin.hpp"

namespace gridfuse {

/// The scans of one input channel in arrival order: when each arrived and the pose it carries.
struct ScanTrack {
  std::vector<double> time_s;
  std::vector<Pose2D> pose;

  /// The pose at `t` [s], interpolated between the neighbouring scans (clamped at both ends).
  [[nodiscard]] GRIDFUSE_API Pose2D poseAt(double t) const;
};

/// One fault of a real range sensor.
struct ScanFault {
  enum class Kind {
    kNoise,       ///< Gaussian range noise, standard deviation `value` [cm]
    kDropBeams,   ///< each beam lost with probability `value`
    kDropScans,   ///< each scan lost with probability `value`
    kMount,       ///< the mount is off by `mount` (x, y [cm], yaw [rad]) from what the scan says
    kTimeOffset,  ///< the scan is paired with the pose `value` [s] later (earlier if negative)
    kPhantom,     ///< `count` phantom discs of radius `value` [cm] that every beam can hit
  };
  Kind kind = Kind::kNoise;
  double value = 0.0;
  Pose2D mount;
  int count = 0;
};

/// Which scans one logical sensor maps, and how they are damaged.
struct ScanFilter {
  std::string sensor;  ///< the logical sensor's name
  /// Per scan index of its input (0, 1, ... in arrival order): 1 = mapped. Null: every scan;
  /// indices past the end are not mapped.
  std::shared_ptr<const std::vector<std::uint8_t>> scans;
  int beam_every = 1, beam_phase = 0;  ///< beams kept: index % beam_every == beam_phase
  /// [cm] cut-off (0: none): readings at or beyond it that are not no-return readings are
  /// dropped, and the scan's maximum range becomes it (no-return readings clear up to it).
  double max_range_cm = 0.0;
  std::vector<ScanFault> faults;
  /// The input's scans, needed by time offsets (poses at other times) and phantoms (placed
  /// around the trajectory).
  std::shared_ptr<const ScanTrack> track;
};

/// A filter at work in one session: its own generator, seeded from the session.
class GRIDFUSE_API ScanFilterState {
 public:
  ScanFilterState(ScanFilter filter, std::uint64_t seed);

  /// The scan as the logical sensor sees it, or `std::nullopt` when it does not map this one.
  /// `index` counts the input's scans from 0, `time_s` is when this one arrived.
  [[nodiscard]] std::optional<RangeScan> apply(const RangeScan& scan, std::uint64_t index,
                                               double time_s);

 private:
  struct Phantom {
    Eigen::Vector2d centre;  ///< [cm], world frame
    double radius_cm;
  };
  ScanFilter filter_;
  std::mt19937_64 rng_;
  std::vector<Phantom> phantoms_;  ///< every phantom fault's discs
};

}  // namespace gridfuse
