// gridfuse evaluate: an experiment design run, analysed and reported.

#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "distributed.hpp"
#include "gridfuse/eval/analysis.hpp"
#include "gridfuse/eval/outputs.hpp"
#include "gridfuse/eval/results_db.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/format.hpp"
#include "gridfuse/report/evaluation_report.hpp"
#include "output.hpp"

namespace gridfuse::cli {

namespace {

namespace fs = std::filesystem;

class EvaluateCommand final : public Command {
 public:
  explicit EvaluateCommand(CLI::App& parent)
      : app_(parent.add_subcommand("evaluate",
                                   "Run an experiment design and rank the fusion algorithms (truth "
                                   "map or, on a log, withheld scans; map-quality measures; "
                                   "Friedman, sign and equivalence tests)")) {
    app_->add_option("design", design_file_, "Design file (YAML)")->check(CLI::ExistingFile);
    merge_ = app_->add_subcommand(
        "merge", "Combine the results.sqlite of several evaluation folders into one database");
    merge_->add_option("folders", merge_inputs_, "Evaluation folders (or results.sqlite files)")
        ->required()
        ->check(CLI::ExistingPath);
    merge_->add_option("-o,--out", merge_out_, "The combined database (e.g. all.sqlite)")
        ->required();
    app_->add_option("-o,--out", out_dir_, "Output folder (default: out/<design name>)");
    app_->add_option("-j,--jobs", jobs_,
                     "Parallel sessions (default: all cores); results do not depend on it");
    app_->add_option("--experiments", experiments_,
                     "Comma-separated experiment names to run (default: all)");
    app_->add_option("--repetitions", repetitions_,
                     "Override the design's repetitions (2 to 100000: the repetitions check and "
                     "the Friedman test need at least two blocks)");
    app_->add_option("--plugin-path", plugin_paths_, "Extra plugin folder (repeatable)");
    app_->add_option("-s,--set", overrides_,
                     "Override a value of the base session: key.path=value (repeatable), e.g. "
                     "'fusion[AdpWA1].params.smoothing=exponential'");
    app_->add_flag("--force", force_,
                   "Replace the output folder even if it is not empty and holds no GridFuse run");
    app_->add_flag("--check", check_,
                   "Load and validate the design and its base session, run nothing");
    app_->add_option("--executor", executor_,
                     "Where the sessions run: 'local' (this machine's cores) or 'slurm' (a job "
                     "array, resumable; see docs/evaluation.md)")
        ->check(CLI::IsMember({"local", "slurm"}));
    app_->add_flag("--plan", plan_,
                   "Print the design's sessions (experiment, repetition, seed), run nothing");
    app_->add_flag("--resume", resume_,
                   "slurm: continue the evaluation in --out, submitting only the sessions without "
                   "results, then merge");
    app_->add_flag("--no-wait", no_wait_,
                   "slurm: return after submitting (merge later with --resume)");
    app_->add_option("--slurm-args", slurm_args_,
                     "slurm: extra sbatch options, e.g. '--partition=cpu --time=00:30:00 "
                     "--account=lab'");
    app_->add_option("--sessions-per-task", sessions_per_task_,
                     "slurm: sessions each array task runs (default: as many as keep the array "
                     "within 1000 tasks)")
        ->check(CLI::PositiveNumber);
    app_->add_option("--from-measures", from_measures_,
                     "Analyse and report the scores of a measures.csv instead of running "
                     "(e.g. an earlier run, or published results in the same layout)")
        ->check(CLI::ExistingFile);
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    if (merge_->parsed()) return mergeDatabases();
    if (design_file_.empty()) throw ConfigError("evaluate: a design file is required (see --help)");
    const Design d = loadDesign(design_file_, overrides_);
    EvaluateOptions eo;
    eo.jobs = jobs_;
    eo.repetitions = repetitions_;
    eo.progress = true;
    for (const auto& p : plugin_paths_) eo.plugin_paths.emplace_back(p);
    std::stringstream ss(experiments_);
    for (std::string item; std::getline(ss, item, ',');) {
      if (!item.empty()) eo.experiments.push_back(item);
    }
    if (check_) return checkOnly(d, eo);
    if (plan_) {
      std::cout << planText(d, planDesign(d, eo));
      return kOk;
    }
    if (executor_ == "slurm") {
      if (!from_measures_.empty()) throw ConfigError("--from-measures runs nothing: no --executor");
      SlurmOptions so;
      so.out = out_dir_;
      so.resume = resume_;
      so.force = force_;
      so.wait = !no_wait_;
      so.slurm_args = slurm_args_;
      so.sessions_per_task = sessions_per_task_;
      return evaluateOnSlurm({design_file_, overrides_, eo}, so);
    }
    if (resume_ || no_wait_ || !slurm_args_.empty() || sessions_per_task_ > 0) {
      throw ConfigError(
          "--resume, --no-wait, --slurm-args and --sessions-per-task go with "
          "--executor slurm");
    }
    const fs::path out = out_dir_.empty() ? fs::path("out") / d.name : fs::path(out_dir_);
    const EvaluationRuns runs =
        from_measures_.empty() ? runDesign(d, eo) : readEvaluationMeasures(d, from_measures_);
    const Analysis analysis = analyse(d, runs);
    const auto dir = openOutput(out, "evaluate", force_);
    if (from_measures_.empty()) {
      report::writeEvaluationOutputs(d, runs, analysis, dir->staging());
    } else {
      copyFileAtomic(from_measures_, dir->staging() / "measures.csv");
      report::writeEvaluationReport(d, runs, analysis, dir->staging());
      writeStats(d, runs, analysis, dir->staging());
    }
    dir->commit();
    std::cout << "design " << d.name << ": " << runs.runs.size() << " sessions in "
              << formatDuration(runs.wall_s) << "\n"
              << analysis.verdict << "\n"
              << "report:   " << (out / "report.md").string() << " and report.html\n"
              << "stats:    " << (out / "stats.json").string() << "\n"
              << "measures: " << (out / "measures.csv").string() << "\n";
    if (from_measures_.empty())
      std::cout << "database: " << (out / "results.sqlite").string() << "\n";
    return kOk;
  }

