#include "vote.hpp"

#include <cstring>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>
#include <optional>

namespace gridfuse::plugins {

PluginInfo voteInfo() {
  return {.name = "vote",
          .version = "1.0.0",
          .summary =
              "OR / MOST / AND: a cell is occupied when at least min_votes logical sensors mark it",
          .params = {{.name = "min_votes",
                      .type = ParamType::kString,
                      .default_value = "majority",
                      .description = "'1' (OR), 'majority' (MOST: more than half), 'all' (AND), "
                                     "or an integer 1..N"}}};
}

VoteOptions parseVoteOptions(const Params& params, const PluginContext& context) {
  const int n = static_cast<int>(context.sensors.size());
  const std::string rule = params.text("min_votes");
  VoteOptions o;
  if (rule == "majority") {
    o.votes_needed = n / 2 + 1;  // strictly more than half (the thesis text, not its code)
  } else if (rule == "all") {
    o.votes_needed = n;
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
    o.votes_needed = static_cast<int>(v);
  }
  o.votes_needed = std::max(o.votes_needed, 1);
  return o;
}

namespace {

// One pass over the cells, 8 at a time: every input is read once and the votes stay in a register.
GRIDFUSE_SIMD_CLONES void voteKernel(const std::int32_t* const* __restrict__ inputs, int n_inputs,
                                     long cells, int needed, std::int32_t* __restrict__ out) {
  using simd::I8;
  const I8 zero = {}, threshold = zero + needed;
  long c = 0;
  for (; c + simd::kLanes <= cells; c += simd::kLanes) {
    I8 votes = zero;
    for (int k = 0; k < n_inputs; ++k) {
      I8 x;
      std::memcpy(&x, inputs[k] + c, sizeof x);
      votes -= x > zero;  // comparisons give −1 where true
    }
    const I8 o = -(votes >= threshold);
    std::memcpy(out + c, &o, sizeof o);
  }
  for (; c < cells; ++c) {
    int votes = 0;
    for (int k = 0; k < n_inputs; ++k) votes += inputs[k][c] > 0 ? 1 : 0;
    out[c] = votes >= needed ? 1 : 0;
  }
}

}  // namespace

FusionOutput Vote::fuse(const FusionInput& input) {
  if (input.grids.empty()) return {Grid(context().local_grid), {}};
  // A cell no input observed has no votes, and at least one is needed: when the host knows the
  // inputs' observed windows, only the cells of their box are voted on, the rest stays 0.
  const std::optional<CellWindow> window = input.knownObservedWindow();
  Grid fused = fusedGridFor(context().local_grid, window, 0, input.spare);
  std::vector<const std::int32_t*> in(input.grids.size());
  forEachRun(window, fused.cols(), fused.data().size(), [&](long base, long m) {
    for (std::size_t k = 0; k < in.size(); ++k) in[k] = input.grids[k].data().data() + base;
    voteKernel(in.data(), static_cast<int>(in.size()), m, options_.votes_needed,
               fused.data().data() + base);
  });
  return {std::move(fused), {}};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::Vote, gridfuse::plugins::voteInfo)
