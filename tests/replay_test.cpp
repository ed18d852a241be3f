// Real-data replay end to end through the CLI: the CARMEN excerpt, bad lines, SE(2) pasting.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/io/grid_csv.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

using testing::gridfuse;
using testing::slurp;
using Result = testing::CliResult;

class Replay : public testing::TempDirTest {
 protected:
  fs::path session(const fs::path& log,
                   const std::string& local = "{size_x_cm: 2000, size_y_cm: 2000, cell_cm: 5}") {
    std::ofstream(dir_ / "s.yaml")
        << "session: {name: replay}\nlocal_grid: " << local
        << "\nglobal_grid: {size: auto, cell_cm: 5}\n"
           "drivers: [{name: log, plugin: carmen_log, params: {file: '"
        << log.string()
        << "'}}]\n"
           "logical_sensors: [{name: L, plugin: laser_endpoints, input: log/laser, "
           "params: {mount_from_reading: true, stamp_radii_cm: [0], free_space: ray}}]\n"
           "fusion: [{name: OR, plugin: vote, params: {min_votes: 1}}]\n";
    return dir_ / "s.yaml";
  }
};

TEST_F(Replay, RealCarmenExcerptEndToEnd) {
  const Result r =
      gridfuse("run " + session(GRIDFUSE_SOURCE_DIR "/tests/data/intel_excerpt.log").string() +
               " --out " + (dir_ / "o").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = nlohmann::json::parse(slurp(dir_ / "o" / "manifest.json"));
  EXPECT_EQ(m["cycles"], 28);
  EXPECT_EQ(m["skipped_lines"], 0);
  EXPECT_EQ(m["drivers"][0]["ignored_lines"], 30);
  for (const char* f :
       {"global/OR.csv", "global/OR.pgm", "global/OR.yaml", "global/OR.png", "ls/L.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "o" / f)) << f;
  }
  const Grid::Array g = readCsvFile((dir_ / "o" / "global" / "OR.csv").string());
  EXPECT_GT((g > 0).count(), 2000);  // walls of the lab
}

TEST_F(Replay, BadLinesAreSkippedOrFatalWithStrict) {
  std::string log = slurp(GRIDFUSE_SOURCE_DIR "/tests/data/intel_excerpt.log");
  const auto at = log.find("FLASER 180 ");
  log.replace(at + 11, 4, "x.yz");  // a non-numeric range in the first scan
  const fs::path bad = dir_ / "bad.log";
  std::ofstream(bad) << log;
  const long line = std::count(log.begin(), log.begin() + static_cast<long>(at), '\n') + 1;
  Result r = gridfuse("run " + session(bad).string() + " --out " + (dir_ / "o").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + bad.string() + ":" + std::to_string(line) +
                       ": FLASER: range 0 is not a number"),
            std::string::npos)
      << r.out;
  const auto m = nlohmann::json::parse(slurp(dir_ / "o" / "manifest.json"));
  EXPECT_EQ(m["skipped_lines"], 1);
  EXPECT_EQ(m["cycles"], 27);
  r = gridfuse("run " + session(bad).string() + " --strict --out " + (dir_ / "s").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(
      r.out.find(bad.string() + ":" + std::to_string(line) + ": FLASER: range 0 is not a number"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "s" / "manifest.json"));
}

TEST_F(Replay, RotatedScanIsPastedAtItsWorldPosition) {
  // Robot at (2.01 m, 1.01 m) facing +Y (90°); beam 1 points straight ahead, 3 m: the wall cell is
  // at world (2.01, 4.01) m. Beam 0 (to the robot's right) is a no-return reading.
  const fs::path log = dir_ / "rot.log";
  std::ofstream(log)
      << "FLASER 2 90.0 3.0 2.01 1.01 1.5707963267948966 2.01 1.01 1.5707963267948966 1 h 1\n";
  const Result r = gridfuse("run " + session(log).string() + " --out " + (dir_ / "o").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Grid::Array g = readCsvFile((dir_ / "o" / "global" / "OR.csv").string());
  const std::string yaml = slurp(dir_ / "o" / "global" / "OR.yaml");
  double ox = 0, oy = 0;
  ASSERT_EQ(std::sscanf(yaml.substr(yaml.find("origin: [")).c_str(), "origin: [%lf, %lf", &ox, &oy),
            2)
      << yaml;
  // Exactly one occupied cell, within one cell of (201, 401) cm: the robot position is floored
  // to the 5 cm lattice and the rotated local grid is resampled nearest-cell (algorithms.md
  // §2.2, 2.3).
  ASSERT_EQ((g > 0).count(), 1);
  Eigen::Index row = 0, col = 0;
  (void)g.maxCoeff(&row, &col);
  const double cx = ox * 100 + 5.0 * static_cast<double>(row) + 2.5,
               cy = oy * 100 + 5.0 * static_cast<double>(col) + 2.5;
  EXPECT_LT(std::hypot(cx - 201, cy - 401), 5 * std::sqrt(2.0)) << cx << ", " << cy;
}

TEST_F(Replay, TheNumberOfThreadsChangesNoOutput) {
  // The shipped Intel session (two lasers, OR, accumulating LogOdds and Evidential, AdpWA1,
  // growing maps, rotated pastes) on the excerpt: one thread and four write the same bytes.
  const std::string run =
      "run " GRIDFUSE_SOURCE_DIR
      "/configs/intel_lab.yaml --set drivers[log].params.file=" GRIDFUSE_SOURCE_DIR
      "/tests/data/intel_excerpt.log";
  for (const char* threads : {"1", "4"}) {
    const Result r =
        gridfuse(run + " --threads " + threads + " --out " + (dir_ / threads).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "1")) {
    if (!e.is_regular_file() || e.path().filename() == "manifest.json") continue;
    ASSERT_EQ(slurp(e.path()), slurp(dir_ / "4" / fs::relative(e.path(), dir_ / "1"))) << e.path();
    ++compared;
  }
  EXPECT_GT(compared, 25);
  const auto m = nlohmann::json::parse(slurp(dir_ / "4" / "manifest.json"));
  EXPECT_EQ(m["cycles"], 28);
}

TEST_F(Replay, AtTheMapsHeadingTheMapsMatchTheRobotsHeading) {
  // The shipped Intel session with a local grid centred on the robot, its local grids turned with
  // the robot (pasted resampled) and kept at the map's heading (pasted cell for cell): every
  // occupied cell of either OR map lies within one cell of an occupied cell of the other; at the
  // map's heading one thread and four write the same bytes.
  const std::string run =
      "run " GRIDFUSE_SOURCE_DIR
      "/configs/intel_lab.yaml --set drivers[log].params.file=" GRIDFUSE_SOURCE_DIR
      "/tests/data/intel_excerpt.log --set local_grid.origin_x_cm=-1000";
  for (const auto& [heading, threads] : {std::pair{"robot", "1"}, {"map", "1"}, {"map", "4"}}) {
    const Result r =
        gridfuse(run + " --set local_grid.heading=" + heading + " --threads " + threads +
                 " --out " + (dir_ / (std::string(heading) + threads)).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "map1")) {
    if (!e.is_regular_file() || e.path().filename() == "manifest.json") continue;
    ASSERT_EQ(slurp(e.path()), slurp(dir_ / "map4" / fs::relative(e.path(), dir_ / "map1")))
        << e.path();
    ++compared;
  }
  EXPECT_GT(compared, 25);
  struct Map {
    Grid::Array cells;
    Eigen::Vector2d origin;  // [cells]
  };
  const auto load = [&](const std::string& run_dir) {
    const fs::path g = dir_ / run_dir / "global";
    const std::string yaml = slurp(g / "OR.yaml");
    double ox = 0, oy = 0;
    EXPECT_EQ(
        std::sscanf(yaml.substr(yaml.find("origin: [")).c_str(), "origin: [%lf, %lf", &ox, &oy), 2);
    return Map{readCsvFile((g / "OR.csv").string()), Eigen::Vector2d(ox, oy) / 0.05};
  };
  const Map robot = load("robot1"), map = load("map1");
  const auto near = [](const Map& a, const Map& b) {  // a's occupied cells near one of b's
    const Eigen::Vector2d shift = a.origin - b.origin;
    const long dr = std::lround(shift.x()), dc = std::lround(shift.y());
    long occupied = 0, matched = 0;
    for (Eigen::Index i = 0; i < a.cells.rows(); ++i) {
      for (Eigen::Index j = 0; j < a.cells.cols(); ++j) {
        if (a.cells(i, j) <= 0) continue;
        ++occupied;
        bool found = false;
        for (long di = -1; di <= 1 && !found; ++di) {
          for (long dj = -1; dj <= 1 && !found; ++dj) {
            const long bi = i + dr + di, bj = j + dc + dj;
            found = bi >= 0 && bj >= 0 && bi < b.cells.rows() && bj < b.cells.cols() &&
                    b.cells(bi, bj) > 0;
          }
        }
        matched += found ? 1 : 0;
      }
    }
    EXPECT_GT(occupied, 2000);
    return static_cast<double>(matched) / static_cast<double>(std::max(1L, occupied));
  };
  EXPECT_GT(near(robot, map), 0.99);
  EXPECT_GT(near(map, robot), 0.99);
}

}  // namespace
}  // namespace gridfuse
