// Contract-test logical sensor: marks the cell at (row, col) of the local grid with `value`
// for every reading; `skip_every` > 0 drops every n-th reading (returns no grid). With
// `reads_local_grid` it maps another sensor's local grids instead of scans: a copy of each, marked.
// With `lent` it marks the cell on the storage the host lends back (`emptyGrid`); with `walk` the
// mark moves along the row from reading to reading.
#include <gridfuse/plugin/api.hpp>

namespace {

class FakeSensor final : public gridfuse::LogicalSensor {
 public:
  gridfuse::ReadingType inputType() const override {
    return reads_local_grid_ ? gridfuse::readingType<gridfuse::LocalGrid>()
                             : gridfuse::readingType<gridfuse::RangeScan>();
  }
  std::vector<std::pair<std::string, std::uint64_t>> counters() const override {
    return {{"lent_grids", lent_grids_}};
  }
  std::optional<gridfuse::LocalGrid> update(const gridfuse::Reading& reading) override {
    ++n_;
    if (skip_ > 0 && n_ % skip_ == 0) return std::nullopt;
    if (reads_local_grid_) {
      gridfuse::LocalGrid out = reading.as<gridfuse::LocalGrid>();
      out.grid(row_, col_) = value_;
      return out;
    }
    lent_grids_ += lent_ && hasLentGrid() ? 1 : 0;
    gridfuse::Grid g = lent_ ? emptyGrid() : gridfuse::Grid(context().local_grid);
    g(row_, col_ + static_cast<int>(walk_ > 0 ? n_ % walk_ : 0)) = value_;
    return gridfuse::LocalGrid{std::move(g), reading.as<gridfuse::RangeScan>().pose};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    row_ = static_cast<int>(p.integer("row"));
    col_ = static_cast<int>(p.integer("col"));
    value_ = static_cast<int>(p.integer("value"));
    skip_ = p.integer("skip_every");
    reads_local_grid_ = p.boolean("reads_local_grid");
    lent_ = p.boolean("lent");
    walk_ = p.integer("walk");
    if (row_ >= context().local_grid.rows()) p.fail("row", "outside the local grid");
    if (col_ >= context().local_grid.cols()) p.fail("col", "outside the local grid");
    if (col_ + walk_ > context().local_grid.cols()) p.fail("walk", "beyond the local grid");
  }

 private:
  int row_ = 0, col_ = 0, value_ = 1;
  long skip_ = 0, n_ = 0, walk_ = 0;
  bool reads_local_grid_ = false;
  bool lent_ = false;
  std::uint64_t lent_grids_ = 0;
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
                      .description = "map another sensor's local grids instead of scans"},
                     {.name = "walk",
                      .type = ParamType::kInt,
                      .default_value = "0",
                      .min = 0,
                      .description = "mark column col + (reading number mod walk) instead"},
                     {.name = "lent",
                      .type = ParamType::kBool,
                      .default_value = "false",
                      .description = "map on the storage the host lends back"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(FakeSensor, info)
