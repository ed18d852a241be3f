// Logical sensors: time per reading on the thesis geometry (28 x 48 local grid) and on a
// 20 m x 20 m local grid; the laser mapper with `free_space: ray` next to MRPT 2.5's
// COccupancyGridMap2D inserting the same scan, in the same run.
//   taskset -c 1 build/bench/gridfuse_mappers_bench   (9 interleaved repetitions by default)
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

#include "camera_blobs.hpp"
#include "laser_endpoints.hpp"
#include "plugin_test_support.hpp"
#include "ratio_reporter.hpp"
#include "sim_lab.hpp"
#include "sonar_grid.hpp"

namespace gridfuse::bench {
namespace {

const GridGeometry kThesis = GridGeometry::centred(140, 240, 5);
const GridGeometry kLarge(400, 400, 5, {-1000, -1000});  // 20 m x 20 m around the robot

// A 19 m square room with eight pillars; the robot at the origin facing +X.
std::vector<Cylinder> pillars() {
  std::vector<Cylinder> p;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4 + 0.2;
    p.push_back({600 * std::cos(a), 600 * std::sin(a), 40, 100, {}});
  }
  return p;
}

float roomRange(double bearing, double max_range) {
  const Eigen::Vector2d d(std::cos(bearing), std::sin(bearing));
  double t = max_range;
  for (int ax = 0; ax < 2; ++ax) {
    if (d[ax] != 0) t = std::min(t, 950.0 / std::abs(d[ax]));
  }
  if (const auto hit = drivers::rayCast(pillars(), {0, 0}, d)) t = std::min(t, *hit);
  return static_cast<float>(t);
}

RangeScan largeScan() {
  RangeScan s;
  s.start_angle = -M_PI / 2;
  s.increment = M_PI / 180;
  s.max_range_cm = 1000;
  for (int n = 0; n < 181; ++n)
    s.ranges_cm.push_back(roomRange(s.start_angle + n * s.increment, 1000));
  return s;
}

RangeScan thesisScan() {
  // The lab scene: the five cylinders seen from x = 60 cm (laser at x = 0).
  const World w = loadWorld(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  RangeScan s;
  s.start_angle = -M_PI / 2;
  s.increment = M_PI / 180;
  s.max_range_cm = 800;
  for (int n = 0; n < 181; ++n) {
    const double a = s.start_angle + n * s.increment;
    const auto hit = drivers::rayCast(w.cylinders, {0, 0}, {std::cos(a), std::sin(a)});
    s.ranges_cm.push_back(static_cast<float>(hit ? *hit : 800));
  }
  return s;
}

void laser(benchmark::State& state, const GridGeometry& g, const RangeScan& scan,
           const std::string& params) {
  plugins::LaserEndpoints l;
  l.configure(testing::contextFor(g),
              testing::paramsFrom(plugins::laserEndpointsInfo().params, params));
  for (auto _ : state) {
    auto out = l.update(scan);
    benchmark::DoNotOptimize(out->grid.data().data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The thesis's stamping alone (endpoints only), then with free space along every beam (the
// default).
void LaserThesis(benchmark::State& s) { laser(s, kThesis, thesisScan(), "{free_space: none}"); }
void LaserThesisRay(benchmark::State& s) { laser(s, kThesis, thesisScan(), "{free_space: ray}"); }
void Laser20m(benchmark::State& s) {
  laser(s, kLarge, largeScan(), "{mount: [0, 0, 0], free_space: none}");
}
// Every beam beyond max_range_cm and no rays: what a reading costs before any mapping (the fresh
// local grid). With rays each beam would still mark the cell it starts in free.
void Laser20mEmpty(benchmark::State& s) {
  laser(s, kLarge, largeScan(), "{mount: [0, 0, 0], max_range_cm: 1, free_space: none}");
}
void Laser20mRay(benchmark::State& s) {
  laser(s, kLarge, largeScan(), "{mount: [0, 0, 0], free_space: ray}");
}

void Mrpt20mRay(benchmark::State& state) {
  mrpt::maps::COccupancyGridMap2D grid(-10, 10, -10, 10, 0.05f);
  mrpt::obs::CObservation2DRangeScan obs;
  const RangeScan scan = largeScan();
  obs.aperture = static_cast<float>(M_PI);
  obs.rightToLeft = true;
  obs.maxRange = 10.0f;
  obs.resizeScan(scan.ranges_cm.size());
  for (std::size_t i = 0; i < scan.ranges_cm.size(); ++i) {
    obs.setScanRange(i, scan.ranges_cm[i] / 100.0f);
    obs.setScanRangeValidity(i, scan.ranges_cm[i] < 1000);
  }
  const mrpt::poses::CPose3D pose(0, 0, 0, 0, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(grid.insertObservation(obs, pose));
  state.SetItemsProcessed(state.iterations());
}

SonarRanges ring(std::vector<double> ranges) {
  SonarRanges s;
  s.max_range_cm = 500;
  for (const double r : ranges) s.transducers.push_back({{}, r});
  return s;
}

void sonar(benchmark::State& state, const GridGeometry& g, const SonarRanges& r) {
  plugins::SonarGrid us;
  us.configure(testing::contextFor(g), testing::paramsFrom(plugins::sonarGridInfo().params, "{}"));
  for (auto _ : state) {
    auto out = us.update(r);
    benchmark::DoNotOptimize(out->grid.data().data());
  }
  state.SetItemsProcessed(state.iterations());
}

void SonarThesis(benchmark::State& s) { sonar(s, kThesis, ring({120, 90, 60, 80, 130, 400})); }
void Sonar20m(benchmark::State& s) { sonar(s, kLarge, ring({420, 390, 360, 380, 430, 480})); }

void CameraThesis(benchmark::State& state) {
  const World w = loadWorld(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  const std::vector<Decoy> decoys = drawDecoys(w, 1);
  drivers::CameraRender cam;
  ImageSet set;
  for (const double pan : {-50.1, -16.7, 16.7, 50.1})
    set.images.push_back(cam.render(w, decoys, {120, 0, 0}, degToRad(pan), false, 3));
  plugins::CameraBlobs c;
  c.configure(testing::contextFor(kThesis),
              testing::paramsFrom(plugins::cameraBlobsInfo().params,
                                  "{erode_iterations: 3, dilate_iterations: 5, area_windows: "
                                  "[[20000, 33000], [600, 1200]]}"));
  for (auto _ : state) {
    auto out = c.update(set);
    benchmark::DoNotOptimize(out->grid.data().data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["images_per_reading"] = 4;
}

BENCHMARK(LaserThesis)->Unit(benchmark::kMicrosecond);
BENCHMARK(LaserThesisRay)->Unit(benchmark::kMicrosecond);
BENCHMARK(Laser20m)->Unit(benchmark::kMicrosecond);
BENCHMARK(Laser20mEmpty)->Unit(benchmark::kMicrosecond);
BENCHMARK(Laser20mRay)->Unit(benchmark::kMicrosecond);
BENCHMARK(Mrpt20mRay)->Unit(benchmark::kMicrosecond);
BENCHMARK(SonarThesis)->Unit(benchmark::kMicrosecond);
BENCHMARK(Sonar20m)->Unit(benchmark::kMicrosecond);
BENCHMARK(CameraThesis)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gridfuse::bench

int main(int argc, char** argv) {
  gridfuse::bench::RatioReporter reporter(
      {{"Laser20mRay", "Mrpt20mRay", 1.0, "GridFuse time per scan / MRPT time per scan"}});
  return gridfuse::bench::runWithRatios(argc, argv, reporter);
}
