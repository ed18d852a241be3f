#include "gridfuse/eval/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string num17(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

namespace {

// The columns of measures.csv after experiment, repetition and algorithm.
std::vector<std::string_view> measureColumns(const Design& design) {
  std::vector<std::string_view> cols(kLabMeasures.begin(), kLabMeasures.end());
  if (design.heldout) cols.insert(cols.end(), kHeldOutMeasures.begin(), kHeldOutMeasures.end());
  return cols;
}

}  // namespace

std::string evaluationMeasuresCsv(const Design& design, const EvaluationRuns& runs) {
  const std::vector<std::string_view> cols = measureColumns(design);
  std::string csv = "experiment,repetition,algorithm";
  for (const std::string_view c : cols) csv.append(",").append(c);
  csv += "\n";
  for (std::size_t e = 0; e < runs.experiments.size(); ++e)
    for (int r = 0; r < runs.repetitions; ++r)
      for (std::size_t a = 0; a < design.algorithms.size(); ++a) {
        const MapQuality& q = runs.at(e, r).quality[a];
        csv += runs.experiments[e]->name + "," + std::to_string(r) + "," + design.algorithms[a];
        for (const std::string_view c : cols) csv.append(",").append(num17(*measureField(q, c)));
        csv += "\n";
      }
  return csv;
}

