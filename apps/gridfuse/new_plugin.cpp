#include "new_plugin.hpp"

#include <cctype>
#include <fstream>

#include "gridfuse/error.hpp"

namespace gridfuse::app {

namespace {

std::string camel(const std::string& name) {
  std::string out;
  bool up = true;
  for (const char c : name) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return out;
}

std::string fill(std::string text, const std::string& name) {
  const std::string cls = camel(name);
  for (const auto& [key, value] :
       {std::pair<std::string, std::string>{"@NAME@", name}, {"@CLASS@", cls}}) {
    for (std::size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size())) {
      text.replace(at, key.size(), value);
    }
  }
  return text;
}

const char* kCMake = R"(cmake_minimum_required(VERSION 3.25)
project(@NAME@ LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the host checks NDEBUG in the build fingerprint
endif()

find_package(GridFuse 0.1 CONFIG REQUIRED)  # -DCMAKE_PREFIX_PATH=<GridFuse install prefix>
gridfuse_add_plugin(@NAME@ SOURCES src/@NAME@.cpp)

enable_testing()
find_package(GTest REQUIRED)
add_executable(@NAME@_test test/@NAME@_test.cpp)
target_link_libraries(@NAME@_test PRIVATE @NAME@_obj GTest::gtest_main)
target_include_directories(@NAME@_test PRIVATE src)
add_test(NAME @NAME@_test COMMAND @NAME@_test)
)";

const char* kFusionHpp = R"(#pragma once

#include <gridfuse/plugin/fusion_algorithm.hpp>

namespace @NAME@ {

/// Parameters, validated by the host against @NAME@Info() before onConfigure runs.
struct Options {
  int min_sensors = 2;  ///< a cell is kept when at least this many sensors mark it
};

/// Keeps the cells marked by at least `min_sensors` logical sensors, with their largest count.
class @CLASS@ final : public gridfuse::FusionAlgorithm {
 public:
  gridfuse::FusionOutput fuse(const gridfuse::FusionInput& input) override;

 protected:
  void onConfigure(const gridfuse::Params& params) override;

 private:
  Options options_;
};

gridfuse::PluginInfo @NAME@Info();

}  // namespace @NAME@
)";

const char* kFusionCpp = R"(#include "@NAME@.hpp"

#include <gridfuse/plugin/api.hpp>

namespace @NAME@ {

gridfuse::PluginInfo @NAME@Info() {
  return {"@NAME@", gridfuse::PluginKind::kFusion, "0.1.0", "keeps cells marked by at least min_sensors sensors",
          {{"min_sensors", gridfuse::ParamType::kInt, "sensors", "2", 1.0, std::nullopt, {},
            "sensors that must mark a cell"}}};
}

void @CLASS@::onConfigure(const gridfuse::Params& params) {
  options_.min_sensors = static_cast<int>(params.integer("min_sensors"));
  if (options_.min_sensors > static_cast<int>(context().sensors.size())) {
    params.fail("min_sensors", "exceeds the number of logical sensors");
  }
}

gridfuse::FusionOutput @CLASS@::fuse(const gridfuse::FusionInput& input) {
  const gridfuse::GridGeometry& g = context().local_grid;
  gridfuse::Grid::Array votes = gridfuse::Grid::Array::Zero(g.rows(), g.cols());
  gridfuse::Grid::Array top = votes;
  for (const gridfuse::Grid& u : *input.grids) {
    votes += (u.data() > 0).cast<std::int32_t>();
    top = top.max(u.data());
  }
  return {gridfuse::Grid(g, (votes >= options_.min_sensors).select(top, 0)), {}};
}

}  // namespace @NAME@

GRIDFUSE_PLUGIN(Fusion, @NAME@::@CLASS@, @NAME@::@NAME@Info)
)";

const char* kFusionTest = R"(#include <gtest/gtest.h>

#include "@NAME@.hpp"

TEST(@CLASS@, KeepsCellsMarkedByEnoughSensors) {
  gridfuse::PluginContext ctx;
  ctx.local_grid = gridfuse::GridGeometry(1, 3, 5, {0, 0});
  ctx.sensors = {"A", "B", "C"};
  @NAME@::@CLASS@ f;
  const auto n = gridfuse::ConfigNode::loadString("p: {min_sensors: 2}", "test.yaml");
  f.configure(ctx, gridfuse::Params(n["p"], @NAME@::@NAME@Info().params));
  std::vector<gridfuse::Grid> in(3, gridfuse::Grid(ctx.local_grid));
  in[0](0, 0) = 4, in[1](0, 0) = 9, in[2](0, 1) = 3;
  const gridfuse::Grid out = f.fuse({0, &in, {}}).fused;
  EXPECT_EQ(out(0, 0), 9);
  EXPECT_EQ(out(0, 1), 0);
}
)";

const char* kSensorHpp = R"(#pragma once

#include <gridfuse/plugin/logical_sensor.hpp>

