// The evaluation harness and the statistics subcommands, end to end through the CLI.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "gridfuse/stats/stats.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

using testing::gridfuse;
using testing::slurp;
using Result = testing::CliResult;

class Evaluate : public testing::TempDirTest {
 protected:
  fs::path design(const std::string& body) {
    std::ofstream(dir_ / "d.yaml") << "design:\n  name: small\n  base_session: " GRIDFUSE_SOURCE_DIR
                                      "/configs/thesis_lab.yaml\n"
                                   << body;
    return dir_ / "d.yaml";
  }
};

const char* kSmall =
    "  algorithms: [OR, MOST, AFL]\n  repetitions: 2\nexperiments:\n"
    "  - {name: faulty, sensors: {LASER1: full, CAM2: {shift: [40, 40]}}}\n"
    "  - {name: dark, environment: {lights_off_from_cycle: 0}}\n";

TEST_F(Evaluate, TwoExperimentsTwoRepetitionsEndToEndAndJobsDoNotMatter) {
  const fs::path d = design(kSmall);
  const Result one =
      gridfuse("evaluate " + d.string() + " --jobs 1 --out " + (dir_ / "j1").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const Result two =
      gridfuse("evaluate " + d.string() + " --jobs 2 --out " + (dir_ / "j2").string());
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_EQ(slurp(dir_ / "j1" / "measures.csv"), slurp(dir_ / "j2" / "measures.csv"));
  EXPECT_EQ(slurp(dir_ / "j1" / "stats.json"), slurp(dir_ / "j2" / "stats.json"));
  EXPECT_EQ(slurp(dir_ / "j1" / "report.md"), slurp(dir_ / "j2" / "report.md"));
  // measures.csv: header + 2 experiments × 2 repetitions × 3 algorithms.
  std::istringstream csv(slurp(dir_ / "j1" / "measures.csv"));
  std::string line;
  int lines = 0;
  std::getline(csv, line);
  EXPECT_EQ(line, "experiment,repetition,algorithm,OO,EE,OE,EO");
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 12);
  const auto s = nlohmann::json::parse(slurp(dir_ / "j1" / "stats.json"));
  EXPECT_EQ(s["tests"].size(), 8u);  // 2 experiments × 4 measures
  EXPECT_EQ(s["critical_value"]["method"], "exact");
  EXPECT_TRUE(s["volr"].is_object());
  for (const char* f : {"report.html", "maps/truth.png", "maps/faulty/AFL.png",
                        "maps/dark/ls_CAM1.png", "plots/faulty_AFL.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "j1" / f)) << f;
  }
  const std::string html = slurp(dir_ / "j1" / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  // Faults reach the sessions: the full LASER1 map is occupied everywhere the robot went.
  // (OR marks every cell where any sensor does, so its OE is high in 'faulty'.)
  EXPECT_NE(slurp(dir_ / "j1" / "report.md").find("| faulty | regular | regular | full |"),
            std::string::npos);
}

TEST_F(Evaluate, SubsetOfExperimentsAndRepetitions) {
  const fs::path d = design(kSmall);
  // Two workers set up sessions from the same design at once, every time: run it a few times
  // (workers once shared the base session's YAML tree, which yaml-cpp does not allow).
  for (int i = 0; i < 4; ++i) {
    const Result r = gridfuse("evaluate " + d.string() + " --jobs 2 --experiments dark " +
                              "--repetitions 3 --out " + (dir_ / "o").string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const auto s = nlohmann::json::parse(slurp(dir_ / "o" / "stats.json"));
  EXPECT_EQ(s["experiments"], nlohmann::json::array({"dark"}));
  EXPECT_EQ(s["repetitions"], 3);
  EXPECT_TRUE(s["volr"].is_null());
  EXPECT_EQ(
      gridfuse("evaluate " + d.string() + " --experiments nope --out " + (dir_ / "x").string())
          .code,
      2);
}

TEST_F(Evaluate, DesignErrorsAreLocated) {
  const fs::path d =
      design("  algorithms: [OR, MOSTLY]\nexperiments:\n  - {sensors: {US9: empty}}\n");
  const Result r = gridfuse("evaluate " + d.string() + " --check");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("d.yaml:4:20: design.algorithms[1]: no fusion instance 'MOSTLY' in the base "
                       "session; it has: OR, "
                       "AND, MOST, AFL, AdpWA1"),
            std::string::npos)
      << r.out;
  const fs::path d2 =
      design("  algorithms: [OR, MOST]\nexperiments:\n  - {sensors: {US9: empty}}\n");
  const Result r2 = gridfuse("evaluate " + d2.string() + " --check");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("d.yaml:6:16: experiments[0].sensors.US9: unknown key (did you mean "
                        "'US1'?); allowed keys: 'US1', 'US2'"),
            std::string::npos)
      << r2.out;
}

TEST(StatsCli, SubcommandsPrintWhatTheLibraryComputes) {
  const fs::path f =
      fs::temp_directory_path() / ("gridfuse_scores_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(f) << "A,B,C\n1,2,3\n1,3,2\n1,2,3\n2,1,3\n";
  Result r = gridfuse("stats friedman " + f.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["statistic"].get<double>(), 4.5, 1e-12);
  EXPECT_EQ(j["rank_sums"]["C"], 11.0);
  r = gridfuse("stats friedman " + f.string() + " --lower-is-better --json");
  EXPECT_EQ(nlohmann::json::parse(r.out)["rank_sums"]["C"], 5.0);
  std::ofstream(f) << "A,B\n1,x\n";
  r = gridfuse("stats friedman " + f.string());
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.out.find(":2: 'x' is not a number"), std::string::npos) << r.out;
  fs::remove(f);

  j = nlohmann::json::parse(gridfuse("stats critical-value --k 5 --n 6 --alpha 0.05 --json").out);
  EXPECT_EQ(j["method"], "exact");
  EXPECT_EQ(j["value"], 15.0);
  EXPECT_NEAR(j["achieved_alpha"].get<double>(), 0.049,
              0.001);  // the thesis's α ≈ 0.049 for k = 5, n = 6
  j = nlohmann::json::parse(gridfuse("stats critical-value --k 12 --n 40 --json").out);
  EXPECT_EQ(j["method"], "large-sample");
  j = nlohmann::json::parse(gridfuse("stats sign-test --wins 13 --losses 3 --json").out);
  EXPECT_NEAR(j["p_value"].get<double>(), 2.0 * 697 / 65536, 1e-12);
  j = nlohmann::json::parse(
      gridfuse("stats volr --exp-min 50 --exp-max 90 --rep-min 3 --rep-max 20 --json").out);
  EXPECT_TRUE(j["experiments_differ"].get<bool>());
  EXPECT_EQ(gridfuse("stats").code, 2);
}

TEST(StatsCli, TruthAndScore) {
  const fs::path t =
      fs::temp_directory_path() / ("gridfuse_truth_" + std::to_string(::getpid()) + ".csv");
  Result r = gridfuse("truth " GRIDFUSE_SOURCE_DIR "/configs/worlds/thesis_lab.yaml --out " +
                      t.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], 107);
  EXPECT_EQ(j["cols"], 48);
  EXPECT_GT(j["occupied"].get<int>(), 5 * 25);
  j = nlohmann::json::parse(
      gridfuse("score " + t.string() + " --truth " + t.string() + " --json").out);
  EXPECT_EQ(j["OO"], 1.0);
  EXPECT_EQ(j["EE"], 1.0);
  EXPECT_EQ(j["OE"], 0.0);
  EXPECT_EQ(j["EO"], 0.0);
  fs::remove(t);
}

}  // namespace
}  // namespace gridfuse
