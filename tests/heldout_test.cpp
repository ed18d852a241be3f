// Designs on real logs end to end through the CLI: the CARMEN excerpt scored against its own
// withheld scans, a laser split into logical sensors, faults of real sensors, the equivalence
// statistics, and the errors such designs can make.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

using testing::gridfuse;
using testing::slurp;
using Result = testing::CliResult;

class HeldOutDesign : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(dir_ / "s.yaml")
        << "session: {name: excerpt}\n"
           "local_grid: {size_x_cm: 1600, size_y_cm: 1600, origin_x_cm: -800, cell_cm: 10}\n"
           "global_grid: {size: auto, cell_cm: 10}\n"
           "drivers: [{name: log, plugin: carmen_log, params: {file: '" GRIDFUSE_SOURCE_DIR
           "/tests/data/intel_excerpt.log'}}]\n"
           "logical_sensors: [{name: L, plugin: laser_endpoints, input: log/laser, "
           "params: {mount_from_reading: true, stamp_radii_cm: [0], free_space: ray}}]\n"
           "fusion:\n"
           "  - {name: OR, plugin: vote, params: {min_votes: 1}}\n"
           "  - {name: AdpWA1, plugin: adpwa, params: {initial_weights: {L: 1.0}}}\n"
           "  - {name: LogOdds, plugin: log_odds, update: accumulate}\n";
  }
  fs::path design(const std::string& header, const std::string& experiments) {
    std::ofstream(dir_ / "d.yaml") << "design:\n  name: excerpt-heldout\n  base_session: s.yaml\n"
                                      "  algorithms: [OR, AdpWA1, LogOdds]\n  repetitions: 2\n"
                                   << header << "experiments:\n"
                                   << experiments;
    return dir_ / "d.yaml";
  }
  static std::vector<std::vector<std::string>> rows(const std::string& csv) {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      out.push_back(f);
    }
    return out;
  }
};

