// Bad input end to end through the real CLI: output folders, YAML, names, sizes, poses, plugin
// folders and statistics. Each test is a regression test of a defect that once crashed, hung,
// allocated without bound or wrote outside --out.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_support.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

using testing::gridfuse;
using testing::slurp;
using Result = testing::CliResult;

const std::string kLab = GRIDFUSE_SOURCE_DIR "/configs/thesis_lab.yaml";
const std::string kExcerpt = GRIDFUSE_SOURCE_DIR "/tests/data/intel_excerpt.log";

class BadInput : public testing::TempDirTest {
 protected:
  // A replay session of `log` (size: auto) with extra `session:` keys.
  fs::path replay(const fs::path& log, const std::string& session_extra = "",
                  const std::string& name = "replay") {
    std::ofstream(dir_ / "s.yaml")
        << "session: {name: " << name << session_extra
        << "}\nlocal_grid: {size_x_cm: 2000, size_y_cm: 2000, cell_cm: 5}\n"
           "global_grid: {size: auto, cell_cm: 5}\n"
           "drivers: [{name: log, plugin: carmen_log, params: {file: '"
        << log.string()
        << "'}}]\n"
           "logical_sensors: [{name: L, plugin: laser_endpoints, input: log/laser, "
           "params: {mount_from_reading: true, stamp_radii_cm: [0], free_space: ray}}]\n"
           "fusion: [{name: OR, plugin: vote, params: {min_votes: 1}}]\n";
    return dir_ / "s.yaml";
  }
  // The excerpt with field `field` (1-based) of line `line` replaced by `value`.
  fs::path editedLog(int line, int field, const std::string& value) {
    std::istringstream in(slurp(kExcerpt));
    std::ofstream out(dir_ / "edited.log");
    int n = 0;
    for (std::string l; std::getline(in, l);) {
      if (++n == line) {
        std::istringstream f(l);
        std::string w, joined;
        for (int k = 1; f >> w; ++k) joined += (k > 1 ? " " : "") + (k == field ? value : w);
        l = joined;
      }
      out << l << "\n";
    }
    return dir_ / "edited.log";
  }
  std::string run(const fs::path& session, const std::string& extra = "") {
    return "run " + session.string() + " --out " + (dir_ / "o").string() + " " + extra;
  }
};

// --- Output folders ----------------------------------------------------------------------------

TEST_F(BadInput, ANonEmptyFolderWithoutARunIsRefusedUnlessForced) {
  fs::create_directories(dir_ / "o");
  std::ofstream(dir_ / "o" / "thesis.tex") << "precious";
  Result r = gridfuse(run(replay(kExcerpt)));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is not empty and holds no GridFuse run"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(dir_ / "o" / "thesis.tex"), "precious");
  r = gridfuse(run(replay(kExcerpt), "--force"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "thesis.tex"));
  EXPECT_TRUE(fs::exists(dir_ / "o" / "manifest.json"));
}

TEST_F(BadInput, ASecondRunReplacesTheFirstWhole) {
  ASSERT_EQ(gridfuse(run(replay(kExcerpt))).code, 0);
  std::ofstream(dir_ / "o" / "global" / "OLD.csv") << "1\n";  // as if from a session since edited
  const Result r = gridfuse(run(replay(kExcerpt)));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "global" / "OLD.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "o" / ".gridfuse-run"));
  for (const auto& e : fs::directory_iterator(dir_)) {  // no staging folder left beside it
    EXPECT_EQ(e.path().filename().string().find(".staging-"), std::string::npos) << e.path();
  }
}

