#include "vote.hpp"

#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo voteInfo() {
  return {"vote",
          PluginKind::kFusion,
          "1.0.0",
          "OR / MOST / AND: a cell is occupied when at least min_votes logical sensors mark it",
          {{"min_votes",
            ParamType::kString,
            "",
            "majority",
            std::nullopt,
            std::nullopt,
            {},
            "'1' (OR), 'majority' (MOST: more than half), 'all' (AND), or an integer 1..N"}}};
}

void Vote::onConfigure(const Params& params) {
  const int n = static_cast<int>(context().sensors.size());
  const std::string rule = params.text("min_votes");
  if (rule == "majority") {
    needed_ = n / 2 + 1;  // strictly more than half (SPEC 6.1, decision 11.6)
  } else if (rule == "all") {
    needed_ = n;
  } else {
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(rule, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != rule.size() || rule.empty()) {
      params.fail("min_votes", "expected 'majority', 'all' or an integer, got '" + rule + "'");
    }
    if (v < 1 || v > n) {
      params.fail("min_votes", "must be between 1 and the number of logical sensors (" +
                                   std::to_string(n) + "), got " + rule);
    }
    needed_ = static_cast<int>(v);
  }
  needed_ = std::max(needed_, 1);
}

FusionOutput Vote::fuse(const FusionInput& input) {
  Grid::Array votes = Grid::Array::Zero(context().local_grid.rows(), context().local_grid.cols());
  for (const Grid& g : *input.grids) votes += (g.data() > 0).cast<std::int32_t>();
  return {Grid(context().local_grid, (votes >= needed_).cast<std::int32_t>()), {}};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(Fusion, gridfuse::plugins::Vote, gridfuse::plugins::voteInfo)
