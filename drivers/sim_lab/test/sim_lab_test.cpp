#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "camera_blobs.hpp"
#include "plugin_test_support.hpp"
#include "sim_lab.hpp"

namespace gridfuse::drivers {
namespace {

using testing::contextFor;
using testing::massCentre;
using testing::paramsFrom;

const GridGeometry kLocal = GridGeometry::centred(140, 240, 5);

struct Capture final : DriverOutput {
  std::vector<std::pair<std::string, Reading>> got;
  void publishReading(const std::string& ch, Reading v) override {
    got.emplace_back(ch, std::move(v));
  }
};

std::filesystem::path writeWorld(const std::string& name, const std::string& body) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("gridfuse_sim_" + std::to_string(::getpid()) + name);
  std::ofstream(p) << body;
  return p;
}

SimLab makeSim(const std::filesystem::path& world, const std::string& extra = "",
               std::uint64_t seed = 1) {
  SimLab s;
  PluginContext ctx = contextFor(kLocal);
  ctx.seed = seed;
  s.configure(ctx,
              paramsFrom(simLabInfo().params, "{world: '" + world.string() + "'" + extra + "}"));
  return s;
}

template <typename T>
std::vector<T> stepAll(SimLab& sim, int steps, const std::string& channel) {
  std::vector<T> out;
  for (int i = 0; i < steps && sim.nextTime(); ++i) {
    Capture c;
    sim.step(c);
    for (auto& [ch, v] : c.got)
      if (ch == channel) out.push_back(v.template as<T>());
  }
  return out;
}

TEST(RayCast, ExactCircleIntersection) {
  const std::vector<Cylinder> c{{100, 0, 20, 50, {}}};
  EXPECT_NEAR(*rayCast(c, {0, 0}, {1, 0}), 90, 1e-12);
  EXPECT_NEAR(*rayCast(c, {0, 6}, {1, 0}), 100 - 8,
              1e-12);  // chord at 6 cm off-axis: 10² − 6² = 8²
  EXPECT_FALSE(rayCast(c, {0, 11}, {1, 0}));
  EXPECT_FALSE(rayCast(c, {0, 0}, {-1, 0}));
}

TEST(SimCamera, RenderedObjectsAreDetectedWithin5cmForAllFourPans) {
  const World base = loadWorld(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  CameraRender cam;
  for (const double pan_deg : {-50.1, -16.7, 16.7, 50.1}) {
    const double pan = degToRad(pan_deg);
    const Pose2D robot{150, 0, 0};
    // 95 cm along the pan: inside CAM1's area window, clear of the calibration's fold near 76 cm.
    const Eigen::Vector2d rel(95 * std::cos(pan), 95 * std::sin(pan));
    World w = base;
    w.cylinders = {{robot.x + rel.x(), rel.y(), 25, 50, {230, 70, 50}}};
    const Image im = cam.render(w, {}, robot, pan, false, 7);
    plugins::CameraBlobs cam1;
    cam1.configure(contextFor(kLocal), paramsFrom(plugins::cameraBlobsInfo().params, "{}"));
    const auto lg = cam1.update(ImageSet{{im}});
    EXPECT_LT((massCentre(lg->grid) - rel).norm(), 5.0) << "cylinder, pan " << pan_deg;
    // A large light-brown decoy at the same place, seen by CAM3's settings.
    World d = base;
    d.cylinders.clear();
    const std::vector<Decoy> decoys{
        {robot.x + rel.x(), rel.y(), 25, 0.3, {215, 175, 125}, "large"}};
    const Image im2 = cam.render(d, decoys, robot, pan, false, 8);
    plugins::CameraBlobs cam3;
    cam3.configure(contextFor(kLocal),
                   paramsFrom(plugins::cameraBlobsInfo().params,
                              "{threshold: 150, erode_iterations: 3, dilate_iterations: 4, "
                              "area_windows: [[20000, 33000], [8000, 20000]]}"));
    EXPECT_LT((massCentre(cam3.update(ImageSet{{im2}})->grid) - rel).norm(), 5.0)
        << "decoy, pan " << pan_deg;
    // Lights off: nothing is bright enough any more.
    const Image dark = cam.render(w, {}, robot, pan, true, 9);
    EXPECT_EQ(cam1.update(ImageSet{{dark}})->grid.data().max(0).sum(), 0) << pan_deg;
  }
}

TEST(SimLaser, EndpointsLieOnTheCylinderSurface) {
  const auto wf = writeWorld("laser.yaml",
                             "floor: {length_cm: 574, width_cm: 240}\n"
                             "cylinders: [{x_cm: 150, y_from_right_cm: 130, diameter_cm: 25}]\n");
  SimLab sim = makeSim(wf, ", sonar_s: 0, camera_pan_s: 0");
  const auto scans = stepAll<RangeScan>(sim, 3, "laser");
  ASSERT_EQ(scans.size(), 3u);
  for (const RangeScan& s : scans) {
    const double t = s.pose.stamp;
    const Pose2D truth{10 * t, 0, 0};
    int hits = 0;
    for (std::size_t n = 0; n < s.ranges_cm.size(); ++n) {
      if (s.ranges_cm[n] >= s.max_range_cm) continue;
      ++hits;
      const double a = s.start_angle + static_cast<double>(n) * s.increment;
      const Eigen::Vector2d e = truth.compose(s.mount).apply(
          {s.ranges_cm[n] * std::cos(a), s.ranges_cm[n] * std::sin(a)});
      EXPECT_NEAR((e - Eigen::Vector2d(150, 10)).norm(), 12.5, 1.5 + 4 * 0.5) << n;
    }
    EXPECT_GT(hits, 5);
  }
  std::filesystem::remove(wf);
}

TEST(SimSonar, NearestSurfaceInTheLobeAndDecoysAreInvisible) {
  // Transducer 3 sits at (−49, 2.5) looking 10° left; a cylinder straight along its axis.
  const double d = 100, bearing = degToRad(10);
  const double cx = -49 + (d + 12.5) * std::cos(bearing), cy = 2.5 + (d + 12.5) * std::sin(bearing);
  const auto wf =
      writeWorld("sonar.yaml", "floor: {length_cm: 574, width_cm: 240}\ncylinders: [{x_cm: " +
                                   std::to_string(cx + 0.35 * 10) +
                                   ", y_from_right_cm: " + std::to_string(cy + 120) +
                                   ", diameter_cm: 25}]\n"
                                   "decoys: [{name: big, count: 30, size_cm: [20, 30], "
                                   "region: {x_cm: [0, 574], y_from_right_cm: [0, 240]}}]\n");
  SimLab sim =
      makeSim(wf, ", laser_s: 0, camera_pan_s: 0, sonar_specular_prob: 0, sonar_sigma_cm: 0");
  const auto r =
      stepAll<SonarRanges>(sim, 1, "sonar");  // first reading at t = 0.35 s: robot at x = 3.5
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].transducers[2].range_cm, d, 0.5);
  // Transducer 6 looks 50° right: nothing there but decoys, which the sonar cannot see.
  EXPECT_DOUBLE_EQ(r[0].transducers[5].range_cm, 500);
  std::filesystem::remove(wf);
}

