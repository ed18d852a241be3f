#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/eval/heldout.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/session/session_config.hpp"

namespace gridfuse {

/// How one laser logical sensor of a log becomes several (evaluation designs on logs).
struct ScanSplit {
  enum class By {
    kEvery,   ///< part k maps training scans k, k + parts, k + 2·parts, ...
    kChunks,  ///< part k maps the k-th of `parts` contiguous runs of the training scans
    kBeams,   ///< every part maps every training scan, part k its beams k, k + parts, ...
    kRandom,  ///< each training scan goes to one part drawn at random (seeded per repetition)
  };
  std::string sensor;  ///< the base session's logical sensor; parts are `<sensor>_1` ...
  int parts = 1;
  By by = By::kEvery;
};

/// One experiment: the condition of every logical sensor and of the environment.
struct Experiment {
  std::string name;
  /// Faults of the non-regular sensors (`empty`, `full`, `shift`), active in every cycle.
  std::vector<FaultConfig> faults;
  /// Faults of real range sensors (designs on logs), per logical sensor, in the listed order.
  std::vector<std::pair<std::string, ScanFault>> scan_faults;
  ScanSplit split;                   ///< designs on logs: the design's, or the experiment's own
  std::vector<std::string> sensors;  ///< the session's logical sensors, in order
  /// Session values this experiment changes: (key.path, YAML value), e.g. the simulator's
  /// `drivers[0].params.lights_off_from_cycle`.
  std::vector<std::pair<std::string, YAML::Node>> sets;
  std::string environment;  ///< human-readable, for the report
};

/// Most repetitions of one experiment a design (or `--repetitions`) may ask for.
inline constexpr int kMaxRepetitions = 100000;

/// An experiment design: what to compare, how often, and under which conditions.
struct Design {
  std::string name;
  std::filesystem::path file;
  std::filesystem::path base_session;
  std::vector<std::string> algorithms;  ///< fusion instances of the base session
  /// Subset of OO, EE, OE, EO; designs on logs also cell_accuracy, brier, log_loss, auc,
  /// boundary_sharpness.
  std::vector<std::string> measures;
  int repetitions = 7;  ///< 2 to kMaxRepetitions
  /// Significance level of the sign test and of the repetitions check; power 1 − β; smallest
  /// difference to detect, as a fraction Δ of the largest mean.
  double alpha = 0.05, beta = 0.2, delta = 0.15;
  /// Significance level of the multiple comparisons (the thesis: ≈ 0.02 for k = 4, n = 7 and
  /// ≈ 0.049 for k = 5, n = 6); `alpha` if the design does not say.
  double comparison_alpha = 0.05;
  /// The two algorithms the sign test compares, if the design names them (as the thesis did for
  /// the AdpWA set); otherwise the two most often in the top subgroup.
  std::vector<std::string> sign_test_pair;
  std::uint64_t seed = 1;  ///< repetition r uses session seed `seed + r` (same in every experiment)
  std::vector<Experiment> experiments;
  SessionConfig base;  ///< the parsed base session
  /// Designs on logs: which scans are withheld to form the reference map (no truth map then).
  std::optional<HeldOutProtocol> heldout;
  ScanSplit default_split;  ///< experiments without `split:` use this
  /// TOST equivalence margins per measure (held-out designs): (measure, margin).
  std::vector<std::pair<std::string, double>> equivalence_margins;
  int bootstrap_resamples = 2000;  ///< paired block bootstrap of the first repetition's maps
  std::string scan_channel;        ///< the scans every logical sensor maps (`<driver>/<channel>`)
};

/// What every session of a design on a log shares: how many scans its input has, which are
/// held out, and when each arrived with its pose.
struct LogPlan {
  std::vector<std::uint8_t> held_out;
  std::shared_ptr<const ScanTrack> track;
};

/// Loads and validates a design and its base session (sensor and algorithm names, conditions);
/// `base_overrides` (`key.path=value`, as `--set`) change the base session first.
/// @throws ConfigError with `file:line:col: key.path: ...`.
GRIDFUSE_API Design loadDesign(const std::filesystem::path& file,
                               const std::vector<std::string>& base_overrides = {});

/// The session of one repetition of one experiment: the base session with the experiment's
/// faults and values, the design's algorithms (in design order) and seed `design.seed + r`.
/// Works on the typed configuration; the base session file is not read again.
/// @throws ConfigError if an experiment's values do not fit the base session.
GRIDFUSE_API SessionConfig experimentSession(const Design& design, const Experiment& experiment,
                                             int repetition, const LogPlan* log = nullptr);

/// "regular", "empty", "full" or "shift dx, dy" for a sensor in an experiment (report tables).
GRIDFUSE_API std::string conditionText(const Experiment& experiment, const std::string& sensor);

/// True for measures where lower is better (OE, EO, brier, log_loss).
[[nodiscard]] inline bool lowerIsBetter(const std::string& measure) {
  return measure == "OE" || measure == "EO" || measure == "brier" || measure == "log_loss";
}

}  // namespace gridfuse
