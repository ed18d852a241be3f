#pragma once

#include <algorithm>
// Helpers for plugin unit tests: parameters from an inline YAML string, contexts, small grids.

#include <initializer_list>
#include <string>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/plugin/params.hpp"

#include <ostream>

namespace gridfuse {
/// Readable grids in GoogleTest failure messages.
inline void PrintTo(const Grid& g, std::ostream* os) {
  *os << g.rows() << "x" << g.cols() << " {";
  for (int i = 0; i < g.rows(); ++i) {
    *os << (i ? "; " : "");
    for (int j = 0; j < g.cols(); ++j) *os << (j ? " " : "") << g(i, j);
  }
  *os << "}";
}
}  // namespace gridfuse

namespace gridfuse::testing {

/// Parameters of `info` from a YAML flow map, e.g. `{min_votes: majority}`.
inline Params paramsFrom(const std::vector<ParamSpec>& specs, const std::string& yaml) {
  const ConfigNode root = ConfigNode::loadString("params: " + yaml, "test.yaml");
  return Params(root["params"], specs);
}

/// The message of the ConfigError that configuring with `yaml` raises, or "(no error)".
template <typename Plugin, typename InfoFn>
std::string configureError(InfoFn info, const PluginContext& ctx, const std::string& yaml) {
  try {
    Plugin p;
    p.configure(ctx, paramsFrom(info().params, yaml));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

inline PluginContext contextFor(const GridGeometry& g, std::vector<std::string> sensors = {},
                                std::string instance = "test") {
  PluginContext c;
  c.instance = std::move(instance);
  c.local_grid = g;
  c.sensors = std::move(sensors);
  return c;
}

/// A rows × cols grid of 5 cm cells filled row by row from `values`.
inline Grid gridOf(int rows, int cols, std::initializer_list<int> values) {
  Grid g(GridGeometry(rows, cols, 5, {0, 0}));
  auto it = values.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) g(i, j) = it == values.end() ? 0 : *it++;
  return g;
}

/// Count-weighted centre [cm] of a grid's occupied cells (far away if none is), e.g. where a
/// stamped disc lies. Free and unknown cells weigh nothing.
inline Eigen::Vector2d massCentre(const Grid& g) {
  Eigen::Vector2d s(0, 0);
  double m = 0;
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) {
      const int v = std::max(g(i, j), 0);
      s += v * g.geometry().cellCenter({i, j});
      m += v;
    }
  return m > 0 ? Eigen::Vector2d(s / m) : Eigen::Vector2d(1e9, 1e9);
}

}  // namespace gridfuse::testing