 private:
  int mergeDatabases() const {
    std::vector<fs::path> sources;
    for (const auto& in : merge_inputs_) {
      sources.push_back(fs::is_directory(in) ? fs::path(in) / "results.sqlite" : fs::path(in));
    }
    const int designs = mergeResultsDatabases(sources, merge_out_);
    std::cout << merge_out_ << ": " << designs << " design" << (designs == 1 ? "" : "s") << " from "
              << sources.size() << " database" << (sources.size() == 1 ? "" : "s")
              << " (query the view results_flat)\n";
    return kOk;
  }

  int checkOnly(const Design& d, const EvaluateOptions& eo) const {
    const SearchPath sp{eo.plugin_paths, d.base.plugin_paths};
    PluginRegistry registry(sp.resolve());
    const Session session(d.base, registry);
    std::cout << design_file_ << ": ok (" << d.experiments.size() << " experiments x "
              << d.repetitions << " repetitions, " << d.algorithms.size() << " algorithms)\n";
    return kOk;
  }

  CLI::App* app_;
  CLI::App* merge_;
  std::vector<std::string> merge_inputs_;
  std::string merge_out_;
  std::string design_file_, out_dir_, experiments_, from_measures_, executor_ = "local",
                                                                    slurm_args_;
  std::vector<std::string> plugin_paths_, overrides_;
  int jobs_ = 0, repetitions_ = 0, sessions_per_task_ = 0;
  bool check_ = false, force_ = false, plan_ = false, resume_ = false, no_wait_ = false;
};

}  // namespace

std::unique_ptr<Command> makeEvaluateCommand(CLI::App& parent) {
  return std::make_unique<EvaluateCommand>(parent);
}

}  // namespace gridfuse::cli