namespace @NAME@ {

/// Parameters, validated by the host against @NAME@Info() before onConfigure runs.
struct Options {
  int count = 1;  ///< added to the cell of every laser endpoint
};

/// Marks the cell of every valid laser endpoint (sensor at the local-grid origin).
class @CLASS@ final : public gridfuse::LogicalSensor {
 public:
  gridfuse::ChannelType inputType() const override { return gridfuse::ChannelType::kRangeScan; }
  std::optional<gridfuse::LocalGrid> update(const gridfuse::ChannelValue& reading) override;

 protected:
  void onConfigure(const gridfuse::Params& params) override;

 private:
  Options options_;
};

gridfuse::PluginInfo @NAME@Info();

}  // namespace @NAME@
)";

const char* kSensorCpp = R"(#include "@NAME@.hpp"

#include <cmath>
#include <gridfuse/plugin/api.hpp>

namespace @NAME@ {

gridfuse::PluginInfo @NAME@Info() {
  return {"@NAME@", gridfuse::PluginKind::kLogicalSensor, "0.1.0", "marks laser endpoint cells",
          {{"count", gridfuse::ParamType::kInt, "", "1", 1.0, std::nullopt, {}, "added per endpoint"}}};
}

void @CLASS@::onConfigure(const gridfuse::Params& params) {
  options_.count = static_cast<int>(params.integer("count"));
}

std::optional<gridfuse::LocalGrid> @CLASS@::update(const gridfuse::ChannelValue& reading) {
  const auto& scan = std::get<gridfuse::RangeScan>(reading);
  gridfuse::Grid g(context().local_grid);
  for (std::size_t n = 0; n < scan.ranges_cm.size(); ++n) {
    const double r = scan.ranges_cm[n];
    if (!std::isfinite(r) || r < 0 || r >= scan.max_range_cm) continue;
    const double a = scan.start_angle + static_cast<double>(n) * scan.increment;
    if (const auto idx = g.geometry().indexOf(scan.mount.apply({r * std::cos(a), r * std::sin(a)}))) {
      g.at(*idx) += options_.count;
    }
  }
  return gridfuse::LocalGrid{std::move(g), scan.pose};
}

}  // namespace @NAME@

GRIDFUSE_PLUGIN(LogicalSensor, @NAME@::@CLASS@, @NAME@::@NAME@Info)
)";

const char* kSensorTest = R"(#include <gtest/gtest.h>

#include "@NAME@.hpp"

TEST(@CLASS@, MarksTheEndpointCell) {
  gridfuse::PluginContext ctx;
  ctx.local_grid = gridfuse::GridGeometry::centred(140, 240, 5);
  @NAME@::@CLASS@ s;
  const auto n = gridfuse::ConfigNode::loadString("p: {count: 3}", "test.yaml");
  s.configure(ctx, gridfuse::Params(n["p"], @NAME@::@NAME@Info().params));
  gridfuse::RangeScan scan;
  scan.max_range_cm = 800;
  scan.ranges_cm = {52.5f};  // straight ahead: cell (10, 24)
  const auto out = s.update(scan);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->grid(10, 24), 3);
  EXPECT_EQ(out->grid.data().sum(), 3);
}
)";

const char* kDriverHpp = R"(#pragma once

#include <gridfuse/plugin/driver.hpp>

namespace @NAME@ {

/// Parameters, validated by the host against @NAME@Info() before onConfigure runs.
struct Options {
  double period_s = 0.5;    ///< time between readings [s]
  double speed_cm_s = 10;   ///< forward speed [cm/s]
  double range_cm = 100;    ///< range of the single beam [cm]
  long count = 20;          ///< number of readings
};

/// A robot driving straight, publishing its pose and a one-beam scan every period.
class @CLASS@ final : public gridfuse::Driver {
 public:
  std::vector<gridfuse::ChannelSpec> channels() const override;
  std::optional<double> nextTime() const override;
  void step(gridfuse::DriverOutput& out) override;

 protected:
  void onConfigure(const gridfuse::Params& params) override;

 private:
  Options options_;
  long n_ = 0;
};

gridfuse::PluginInfo @NAME@Info();

}  // namespace @NAME@
)";

const char* kDriverCpp = R"(#include "@NAME@.hpp"

#include <gridfuse/plugin/api.hpp>

