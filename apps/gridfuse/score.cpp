// gridfuse score: a map against a truth map.

#include "cli.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/map_server.hpp"
#include "gridfuse/measures/map_quality.hpp"

namespace gridfuse::cli {

namespace {

bool isYaml(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

class ScoreCommand final : public Command {
 public:
  explicit ScoreCommand(CLI::App& parent)
      : app_(parent.add_subcommand(
            "score", "Score a map against a truth or reference map (OO, EE, OE, EO)")) {
    app_->footer(
        "Maps are CSV grids (any integers; > 0 is occupied) or map_server pairs (the .yaml next to "
        "its .pgm, any mode). Two CSV grids are compared cell by cell from cell (0, 0) over the "
        "truth's extent. When both are map_server pairs the map is resampled onto the "
        "reference's cells by their origins and resolutions, and only the reference's known "
        "(occupied or free) cells are scored.");
    app_->add_option("map", map_file_, "Map: CSV grid or map_server .yaml")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("--truth", truth_file_, "Truth or reference map: CSV grid or map_server .yaml")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const bool map_yaml = isYaml(map_file_), truth_yaml = isYaml(truth_file_);
    MapQuality q;
    if (map_yaml && truth_yaml) {
      q = mapQualityOverKnown(readMapServer(map_file_), readMapServer(truth_file_));
    } else if (truth_yaml) {
      throw DataError(map_file_ +
                      ": a CSV grid has no origin or resolution to align with the map_server "
                      "reference; score the map's .yaml (every run writes one) instead");
    } else {
      const Grid::Array map = map_yaml ? readMapServer(map_file_).data() : readCsvFile(map_file_);
      try {
        q = mapQuality(map, readCsvFile(truth_file_));
      } catch (const DataError& e) {
        throw DataError(map_file_ + ": " + e.what() + " of " + truth_file_);
      }
    }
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
