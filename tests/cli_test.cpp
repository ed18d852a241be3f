// End-to-end tests through the real `gridfuse` binary, its plugin loader and shipped configs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "cli_support.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

using testing::gridfuse;
using testing::slurp;
using Result = testing::CliResult;

const std::string kLab = GRIDFUSE_SOURCE_DIR "/configs/thesis_lab.yaml";

class ThesisLab : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("gridfuse_cli_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    // On four threads: `SameSeedGivesByteIdenticalOutputs` repeats the run on one.
    const Result r = gridfuse("run " + kLab + " --threads 4 --out " + (*dir_ / "a").string());
    ASSERT_EQ(r.code, 0) << r.out;
    world_ = new World(loadWorld(GRIDFUSE_SOURCE_DIR "/configs/worlds/thesis_lab.yaml"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete world_;
  }
  static Grid::Array map(const std::string& rel, const fs::path& run = "a") {
    return readCsvFile((*dir_ / run / rel).string());
  }
  // Distance [cm] from the centre of global cell (i, j) to the nearest cylinder surface / centre.
  static double toSurface(int i, int j) {
    double best = 1e9;
    for (const Cylinder& c : world_->cylinders) {
      best = std::min(best, std::abs(std::hypot(5 * i + 2.5 - c.x_cm, 5 * j + 2.5 - 120 - c.y_cm) -
                                     c.diameter_cm / 2));
    }
    return best;
  }
  static double toCentre(int i, int j) {
    double best = 1e9;
    for (const Cylinder& c : world_->cylinders)
      best = std::min(best, std::hypot(5 * i + 2.5 - c.x_cm, 5 * j + 2.5 - 120 - c.y_cm));
    return best;
  }
  static inline fs::path* dir_ = nullptr;
  static inline World* world_ = nullptr;
};

TEST_F(ThesisLab, RunsTo400cmWithAboutThirtyEightCycles) {
  const auto m = nlohmann::json::parse(slurp(*dir_ / "a" / "manifest.json"));
  EXPECT_EQ(m["status"], "ok");
  EXPECT_GE(m["cycles"].get<int>(), 30);
  EXPECT_LE(m["cycles"].get<int>(), 46);
  EXPECT_GE(m["distance_cm"].get<double>(), 400);
  EXPECT_LT(m["distance_cm"].get<double>(), 410);
  EXPECT_EQ(m["end_reason"], "distance");
  EXPECT_EQ(m["plugins"].size(), 20u);  // 1 driver, 7 logical sensors, 12 fusion instances
  for (const char* f : {"OR", "AND", "MOST", "AFL", "AdpWA1", "AdpWA2", "AdpWA3", "AdpWA4",
                        "LogOdds", "AdpWA-agreement", "Evidential", "Evidential-learnt"}) {
    for (const char* ext : {".csv", ".pgm", ".yaml", ".png"}) {
      EXPECT_TRUE(fs::exists(*dir_ / "a" / "global" / (std::string(f) + ext))) << f << ext;
    }
    EXPECT_TRUE(fs::exists(*dir_ / "a" / "measures" / (std::string(f) + ".csv"))) << f;
  }
  // Probabilistic and evidential algorithms also write their layers.
  for (const char* f : {"global/LogOdds.probability.csv", "global/LogOdds.probability.pgm",
                        "global/LogOdds.probability.yaml", "global/Evidential.probability.pgm",
                        "global/Evidential.conflict.csv", "global/Evidential.conflict.png",
                        "ls/LASER1.pgm", "ls/LASER1.yaml"}) {
    EXPECT_TRUE(fs::exists(*dir_ / "a" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(*dir_ / "a" / "global" / "LogOdds.log_odds.csv"));  // internal name
  // The maps are trinary: the lab's evidence has free and unknown cells in every global map.
  const Grid::Array or_map = map("global/OR.csv");
  EXPECT_GT((or_map > 0).count(), 0);
  EXPECT_GT((or_map == kFree).count(), 0);
  EXPECT_GT((or_map == kUnknown).count(), 0);
  const std::string summary = slurp(*dir_ / "a" / "summary.md");
  EXPECT_NE(summary.find("| AdpWA1 |"), std::string::npos);
  EXPECT_NE(summary.find("| LASER1 |"), std::string::npos);
}

TEST_F(ThesisLab, SameSeedGivesByteIdenticalOutputs) {
  // Whatever the number of threads.
  ASSERT_EQ(gridfuse("run " + kLab + " --threads 1 --out " + (*dir_ / "b").string()).code, 0);
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(*dir_ / "a")) {
    if (!e.is_regular_file() || e.path().filename() == "manifest.json") continue;
    const fs::path other = *dir_ / "b" / fs::relative(e.path(), *dir_ / "a");
    ASSERT_EQ(slurp(e.path()), slurp(other)) << e.path();
    ++compared;
  }
  EXPECT_GT(compared, 60);
  ASSERT_EQ(gridfuse("run " + kLab + " --seed 2 --out " + (*dir_ / "c").string()).code, 0);
  EXPECT_NE(slurp(*dir_ / "a" / "ls" / "CAM2.csv"), slurp(*dir_ / "c" / "ls" / "CAM2.csv"));
}

TEST_F(ThesisLab, LaserMarksAreTightOnTheCylinders) {
  // Error budget: 4 cm stamp + 3.5 cm half cell diagonal + laser noise (±1.5 cm systematic,
  // σ 0.5) + odometry drift, plus the thesis's whole-cell flooring of the robot position when
  // pasting (algorithms.md §2.2, up to 5 cm). Most marks are within 10 cm, none beyond 15 cm.
  const Grid::Array l = map("ls/LASER1.csv");
  int cells = 0, within10 = 0;
  for (int i = 0; i < l.rows(); ++i)
    for (int j = 0; j < l.cols(); ++j)
      if (l(i, j) > 0) {
        ++cells;
        within10 += toSurface(i, j) <= 10.0;
        EXPECT_LE(toSurface(i, j), 15.0) << i << "," << j;
      }
  EXPECT_GT(cells, 5 * 8);  // every cylinder is marked
  EXPECT_GE(within10, 0.9 * cells) << within10 << " of " << cells;
}

TEST_F(ThesisLab, SonarDrawsWideArcs) {
  const Grid::Array us = map("ls/US1.csv"), laser = map("ls/LASER1.csv");
  int far = 0, total = 0;
  for (int i = 0; i < us.rows(); ++i)
    for (int j = 0; j < us.cols(); ++j)
      if (us(i, j) > 0) {
        ++total;
        far += toSurface(i, j) > 10.0;
      }
  EXPECT_GT(total, 0);
  // Arcs spread beyond the objects' surfaces, unlike the laser's marks.
  EXPECT_GT(far, total / 5) << far << " of " << total;
  EXPECT_GT(total, (laser > 0).count() / 2);
}

TEST_F(ThesisLab, CamerasSeeCylindersAndDecoys) {
  const Grid::Array cam1 = map("ls/CAM1.csv"), cam2 = map("ls/CAM2.csv");
  int near_cylinder = 0, away = 0;
  for (int i = 0; i < cam1.rows(); ++i)
    for (int j = 0; j < cam1.cols(); ++j) {
      if (cam1(i, j) > 0 && toCentre(i, j) < 20) ++near_cylinder;
      if (cam2(i, j) > 0 && toCentre(i, j) > 40) ++away;  // decoys lie away from the cylinders
    }
  EXPECT_GT(near_cylinder, 10);
  EXPECT_GT(away, 10);
}

// FNV-1a 64-bit hash, as tests/data/thesis_lab_count_view.txt was made.
std::string fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

TEST_F(ThesisLab, ThesisAlgorithmsSeeTheCountsTheyWereWrittenFor) {
  // Golden hashes from the run before evidence grids: every thesis algorithm's global map on the
  // count view and its measures byte for byte, and every per-sensor map on the count view.
  std::ifstream golden(GRIDFUSE_SOURCE_DIR "/tests/data/thesis_lab_count_view.txt");
  ASSERT_TRUE(golden);
  std::string line;
  int checked = 0;
  while (std::getline(golden, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string rel = line.substr(0, line.find(' ')), want = line.substr(line.find(' ') + 1);
    std::string text;
    if (rel.starts_with("measures/")) {
      text = slurp(*dir_ / "a" / rel);
    } else {
      const Grid::Array a = map(rel);
      for (int i = 0; i < a.rows(); ++i) {
        for (int j = 0; j < a.cols(); ++j) {
          if (j) text += ',';
          text += std::to_string(std::max(a(i, j), 0));
        }
        text += '\n';
      }
    }
    EXPECT_EQ(fnv1a(text), want) << rel;
    ++checked;
  }
  EXPECT_EQ(checked, 25);
}

TEST_F(ThesisLab, ScoreAndTruthReadMapServerPairs) {
  // A run's own map_server pair read back as a truth map has the CSV's classes, and scores
  // perfectly against itself; the AND map against the OR map's known cells misses occupied.
  const fs::path g = *dir_ / "a" / "global";
  const Result t = gridfuse("truth " + (g / "OR.yaml").string() + " --json");
  ASSERT_EQ(t.code, 0) << t.out;
  const auto j = nlohmann::json::parse(t.out);
  const Grid::Array or_map = map("global/OR.csv");
  EXPECT_EQ(j["occupied"], (or_map > 0).count());
  EXPECT_EQ(j["free"], (or_map == kFree).count());
  EXPECT_EQ(j["unknown"], (or_map == kUnknown).count());
  const auto score = [&](const std::string& m, const std::string& truth) {
    const Result r =
        gridfuse("score " + (g / m).string() + " --truth " + (g / truth).string() + " --json");
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(r.out);
  };
  const auto self = score("OR.yaml", "OR.yaml");
  EXPECT_DOUBLE_EQ(self["OO"].template get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(self["EE"].get<double>(), 1.0);
  const auto a = score("AND.yaml", "OR.yaml");
  EXPECT_LT(a["OO"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(a["OE"].get<double>(), 0.0);  // AND never marks what OR leaves free
  // A CSV map cannot be aligned with a map_server reference.
  const Result bad =
      gridfuse("score " + (g / "OR.csv").string() + " --truth " + (g / "OR.yaml").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("has no origin or resolution"), std::string::npos) << bad.out;
}

TEST_F(ThesisLab, LightsOffStopsTheCameraMarks) {
  ASSERT_EQ(gridfuse("run " + kLab + " --set drivers[0].params.lights_off_from_cycle=0 --out " +
                     (*dir_ / "dark").string())
                .code,
            0);
  for (const char* cam : {"CAM1", "CAM2", "CAM3"}) {
    EXPECT_EQ(map(std::string("ls/") + cam + ".csv", "dark").max(0).sum(), 0) << cam;
  }
  ASSERT_EQ(gridfuse("run " + kLab + " --set drivers[0].params.lights_off_from_cycle=15 --out " +
                     (*dir_ / "dusk").string())
                .code,
            0);
  // Cycle 15 happens at x ≈ 155 cm; the camera sees at most 140 cm ahead of the robot.
  const Grid::Array c = map("ls/CAM2.csv", "dusk");
  EXPECT_GT(c.max(0).sum(), 0);
  EXPECT_EQ(c.bottomRows(c.rows() - 62).max(0).sum(), 0);
  EXPECT_EQ(map("ls/LASER1.csv", "dusk").max(0).sum(), map("ls/LASER1.csv").max(0).sum());
}

TEST(Cli, UnknownCommandsGetASuggestion) {
  const Result r = gridfuse("rnu configs/thesis_lab.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("error: unknown command 'rnu'; did you mean 'run'?"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("commands: run validate plugins evaluate"), std::string::npos) << r.out;
  const Result far = gridfuse("frobnicate");
  EXPECT_EQ(far.code, 2);
  EXPECT_EQ(far.out.find("did you mean"), std::string::npos) << far.out;
}

TEST(Cli, UnknownFlagsGetASuggestion) {
  const Result r = gridfuse("evaluate " GRIDFUSE_SOURCE_DIR
                            "/configs/experiments/adpwa.yaml --jbos 2 --repetiton=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("error: unknown option '--jbos' (did you mean '--jobs'?)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("error: unknown option '--repetiton' (did you mean '--repetitions'?)"),
            std::string::npos)
      << r.out;
}

TEST(Cli, ShortFlags) {
  // -s is --set, -o is --out: a two-cycle lab run through them.
  const fs::path out = fs::temp_directory_path() / ("gridfuse_short_" + std::to_string(::getpid()));
  const Result r = gridfuse("run " + kLab + " -s session.end.cycles=2 -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("session thesis-lab: 2 cycles, "), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  fs::remove_all(out);
}

TEST(Cli, RunAndValidateSpeakJson) {
  const fs::path out = fs::temp_directory_path() / ("gridfuse_json_" + std::to_string(::getpid()));
  const Result v = gridfuse("validate " + kLab + " --json");
  ASSERT_EQ(v.code, 0) << v.out;
  const auto vj = nlohmann::json::parse(v.out);
  EXPECT_EQ(vj["status"], "ok");
  EXPECT_EQ(vj["logical_sensors"].size(), 7u);
  EXPECT_EQ(vj["fusion"][0]["name"], "OR");
  EXPECT_EQ(vj["pose_channel"], "lab/pose");
  // stdout is the JSON document alone (no progress lines).
  const std::string cmd = std::string(GRIDFUSE_CLI) + " run " + kLab +
                          " -s session.end.cycles=2 --json -o " + out.string() + " 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
  EXPECT_EQ(::pclose(p), 0);
  const auto rj = nlohmann::json::parse(text);
  EXPECT_EQ(rj["cycles"], 2);
  EXPECT_EQ(rj["end_reason"], "cycles");
  EXPECT_EQ(rj["out"], out.string());
  fs::remove_all(out);
}

TEST(Cli, ProgressIsPlainLinesWithPercentageWhenNotATerminal) {
  const fs::path out = fs::temp_directory_path() / ("gridfuse_prog_" + std::to_string(::getpid()));
  const Result r = gridfuse("run " + kLab + " -o " + out.string());  // stderr is a pipe here
  ASSERT_EQ(r.code, 0) << r.out;
  const std::regex line(
      R"(\ncycle \d+ +\d+%  ETA (\d+ s|\d+ min \d+ s)  [\d.]+ (cm|m)  [\d.]+ cycles/s\n)");
  EXPECT_TRUE(std::regex_search(r.out, line)) << r.out;
  EXPECT_EQ(r.out.find('\r'), std::string::npos);  // no redrawn line
  fs::remove_all(out);
}

TEST(Cli, EveryConfigurationErrorOfAFileInOneRun) {
  const fs::path dir =
      fs::temp_directory_path() / ("gridfuse_cli_all_" + std::to_string(::getpid()));
  fs::create_directories(dir / "worlds");
  fs::copy_file(GRIDFUSE_SOURCE_DIR "/configs/worlds/thesis_lab.yaml",
                dir / "worlds" / "thesis_lab.yaml", fs::copy_options::overwrite_existing);
  std::string lab = slurp(kLab);
  const auto edit = [&](const std::string& from, const std::string& to) {
    ASSERT_NE(lab.find(from), std::string::npos) << from;
    lab.replace(lab.find(from), from.size(), to);
  };
  // Five independent mistakes: two in one sensor's parameters, one in another sensor, a fusion
  // parameter and a fusion plugin's name.
  edit("{combine: or}", "{combine: and, range_cm: 3}");
  edit("params: {stride: 1}", "params: {stride: 0}");
  edit("{min_votes: 1}", "{min_votes: some}");
  edit("plugin: vote, params: {min_votes: all}", "plugin: voet, params: {min_votes: all}");
  std::ofstream(dir / "bad.yaml") << lab;
  const Result r = gridfuse("validate " + (dir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.out;  // the first error is a configuration error
  for (const char* e : {"logical_sensors[0].params.combine: expected 'or' or 'probabilistic'",
                        "logical_sensors[0].params.range_cm: unknown key",
                        "logical_sensors[2].params.stride: value 0 is outside",
                        "fusion[0].params.min_votes: expected 'majority', 'all' or an integer",
                        "fusion[1].plugin: unknown fusion plugin 'voet' (did you mean 'vote'?)"}) {
    EXPECT_NE(r.out.find(e), std::string::npos) << e << "\n" << r.out;
  }
  std::size_t lines = 0;
  for (std::size_t at = r.out.find("error: "); at != std::string::npos;
       at = r.out.find("error: ", at + 1))
    ++lines;
  EXPECT_EQ(lines, 5u) << r.out;
  // A file that is not a map of sections is one error, not one per missing section.
  std::ofstream(dir / "scalar.yaml") << "just a scalar\n";
  const Result scalar = gridfuse("validate " + (dir / "scalar.yaml").string());
  EXPECT_EQ(scalar.code, 2);
  EXPECT_NE(scalar.out.find("scalar.yaml:1:1: expected a map of sections"), std::string::npos)
      << scalar.out;
  EXPECT_EQ(scalar.out.find("error: ", scalar.out.find("error: ") + 1), std::string::npos)
      << scalar.out;
  fs::remove_all(dir);
}

TEST(Cli, ConfigErrorsNameFileLineColumn) {
  const fs::path dir =
      fs::temp_directory_path() / ("gridfuse_cli_err_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string lab = slurp(kLab);
  lab.replace(lab.find("{combine: or}"), 13, "{combine: and}");
  std::ofstream(dir / "bad.yaml") << lab;
  // Worlds are found relative to the session file.
  fs::create_directories(dir / "worlds");
  fs::copy_file(GRIDFUSE_SOURCE_DIR "/configs/worlds/thesis_lab.yaml",
                dir / "worlds" / "thesis_lab.yaml", fs::copy_options::overwrite_existing);
  Result r = gridfuse("validate " + (dir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.yaml:21:73: logical_sensors[0].params.combine: expected 'or' or "
                       "'probabilistic', got 'and'"),
            std::string::npos)
      << r.out;
  std::string unknown = slurp(kLab);
  unknown.replace(unknown.find("plugin: sonar_grid"), 18, "plugin: sonar_gird");
  std::ofstream(dir / "unknown.yaml") << unknown;
  r = gridfuse("validate " + (dir / "unknown.yaml").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unknown logical-sensor plugin 'sonar_gird' (did you mean 'sonar_grid'?); "
                       "available logical-sensor plugins: "
                       "camera_blobs, laser_endpoints, sonar_grid"),
            std::string::npos)
      << r.out;
  r = gridfuse("run " + kLab + " --set session.end.cycles=oops --out " + (dir / "o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.out.find("--set session.end.cycles: session.end.cycles: expected an integer, got 'oops'"),
      std::string::npos)
      << r.out;
  EXPECT_EQ(gridfuse("run").code, 2);
  fs::remove_all(dir);
}

TEST(Cli, SetOverridesAndSaveCycles) {
  const fs::path dir =
      fs::temp_directory_path() / ("gridfuse_cli_set_" + std::to_string(::getpid()));
  const Result r = gridfuse("run " + kLab +
                            " --set 'session.end={cycles: 4}' --save-cycles --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 cycles"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "cycles" / "0003" / "ls_CAM1.csv"));
  EXPECT_TRUE(fs::exists(dir / "cycles" / "0003" / "fused_AdpWA1.csv"));
  EXPECT_FALSE(fs::exists(dir / "cycles" / "0004"));
  fs::remove_all(dir);
}

TEST(Cli, LiveAddsAFoxgloveSinkAndItsErrorsAreLocated) {
  const fs::path dir =
      fs::temp_directory_path() / ("gridfuse_cli_live_" + std::to_string(::getpid()));
  Result r = gridfuse("run " + kLab + " --live nonsense --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--live nonsense: expected [HOST:]PORT"), std::string::npos) << r.out;
  // The entry is the session's like any other: --set reaches it, errors inside it name --live.
  r = gridfuse("run " + kLab + " --live 127.0.0.1:0 --set 'sinks[live].params.max_rate_hz=-1'" +
               " --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(
      r.out.find("--set sinks[live].params.max_rate_hz: sinks[0].params.max_rate_hz: value -1"),
      std::string::npos)
      << r.out;
  r = gridfuse("run " + kLab + " --live 999.0.0.1:0 --out " + dir.string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("instance 'live' (plugin 'foxglove') failed in start: '999.0.0.1' is not "
                       "an IP address"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  // With nobody watching, the run is the run without the sink, plus the sink in the manifest.
  r = gridfuse("run " + kLab + " --live 127.0.0.1:0 --set 'session.end={cycles: 3}' --out " +
               dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("live view 'live': ws://127.0.0.1:"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(slurp(dir / "manifest.json"));
  EXPECT_EQ(m["sinks"][0]["name"], "live");
  EXPECT_EQ(m["sinks"][0]["cycles_declined"], 3);
  // Nor are the final maps: no client could see them (no subscriber, no linger).
  EXPECT_EQ(m["sinks"][0]["frames_offered"], 0);
  EXPECT_EQ(m["sinks"][0]["frames_delivered"], 0);
  fs::remove_all(dir);
}

TEST(Cli, PluginsListsEveryShippedPlugin) {
  const Result r = gridfuse("plugins --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& p : j["plugins"]) names.push_back(p["name"]);
  std::sort(names.begin(), names.end());
  for (const char* n : {"adpwa", "afl", "camera_blobs", "carmen_log", "evidential", "foxglove",
                        "laser_endpoints", "log_odds", "sim_lab", "sonar_grid", "vote"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  EXPECT_EQ(j["rejected"].size(), 0u);
  for (const auto& p : j["plugins"]) {
    for (const auto& q : p["params"])
      EXPECT_FALSE(q["description"].get<std::string>().empty()) << p["name"];
  }
  EXPECT_EQ(gridfuse("plugins").code, 0);
}

}  // namespace
}  // namespace gridfuse
