#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "gridfuse/error.hpp"
#include "gridfuse/plugin/api.hpp"
#include "gridfuse/registry/registry.hpp"

namespace gridfuse {
namespace {

namespace fs = std::filesystem;

PluginRegistry testRegistry() { return PluginRegistry({GRIDFUSE_TEST_PLUGIN_DIR}); }

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

bool isMapped(const std::string& file) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  const std::string name = fs::path(file).filename().string();
  while (std::getline(maps, line)) {
    if (contains(line, name)) return true;
  }
  return false;
}

// A folder of copies of the test plugins under other names, removed at the end.
class PluginFolder {
 public:
  PluginFolder() {
    static int n = 0;
    dir_ = fs::temp_directory_path() /
           ("gridfuse_registry_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~PluginFolder() { fs::remove_all(dir_); }
  PluginFolder(const PluginFolder&) = delete;
  PluginFolder& operator=(const PluginFolder&) = delete;
  /// Copies test plugin `plugin` (e.g. "fake_fusion") here as `file`.
  std::string add(const std::string& plugin, const std::string& file) const {
    const fs::path to = dir_ / file;
    fs::copy_file(fs::path(GRIDFUSE_TEST_PLUGIN_DIR) / ("libtest_" + plugin + ".so"), to);
    return to.string();
  }
  [[nodiscard]] const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

TEST(Registry, LoadsALibgridfuseFileOnlyWhenItsPluginIsWanted) {
  // libgridfuse_<name>.so holds <name>: a lookup loads only that file; a listing loads all and
  // refuses what the full scan would have refused, in the same order.
  const PluginFolder d;
  const std::string fusion = d.add("fake_fusion", "libgridfuse_test_fake_fusion.so");
  const std::string bad = d.add("bad_version", "libgridfuse_test_bad_version.so");
  const std::string misnamed = d.add("fake_sensor", "libgridfuse_other.so");
  const std::string driver = d.add("fake_driver", "drivers.so");  // another name: loaded now
  PluginRegistry reg({d.dir()});
  EXPECT_TRUE(isMapped(driver));
  EXPECT_FALSE(isMapped(fusion));
  EXPECT_EQ(reg.find(PluginKind::kFusion, "test_fake_fusion").file, fusion);
  EXPECT_TRUE(isMapped(fusion));
  EXPECT_FALSE(isMapped(bad));
  EXPECT_FALSE(isMapped(misnamed));
  ASSERT_EQ(reg.rejected().size(), 2u);  // in file order
  EXPECT_EQ(reg.rejected()[1].file, bad);
  EXPECT_EQ(reg.rejected()[1].reason, RejectReason::kApiVersion);
  EXPECT_EQ(reg.rejected()[0].file, misnamed);
  EXPECT_EQ(reg.rejected()[0].reason, RejectReason::kBadDescription);
  EXPECT_EQ(reg.rejected()[0].detail,
            "holds the plugin 'test_fake_sensor', but a file named libgridfuse_other.so must hold "
            "the plugin 'other' (rename the file or the plugin)");
  std::vector<std::string> names;
  for (const auto& e : reg.plugins()) names.push_back(e.info.name);
  EXPECT_EQ(names, (std::vector<std::string>{"test_fake_driver", "test_fake_fusion"}));
}

TEST(Registry, ThePluginFirstInTheSearchPathWinsHoweverItsFilesAreNamed) {
  // The same plugin in two folders, once under its libgridfuse_ name and once under another:
  // the first folder's copy is used and the other reported as shadowed, in either order.
  for (const bool named_first : {true, false}) {
    const PluginFolder a, b;
    const std::string first = named_first ? a.add("fake_fusion", "libgridfuse_test_fake_fusion.so")
                                          : a.add("fake_fusion", "fusion.so");
    const std::string second = named_first
                                   ? b.add("fake_fusion", "fusion.so")
                                   : b.add("fake_fusion", "libgridfuse_test_fake_fusion.so");
    PluginRegistry reg({a.dir(), b.dir()});
    EXPECT_EQ(reg.find(PluginKind::kFusion, "test_fake_fusion").file, first) << named_first;
    ASSERT_EQ(reg.rejected().size(), 1u) << named_first;
    EXPECT_EQ(reg.rejected()[0].file, second);
    EXPECT_EQ(reg.rejected()[0].reason, RejectReason::kShadowed);
  }
}

TEST(Registry, ARefusedLibgridfuseFileLeavesItsNameToTheNextFolder) {
  const PluginFolder a, b;
  a.add("bad_version", "libgridfuse_test_fake_fusion.so");  // refused when loaded
  const std::string good = b.add("fake_fusion", "libgridfuse_test_fake_fusion.so");
  PluginRegistry reg({a.dir(), b.dir()});
  EXPECT_EQ(reg.find(PluginKind::kFusion, "test_fake_fusion").file, good);
  try {
    reg.find(PluginKind::kDriver, "other");
    ADD_FAILURE();
  } catch (const PluginLoadError& e) {
    EXPECT_TRUE(contains(e.what(), "unknown driver plugin 'other'")) << e.what();
    EXPECT_TRUE(contains(e.what(), "was built for plugin API version 999")) << e.what();
  }
}

TEST(Registry, ScanFindsPluginsAndSkipsNonPlugins) {
  const PluginRegistry reg = testRegistry();
  std::vector<std::string> names;
  for (const auto& e : reg.plugins()) names.push_back(e.info.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names,
            (std::vector<std::string>{"test_fake_driver", "test_fake_fusion", "test_fake_sensor",
                                      "test_fake_sink", "test_lifetime_probe"}));
  for (const auto& r : reg.rejected()) {
    EXPECT_FALSE(contains(r.file.string(), "no_exports")) << "non-plugins are skipped silently";
  }
}

TEST(Registry, WrongApiVersionIsRefusedNamingFileAndVersions) {
  const PluginRegistry reg = testRegistry();
  const auto it = std::find_if(
      reg.rejected().begin(), reg.rejected().end(),
      [](const RejectedPlugin& r) { return contains(r.file.string(), "bad_version"); });
  ASSERT_NE(it, reg.rejected().end());
  EXPECT_EQ(it->reason, RejectReason::kApiVersion);
  EXPECT_TRUE(it->isAbiMismatch());
  EXPECT_EQ(it->detail, "was built for plugin API version 999, this host uses version " +
                            std::to_string(kPluginApiVersion));
  PluginRegistry r2 = testRegistry();
  try {
    r2.find(PluginKind::kFusion, GRIDFUSE_BAD_VERSION_PLUGIN);
    ADD_FAILURE();
  } catch (const ApiVersionMismatch& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string("plugin file ") + GRIDFUSE_BAD_VERSION_PLUGIN +
                  " was built for plugin API version 999, this host uses version " +
                  std::to_string(kPluginApiVersion));
  }
}

TEST(Registry, MissingFactoryIsRefused) {
  const PluginRegistry reg = testRegistry();
  const auto it =
      std::find_if(reg.rejected().begin(), reg.rejected().end(),
                   [](const RejectedPlugin& r) { return contains(r.file.string(), "no_factory"); });
  ASSERT_NE(it, reg.rejected().end());
  EXPECT_EQ(it->reason, RejectReason::kMissingExport);
  EXPECT_FALSE(it->isAbiMismatch());
  EXPECT_EQ(it->detail, "does not export 'gridfuse_info'");
}

TEST(Registry, LibraryExportingNothingIsRefusedWhenNamed) {
  PluginRegistry reg = testRegistry();
  try {
    reg.find(PluginKind::kFusion, GRIDFUSE_NO_EXPORTS_PLUGIN);
    ADD_FAILURE();
  } catch (const PluginLoadError& e) {
    EXPECT_EQ(std::string(e.what()), std::string("plugin file ") + GRIDFUSE_NO_EXPORTS_PLUGIN +
                                         " is not a GridFuse plugin (it exports no "
                                         "'gridfuse_api_version' in section 'gridfuse')");
  }
}

TEST(Registry, UnknownNameListsAvailablePluginsOfThatKind) {
  PluginRegistry reg = testRegistry();
  try {
    reg.find(PluginKind::kFusion, "vot");
    ADD_FAILURE();
  } catch (const PluginLoadError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(
        contains(msg,
                 "unknown fusion plugin 'vot'; available fusion plugins: "
                 "test_fake_fusion, test_lifetime_probe; searched: " GRIDFUSE_TEST_PLUGIN_DIR))
        << msg;
    EXPECT_TRUE(contains(msg, "bad_version")) << "rejected files are listed: " << msg;
  }
  try {
    reg.find(PluginKind::kDriver, "test_fake_fusion");
    ADD_FAILURE();
  } catch (const PluginLoadError& e) {
    EXPECT_TRUE(contains(e.what(), "('test_fake_fusion' is a fusion plugin)")) << e.what();
  }
}

TEST(Registry, DescribesParameters) {
  PluginRegistry reg = testRegistry();
  const PluginEntry& e = reg.find(PluginKind::kDriver, "test_fake_driver");
  EXPECT_EQ(e.info.kind, PluginKind::kDriver);
  EXPECT_EQ(e.info.version, "1.0.0");
  ASSERT_EQ(e.info.params.size(), 8u);
  EXPECT_EQ(e.info.params[0].name, "period_s");
  EXPECT_EQ(e.info.params[0].unit, "s");
}

TEST(Registry, LibraryUnloadsOnlyAfterTheLastObject) {
  const fs::path log =
      fs::temp_directory_path() / ("gridfuse_lifetime_" + std::to_string(::getpid()));
  fs::remove(log);
  std::shared_ptr<FusionAlgorithm> obj;
  {
    PluginRegistry reg({});
    obj = reg.create<FusionAlgorithm>(GRIDFUSE_LIFETIME_PLUGIN);
    const ConfigNode n = ConfigNode::loadString("p: {log_file: '" + log.string() + "'}", "t");
    PluginContext ctx;
    const Params params(n["p"],
                        reg.find(PluginKind::kFusion, GRIDFUSE_LIFETIME_PLUGIN).info.params);
    obj->configure(ctx, params);
  }
  // The registry is gone; the object alone keeps the library mapped.
  EXPECT_TRUE(isMapped(GRIDFUSE_LIFETIME_PLUGIN));
  std::shared_ptr<FusionAlgorithm> copy = obj;
  obj.reset();
  EXPECT_TRUE(isMapped(GRIDFUSE_LIFETIME_PLUGIN));
  copy.reset();
  EXPECT_FALSE(isMapped(GRIDFUSE_LIFETIME_PLUGIN))
      << "built with -fno-gnu-unique, so dlclose unmaps it";
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "destructor mapped=1");
  fs::remove(log);
}

}  // namespace
}  // namespace gridfuse
