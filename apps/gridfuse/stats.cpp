// gridfuse stats: the statistics of the evaluation method on the user's own numbers.

#include "gridfuse/stats/stats.hpp"
#include "cli.hpp"
#include "gridfuse/stats/scores_csv.hpp"

namespace gridfuse::cli {

namespace {

class StatsCommand final : public Command {
 public:
  explicit StatsCommand(CLI::App& parent)
      : app_(parent.add_subcommand(
            "stats",
            "Statistics of the evaluation method on your own data (see docs/evaluation.md)")) {
    app_->require_subcommand(1);
    friedman_ =
        app_->add_subcommand("friedman", "Friedman test: rows = blocks, header = treatment names");
    friedman_->add_option("scores", scores_file_, "Scores CSV")
        ->required()
        ->check(CLI::ExistingFile);
    friedman_->add_flag("--lower-is-better", lower_, "Smaller scores rank higher");
    critical_ = app_->add_subcommand("critical-value",
                                     "Critical rank-sum difference for multiple comparisons");
    critical_->add_option("--k", k_, "Treatments")->required()->check(CLI::Range(2, 1000));
    critical_->add_option("--n", n_, "Blocks")->required()->check(CLI::Range(1, 100000));
    critical_->add_option("--alpha", alpha_, "Significance level")
        ->check(CLI::Range(1e-9, 0.999999));
    sign_ = app_->add_subcommand("sign-test", "Exact two-sided sign test");
    sign_->add_option("--wins", wins_, "Wins")->required()->check(CLI::NonNegativeNumber);
    sign_->add_option("--losses", losses_, "Losses")->required()->check(CLI::NonNegativeNumber);
    volr_ = app_->add_subcommand(
        "volr", "Volume of overlap region: are experiments more different than repetitions?");
    volr_->add_option("--exp-min", exp_min_, "Smallest non-zero between-experiment difference")
        ->required();
    volr_->add_option("--exp-max", exp_max_, "Largest between-experiment difference")->required();
    volr_->add_option("--rep-min", rep_min_, "Smallest non-zero within-experiment difference")
        ->required();
    volr_->add_option("--rep-max", rep_max_, "Largest within-experiment difference")->required();
    for (CLI::App* sub : {friedman_, critical_, sign_, volr_})
      sub->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    if (friedman_->parsed()) return friedman();
    if (critical_->parsed()) {
      const CriticalValue c = criticalValue(k_, n_, alpha_);
      return emit({{"value", c.value}, {"achieved_alpha", c.achieved_alpha}, {"method", c.method}},
                  json_);
    }
    if (sign_->parsed())
      return emit({{"wins", wins_}, {"losses", losses_}, {"p_value", signTestP(wins_, losses_)}},
                  json_);
    const double v = volr(exp_min_, exp_max_, rep_min_, rep_max_);  // refuses NaN and inf
    return emit({{"volr", v}, {"experiments_differ", v < 0}}, json_);
  }

 private:
  int friedman() const {
    const ScoresTable t = readScoresCsv(scores_file_);
    const FriedmanResult r = gridfuse::friedman(t.blocks, lower_);
    nlohmann::ordered_json sums = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < t.treatments.size(); ++i) sums[t.treatments[i]] = r.rank_sums[i];
    return emit({{"statistic", r.statistic},
                 {"p_value", r.p_value},
                 {"blocks", r.blocks},
                 {"rank_sums", sums}},
                json_);
  }

  CLI::App* app_;
  CLI::App *friedman_, *critical_, *sign_, *volr_;
  std::string scores_file_;
  bool lower_ = false, json_ = false;
  int k_ = 0, n_ = 0;
  double alpha_ = 0.05, exp_min_ = 0, exp_max_ = 0, rep_min_ = 0, rep_max_ = 0;
  long wins_ = 0, losses_ = 0;
};

}  // namespace

std::unique_ptr<Command> makeStatsCommand(CLI::App& parent) {
  return std::make_unique<StatsCommand>(parent);
}

}  // namespace gridfuse::cli
