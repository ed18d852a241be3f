// gridfuse truth: a world's truth map.

#include "cli.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse::cli {

namespace {

class TruthCommand final : public Command {
 public:
  explicit TruthCommand(CLI::App& parent)
      : app_(parent.add_subcommand("truth", "Rasterise a world's truth map (SPEC 7)")) {
    app_->add_option("world", world_file_, "World file (YAML)")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("--out", out_file_, "Write the truth map as CSV here");
    app_->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const Grid t = truthMap(loadWorld(world_file_));
    if (!out_file_.empty()) writeFileAtomic(out_file_, gridCsv(t));
    return emit({{"rows", t.rows()}, {"cols", t.cols()}, {"occupied", (t.data() > 0).count()}},
                json_);
  }

 private:
  CLI::App* app_;
  std::string world_file_, out_file_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeTruthCommand(CLI::App& parent) {
  return std::make_unique<TruthCommand>(parent);
}

}  // namespace gridfuse::cli
