// The Intel map built twice in one run: by GridFuse's fastest single-sensor log-odds session
// (bench/intel_logodds.yaml) and by MRPT 2.5's COccupancyGridMap2D fed the same scans in the same
// poses. Both sides include parsing the log. Prints the median wall time of each over R runs,
// their ratio, and how the two maps' occupied / free / unknown classes agree.
//   GRIDFUSE_DATA_PATH=DIR build/bench/gridfuse_intel_vs_mrpt bench/intel_logodds.yaml
//   build/plugins \
//       [R] [MRPT_CUT_M]
// MRPT_CUT_M is MRPT's maxDistanceInsertion (default 10 m, the session's cut).
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "gridfuse/session/allocator.hpp"
#include "gridfuse/session/session.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using gridfuse::Grid;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The scans into MRPT's map: each beam set out from the sensor pose, beams evenly over the
// aperture as MRPT spreads them (the first beam's bearing and the increment kept exactly).
mrpt::maps::COccupancyGridMap2D mrptMap(const gridfuse::ScanLog& log, double cut_m) {
  mrpt::maps::COccupancyGridMap2D map(-10, 10, -10, 10, 0.05f);  // grows as the scans reach out
  map.insertionOptions.maxDistanceInsertion = static_cast<float>(cut_m);
  mrpt::obs::CObservation2DRangeScan obs;
  for (const gridfuse::RangeScan& s : log.scans) {
    const std::size_t n = s.ranges_cm.size();
    if (n < 2) continue;
    const double aperture = std::abs(s.increment) * static_cast<double>(n - 1);
    obs.aperture = static_cast<float>(aperture);
    obs.rightToLeft = s.increment > 0;
    obs.maxRange = static_cast<float>(s.max_range_cm / 100.0);
    // MRPT's beam 0 is at −aperture/2 in the sensor frame (rightToLeft): turn the sensor so that
    // it lands on the scan's first bearing.
    const double first = s.increment > 0 ? s.start_angle : s.start_angle + s.increment * (n - 1);
    obs.sensorPose = mrpt::poses::CPose3D(s.mount.x / 100.0, s.mount.y / 100.0, 0.0,
                                          s.mount.yaw + first + aperture / 2, 0.0, 0.0);
    obs.resizeScan(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float r = s.ranges_cm[i];
      const bool valid = std::isfinite(r) && r >= 0 && r < s.max_range_cm;
      obs.setScanRange(i, valid ? r / 100.0f : 0.0f);
      obs.setScanRangeValidity(i, valid);
    }
    map.insertObservation(
        obs, mrpt::poses::CPose3D(s.pose.x / 100.0, s.pose.y / 100.0, 0.0, s.pose.yaw, 0.0, 0.0));
  }
  return map;
}

int classOf(std::int32_t v) { return v > 0 ? 0 : v == gridfuse::kFree ? 1 : 2; }
// MRPT's cells hold the probability of being free.
int classOf(float p_free) { return p_free < 0.5f ? 0 : p_free > 0.5f ? 1 : 2; }

}  // namespace

int main(int argc, char** argv) {
  gridfuse::keepFreedMapsInTheHeap();  // as the gridfuse CLI does
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SESSION.yaml PLUGIN_DIR [RUNS] [MRPT_CUT_M]\n", argv[0]);
    return 2;
  }
  const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const double cut_m = argc > 4 ? std::atof(argv[4]) : 10.0;
  try {
    gridfuse::SearchPath sp;
    sp.cli = {argv[2]};
    gridfuse::PluginRegistry registry(sp.resolve());
    std::vector<double> ours, theirs;
    Grid grid(gridfuse::GridGeometry(1, 1, 1.0, {0.0, 0.0}));
    std::unique_ptr<mrpt::maps::COccupancyGridMap2D> mrpt;
    int scans = 0;
    for (int k = 0; k < runs; ++k) {  // interleaved, so both see the same machine
      const auto t0 = Clock::now();
      const gridfuse::SessionConfig cfg = gridfuse::loadSession(argv[1]);
      gridfuse::Session session(cfg, registry);
      const gridfuse::RunResult rr = session.run({});
      const auto t1 = Clock::now();
      ours.push_back(seconds(t0, t1));
      grid = session.fusedGlobal(cfg.fusion.front().name);
      scans = rr.cycles;
      const auto t2 = Clock::now();
      const gridfuse::SessionConfig again = gridfuse::loadSession(argv[1]);
      const gridfuse::ScanLog log =
          gridfuse::collectScans(again, registry, again.logical_sensors.front().input);
      auto map = std::make_unique<mrpt::maps::COccupancyGridMap2D>(mrptMap(log, cut_m));
      const auto t3 = Clock::now();
      theirs.push_back(seconds(t2, t3));
      mrpt = std::move(map);
    }
    // Agreement over the cells either map knows, on GridFuse's cells (MRPT's cell at each centre).
    std::array<std::array<long, 3>, 3> n{};
    const gridfuse::GridGeometry& g = grid.geometry();
    for (int i = 0; i < g.rows(); ++i) {
      for (int j = 0; j < g.cols(); ++j) {
        const Eigen::Vector2d c = g.cellCenter({i, j}) / 100.0;
        ++n[static_cast<std::size_t>(classOf(grid(i, j)))][static_cast<std::size_t>(
            classOf(mrpt->getPos(static_cast<float>(c.x()), static_cast<float>(c.y()))))];
      }
    }
    const long known = [&] {
      long s = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s += (a < 2 || b < 2) ? n[a][b] : 0;
      return s;
    }();
    const double a = median(ours), b = median(theirs);
    std::printf("intel log, %d scans, median of %d interleaved runs (parsing included):\n", scans,
                runs);
    std::printf("  GridFuse %s: %.3f s (%.0f scans/s)\n", argv[1], a, scans / a);
    std::printf("  MRPT COccupancyGridMap2D:  %.3f s (%.0f scans/s)\n", b, scans / b);
    std::printf("  ratio GridFuse / MRPT: %.2f (target <= 3)\n", a / b);
    std::printf(
        "  classes over %ld cells either map knows (rows GridFuse, columns MRPT; occupied, "
        "free, unknown):\n",
        known);
    const char* names[3] = {"occupied", "free", "unknown"};
    for (int r = 0; r < 3; ++r) {
      std::printf("    %-9s", names[r]);
      for (int c = 0; c < 3; ++c) {
        if (r == 2 && c == 2) {
          std::printf("        —");  // neither knows it: not counted
        } else {
          std::printf(" %8.4f", known > 0 ? static_cast<double>(n[r][c]) / known : 0.0);
        }
      }
      std::printf("\n");
    }
    std::printf("  same class: %.4f of the known cells\n",
                known > 0 ? static_cast<double>(n[0][0] + n[1][1]) / known : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
