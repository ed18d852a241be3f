#include <gtest/gtest.h>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/plugin/params.hpp"
#include "gridfuse/session/session_config.hpp"

namespace gridfuse {
namespace {

const char* kSession = R"(session: {name: t, seed: 3, end: {cycles: 5}}
local_grid: {size_x_cm: 140, size_y_cm: 240, cell_cm: 5}
global_grid: {size_x_cm: 800, size_y_cm: 240}
drivers:
  - {name: lab, plugin: sim}
logical_sensors:
  - name: US1
    plugin: sonar_grid
    input: lab/sonar
    params: {combine: or}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
faults:
  - {sensor: US1, mode: shift, dx_cm: 40, dy_cm: -40, from_cycle: 2}
)";

std::string errorOf(const std::string& yaml) {
  try {
    (void)parseSession(ConfigNode::loadString(yaml, "s.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(SessionConfig, ParsesTheExampleSession) {
  const SessionConfig c = parseSession(ConfigNode::loadString(kSession, "s.yaml"));
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.seed, 3u);
  EXPECT_EQ(*c.end.cycles, 5);
  EXPECT_EQ(c.local_grid.rows(), 28);
  EXPECT_EQ(c.global_grid.rows(), 160);
  EXPECT_EQ(c.global_grid.origin(), Eigen::Vector2d(0, -120));
  EXPECT_EQ(c.global_update, PasteRule::kOverwriteNonzero);
  ASSERT_EQ(c.logical_sensors.size(), 1u);
  EXPECT_EQ(c.logical_sensors[0].input, "lab/sonar");
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].mode, FaultConfig::Mode::kShift);
  EXPECT_EQ(c.faults[0].dy_cm, -40);
  EXPECT_FALSE(c.faults[0].activeAt(1));
  EXPECT_TRUE(c.faults[0].activeAt(2));
}

TEST(SessionConfig, TypoKeyIsAnErrorAtItsPosition) {
  EXPECT_EQ(errorOf(replace(kSession, "    input: lab/sonar", "    inptu: lab/sonar")),
            "s.yaml:9:5: logical_sensors[0].inptu: unknown key (did you mean 'input'?); allowed "
            "keys: 'name', 'plugin', "
            "'input', 'params'");
}

TEST(SessionConfig, WrongTypeNamesTheExpectedType) {
  EXPECT_EQ(errorOf(replace(kSession, "seed: 3", "seed: three")),
            "s.yaml:1:26: session.seed: expected a non-negative integer, got 'three'");
  EXPECT_EQ(errorOf(replace(kSession, "size_x_cm: 800", "size_x_cm: [800]")),
            "s.yaml:3:26: global_grid.size_x_cm: expected a number, got a list");
}

TEST(SessionConfig, MissingRequiredKeyReportsTheParent) {
  EXPECT_EQ(errorOf(replace(kSession, "    plugin: sonar_grid\n", "")),
            "s.yaml:7:5: logical_sensors[0].plugin: required key is missing");
}

TEST(SessionConfig, SemanticErrors) {
  EXPECT_EQ(errorOf(replace(kSession, "{name: OR,", "{name: US1,")),
            "s.yaml:12:12: fusion[0].name: duplicate instance name 'US1'");
  EXPECT_EQ(errorOf(replace(kSession, "sensor: US1", "sensor: US9")),
            "s.yaml:14:14: faults[0].sensor: no logical sensor named 'US9'");
  EXPECT_EQ(
      errorOf(replace(kSession, "size_x_cm: 140", "size_x_cm: 141")),
      "s.yaml:2:13: local_grid: X extent 141 cm is not a positive whole number of 5 cm cells");
  EXPECT_EQ(
      errorOf(replace(kSession, "input: lab/sonar", "input: sonar")),
      "s.yaml:9:12: logical_sensors[0].input: expected '<driver>/<channel>', e.g. 'lab/sonar'");
}

TEST(SessionConfig, LocalGridHeading) {
  EXPECT_EQ(parseSession(ConfigNode::loadString(kSession, "s.yaml")).local_heading,
            LocalHeading::kRobot);
  const std::string map = replace(kSession, "cell_cm: 5}", "cell_cm: 5, heading: map}");
  EXPECT_EQ(parseSession(ConfigNode::loadString(map, "s.yaml")).local_heading, LocalHeading::kMap);
  EXPECT_EQ(errorOf(replace(kSession, "cell_cm: 5}", "cell_cm: 5, heading: north}")),
            "s.yaml:2:67: local_grid.heading: expected 'robot' or 'map', got 'north'");
  // The frame of the local grids: the robot's pose, or its position at heading 0.
  const Pose2D robot{120, -35, 0.4, 2.5};
  EXPECT_EQ(localFrame(LocalHeading::kRobot, robot).yaw, 0.4);
  const Pose2D frame = localFrame(LocalHeading::kMap, robot);
  EXPECT_EQ(frame.x, 120);
  EXPECT_EQ(frame.y, -35);
  EXPECT_EQ(frame.yaw, 0.0);
  EXPECT_EQ(frame.stamp, 2.5);
}

TEST(SessionConfig, MalformedYamlHasALocation) {
  EXPECT_EQ(errorOf("session: {name: t\n"),
            "s.yaml:2:1: malformed YAML: end of map flow not found");
}

TEST(ConfigNode, OverrideReplacesAndIsReportedAsSet) {
  ConfigNode root = ConfigNode::loadString(kSession, "s.yaml");
  root.override("session.end.cycles", "9");
  root.override("logical_sensors[0].params.combine", "probabilistic");
  root.override("session.seed", "x");
  EXPECT_EQ(root["session"]["end"].require<int>("cycles"), 9);
  EXPECT_EQ(root["logical_sensors"][0]["params"].require<std::string>("combine"), "probabilistic");
  try {
    (void)parseSession(root);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--set session.seed: session.seed: expected a non-negative integer, got 'x'");
  }
  EXPECT_THROW(root.override("drivers[7].name", "x"), ConfigError);
}

TEST(ConfigNode, OverrideAddressesListElementsByName) {
  ConfigNode root = ConfigNode::loadString(kSession, "s.yaml");
  root.override("logical_sensors[US1].params.combine", "bad");
  EXPECT_EQ(root["logical_sensors"][0]["params"].require<std::string>("combine"), "bad");
  // Errors at the replaced value name it as the user wrote it.
  EXPECT_EQ(root["logical_sensors"][0]["params"]["combine"].location(),
            "--set logical_sensors[US1].params.combine");
  try {
    root.override("logical_sensors[NOPE].params.combine", "or");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--set logical_sensors[NOPE].params.combine: no list element named 'NOPE'; "
                 "the list has: US1");
  }
}

