// Contract-test logical sensor: marks the cell at (row, col) of the local grid with `value`
// for every reading; `skip_every` > 0 drops every n-th reading (returns no grid).
#include <gridfuse/plugin/api.hpp>

namespace {

class FakeSensor final : public gridfuse::LogicalSensor {
 public:
  gridfuse::ChannelType inputType() const override { return gridfuse::ChannelType::kRangeScan; }
  std::optional<gridfuse::LocalGrid> update(const gridfuse::ChannelValue& reading) override {
    const auto& scan = std::get<gridfuse::RangeScan>(reading);
    ++n_;
    if (skip_ > 0 && n_ % skip_ == 0) return std::nullopt;
    gridfuse::Grid g(context().local_grid);
    g(row_, col_) = value_;
    return gridfuse::LocalGrid{g, scan.pose};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    row_ = static_cast<int>(p.integer("row"));
    col_ = static_cast<int>(p.integer("col"));
    value_ = static_cast<int>(p.integer("value"));
    skip_ = p.integer("skip_every");
    if (row_ >= context().local_grid.rows()) p.fail("row", "outside the local grid");
    if (col_ >= context().local_grid.cols()) p.fail("col", "outside the local grid");
  }

 private:
  int row_ = 0, col_ = 0, value_ = 1;
  long skip_ = 0, n_ = 0;
};

gridfuse::PluginInfo info() {
  using gridfuse::ParamType;
  return {
      "test_fake_sensor",
      gridfuse::PluginKind::kLogicalSensor,
      "1.0.0",
      "marks one cell",
      {{"row", ParamType::kInt, "", "0", 0.0, std::nullopt, {}, "row to mark"},
       {"col", ParamType::kInt, "", "0", 0.0, std::nullopt, {}, "column to mark"},
       {"value", ParamType::kInt, "", "1", 1.0, std::nullopt, {}, "count written"},
       {"skip_every", ParamType::kInt, "", "0", 0.0, std::nullopt, {}, "drop every n-th reading"}}};
}

}  // namespace

GRIDFUSE_PLUGIN(LogicalSensor, FakeSensor, info)
