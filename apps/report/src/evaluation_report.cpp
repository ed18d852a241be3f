#include "gridfuse/report/evaluation_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/report/html.hpp"
#include "gridfuse/report/png.hpp"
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

// relative path → PNG bytes: the truth map and the first repetition's global maps.
std::map<std::string, std::string> mapPictures(const Design& design, const EvaluationRuns& runs) {
  const auto picture = [](const Grid& g) { return encodeCountPng(g, defaultPngScale(g)); };
  std::map<std::string, std::string> pngs;
  pngs["maps/truth.png"] =
      encodeCountPng(runs.truth, defaultPngScale(runs.truth), Background::kKnown);
  for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
    const Experiment& x = *runs.experiments[e];
    const RunOutcome& o = runs.at(e, 0);
    if (o.fused.empty()) continue;  // scores read from a measures.csv: no maps
    for (std::size_t a = 0; a < design.algorithms.size(); ++a)
      pngs[mapPath(x, design.algorithms[a])] = picture(o.fused[a]);
    for (std::size_t s = 0; s < runs.sensors.size(); ++s)
      pngs[mapPath(x, "ls_" + runs.sensors[s])] = picture(o.sensors[s]);
  }
  return pngs;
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

void mapsSection(std::ostringstream& md, const Design& design, const EvaluationRuns& runs,
                 const std::map<std::string, std::string>& svgs) {
  if (runs.runs.empty() || runs.runs.front().fused.empty()) return;
  md << "\n## Maps (first repetition)\n\nTruth: ![truth](maps/truth.png)\n\n";
  for (const Experiment* e : runs.experiments) {
    md << "### Experiment " << e->name << "\n\n| algorithm | global map |\n|---|---|\n";
    for (const auto& a : design.algorithms)
      md << "| " << a << " | ![" << a << "](" << mapPath(*e, a) << ") |\n";
    for (const auto& s : runs.sensors)
      md << "| " << s << " (LS) | ![" << s << "](" << mapPath(*e, "ls_" + s) << ") |\n";
    for (const auto& a : design.algorithms) {
      const std::string rel = plotPath(*e, a);
      if (svgs.count(rel)) md << "\n![" << a << " weights](" << rel << ")\n";
    }
    md << "\n";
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
  md << ". Map measures against the truth map; Friedman tests and multiple comparisons at "
        "α = "
     << num(design.comparison_alpha) << ".\n\n## Verdict\n\n"
     << a.verdict << "\n\n";
  designSection(md, runs);
  comparisonsSection(md, design, runs, a);
  signTestSection(md, design, runs, a);
  checksSection(md, design, a);
  mapsSection(md, design, runs, svgs);
  return md.str();
}

}  // namespace

std::string evaluationMarkdown(const Design& design, const EvaluationRuns& runs,
                               const Analysis& analysis) {
  return markdown(design, runs, analysis, weightPlots(design, runs));
}

void writeEvaluationReport(const Design& design, const EvaluationRuns& runs,
                           const Analysis& analysis, const fs::path& out) {
  const std::map<std::string, std::string> pngs = mapPictures(design, runs);
  for (const auto& [rel, bytes] : pngs) writeFileAtomic(out / rel, bytes);
  const std::map<std::string, std::string> svgs = weightPlots(design, runs);
  for (const auto& [rel, svg] : svgs) writeFileAtomic(out / rel, svg);
  const std::string md = markdown(design, runs, analysis, svgs);
  writeFileAtomic(out / "report.md", md);
  writeFileAtomic(out / "report.html", markdownToHtml(md, design.name, svgs, pngs));
}

}  // namespace gridfuse::report