std::string statsJson(const Design& design, const EvaluationRuns& runs, const Analysis& a) {
  const auto& algs = design.algorithms;
  const std::size_t K = algs.size();
  Json stats;
  stats["design"] = design.name;
  stats["experiments"] = Json::array();
  for (const Experiment* e : runs.experiments) stats["experiments"].push_back(e->name);
  stats["repetitions"] = runs.repetitions;
  stats["algorithms"] = algs;
  stats["measures"] = design.measures;
  stats["critical_value"] = {
      {"value", a.critical.value},   {"achieved_alpha", a.critical.achieved_alpha},
      {"method", a.critical.method}, {"k", K},
      {"n", runs.repetitions},       {"alpha", design.comparison_alpha}};
  Json tests = Json::array();
  for (const CaseTest& c : a.tests) {
    Json j{{"experiment", runs.experiments[c.experiment]->name},
           {"measure", c.measure},
           {"statistic", c.friedman.statistic},
           {"p_value", c.friedman.p_value}};
    Json per = Json::object();
    for (std::size_t k = 0; k < K; ++k)
      per[algs[k]] = {{"rank_sum", c.friedman.rank_sums[k]}, {"subgroups", c.letters[k]}};
    j["algorithms"] = per;
    tests.push_back(j);
  }
  stats["tests"] = tests;
  stats["top_subgroup_counts"] = Json::object();
  for (std::size_t k = 0; k < K; ++k) stats["top_subgroup_counts"][algs[k]] = a.top_count[k];
  const SignTestResult& s = a.sign;
  Json cases = Json::array();
  for (const SignTestCase& c : s.cases) {
    cases.push_back({{"experiment", runs.experiments[c.experiment]->name},
                     {"measure", c.measure},
                     {"best_better", c.best_better},
                     {"second_better", c.second_better},
                     {"winner", c.winner() > 0   ? algs[s.best]
                                : c.winner() < 0 ? algs[s.second]
                                                 : "tie"}});
  }
  stats["sign_test"] = {{"unit", "experiment x measure case"},
                        {"best", algs[s.best]},
                        {"second", algs[s.second]},
                        {"wins", s.wins},
                        {"losses", s.losses},
                        {"ties", s.ties},
                        {"p_value", s.p_value},
                        {"cases", cases},
                        {"per_repetition",
                         {{"wins", s.repetition_wins},
                          {"losses", s.repetition_losses},
                          {"ties", s.repetition_ties},
                          {"p_value", s.repetition_p_value}}}};
  const OverlapCheck& o = a.overlap;
  const std::size_t n_ls = runs.sensors.size();
  stats["volr"] = o.available ? Json{{"between_min", o.between_min},
                                     {"between_max", o.between_max},
                                     {"within_min", o.within_min},
                                     {"within_max", o.within_max},
                                     {"comparisons_between", o.pairs_between * n_ls},
                                     {"comparisons_within", o.pairs_within * n_ls},
                                     {"volr", o.volr},
                                     {"warning", o.volr >= 0}}
                              : Json(nullptr);
  Json reps = Json::object();
  for (const RepetitionsCheck& r : a.repetitions) {
    reps[r.measure] = {
        {"max_sd", r.max_sd}, {"delta", r.delta}, {"needed", r.needed}, {"enough", r.enough}};
  }
  stats["repetitions_needed"] = reps;
  Json pooled = Json::object();
  for (const PooledRanks& p : a.pooled) {
    Json per = Json::object();
    for (std::size_t k = 0; k < K; ++k)
      per[algs[k]] = {{"mean_rank", p.mean_rank[k]}, {"subgroups", p.letters[k]}};
    pooled[p.measure] = {{"blocks", p.friedman.blocks},
                         {"statistic", p.friedman.statistic},
                         {"p_value", p.friedman.p_value},
                         {"critical_rank_sum", p.critical.value},
                         {"critical_method", p.critical.method},
                         {"critical_difference", p.critical_difference},
                         {"algorithms", per}};
  }
  stats["pooled_ranks"] = pooled;
  Json tied = Json::array();
  for (const std::size_t k : a.tied_with_best) tied.push_back(algs[k]);
  stats["tied_with_best"] = tied;
  if (!a.equivalence.empty()) {
    Json eq = Json::array();
    for (const EquivalenceCase& c : a.equivalence) {
      Json j{{"experiment", runs.experiments[c.experiment]->name},
             {"measure", c.measure},
             {"best", algs[a.sign.best]},
             {"second", algs[a.sign.second]}};
      if (c.has_tost) {
        const TostResult& t = c.tost;
        j["tost"] = {{"margin", c.margin},        {"n", t.n},
                     {"mean_difference", t.mean}, {"sd", t.sd},
                     {"p_lower", t.p_lower},      {"p_upper", t.p_upper},
                     {"p_value", t.p_value},      {"ci_low", t.ci_low},
                     {"ci_high", t.ci_high},      {"equivalent", t.equivalent}};
      }
      if (c.has_bootstrap) {
        const BootstrapResult& b = c.bootstrap;
        j["bootstrap"] = {{"difference", b.estimate},
                          {"ci_low", b.ci_low},
                          {"ci_high", b.ci_high},
                          {"confidence", b.confidence},
                          {"resamples", b.resamples},
                          {"blocks", b.blocks},
                          {"block_cells", kBootstrapBlockCells}};
      }
      eq.push_back(j);
    }
    stats["equivalence"] = eq;
  }
  stats["verdict"] = a.verdict;
  return stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

EvaluationRuns readEvaluationMeasures(const Design& design, const fs::path& csv) {
  const std::string file = csv.string();
  std::istringstream in(readWholeFile(csv, "measures CSV"));
  std::string line;
  const std::vector<std::string_view> cols = measureColumns(design);
  std::string header = "experiment,repetition,algorithm";
  for (const std::string_view c : cols) header.append(",").append(c);
  if (!std::getline(in, line)) line.clear();
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != header) throw DataError(file + ":1: expected the header " + header);
  const std::size_t fields = 3 + cols.size();
  // (experiment, repetition, algorithm) → scores
  std::map<std::tuple<std::string, int, std::string>, MapQuality> scores;
  int max_rep = -1;
  for (long n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    const auto bad = [&](const std::string& why) {
      throw DataError(file + ":" + std::to_string(n) + ": " + why);
    };
    if (f.size() != fields) {
      bad("expected " + std::to_string(fields) + " fields, found " + std::to_string(f.size()));
    }
    MapQuality q;
    int rep = -1;
    try {
      std::size_t used = 0;
      rep = std::stoi(f[1], &used);
      if (used != f[1].size()) throw std::invalid_argument(f[1]);
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const std::string& x = f[3 + k];
        const double v = std::stod(x, &used);
        // The lab measures are always defined; a held-out one may be NaN (an AUC without walls).
        if (used != x.size() || std::isinf(v) || (k < kLabMeasures.size() && std::isnan(v)))
          throw std::invalid_argument(x);
        *measureField(q, cols[k]) = v;
      }
    } catch (const std::exception&) {
      bad("repetition and scores must be finite numbers");
    }
    if (rep < 0 || rep >= kMaxRepetitions) {
      bad("repetition must be within 0 to " + std::to_string(kMaxRepetitions - 1));
    }
    max_rep = std::max(max_rep, rep);
    if (!scores.emplace(std::tuple{f[0], rep, f[2]}, q).second) {
      bad("a second row for experiment " + f[0] + ", repetition " + f[1] + ", algorithm " + f[2]);
    }
  }
  EvaluationRuns runs;
  for (const Experiment& e : design.experiments) {
    for (const auto& [key, q] : scores) {
      if (std::get<0>(key) == e.name) {
        runs.experiments.push_back(&e);
        break;
      }
    }
  }
  if (runs.experiments.empty()) throw DataError(file + ": no experiment of the design");
  runs.repetitions = max_rep + 1;
  for (const auto& ls : design.base.logical_sensors) runs.sensors.push_back(ls.name);
  if (!design.heldout) runs.truth = truthMap(loadWorld(design.base.evaluation_world));
  for (const Experiment* e : runs.experiments) {
    for (int r = 0; r < runs.repetitions; ++r) {
      RunOutcome o;
      for (const std::string& a : design.algorithms) {
        const auto it = scores.find({e->name, r, a});
        if (it == scores.end()) {
          throw DataError(file + ": no scores for experiment " + e->name + ", repetition " +
                          std::to_string(r) + ", algorithm " + a);
        }
        o.quality.push_back(it->second);
      }
      runs.runs.push_back(std::move(o));
    }
  }
  return runs;
}