TEST(SimLab, ScheduleAndPanOrder) {
  SimLab sim = makeSim(GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml");
  std::vector<std::string> order;
  std::vector<double> first_pans;
  for (int i = 0; i < 6; ++i) {
    Capture c;
    const double t = *sim.nextTime();
    sim.step(c);
    for (auto& [ch, v] : c.got) {
      if (ch == "pose") continue;
      order.push_back(ch);
      if (ch == "camera") {
        const auto& set = v.as<ImageSet>();
        ASSERT_EQ(set.images.size(), 4u);
        EXPECT_NEAR(set.images.back().pose.stamp, t, 1e-9);
        first_pans.push_back(radToDeg(set.images.front().pan));
      }
    }
  }
  EXPECT_EQ(order,
            (std::vector<std::string>{"sonar", "laser", "camera", "sonar", "laser", "camera"}));
  EXPECT_NEAR(first_pans[0], -50.1, 1e-9);  // even camera cycle
  EXPECT_NEAR(first_pans[1], 50.1, 1e-9);   // odd: reversed
}

TEST(SimLab, DecoysDependOnTheSeedOnly) {
  const std::string w = GRIDFUSE_CONFIG_DIR "/worlds/thesis_lab.yaml";
  SimLab a = makeSim(w, "", 11), b = makeSim(w, "", 11), c = makeSim(w, "", 12);
  ASSERT_FALSE(a.decoys().empty());
  EXPECT_EQ(a.decoys()[0].x_cm, b.decoys()[0].x_cm);
  EXPECT_NE(a.decoys()[0].x_cm, c.decoys()[0].x_cm);
}

}  // namespace
}  // namespace gridfuse::drivers
