#include <gtest/gtest.h>

#include <cmath>

#include "camera_blobs.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::massCentre;
using testing::paramsFrom;

const GridGeometry kLocal = GridGeometry::centred(140, 240, 5);

// A dark 768 × 576 grey image.
Image blank(double pan_deg = 0, Pose2D pose = {}) {
  Image im;
  im.width = 768;
  im.height = 576;
  im.channels = 1;
  im.bytes.assign(768u * 576u, 20);
  im.pan = degToRad(pan_deg);
  im.pose = pose;
  return im;
}

void disc(Image& im, double row, double col, double radius, std::uint8_t v = 230) {
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (std::hypot(y - row, x - col) <= radius)
        im.bytes[static_cast<std::size_t>(y) * im.width + x] = v;
}

void box(Image& im, int r0, int r1, int c0, int c1, std::uint8_t v) {
  for (int y = r0; y < r1; ++y)
    for (int x = c0; x < c1; ++x) im.bytes[static_cast<std::size_t>(y) * im.width + x] = v;
}

// Ground point of pixel (row, col) written out from algorithms.md §4.3, independently of the
// plugin.
Eigen::Vector2d specGround(double row, double col, double pan_deg) {
  const double x = -6.17e-12 * std::pow(row, 5) + 1.59e-8 * std::pow(row, 4) -
                   1.54e-5 * std::pow(row, 3) + 0.007846 * row * row - 2.3348 * row + 406.14;
  const double yr = 60.459 * (col - 385) / (row + 117) + 0.2418;
  const double p = pan_deg * M_PI / 180;
  return {std::cos(p) * x + std::sin(p) * yr, std::sin(p) * x - std::cos(p) * yr};
}

CameraBlobs make(const std::string& yaml) {
  CameraBlobs c;
  c.configure(contextFor(kLocal), paramsFrom(cameraBlobsInfo().params, yaml));
  return c;
}

TEST(CameraBlobs, DiscCentroidMapsToTheCalibratedGroundPointForEveryPan) {
  for (const double pan : {-50.1, -16.7, 16.7, 50.1}) {
    Image im = blank(pan);
    disc(im, 300, 420, 80);
    CameraBlobs cam = make("{}");  // CAM1 defaults
    const auto out = cam.update(ImageSet{{im}});
    ASSERT_TRUE(out);
    ASSERT_EQ(cam.counters()[1].second, 1u) << pan;
    const Eigen::Vector2d expected = specGround(300, 420, pan);
    EXPECT_LT((massCentre(out->grid) - expected).norm(), 2.5)
        << pan << ": " << expected.transpose();
    EXPECT_EQ(out->grid.data().max(0).sum(), 8 * 12);  // every stamp point inside the grid
  }
}

TEST(CameraBlobs, AreaWindowsAcceptAndReject) {
  Image im = blank();
  disc(im, 300, 385, 40);                           // area ≈ 5000 px²
  EXPECT_EQ(BlobDetector{}.detect(im).size(), 0u);  // CAM1 window [15000, 47000]
  BlobDetector d;
  d.area_windows = {{20000, 33000}, {4000, 6000}};
  ASSERT_EQ(d.detect(im).size(), 1u);
  EXPECT_NEAR(d.detect(im)[0].area, M_PI * 40 * 40, 0.03 * M_PI * 40 * 40);
}

TEST(CameraBlobs, ErodeRemovesASpeckAndDilateClosesAGap) {
  BlobDetector d;
  d.area_windows = {{1, 1e6}};
  Image im = blank();
  disc(im, 300, 300, 60);
  box(im, 100, 103, 600, 603, 230);  // 3 × 3 speck
  EXPECT_EQ(d.detect(im).size(), 2u);
  d.erode_iterations = 3;
  EXPECT_EQ(d.detect(im).size(), 1u);

  BlobDetector g;
  g.area_windows = {{1, 1e6}};
  Image split = blank();
  disc(split, 300, 300, 60);
  box(split, 200, 400, 298, 302, 20);  // a 4 px dark gap through the disc
  EXPECT_EQ(g.detect(split).size(), 2u);
  g.dilate_iterations = 3;
  EXPECT_EQ(g.detect(split).size(), 1u);
}