std::string sensorMeasuresCsv(const Design& design, const EvaluationRuns& runs) {
  const std::vector<std::string_view> cols = measureColumns(design);
  std::string csv = "experiment,repetition,sensor";
  for (const std::string_view c : cols) csv.append(",").append(c);
  csv += "\n";
  for (std::size_t e = 0; e < runs.experiments.size(); ++e)
    for (int r = 0; r < runs.repetitions; ++r) {
      const RunOutcome& o = runs.at(e, r);
      for (std::size_t s = 0; s < o.sensor_quality.size() && s < runs.sensors.size(); ++s) {
        const MapQuality& q = o.sensor_quality[s];
        if (!(q.scored_cells >= 0)) continue;  // not in this experiment
        csv += runs.experiments[e]->name + "," + std::to_string(r) + "," + runs.sensors[s];
        for (const std::string_view c : cols) csv.append(",").append(num17(*measureField(q, c)));
        csv += "\n";
      }
    }
  return csv;
}

void writeEvaluationData(const Design& design, const EvaluationRuns& runs, const fs::path& out) {
  writeFileAtomic(out / "measures.csv", evaluationMeasuresCsv(design, runs));
  const bool scored = std::any_of(runs.runs.begin(), runs.runs.end(),
                                  [](const RunOutcome& o) { return !o.sensor_quality.empty(); });
  if (design.heldout && scored) {
    writeFileAtomic(out / "sensor_measures.csv", sensorMeasuresCsv(design, runs));
  }
}

void writeStats(const Design& design, const EvaluationRuns& runs, const Analysis& analysis,
                const fs::path& out) {
  writeFileAtomic(out / "stats.json", statsJson(design, runs, analysis));
}

}  // namespace gridfuse
