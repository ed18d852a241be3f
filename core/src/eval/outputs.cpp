#include "gridfuse/eval/outputs.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"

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

void prepareEvaluationDir(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create output folder " + out.string() + ": " + ec.message());
  fs::remove(out / "stats.json", ec);
}

std::string evaluationMeasuresCsv(const Design& design, const EvaluationRuns& runs) {
  std::string csv = "experiment,repetition,algorithm,OO,EE,OE,EO\n";
  for (std::size_t e = 0; e < runs.experiments.size(); ++e)
    for (int r = 0; r < runs.repetitions; ++r)
      for (std::size_t a = 0; a < design.algorithms.size(); ++a) {
        const MapQuality& q = runs.at(e, r).quality[a];
        csv += runs.experiments[e]->name + "," + std::to_string(r) + "," + design.algorithms[a] +
               "," + num17(q.oo) + "," + num17(q.ee) + "," + num17(q.oe) + "," + num17(q.eo) + "\n";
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
      {"n", runs.repetitions},       {"alpha", design.alpha}};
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
  stats["sign_test"] = {{"best", algs[s.best]}, {"second", algs[s.second]}, {"wins", s.wins},
                        {"losses", s.losses},   {"ties", s.ties},           {"p_value", s.p_value}};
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
  stats["verdict"] = a.verdict;
  return stats.dump(2) + "\n";
}

void writeEvaluationData(const Design& design, const EvaluationRuns& runs, const fs::path& out) {
  writeFileAtomic(out / "measures.csv", evaluationMeasuresCsv(design, runs));
}

void writeStats(const Design& design, const EvaluationRuns& runs, const Analysis& analysis,
                const fs::path& out) {
  writeFileAtomic(out / "stats.json", statsJson(design, runs, analysis));
}

}  // namespace gridfuse