TEST_F(HeldOutDesign, ScoresEveryMapOnTheWithheldScansAndJobsDoNotMatter) {
  const fs::path d = design(
      "  heldout: {every: 4, min_observations: 2, max_range_cm: 800}\n"
      "  split: {sensor: L, parts: 2, by: random}\n",
      "  - {name: clean}\n"
      "  - {name: noisy, sensors: {L_2: {noise_cm: 20}}}\n"
      "  - {name: blind, sensors: {L_1: {dropout_scans: 1.0}, L_2: {dropout_scans: 1.0}}}\n"
      "  - {name: beams, sensors: {L_1: {dropout_beams: 0.5}}}\n"
      "  - {name: mount, sensors: {L_1: {mount: [0, 0, 5]}}}\n"
      "  - {name: late, sensors: {L_1: {time_offset_s: 0.5}}}\n"
      "  - {name: phantom, sensors: {L_1: {phantom: {count: 100, radius_cm: 30}}}}\n"
      "  - {name: shifted, sensors: {L_2: {shift: [50, 0]}}}\n");
  const Result one =
      gridfuse("evaluate " + d.string() + " --jobs 1 --out " + (dir_ / "a").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const Result two =
      gridfuse("evaluate " + d.string() + " --jobs 2 --out " + (dir_ / "b").string());
  ASSERT_EQ(two.code, 0) << two.out;
  for (const char* f : {"measures.csv", "stats.json", "report.md"})
    EXPECT_EQ(slurp(dir_ / "a" / f), slurp(dir_ / "b" / f)) << f;

  const auto table = rows(slurp(dir_ / "a" / "measures.csv"));
  ASSERT_EQ(table.size(), 1u + 8 * 2 * 3);
  EXPECT_EQ(table[0], (std::vector<std::string>{"experiment", "repetition", "algorithm", "OO", "EE",
                                                "OE", "EO", "cell_accuracy", "brier", "log_loss",
                                                "auc", "boundary_sharpness", "scored_cells"}));
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(table[0].begin(), table[0].end(), name) -
                                    table[0].begin());
  };
  const std::string scored = table[1][col("scored_cells")];
  EXPECT_GT(std::stod(scored), 500);  // the reference scores the same cells for every map
  for (std::size_t r = 1; r < table.size(); ++r) {
    EXPECT_EQ(table[r][col("scored_cells")], scored);
    const double acc = std::stod(table[r][col("cell_accuracy")]);
    if (table[r][0] == "clean") EXPECT_GT(acc, 0.6) << table[r][2];
    // Without a single scan every map is unknown: no cell is right, and p = 0.5 everywhere.
    if (table[r][0] == "blind") {
      EXPECT_EQ(acc, 0.0) << table[r][2];
      EXPECT_DOUBLE_EQ(std::stod(table[r][col("brier")]), 0.25);
    }
  }
  // Noise on one of the two parts changes the maps; the random split differs by repetition.
  const auto value = [&](const std::string& e, const std::string& rep, const std::string& alg) {
    for (const auto& r : table)
      if (r[0] == e && r[1] == rep && r[2] == alg) return r[col("cell_accuracy")];
    return std::string();
  };
  // Every fault changes what the maps are scored as.
  for (const char* e : {"noisy", "beams", "mount", "late", "phantom", "shifted"})
    EXPECT_NE(value("clean", "0", "OR"), value(e, "0", "OR")) << e;
  EXPECT_NE(value("clean", "0", "AdpWA1"), value("clean", "1", "AdpWA1"));

  // Each logical sensor's own map is scored too; the blind parts saw nothing.
  const auto sensors = rows(slurp(dir_ / "a" / "sensor_measures.csv"));
  ASSERT_EQ(sensors.size(), 1u + 8 * 2 * 2);
  EXPECT_EQ(sensors[0][2], "sensor");
  for (std::size_t r = 1; r < sensors.size(); ++r) {
    EXPECT_EQ(sensors[r][col("scored_cells")], scored);
    if (sensors[r][0] == "blind") EXPECT_EQ(std::stod(sensors[r][col("cell_accuracy")]), 0.0);
    if (sensors[r][0] == "clean") EXPECT_GT(std::stod(sensors[r][col("cell_accuracy")]), 0.3);
  }
  const auto s = nlohmann::json::parse(slurp(dir_ / "a" / "stats.json"));
  EXPECT_EQ(s["measures"],
            nlohmann::json({"cell_accuracy", "brier", "log_loss", "auc", "boundary_sharpness"}));
  ASSERT_TRUE(s["equivalence"].is_array());
  bool tost = false, boot = false;
  for (const auto& c : s["equivalence"]) {
    if (c["measure"] == "cell_accuracy" && c.contains("tost")) {
      tost = true;
      EXPECT_EQ(c["tost"]["margin"], 0.02);
      EXPECT_EQ(c["tost"]["n"], 2);
    }
    if (c.contains("bootstrap")) {
      boot = true;
      EXPECT_LE(c["bootstrap"]["ci_low"].get<double>(), c["bootstrap"]["difference"].get<double>());
      EXPECT_GE(c["bootstrap"]["ci_high"].get<double>(),
                c["bootstrap"]["difference"].get<double>());
    }
  }
  EXPECT_TRUE(tost);
  EXPECT_TRUE(boot);
  const std::string md = slurp(dir_ / "a" / "report.md");
  EXPECT_NE(md.find("| noisy | regular | noise 20 cm |"), std::string::npos) << md;
  EXPECT_NE(md.find("Equivalence"), std::string::npos);
}

