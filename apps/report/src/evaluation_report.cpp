#include "gridfuse/report/evaluation_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "gridfuse/eval/outputs.hpp"
#include "gridfuse/eval/results_db.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/report/figure.hpp"
#include "gridfuse/report/html.hpp"
#include "gridfuse/report/svg.hpp"

namespace gridfuse::report {

namespace fs = std::filesystem;

namespace {

std::string num(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string mapPath(const Experiment& e, const std::string& name) {
  return "maps/" + e.name + "/" + name + ".png";
}
std::string plotPath(const Experiment& e, const std::string& algorithm) {
  return "plots/" + e.name + "_" + algorithm + ".svg";
}

// relative path → PNG bytes: the truth map and the first repetition's global maps, all in one
// frame so that every picture of the report has the same scale and window.
std::map<std::string, std::string> mapPictures(const Design& design, const EvaluationRuns& runs) {
  std::vector<const Grid*> maps;
  const std::vector<const Grid*> known{&runs.truth};
  std::vector<Pose2D> paths;
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    const RunOutcome& o = runs.at(e, 0);
    for (const Grid& g : o.fused) maps.push_back(&g);
    for (const Grid& g : o.sensors) maps.push_back(&g);
    paths.insert(paths.end(), o.path.begin(), o.path.end());
  }
  const MapFrame frame = MapFrame::around(maps, known, paths);
  std::map<std::string, std::string> pngs;
  pngs["maps/truth.png"] =
      drawCountMap(runs.truth, frame,
                   {design.heldout ? "reference (withheld scans)" : "truth map",
                    design.heldout ? Background::kEvidence : Background::kKnown,
                    {}});
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    const Experiment& x = *runs.experiments[e];
    const RunOutcome& o = runs.at(e, 0);
    if (o.fused.empty()) continue;  // scores read from a measures.csv: no maps
    const std::span<const Pose2D> path = o.path;
    for (std::size_t a = 0; a < design.algorithms.size(); ++a) {
      pngs[mapPath(x, design.algorithms[a])] = drawCountMap(
          o.fused[a], frame, {x.name + ": " + design.algorithms[a], Background::kEvidence, path});
    }
    for (std::size_t s = 0; s < runs.sensors.size(); ++s) {
      pngs[mapPath(x, "ls_" + runs.sensors[s])] = drawCountMap(
          o.sensors[s], frame,
          {x.name + ": logical sensor " + runs.sensors[s], Background::kEvidence, path});
    }
  }
  return pngs;
}

std::string boxPath(const std::string& measure) { return "plots/box_" + measure + ".svg"; }
std::string cdPath(const std::string& measure) { return "plots/cd_" + measure + ".svg"; }

// relative path → SVG: per measure, box plots of every algorithm per experiment and the
// critical-difference diagram of the pooled ranks.
std::map<std::string, std::string> overviewPlots(const Design& design, const EvaluationRuns& runs,
                                                 const Analysis& a) {
  std::map<std::string, std::string> svgs;
  std::vector<std::string> groups;
  for (const Experiment* e : runs.experiments) groups.push_back(e->name);
  for (std::size_t mi = 0; mi < design.measures.size(); ++mi) {
    const std::string& m = design.measures[mi];
    std::vector<std::vector<std::vector<double>>> values(runs.experiments.size());
    for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
      values[e].resize(design.algorithms.size());
      for (std::size_t k = 0; k < design.algorithms.size(); ++k)
        for (int r = 0; r < runs.repetitions; ++r)
          values[e][k].push_back(pickMeasure(runs.at(e, r).quality[k], m));
    }
    svgs[boxPath(m)] =
        svgBoxPlot(m + (lowerIsBetter(m) ? " (lower is better)" : " (higher is better)") +
                       " per experiment, over " + std::to_string(runs.repetitions) + " repetitions",
                   groups, design.algorithms, values);
    const PooledRanks& p = a.pooled[mi];
    svgs[cdPath(m)] = svgCriticalDifference(
        m + ": mean ranks over " + std::to_string(p.friedman.blocks) +
            " experiment × repetition blocks, α = " + num(design.comparison_alpha, 3),
        design.algorithms, p.mean_rank, p.critical_difference, p.letters);
  }
  return svgs;
}

