// Contract-test logical sensor: marks the cell at (row, col) of the local grid with `value`
// for every reading; `skip_every` > 0 drops every n-th reading (returns no grid). With
// `reads_local_grid` it maps another sensor's local grids instead of scans: a copy of each, marked.
#include <gridfuse/plugin/api.hpp>

namespace {

class FakeSensor final : public gridfuse::LogicalSensor {
 public:
  gridfuse::ReadingType inputType() const override {
    return reads_local_grid_ ? gridfuse::readingType<gridfuse::LocalGrid>()
                             : gridfuse::readingType<gridfuse::RangeScan>();
  }
  std::optional<gridfuse::LocalGrid> update(const gridfuse::Reading& reading) override {
    ++n_;
    if (skip_ > 0 && n_ % skip_ == 0) return std::nullopt;
    if (reads_local_grid_) {
      gridfuse::LocalGrid out = reading.as<gridfuse::LocalGrid>();
      out.grid(row_, col_) = value_;
      return out;
    }
    gridfuse::Grid g(context().local_grid);
    g(row_, col_) = value_;
    return gridfuse::LocalGrid{g, reading.as<gridfuse::RangeScan>().pose};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    row_ = static_cast<int>(p.integer("row"));
    col_ = static_cast<int>(p.integer("col"));
    value_ = static_cast<int>(p.integer("value"));
    skip_ = p.integer("skip_every");
    reads_local_grid_ = p.boolean("reads_local_grid");
    if (row_ >= context().local_grid.rows()) p.fail("row", "outside the local grid");
    if (col_ >= context().local_grid.cols()) p.fail("col", "outside the local grid");
  }

 private:
  int row_ = 0, col_ = 0, value_ = 1;
  long skip_ = 0, n_ = 0;
  bool reads_local_grid_ = false;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {.name = "test_fake_sensor",
          .version = "1.0.0",
          .summary = "marks one cell",
          .params = {{.name = "row",
                      .type = ParamType::kInt,
                      .default_value = "0",
                      .min = 0,
                      .description = "row to mark"},
                     {.name = "col",
                      .type = ParamType::kInt,
                      .default_value = "0",
                      .min = 0,
                      .description = "column to mark"},
                     {.name = "value",
                      .type = ParamType::kInt,
                      .default_value = "1",
                      .min = 1,
                      .description = "count written"},
                     {.name = "skip_every",
                      .type = ParamType::kInt,
                      .default_value = "0",
                      .min = 0,
                      .description = "drop every n-th reading"},
                     {.name = "reads_local_grid",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "map another sensor's local grids instead of scans"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeSensor, info)
