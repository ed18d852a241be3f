// Documentation matches the code: every shipped plugin's README lists each of its parameters
// with the default the plugin declares.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "gridfuse/registry/registry.hpp"

namespace gridfuse {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Docs, PluginReadmesListEveryParameterWithItsDefault) {
  const std::map<std::string, std::string> readme{{"vote", "plugins/vote"},
                                                  {"afl", "plugins/afl"},
                                                  {"adpwa", "plugins/adpwa"},
                                                  {"log_odds", "plugins/log_odds"},
                                                  {"evidential", "plugins/evidential"},
                                                  {"sonar_grid", "plugins/sonar_grid"},
                                                  {"laser_endpoints", "plugins/laser_endpoints"},
                                                  {"camera_blobs", "plugins/camera_blobs"},
                                                  {"python", "plugins/python"},
                                                  {"sim_lab", "drivers/sim_lab"},
                                                  {"carmen_log", "drivers/carmen_log"},
                                                  {"rosbag1", "drivers/rosbag1"},
                                                  {"foxglove", "plugins/foxglove"},
                                                  {"ros1", "drivers/ros1"},
                                                  {"ros1_map", "plugins/ros1_map"}};
  PluginRegistry reg({GRIDFUSE_BUILD_PLUGIN_DIR});
  int checked = 0;
  for (const PluginEntry& e : reg.plugins()) {
    const auto it = readme.find(e.info.name);
    ASSERT_NE(it, readme.end()) << "no README registered for plugin " << e.info.name;
    const std::string text =
        slurp(std::filesystem::path(GRIDFUSE_SOURCE_DIR) / it->second / "README.md");
    ASSERT_FALSE(text.empty()) << it->second;
    for (const ParamSpec& p : e.info.params) {
      const std::string row = "| `" + p.name + "` |";
      const auto at = text.find(row);
      ASSERT_NE(at, std::string::npos) << e.info.name << ": README has no row for " << p.name;
      const std::string line = text.substr(at, text.find('\n', at) - at);
      const std::string expected =
          p.default_value.empty() ? "required" : "`" + p.default_value + "`";
      EXPECT_NE(line.find(expected), std::string::npos)
          << e.info.name << "." << p.name << ": README row does not show default " << expected
          << ":\n"
          << line;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

}  // namespace
}  // namespace gridfuse