// relative path → SVG: per experiment and adaptive algorithm, the weight (or the first value the
// algorithm reports) of every sensor over the cycles of the first repetition.
std::map<std::string, std::string> weightPlots(const Design& design, const EvaluationRuns& runs) {
  std::map<std::string, std::string> svgs;
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    const Experiment& x = *runs.experiments[e];
    for (std::size_t a = 0; a < runs.at(e, 0).rows.size(); ++a) {
      const auto& rows = runs.at(e, 0).rows[a];
      bool has_weight = false;
      std::string value_name;
      for (const auto& row : rows) {
        has_weight = has_weight || !std::isnan(row.report.weight);
        if (value_name.empty() && !row.report.values.empty())
          value_name = row.report.values.front().first;
      }
      if (!has_weight && value_name.empty()) continue;  // not adaptive
      std::vector<std::vector<std::pair<int, double>>> series(runs.sensors.size());
      for (const auto& row : rows) {
        double y = row.report.weight;
        if (!has_weight) {
          for (const auto& [n, v] : row.report.values)
            if (n == value_name) y = v;
        }
        series[static_cast<std::size_t>(row.sensor)].emplace_back(row.cycle, y);
      }
      const std::string what = has_weight ? "weight" : value_name;
      svgs[plotPath(x, design.algorithms[a])] = svgLinePlot(
          "experiment " + x.name + ": " + design.algorithms[a] + " — " + what + " per sensor",
          runs.sensors, series);
    }
  }
  return svgs;
}

// Mean ± SD of every algorithm and measure over all experiments and repetitions (the best
// mean of each measure in bold), then the plots.
void summarySection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs) {
  const std::size_t K = design.algorithms.size();
  md << "## Summary\n\nMean ± SD over " << runs.experiments.size() << " experiments × "
     << runs.repetitions << " repetitions; the best mean of each measure in bold.\n\n| measure |";
  for (const auto& alg : design.algorithms) md << " " << alg << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < K; ++k) md << "---|";
  md << "\n";
  for (const std::string& m : design.measures) {
    std::vector<double> mean(K, 0.0), sd(K, 0.0);
    for (std::size_t k = 0; k < K; ++k) {
      std::vector<double> v;
      for (std::size_t e = 0; e < runs.experiments.size(); ++e)
        for (int r = 0; r < runs.repetitions; ++r)
          v.push_back(pickMeasure(runs.at(e, r).quality[k], m));
      for (const double x : v) mean[k] += x / static_cast<double>(v.size());
      for (const double x : v) sd[k] += (x - mean[k]) * (x - mean[k]);
      sd[k] = v.size() > 1 ? std::sqrt(sd[k] / static_cast<double>(v.size() - 1)) : 0.0;
    }
    const auto best =
        static_cast<std::size_t>((lowerIsBetter(m) ? std::min_element(mean.begin(), mean.end())
                                                   : std::max_element(mean.begin(), mean.end())) -
                                 mean.begin());
    md << "| " << m << (lowerIsBetter(m) ? " ↓" : " ↑") << " |";
    for (std::size_t k = 0; k < K; ++k) {
      const std::string cell = num(mean[k], 3) + " ± " + num(sd[k], 2);
      md << " " << (k == best ? "**" + cell + "**" : cell) << " |";
    }
    md << "\n";
  }
  md << "\nCritical-difference diagrams: every experiment × repetition is one block of a Friedman "
        "test per measure; algorithms joined by a bar are not significantly different (their mean "
        "ranks differ by less than CD).\n\n";
  for (std::size_t mi = 0; mi < design.measures.size(); ++mi) {
    const std::string& m = design.measures[mi];
    md << "![" << m << " ranks](" << cdPath(m) << ") ![" << m << " per experiment](" << boxPath(m)
       << ")\n\n";
  }
}

void designSection(std::ostringstream& md, const EvaluationRuns& runs) {
  md << "## Design\n\n| exp |";
  for (const auto& s : runs.sensors) md << " " << s << " |";
  md << " environment |\n|---|";
  for (std::size_t s = 0; s < runs.sensors.size(); ++s) md << "---|";
  md << "---|\n";
  for (const Experiment* e : runs.experiments) {
    md << "| " << e->name << " |";
    for (const auto& s : runs.sensors) md << " " << conditionText(*e, s) << " |";
    md << " " << e->environment << " |\n";
  }
}

void comparisonsSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs,
                        const Analysis& a) {
  const auto& algs = design.algorithms;
  const std::size_t K = algs.size(), M = design.measures.size();
  md << "\n## Multiple comparisons\n\nCritical rank-sum difference r = " << num(a.critical.value)
     << " (" << a.critical.method << ", achieved α = " << num(a.critical.achieved_alpha, 3)
     << ", k = " << K << ", n = " << runs.repetitions
     << "). Cells: rank sum and homogeneous subgroups (A = best group); Friedman p-value per "
        "row.\n\n";
  for (std::size_t mi = 0; mi < M; ++mi) {
    const std::string& m = design.measures[mi];
    md << "### " << m << (lowerIsBetter(m) ? " (lower is better)" : " (higher is better)")
       << "\n\n| exp |";
    for (const auto& alg : algs) md << " " << alg << " |";
    md << " Friedman χ² | p |\n|---|";
    for (std::size_t k = 0; k < K; ++k) md << "---|";
    md << "---|---|\n";
    for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
      const CaseTest& c = a.test(e, mi, M);
      md << "| " << runs.experiments[e]->name << " |";
      for (std::size_t k = 0; k < K; ++k)
        md << " " << num(c.friedman.rank_sums[k]) << " " << c.letters[k] << " |";
      md << " " << num(c.friedman.statistic) << " | " << num(c.friedman.p_value, 3) << " |\n";
    }
    md << "\n";
  }
}

void signTestSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs,
                     const Analysis& a) {
  const auto& algs = design.algorithms;
  const SignTestResult& s = a.sign;
  md << "## Sign test\n\nThe unit is the (experiment, measure) case: in each case, the algorithm "
        "better in more repetitions wins it; equal counts tie it.\n\n"
        "| best | second | cases won | lost | tied | p (two-sided, exact) |\n"
        "|---|---|---|---|---|---|\n| "
     << algs[s.best] << " | " << algs[s.second] << " | " << s.wins << " | " << s.losses << " | "
     << s.ties << " | " << num(s.p_value, 3) << " |\n\n"
     << "Repetitions in which " << algs[s.best] << " / " << algs[s.second]
     << " was better, per case (→ the case's winner):\n\n| exp |";
  for (const std::string& m : design.measures) md << " " << m << " |";
  md << "\n|---|";
  for (std::size_t mi = 0; mi < design.measures.size(); ++mi) md << "---|";
  md << "\n";
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    md << "| " << runs.experiments[e]->name << " |";
    for (const SignTestCase& c : s.cases) {
      if (c.experiment != e) continue;
      md << " " << c.best_better << " / " << c.second_better << " → "
         << (c.winner() > 0   ? algs[s.best]
             : c.winner() < 0 ? algs[s.second]
                              : "tie")
         << " |";
    }
    md << "\n";
  }
  md << "\nCounted per repetition instead (not the thesis's unit, for comparison only): "
     << s.repetition_wins << " wins, " << s.repetition_losses << " losses, " << s.repetition_ties
     << " ties, p = " << num(s.repetition_p_value, 3) << ".\n\n";
}

