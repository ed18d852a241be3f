// gridfuse stats: the statistics of the evaluation method on the user's own numbers.

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cli.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/stats/scores_csv.hpp"
#include "gridfuse/stats/stats.hpp"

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
    tost_ = app_->add_subcommand(
        "tost", "Two one-sided tests of equivalence on paired scores (rows = blocks)");
    tost_->add_option("scores", scores_file_, "Scores CSV (header = treatment names)")
        ->required()
        ->check(CLI::ExistingFile);
    tost_->add_option("--margin", margin_, "Equivalence margin, in the scores' unit")
        ->required()
        ->check(CLI::PositiveNumber);
    tost_->add_option("--alpha", alpha_, "Significance level of each one-sided test")
        ->check(CLI::Range(1e-9, 0.499999));
    tost_->add_option("--pair", pair_, "The two treatments to compare (default: the only two)")
        ->expected(2);
    boot_ = app_->add_subcommand(
        "bootstrap", "Paired spatial block bootstrap CI of mean(a) - mean(b) over map cells");
    boot_
        ->add_option("cells", scores_file_,
                     "CSV with the header row,col,a,b: one scored cell per line")
        ->required()
        ->check(CLI::ExistingFile);
    boot_->add_option("--block", block_, "Block side [cells]")->check(CLI::Range(1, 100000));
    boot_->add_option("--resamples", resamples_, "Bootstrap resamples")
        ->check(CLI::Range(10, 10000000));
    boot_->add_option("--confidence", confidence_, "Confidence level")
        ->check(CLI::Range(0.5, 0.999999));
    boot_->add_option("--seed", seed_, "Seed of the resampling");
    for (CLI::App* sub : {friedman_, critical_, sign_, volr_, tost_, boot_})
      sub->add_flag("--json", json_, "Machine-readable output");
  }
  CLI::App* app() const override { return app_; }

  int run() override {
    if (friedman_->parsed()) return friedman();
    if (tost_->parsed()) return runTost();
    if (boot_->parsed()) return runBootstrap();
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

  int runTost() const {
    const ScoresTable t = readScoresCsv(scores_file_);
    std::vector<std::string> pair = pair_;
    if (pair.empty()) {
      if (t.treatments.size() != 2) {
        throw ConfigError("--pair: " + scores_file_ + " has " +
                          std::to_string(t.treatments.size()) +
                          " treatments; name the two to compare");
      }
      pair = t.treatments;
    }
    std::array<std::size_t, 2> col{};
    for (std::size_t k = 0; k < 2; ++k) {
      const auto it = std::find(t.treatments.begin(), t.treatments.end(), pair[k]);
      if (it == t.treatments.end()) {
        std::string list;
        for (const auto& n : t.treatments) list += (list.empty() ? "" : ", ") + n;
        throw ConfigError("--pair: no treatment '" + pair[k] + "' in " + scores_file_ +
                          "; it has: " + list);
      }
      col[k] = static_cast<std::size_t>(it - t.treatments.begin());
    }
    std::vector<double> d;
    d.reserve(t.blocks.size());
    for (const auto& row : t.blocks) d.push_back(row[col[0]] - row[col[1]]);
    const TostResult r = tost(d, margin_, alpha_);
    return emit({{"a", pair[0]},
                 {"b", pair[1]},
                 {"n", r.n},
                 {"mean_difference", r.mean},
                 {"sd", r.sd},
                 {"margin", margin_},
                 {"p_lower", r.p_lower},
                 {"p_upper", r.p_upper},
                 {"p_value", r.p_value},
                 {"ci_low", r.ci_low},
                 {"ci_high", r.ci_high},
                 {"equivalent", r.equivalent}},
                json_);
  }

  int runBootstrap() const {
    std::ifstream in(scores_file_);
    std::string line;
    if (!std::getline(in, line)) line.clear();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line != "row,col,a,b")
      throw DataError(scores_file_ + ":1: expected the header row,col,a,b");
    std::vector<int> rows, cols;
    std::vector<double> a, b;
    for (long n = 2; std::getline(in, line); ++n) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      std::stringstream ss(line);
      std::vector<std::string> f;
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      try {
        if (f.size() != 4) throw std::invalid_argument(line);
        std::size_t u0 = 0, u1 = 0, u2 = 0, u3 = 0;
        const int r = std::stoi(f[0], &u0), c = std::stoi(f[1], &u1);
        const double x = std::stod(f[2], &u2), y = std::stod(f[3], &u3);
        if (u0 != f[0].size() || u1 != f[1].size() || u2 != f[2].size() || u3 != f[3].size() ||
            !std::isfinite(x) || !std::isfinite(y))
          throw std::invalid_argument(line);
        rows.push_back(r);
        cols.push_back(c);
        a.push_back(x);
        b.push_back(y);
      } catch (const std::exception&) {
        throw DataError(scores_file_ + ":" + std::to_string(n) +
                        ": expected row,col (integers) and a,b (finite numbers)");
      }
    }
    const BootstrapResult r =
        blockBootstrap(blockSums(rows, cols, a, b, block_), resamples_, confidence_, seed_);
    return emit({{"cells", rows.size()},
                 {"blocks", r.blocks},
                 {"block_cells", block_},
                 {"difference", r.estimate},
                 {"ci_low", r.ci_low},
                 {"ci_high", r.ci_high},
                 {"confidence", r.confidence},
                 {"resamples", r.resamples},
                 {"seed", seed_}},
                json_);
  }

  CLI::App* app_;
  CLI::App *friedman_, *critical_, *sign_, *volr_, *tost_, *boot_;
  std::vector<std::string> pair_;
  double margin_ = 0, confidence_ = 0.95;
  int block_ = 10, resamples_ = 2000;
  std::uint64_t seed_ = 1;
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