std::vector<ParamSpec> specs() {
  return {{"cell_cm", ParamType::kNumber, "cm", "10", 0.5, 100.0, {}, "cell size"},
          {"combine",
           ParamType::kChoice,
           "",
           "or",
           std::nullopt,
           std::nullopt,
           {"or", "probabilistic"},
           "rule"},
          {"stride", ParamType::kInt, "", "", 1.0, std::nullopt, {}, "beam stride"},
          {"radii_cm",
           ParamType::kNumberList,
           "cm",
           "[0, 2, 4]",
           0.0,
           std::nullopt,
           {},
           "stamp radii"}};
}

std::string paramError(const std::string& yaml) {
  try {
    const ConfigNode n = ConfigNode::loadString(yaml, "p.yaml");
    Params p(n["params"], specs());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Params, DefaultsAndValues) {
  const ConfigNode n =
      ConfigNode::loadString("params: {stride: 3, combine: probabilistic}", "p.yaml");
  const Params p(n["params"], specs());
  EXPECT_EQ(p.integer("stride"), 3);
  EXPECT_EQ(p.text("combine"), "probabilistic");
  EXPECT_DOUBLE_EQ(p.number("cell_cm"), 10.0);
  EXPECT_EQ(p.numbers("radii_cm"), (std::vector<double>{0, 2, 4}));
  EXPECT_TRUE(p.isSet("stride"));
  EXPECT_FALSE(p.isSet("cell_cm"));
}

TEST(Params, SchemaViolationsAreLocated) {
  EXPECT_EQ(paramError("params: {stride: 1, cel_cm: 5}"),
            "p.yaml:1:21: params.cel_cm: unknown key (did you mean 'cell_cm'?); allowed keys: "
            "'cell_cm', 'combine', "
            "'stride', 'radii_cm'");
  EXPECT_EQ(paramError("params: {stride: 0}"),
            "p.yaml:1:18: params.stride: value 0 is outside the allowed range [1, inf]");
  EXPECT_EQ(paramError("params: {stride: 1, combine: and}"),
            "p.yaml:1:30: params.combine: expected 'or' or 'probabilistic', got 'and'");
  EXPECT_EQ(paramError("params: {stride: 1, radii_cm: [0, -2]}"),
            "p.yaml:1:35: params.radii_cm[1]: value -2 is outside the allowed range [0, inf] cm");
  EXPECT_EQ(paramError("params: {cell_cm: 5}"),
            "p.yaml:1:9: params.stride: required parameter is missing (beam stride)");
  EXPECT_EQ(paramError("params: {stride: 1.5}"),
            "p.yaml:1:18: params.stride: expected an integer, got '1.5'");
}

}  // namespace
}  // namespace gridfuse