void checksSection(std::ostringstream& md, const Design& design, const Analysis& a) {
  const auto& algs = design.algorithms;
  md << "Top-subgroup memberships:";
  for (std::size_t k = 0; k < algs.size(); ++k)
    md << " " << algs[k] << " " << a.top_count[k] << ";";
  if (!a.tied_with_best.empty()) {
    md << " " << algs[a.sign.best] << " is tied on this count with";
    for (const std::size_t k : a.tied_with_best) md << " " << algs[k];
    md << "; the tie is broken by the total rank sum over all cases.";
  }
  md << "\n\n## Are experiments different and repetitions similar?\n\n";
  const OverlapCheck& o = a.overlap;
  if (o.available) {
    md << "Per-pair maximum over logical sensors of differing cells: between experiments "
       << o.between_min << "–" << o.between_max << " (" << o.pairs_between
       << " pairs), within experiments " << o.within_min << "–" << o.within_max << " ("
       << o.pairs_within << " pairs). VOLR = " << num(o.volr, 3)
       << (o.volr < 0 ? " < 0: experiments differ and repetitions agree.\n\n"
                      : " ≥ 0: **warning** — the ranges overlap, experiments are not clearly "
                        "different from repetitions.\n\n");
  } else {
    md << "Needs at least two experiments.\n\n";
  }
  md << "## Repetitions needed (α = " << num(design.alpha) << ", β = " << num(design.beta)
     << ", Δ = " << num(design.delta)
     << " × largest mean)\n\n| measure | largest SD | Δ | R needed | enough? "
        "|\n|---|---|---|---|---|\n";
  for (const RepetitionsCheck& r : a.repetitions) {
    md << "| " << r.measure << " | " << num(r.max_sd, 3) << " | " << num(r.delta, 3) << " | "
       << r.needed << " | " << (r.enough ? "yes" : "no") << " |\n";
  }
}

// Held-out designs: how the reference was made, and how close the sign-test pair is.
void referenceSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs) {
  const HeldOutProtocol& p = *design.heldout;
  std::size_t held = 0, total = 0;
  if (runs.log) {
    total = runs.log->held_out.size();
    for (const std::uint8_t h : runs.log->held_out) held += h;
  }
  const long scored = (runs.truth.data() != kUnknown).count();
  const long walls = (runs.truth.data() > 0).count();
  md << "## Reference\n\nNo ground truth: "
     << (p.kind == HeldOutProtocol::Kind::kEvery
             ? "every " + std::to_string(p.every) + "th scan"
             : "the last " + num(100 * (1 - p.split), 3) + " % of the scans (in time order)")
     << " of `" << design.scan_channel << "`"
     << (runs.log ? " (" + std::to_string(held) + " of " + std::to_string(total) + " scans)" : "")
     << " never reaches a logical sensor; those scans are cast into a reference grid of "
     << num(design.base.global_grid.cellCm()) << " cm cells: a cell with at least "
     << p.min_observations << " hits and pass-throughs is scored, occupied when hits / (hits + "
     << "pass-throughs) > " << num(p.occupied_above) << ", else free"
     << (p.max_range_cm > 0 ? "; readings at or beyond " + num(p.max_range_cm) +
                                  " cm are dropped (for mapping as well), no-return readings "
                                  "clear up to that range"
                            : "")
     << ".";
  if (runs.log) md << " " << scored << " cells are scored, " << walls << " of them occupied.";
  md << "\n\n";
}

void equivalenceSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs,
                        const Analysis& a) {
  if (a.equivalence.empty()) return;
  const auto& algs = design.algorithms;
  md << "## Equivalence and bootstrap: " << algs[a.sign.best] << " − " << algs[a.sign.second]
     << "\n\nTOST: two one-sided t tests on the differences paired by repetition, equivalent when "
        "both reject at α = "
     << num(design.alpha) << " (the interval is the " << num(100 * (1 - 2 * design.alpha), 3)
     << " % CI of the mean difference). Bootstrap: the first repetition's maps, "
     << kBootstrapBlockCells << " × " << kBootstrapBlockCells
     << " blocks of reference cells resampled with replacement, the same draw for both maps ("
     << design.bootstrap_resamples << " resamples, " << num(100 * (1 - design.alpha), 3)
     << " % percentile interval).\n\n"
        "| exp | measure | margin | mean difference | TOST p | equivalent | bootstrap difference "
        "[CI] |\n|---|---|---|---|---|---|---|\n";
  for (const EquivalenceCase& c : a.equivalence) {
    md << "| " << runs.experiments[c.experiment]->name << " | " << c.measure << " | ";
    if (c.has_tost) {
      md << "±" << num(c.margin) << " | " << num(c.tost.mean, 3) << " [" << num(c.tost.ci_low, 3)
         << ", " << num(c.tost.ci_high, 3) << "] | " << num(c.tost.p_value, 3) << " | "
         << (c.tost.equivalent ? "yes" : "no") << " | ";
    } else {
      md << "— | — | — | — | ";
    }
    if (c.has_bootstrap) {
      md << num(c.bootstrap.estimate, 3) << " [" << num(c.bootstrap.ci_low, 3) << ", "
         << num(c.bootstrap.ci_high, 3) << "] |\n";
    } else {
      md << "— |\n";
    }
  }
  md << "\n";
}