TEST_F(HeldOutDesign, ExperimentsSplitIntoDifferentNumbersOfParts) {
  const fs::path d = design("  heldout: {split: 0.8}\n  split: {sensor: L, parts: 1, by: chunks}\n",
                            "  - {name: K1}\n"
                            "  - {name: K2, split: {parts: 2}}\n");
  const Result r = gridfuse("evaluate " + d.string() + " --out " + (dir_ / "o").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string md = slurp(dir_ / "o" / "report.md");
  EXPECT_NE(md.find("| K1 | regular | absent |"), std::string::npos) << md;
  EXPECT_NE(md.find("| K2 | regular | regular |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(dir_ / "o" / "maps" / "K2" / "ls_L_2.png"));
}

TEST_F(HeldOutDesign, MistakesAreLocated) {
  struct Case {
    std::string header, experiments, message;
  };
  const std::vector<Case> cases{
      {"  split: {sensor: L, parts: 2}\n", "  - {name: a}\n",
       "d.yaml:6:10: design.split: a split needs heldout: (designs on logs)"},
      {"  heldout: {every: 4, split: 0.5}\n", "  - {name: a}\n",
       "design.heldout: expected either every: N"},
      {"  heldout: {every: 4}\n  split: {sensor: L, parts: 2}\n",
       "  - {name: a, sensors: {L: {noise_cm: 3}}}\n",
       "experiments[0].sensors.L: unknown key (did you mean 'L_1'?); allowed keys: 'L_1', 'L_2'"},
      {"  heldout: {every: 4}\n  split: {sensor: L, parts: 2}\n",
       "  - {name: a, sensors: {L_1: {noise_cm: -3}}}\n",
       "experiments[0].sensors.L_1.noise_cm: must be >= 0"},
      {"  heldout: {every: 4}\n", "  - {name: a, split: {parts: 2}}\n",
       "experiments[0].split: the design names no sensor to split (design.split.sensor)"},
      {"  heldout: {every: 4}\n  split: {sensor: X, parts: 2}\n", "  - {name: a}\n",
       "design.split.sensor: no logical sensor 'X' in the base session"},
      {"  heldout: {every: 4}\n  measures: [brier, OE, scored_cells]\n", "  - {name: a}\n",
       "design.measures[2]: expected OO, EE, OE, EO, cell_accuracy"},
      {"  measures: [brier]\n", "  - {name: a}\n",
       "design.base_session: the base session needs `evaluation: {world: ...}` (the truth map), or "
       "the design `heldout:`"},
      {"  heldout: {every: 4}\n  equivalence_margins: {auc: 0}\n", "  - {name: a}\n",
       "design.equivalence_margins.auc: a margin must be positive"},
  };
  for (const Case& c : cases) {
    const fs::path d = design(c.header, c.experiments);
    const Result r = gridfuse("evaluate " + d.string() + " --check");
    EXPECT_EQ(r.code, 2) << c.header << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.header << c.experiments << r.out;
  }
}

TEST(StatsCli, TostAndBootstrapOnTheUsersOwnNumbers) {
  const fs::path dir = fs::temp_directory_path() / ("gridfuse_stats_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.csv") << "A,B,C\n0.92,0.91,0\n0.93,0.91,0\n0.925,0.91,0\n";
  // Differences 0.01, 0.02, 0.015 (2 degrees of freedom): P(T ≤ (0.015 − 0.03)/se) in closed form.
  Result r =
      gridfuse("stats tost " + (dir / "s.csv").string() + " --pair A B --margin 0.03 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const double t = -0.015 / (0.005 / std::sqrt(3.0));
  EXPECT_NEAR(j["p_upper"].get<double>(), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-9);
  EXPECT_EQ(j["equivalent"], true);
  r = gridfuse("stats tost " + (dir / "s.csv").string() + " --margin 0.03");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("has 3 treatments; name the two to compare"), std::string::npos) << r.out;
  r = gridfuse("stats tost " + (dir / "s.csv").string() + " --pair A D --margin 0.03");
  EXPECT_NE(r.out.find("no treatment 'D'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("it has: A, B, C"), std::string::npos) << r.out;

  std::ofstream(dir / "c.csv") << "row,col,a,b\n0,0,1,0\n0,1,1,1\n12,0,0,0\n";
  r = gridfuse("stats bootstrap " + (dir / "c.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto b = nlohmann::json::parse(r.out);
  EXPECT_EQ(b["blocks"], 2);
  EXPECT_NEAR(b["difference"].get<double>(), 1.0 / 3.0, 1e-15);
  std::ofstream(dir / "bad.csv") << "row,col,a,b\n0,0,1,0\n0,x,1,1\n";
  r = gridfuse("stats bootstrap " + (dir / "bad.csv").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("bad.csv:3: expected row,col"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gridfuse
