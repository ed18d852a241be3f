// gridfuse truth: a world's truth map, or a map_server map as a truth map.

#include <yaml-cpp/yaml.h>

#include "cli.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/map_server.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse::cli {

namespace {

class TruthCommand final : public Command {
 public:
  explicit TruthCommand(CLI::App& parent)
      : app_(parent.add_subcommand(
            "truth", "Rasterise a world's truth map, or read a map_server map as one")) {
    app_->footer(
        "A world file gives a truth map with every cell known (occupied 1, empty 0). A map_server "
        "YAML (with `image:`) gives an evidence grid: occupied 1, free -1, unknown 0.");
    app_->add_option("world", world_file_, "World file, or a map_server .yaml")
        ->required()
        ->check(CLI::ExistingFile);
    app_->add_option("-o,--out", out_file_,
                     "Write the truth map here: CSV, or a map_server pair when it ends in .yaml");
    app_->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    const ConfigNode doc = ConfigNode::loadFile(world_file_);
    const bool map_server = doc.isMap() && doc["image"].defined();
    const Grid t = map_server ? readMapServer(world_file_) : truthMap(loadWorld(world_file_));
    if (!out_file_.empty()) {
      const std::filesystem::path out(out_file_);
      if (out.extension() == ".yaml") {
        std::filesystem::path pgm = out;
        pgm.replace_extension(".pgm");
        writeFileAtomic(pgm, encodeMapPgm(t));
        writeFileAtomic(out, mapServerYaml(t.geometry(), pgm.filename().string()));
      } else {
        writeGridCsvFile(out, t);
      }
    }
    return emit({{"rows", t.rows()},
                 {"cols", t.cols()},
                 {"occupied", (t.data() > 0).count()},
                 {"free", (t.data() == kFree).count()},
                 {"unknown", map_server ? (t.data() == kUnknown).count() : 0}},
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