// The maps of each experiment in one paragraph after the truth map, so HTML lays them side by
// side; every picture has the same window and scale.
void mapsSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs,
                 const std::map<std::string, std::string>& svgs) {
  if (runs.runs.empty() || runs.runs.front().fused.empty()) return;
  md << "\n## Maps (first repetition)\n\nEvery picture shows the same part of the world at the "
        "same scale, with the robot's path.\n\n";
  for (const Experiment* e : runs.experiments) {
    md << "### Experiment " << e->name << "\n\n![truth](maps/truth.png)";
    for (const auto& a : design.algorithms) md << " ![" << a << "](" << mapPath(*e, a) << ")";
    for (const auto& s : runs.sensors) md << " ![" << s << "](" << mapPath(*e, "ls_" + s) << ")";
    md << "\n\n";
    for (const auto& a : design.algorithms) {
      const std::string rel = plotPath(*e, a);
      if (svgs.count(rel)) md << "![" << a << " weights](" << rel << ")\n\n";
    }
  }
}

std::string markdown(const Design& design, const EvaluationRuns& runs, const Analysis& a,
                     const std::map<std::string, std::string>& svgs) {
  const int R = runs.repetitions;
  std::ostringstream md;
  md << "# Evaluation: " << design.name << "\n\n"
     << "Base session `" << design.base_session.filename().string() << "`, "
     << runs.experiments.size() << " experiments × " << R << " repetitions (seeds " << design.seed
     << "…" << design.seed + static_cast<std::uint64_t>(R) - 1 << "), algorithms";
  for (const auto& alg : design.algorithms) md << " " << alg;
  md << ". Map measures against the "
     << (design.heldout ? "reference from withheld scans" : "truth map")
     << "; Friedman tests and multiple comparisons at α = " << num(design.comparison_alpha)
     << ".\n\n## Verdict\n\n"
     << a.verdict << "\n\n";
  summarySection(md, design, runs);
  if (design.heldout) referenceSection(md, design, runs);
  designSection(md, runs);
  comparisonsSection(md, design, runs, a);
  signTestSection(md, design, runs, a);
  equivalenceSection(md, design, runs, a);
  checksSection(md, design, a);
  mapsSection(md, design, runs, svgs);
  return md.str();
}

}  // namespace

std::string evaluationMarkdown(const Design& design, const EvaluationRuns& runs,
                               const Analysis& analysis) {
  return markdown(design, runs, analysis, weightPlots(design, runs));
}

namespace {

std::map<std::string, std::string> allPlots(const Design& design, const EvaluationRuns& runs,
                                            const Analysis& analysis) {
  std::map<std::string, std::string> svgs = weightPlots(design, runs);
  svgs.merge(overviewPlots(design, runs, analysis));
  return svgs;
}

}  // namespace

void writeEvaluationReport(const Design& design, const EvaluationRuns& runs,
                           const Analysis& analysis, const fs::path& out) {
  const std::map<std::string, std::string> pngs = mapPictures(design, runs);
  for (const auto& [rel, bytes] : pngs) writeFileAtomic(out / rel, bytes);
  const std::map<std::string, std::string> svgs = allPlots(design, runs, analysis);
  for (const auto& [rel, svg] : svgs) writeFileAtomic(out / rel, svg);
  const std::string md = markdown(design, runs, analysis, svgs);
  writeFileAtomic(out / "report.md", md);
  writeFileAtomic(out / "report.html", markdownToHtml(md, design.name, svgs, pngs));
}

void writeEvaluationOutputs(const Design& design, const EvaluationRuns& runs,
                            const Analysis& analysis, const std::filesystem::path& out) {
  writeEvaluationData(design, runs, out);
  writeResultsDatabase(design, runs, out / "results.sqlite");
  writeEvaluationReport(design, runs, analysis, out);
  writeStats(design, runs, analysis, out);
}

}  // namespace gridfuse::report
