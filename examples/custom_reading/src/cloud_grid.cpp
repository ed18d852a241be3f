// Logical sensor: example.PointCloud2D → local grid, `count` added to the cell of every point.

#include <example/point_cloud.hpp>
#include <gridfuse/plugin/api.hpp>

namespace example {

class CloudGrid final : public gridfuse::LogicalSensor {
 public:
  gridfuse::ReadingType inputType() const override { return gridfuse::readingType<PointCloud2D>(); }
  std::optional<gridfuse::LocalGrid> update(const gridfuse::Reading& reading) override {
    const PointCloud2D& cloud = reading.as<PointCloud2D>();
    gridfuse::Grid g(context().local_grid);
    for (std::size_t k = 0; k < cloud.x_cm.size(); ++k) {
      const Eigen::Vector2d p = cloud.mount.apply({cloud.x_cm[k], cloud.y_cm[k]});
      if (const auto idx = g.geometry().indexOf(p)) g.at(*idx) += count_;
    }
    return gridfuse::LocalGrid{std::move(g), cloud.pose};
  }

 protected:
  void onConfigure(const gridfuse::Params& p) override {
    count_ = static_cast<int>(p.integer("count"));
  }

 private:
  int count_ = 1;
};

gridfuse::PluginInfo cloudGridInfo() {
  return {.name = "example_cloud_grid",
          .version = "0.1.0",
          .summary = "marks the cell of every point of an example.PointCloud2D",
          .params = {{.name = "count",
                      .type = gridfuse::ParamType::kInt,
                      .default_value = "1",
                      .min = 1,
                      .description = "added per point"}}};
}

}  // namespace example

GRIDFUSE_PLUGIN(example::CloudGrid, example::cloudGridInfo)