TEST(CameraBlobs, BorderRejection) {
  BlobDetector d;
  d.area_windows = {{1, 1e6}};
  for (const auto& [row, col, kept] :
       {std::tuple{40.0, 385.0, false}, std::tuple{60.0, 385.0, true},
        std::tuple{300.0, 8.0, false}, std::tuple{300.0, 762.0, false},
        std::tuple{570.0, 385.0, false}}) {
    Image im = blank();
    disc(im, row, col, 5);
    EXPECT_EQ(d.detect(im).size(), kept ? 1u : 0u) << row << "," << col;
  }
}

TEST(CameraBlobs, RgbIsConvertedToGrey) {
  Image im = blank();
  im.channels = 3;
  im.bytes.assign(768u * 576u * 3u, 10);
  for (int y = 220; y < 380; ++y)
    for (int x = 305; x < 465; ++x) {
      const std::size_t p = (static_cast<std::size_t>(y) * 768 + x) * 3;
      im.bytes[p] = 250;  // red: grey = 0.299·250 + 0.587·10 + 0.114·10 ≈ 82 < 120
    }
  EXPECT_EQ(BlobDetector{}.detect(im).size(), 0u);
  BlobDetector low;
  low.threshold = 60;
  EXPECT_EQ(low.detect(im).size(), 1u);
}

TEST(CameraBlobs, MotionCompensationUsesTheLastImagePose) {
  Image first = blank(0, {0, 0, 0});
  disc(first, 300, 385, 80);
  const Image last = blank(0, {20, 0, 0});  // robot moved 20 cm forward before the last image
  const Eigen::Vector2d p = specGround(300, 385, 0);
  CameraBlobs with = make("{}"), without = make("{motion_compensation: false}");
  const auto a = with.update(ImageSet{{first, last}});
  const auto b = without.update(ImageSet{{first, last}});
  EXPECT_DOUBLE_EQ(a->pose.x, 20);  // the LGM is expressed in the last image's pose
  EXPECT_LT((massCentre(a->grid) - (p - Eigen::Vector2d(20, 0))).norm(), 2.5);
  EXPECT_LT((massCentre(b->grid) - p).norm(), 2.5);
}

TEST(CameraBlobs, FourPanOrderingDefinesTheReferenceImage) {
  // Even cycles −50 … 50, odd cycles 50 … −50 (algorithms.md §3): the last pan's pose is the
  // reference.
  std::vector<Image> even, odd;
  const double pans[4] = {-50.1, -16.7, 16.7, 50.1};
  for (int k = 0; k < 4; ++k) even.push_back(blank(pans[k], {k * 5.0, 0, 0}));
  for (int k = 0; k < 4; ++k) odd.push_back(blank(pans[3 - k], {k * 5.0, 0, 0}));
  disc(even[0], 300, 385, 80);  // seen at −50.1° from x = 0
  disc(odd[3], 300, 385, 80);   // seen at −50.1° from x = 15
  const auto e = make("{}").update(ImageSet{even});
  const auto o = make("{}").update(ImageSet{odd});
  EXPECT_DOUBLE_EQ(e->pose.x, 15);
  EXPECT_DOUBLE_EQ(o->pose.x, 15);
  const Eigen::Vector2d p = specGround(300, 385, -50.1);
  EXPECT_LT((massCentre(e->grid) - (p - Eigen::Vector2d(15, 0))).norm(), 2.5);
  EXPECT_LT((massCentre(o->grid) - p).norm(), 2.5);
}

TEST(CameraBlobs, BadAreaWindowIsAConfigError) {
  EXPECT_EQ(testing::configureError<CameraBlobs>(cameraBlobsInfo, contextFor(kLocal),
                                                 "{area_windows: [[5, 1]]}"),
            "test.yaml:1:25: params.area_windows[0]: expected 0 <= min <= max");
}

}  // namespace
}  // namespace gridfuse::plugins