TEST_F(BadInput, AStagingFolderOfADeadProcessIsRemoved) {
  const fs::path stale = dir_ / ".o.staging-999999999";
  fs::create_directories(stale / "global");
  std::ofstream(stale / "global" / "x.csv.tmp.999999999") << "half";
  ASSERT_EQ(gridfuse(run(replay(kExcerpt))).code, 0);
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(BadInput, AnInterruptedRunLeavesNothingBehind) {
  ASSERT_EQ(gridfuse(run(replay(kExcerpt))).code, 0);
  const std::string before = slurp(dir_ / "o" / "manifest.json");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string out = (dir_ / "o").string();
    ::execl(GRIDFUSE_CLI, GRIDFUSE_CLI, "run", kLab.c_str(), "--realtime", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path staging = dir_ / (".o.staging-" + std::to_string(pid));
  for (int i = 0; i < 200 && !fs::exists(staging); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(staging));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(slurp(dir_ / "o" / "manifest.json"), before);  // the earlier run, untouched
}

// --- Names that become paths -----------------------------------------------------------------

TEST_F(BadInput, NamesThatWouldLeaveTheOutputFolderAreRefused) {
  for (const char* name : {"'../../x'", "/abs/path", "'.hidden'", "'a b'"}) {
    const Result r = gridfuse("validate " + replay(kExcerpt, "", name).string());
    EXPECT_EQ(r.code, 2) << name << r.out;
    EXPECT_NE(r.out.find("session.name: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("names become file names"), std::string::npos) << r.out;
  }
  std::ofstream(dir_ / "d.yaml") << "design: {name: d, base_session: " << kLab
                                 << ", algorithms: [OR, AND]}\n"
                                    "experiments: [{name: ../../escape}]\n";
  const Result r = gridfuse("evaluate " + (dir_ / "d.yaml").string() + " --check");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("d.yaml:2:22: experiments[0].name: '../../escape': names become file names"),
            std::string::npos)
      << r.out;
}

// --- YAML ------------------------------------------------------------------------------------

TEST_F(BadInput, DuplicateKeysAreErrorsAtTheSecondKey) {
  std::string text = slurp(replay(kExcerpt));
  text.replace(text.find("{name: replay}"), 14, "{name: replay, name: other}");
  std::ofstream(dir_ / "s.yaml") << text;
  const Result r = gridfuse("validate " + (dir_ / "s.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("s.yaml:1:25: duplicate key 'name' (first given at line 1)"),
            std::string::npos)
      << r.out;
}

TEST_F(BadInput, DeepNestingIsAnErrorNotACrash) {
  std::ofstream(dir_ / "deep.yaml")
      << "session: " << std::string(100000, '[') << std::string(100000, ']') << "\n";
  Result r = gridfuse("validate " + (dir_ / "deep.yaml").string());
  EXPECT_EQ(r.code, 2) << r.out.substr(0, 300);
  EXPECT_NE(r.out.find("deep.yaml:1:"), std::string::npos) << r.out.substr(0, 300);
  EXPECT_NE(r.out.find("nested"), std::string::npos) << r.out.substr(0, 300);
  std::ofstream(dir_ / "deep.yaml")
      << "session: " << std::string(100, '[') << std::string(100, ']') << "\n";
  r = gridfuse("validate " + (dir_ / "deep.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nested deeper than 64 levels"), std::string::npos) << r.out;
}

TEST_F(BadInput, AFolderWhereAFileIsExpectedIsNamed) {
  fs::create_directories(dir_ / "logdir");
  const Result r = gridfuse(run(replay(dir_ / "logdir")));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("logdir: expected a log file, found a folder"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("underflow"), std::string::npos);
}

TEST_F(BadInput, MapImagesAndGridsThatAreFoldersOrHugeAreNamed) {
  fs::create_directories(dir_ / "img.pgm");
  std::ofstream(dir_ / "m.yaml") << "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  Result r = gridfuse("truth " + (dir_ / "m.yaml").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("img.pgm: expected a map image, found a folder"), std::string::npos)
      << r.out;
  fs::remove(dir_ / "img.pgm");
  std::ofstream(dir_ / "img.pgm") << "P2\n100000 100000\n255\n0 0 0\n";  // 10^10 pixels claimed
  r = gridfuse("truth " + (dir_ / "m.yaml").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("implausible size 100000 x 100000"), std::string::npos) << r.out;
  std::ofstream(dir_ / "img.pgm") << "P2\n8000 8000\n255\n0 0 0\n";  // allowed size, 3 pixels
  r = gridfuse("truth " + (dir_ / "m.yaml").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("truncated: 64000000 pixels expected"), std::string::npos) << r.out;
}

TEST_F(BadInput, AGlobalGridSmallerThanTheTruthMapIsAConfigurationError) {
  std::string lab = slurp(kLab);
  const std::string from = "size_x_cm: 800";
  ASSERT_NE(lab.find(from), std::string::npos);
  lab.replace(lab.find(from), from.size(), "size_x_cm: 100");
  const std::string worlds = GRIDFUSE_SOURCE_DIR "/configs/worlds/";
  for (std::size_t at; (at = lab.find(" worlds/")) != std::string::npos;)
    lab.replace(at, 8, " " + worlds);
  std::ofstream(dir_ / "lab.yaml") << lab;
  const Result r = gridfuse("validate " + (dir_ / "lab.yaml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("evaluation.world: the truth map of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("has 107 x 48 cells; global_grid has only 20 x 48"), std::string::npos)
      << r.out;
}

// --- Sizes and poses -------------------------------------------------------------------------

TEST_F(BadInput, HugeGridsAreRefusedBeforeAllocating) {
  std::string text = slurp(replay(kExcerpt));
  text.replace(text.find("{size: auto, cell_cm: 5}"), 24,
               "{size_x_cm: 200000, size_y_cm: 250000, cell_cm: 5}");  // 10^9 + cells
  std::ofstream(dir_ / "s.yaml") << text;
  Result r = gridfuse("validate " + (dir_ / "s.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("s.yaml:3:14: global_grid: 40000 x 50000 = 2000000000 cells is more than "
                       "session.limits.max_map_cells (67108864)"),
            std::string::npos)
      << r.out;
  text.replace(text.find("200000"), 6, "1e30");
  std::ofstream(dir_ / "s.yaml") << text;
  r = gridfuse("validate " + (dir_ / "s.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("X extent 1e+30 cm is 2e+29 cells of 5 cm; at most 1.07374e+09 per side"),
            std::string::npos)
      << r.out;
}

TEST_F(BadInput, AFarPoseStopsTheGrowthAndIsNamed) {
  // Line 10 is the first FLASER; field 183 its laser x [m]: 100 km away.
  const fs::path log = editedLog(10, 183, "100000");
  Result r = gridfuse(run(replay(log)));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("cycle 1: the global maps would grow to 2000793 x 830 cells, more than "
                       "session.limits.max_map_cells (67108864): the robot's poses span x from "
                       "68 cm (" +
                       log.string() + ":22) to 10000000 cm (" + log.string() + ":10)"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  // The limit is the user's to set: the first cycle alone fits a smaller one.
  r = gridfuse(run(replay(log, ", limits: {max_map_cells: 1000}"), "--set session.end.cycles=1"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("cycle 0: the global maps would grow to 715 x 715 cells, more than "
                       "session.limits.max_map_cells (1000)"),
            std::string::npos)
      << r.out;
}

TEST_F(BadInput, CoordinatesBeyondAThousandKilometresAreCorruptLines) {
  const fs::path log = editedLog(10, 183, "1e307");
  const Result r = gridfuse(run(replay(log)));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(log.string() + ":10: FLASER: field 183 ('x') is out of range: '1e307' m"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "o" / "manifest.json"))["skipped_lines"], 1);
}

TEST_F(BadInput, ALogWithoutUsableScansIsADataError) {
  std::ofstream(dir_ / "empty.log") << "# nothing\nPARAM robot_frontlaser_offset 0.0 nohost 0\n";
  const Result r = gridfuse(run(replay(dir_ / "empty.log")));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("empty.log: no usable laser messages of the selected types (FLASER; 0 "
                       "malformed lines skipped)"),
            std::string::npos)
      << r.out;
}

TEST_F(BadInput, WorldFilesCannotAskForUnboundedWork) {
  const std::string world = slurp(GRIDFUSE_SOURCE_DIR "/configs/worlds/thesis_lab.yaml");
  const auto check = [&](const std::string& from, const std::string& to, const std::string& want) {
    std::string w = world;
    const auto at = w.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    w.replace(at, from.size(), to);
    std::ofstream(dir_ / "w.yaml") << w;
    const Result r = gridfuse("truth " + (dir_ / "w.yaml").string());
    EXPECT_EQ(r.code, 2) << to << r.out;
    EXPECT_NE(r.out.find(want), std::string::npos) << to << r.out;
  };
  check("radius_step_cm: 1,", "radius_step_cm: 1e-300,", "samples; at most 100000000");
  check("radius_cm: 15,", "radius_cm: 1e9,", "samples; at most 100000000");
  check("count: 8,", "count: 2000000000,", "decoys[0].count: must be within 0 to 100000");
}

// --- Plugin folders ------------------------------------------------------------------------

TEST_F(BadInput, ADamagedLibraryInAPluginFolderIsRefusedByName) {
  const std::string good = slurp(GRIDFUSE_BUILD_PLUGIN_DIR "/libgridfuse_vote.so");
  fs::create_directories(dir_ / "p");
  // Section header table pointing past the end; then every section header's name offset huge.
  std::string a = good;
  a.replace(0x28, 8, std::string("\xff\xff\xff\x7f\0\0\0\0", 8));
  std::ofstream(dir_ / "p" / "libdamaged_shoff.so", std::ios::binary) << a;
  std::string b = good.substr(0, good.size() / 2);  // truncated
  std::ofstream(dir_ / "p" / "libdamaged_cut.so", std::ios::binary) << b;
  std::ofstream(dir_ / "p" / "libnot_elf.so") << "INPUT(-lfoo)\n";  // a linker script
  // A refusal whose text (the file name) is not UTF-8 must not break the JSON listing.
  std::ofstream(dir_ / "p" / "lib\xff\xfe.so", std::ios::binary) << b;
  const Result r = gridfuse("plugins --plugin-path " + (dir_ / "p").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("libdamaged_shoff.so: it is a damaged ELF file: section header table "
                       "beyond the end of the file"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("libdamaged_cut.so: it is a damaged ELF file"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("libnot_elf.so"), std::string::npos) << r.out;  // not a library: ignored
  EXPECT_NE(r.out.find("vote"), std::string::npos);  // the real plugins are still listed
  const Result j = gridfuse("plugins --json --plugin-path " + (dir_ / "p").string());
  EXPECT_EQ(j.code, 0);
  const auto listing = nlohmann::json::parse(j.out.substr(j.out.find('{')));
  EXPECT_EQ(listing["rejected"].size(), 3u) << j.out;
}

TEST_F(BadInput, AStrippedPluginIsStillFound) {
  // The scan reads .dynsym as well as .symtab, so `strip` (as packagers do) keeps a plugin usable.
  fs::create_directories(dir_ / "p");
  fs::copy_file(GRIDFUSE_BUILD_PLUGIN_DIR "/libgridfuse_vote.so", dir_ / "p" / "libvote_s.so");
  if (std::system(("strip " + (dir_ / "p" / "libvote_s.so").string() + " 2>/dev/null").c_str()))
    GTEST_SKIP() << "no strip";
  const Result r = gridfuse("plugins --json --plugin-path " + (dir_ / "p").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"file\": \"" + (dir_ / "p" / "libvote_s.so").string() + "\""),
            std::string::npos)
      << r.out;
}

TEST_F(BadInput, ARelativePluginPathIsRelativeToTheSessionFile) {
  fs::create_directories(dir_ / "mine");
  fs::copy_file(GRIDFUSE_BUILD_PLUGIN_DIR "/libgridfuse_vote.so", dir_ / "mine" / "libvote2.so");
  std::string text = slurp(replay(kExcerpt));
  text.replace(text.find("plugin: vote"), 12, "plugin: mine/libvote2.so");
  std::ofstream(dir_ / "s.yaml") << text;
  const Result r = gridfuse("validate " + (dir_ / "s.yaml").string());  // cwd is elsewhere
  EXPECT_EQ(r.code, 0) << r.out;
}

// --- Statistics ------------------------------------------------------------------------------

TEST_F(BadInput, StatisticsStayFiniteAndFast) {
  Result r = gridfuse("stats critical-value --k 1000 --n 100000 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const double v = nlohmann::json::parse(r.out)["value"];
  EXPECT_GT(v, 600000);  // q(0.05; 1000, inf) ~ 6.5 times sqrt(n k (k+1) / 12) ~ 91,000
  EXPECT_LT(v, 700000);
  r = gridfuse("stats sign-test --wins 4000000000000000000 --losses 4000000000000000000 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["p_value"], 1.0);
  r = gridfuse("stats sign-test --wins 600000 --losses 400000 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(nlohmann::json::parse(r.out)["p_value"].get<double>(), 1e-300);
  r = gridfuse("stats volr --exp-min nan --exp-max 1 --rep-min 0 --rep-max 1");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("VOLR needs finite differences"), std::string::npos) << r.out;
}

TEST_F(BadInput, ScoresCsvProblemsNameTheFileAndLine) {
  const auto check = [&](const std::string& csv, const std::string& want) {
    std::ofstream(dir_ / "s.csv") << csv;
    const Result r = gridfuse("stats friedman " + (dir_ / "s.csv").string());
    EXPECT_EQ(r.code, 4) << csv;
    EXPECT_NE(r.out.find((dir_ / "s.csv").string() + want), std::string::npos) << r.out;
  };
  check("A,B\n1,nan\n", ":2: 'nan' is not a finite number");
  check("A,B\n1,inf\n", ":2: 'inf' is not a finite number");
  check("A,A\n1,2\n", ":1: column name 'A' appears twice");
  check("A,B\n", ": no rows of scores below the header");
  std::ofstream(dir_ / "q.csv") << "\"OR\",\"A, B\"\n1,2\n2,3\n";
  const Result r = gridfuse("stats friedman " + (dir_ / "q.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["rank_sums"].contains("OR"));
  EXPECT_TRUE(j["rank_sums"].contains("A, B"));
}

TEST_F(BadInput, HugeRepetitionsAreRefused) {
  const Result r = gridfuse("evaluate " GRIDFUSE_SOURCE_DIR
                            "/configs/experiments/extended_framework.yaml --repetitions 2000000000 "
                            "--out " +
                            (dir_ / "e").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--repetitions: at most 100000 repetitions"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace gridfuse