namespace @NAME@ {

gridfuse::PluginInfo @NAME@Info() {
  using gridfuse::ParamType;
  return {"@NAME@", gridfuse::PluginKind::kDriver, "0.1.0", "straight-driving robot with a one-beam scan",
          {{"period_s", ParamType::kNumber, "s", "0.5", 1e-3, std::nullopt, {}, "time between readings"},
           {"speed_cm_s", ParamType::kNumber, "cm/s", "10", 0.0, std::nullopt, {}, "forward speed"},
           {"range_cm", ParamType::kNumber, "cm", "100", 0.0, std::nullopt, {}, "beam range"},
           {"count", ParamType::kInt, "", "20", 0.0, std::nullopt, {}, "number of readings"}}};
}

void @CLASS@::onConfigure(const gridfuse::Params& params) {
  options_ = {params.number("period_s"), params.number("speed_cm_s"), params.number("range_cm"),
              params.integer("count")};
}

std::vector<gridfuse::ChannelSpec> @CLASS@::channels() const {
  return {{"pose", gridfuse::ChannelType::kPose}, {"scan", gridfuse::ChannelType::kRangeScan}};
}

std::optional<double> @CLASS@::nextTime() const {
  if (n_ >= options_.count) return std::nullopt;
  return options_.period_s * static_cast<double>(n_ + 1);
}

void @CLASS@::step(gridfuse::DriverOutput& out) {
  const double t = *nextTime();
  const gridfuse::Pose2D pose{options_.speed_cm_s * t, 0, 0, t};
  out.publish("pose", pose);
  gridfuse::RangeScan scan;
  scan.pose = pose;
  scan.max_range_cm = 1000;
  scan.ranges_cm = {static_cast<float>(options_.range_cm)};
  out.publish("scan", scan);
  ++n_;
}

}  // namespace @NAME@

GRIDFUSE_PLUGIN(Driver, @NAME@::@CLASS@, @NAME@::@NAME@Info)
)";

const char* kDriverTest = R"(#include <gtest/gtest.h>

#include "@NAME@.hpp"

struct Capture final : gridfuse::DriverOutput {
  std::vector<std::string> channels;
  void publish(const std::string& ch, gridfuse::ChannelValue) override { channels.push_back(ch); }
};

TEST(@CLASS@, PublishesPoseAndScanUntilCount) {
  @NAME@::@CLASS@ d;
  const auto n = gridfuse::ConfigNode::loadString("p: {count: 2}", "test.yaml");
  d.configure({}, gridfuse::Params(n["p"], @NAME@::@NAME@Info().params));
  Capture c;
  ASSERT_TRUE(d.nextTime());
  d.step(c);
  d.step(c);
  EXPECT_FALSE(d.nextTime());
  EXPECT_EQ(c.channels, (std::vector<std::string>{"pose", "scan", "pose", "scan"}));
}
)";

const char* kReadme = R"(# `@NAME@` (@KIND@ plugin)

Generated by `gridfuse new-plugin`. Describe in two paragraphs what the algorithm does, with the
SPEC section it implements, then list every parameter (it must match `@NAME@Info()`).

```sh
cmake -S . -B build -DCMAKE_PREFIX_PATH=<GridFuse install prefix>
cmake --build build && ctest --test-dir build
gridfuse plugins --plugin-path build        # the plugin and its parameters
gridfuse run session.yaml --plugin-path build
```

| parameter | type | unit | default | allowed | meaning |
|---|---|---|---|---|---|
@PARAMS@
)";

}  // namespace

std::filesystem::path writePluginSkeleton(const std::string& kind, const std::string& name,
                                          const std::filesystem::path& dir) {
  if (name.empty() || !(std::islower(static_cast<unsigned char>(name[0])) || name[0] == '_') ||
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
    throw ConfigError("plugin name '" + name +
                      "' must be a lower-case C identifier (e.g. my_fusion)");
  }
  const char *hpp = nullptr, *cpp = nullptr, *test = nullptr, *params = nullptr;
  if (kind == "fusion") {
    hpp = kFusionHpp, cpp = kFusionCpp, test = kFusionTest;
    params = "| `min_sensors` | int | sensors | `2` | 1..N | sensors that must mark a cell |";
  } else if (kind == "logical-sensor") {
    hpp = kSensorHpp, cpp = kSensorCpp, test = kSensorTest;
    params = "| `count` | int | — | `1` | ≥ 1 | added per endpoint |";
  } else if (kind == "driver") {
    hpp = kDriverHpp, cpp = kDriverCpp, test = kDriverTest;
    params =
        "| `period_s` | number | s | `0.5` | ≥ 0.001 | time between readings |\n"
        "| `speed_cm_s` | number | cm/s | `10` | ≥ 0 | forward speed |\n"
        "| `range_cm` | number | cm | `100` | ≥ 0 | beam range |\n"
        "| `count` | int | — | `20` | ≥ 0 | number of readings |";
  } else {
    throw ConfigError("--kind must be fusion, logical-sensor or driver, got '" + kind + "'");
  }
  const std::filesystem::path root = dir / name;
  if (std::filesystem::exists(root))
    throw ConfigError(root.string() + " already exists; not overwriting it");
  std::filesystem::create_directories(root / "src");
  std::filesystem::create_directories(root / "test");
  auto write = [&](const std::filesystem::path& rel, const std::string& text) {
    std::ofstream out(root / rel);
    out << fill(text, name);
    if (!out) throw Error("cannot write " + (root / rel).string());
  };
  std::string readme = kReadme;
  readme.replace(readme.find("@KIND@"), 6, kind);
  readme.replace(readme.find("@PARAMS@"), 8, params);
  write("CMakeLists.txt", kCMake);
  write("src/" + name + ".hpp", hpp);
  write("src/" + name + ".cpp", cpp);
  write("test/" + name + "_test.cpp", test);
  write("README.md", readme);
  return root;
}

}  // namespace gridfuse::app
