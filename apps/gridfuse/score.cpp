// gridfuse score: a map against a truth map.

#include "cli.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/measures/map_quality.hpp"

namespace gridfuse::cli {

namespace {

class ScoreCommand final : public Command {
 public:
  explicit ScoreCommand(CLI::App& parent)
      : app_(parent.add_subcommand("score",
                                   "Score a map against a truth map (SPEC 8: OO, EE, OE, EO)")) {
    app_->add_option("map", map_file_, "Map CSV (any integers; > 0 is occupied)")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("--truth", truth_file_, "Truth map CSV")->required()->check(CLI::ExistingFile);
    app_->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const MapQuality q = mapQuality(readCsvFile(map_file_), readCsvFile(truth_file_));
    return emit({{"OO", q.oo}, {"EE", q.ee}, {"OE", q.oe}, {"EO", q.eo}}, json_);
  }

 private:
  CLI::App* app_;
  std::string map_file_, truth_file_;
  bool json_ = false;
};

}  // namespace

std::unique_ptr<Command> makeScoreCommand(CLI::App& parent) {
  return std::make_unique<ScoreCommand>(parent);
}

}  // namespace gridfuse::cli
