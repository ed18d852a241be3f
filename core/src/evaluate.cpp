#include "gridfuse/eval/evaluate.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <thread>

#include "gridfuse/error.hpp"
#include "gridfuse/eval/stats.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/io/image_io.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/world/world.hpp"

namespace gridfuse {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

struct RunOutcome {
  std::vector<MapQuality> quality;                // per design algorithm
  std::vector<std::vector<std::uint8_t>> ls_bin;  // per logical sensor: binarised evaluation window
  // Kept for the first repetition only (pictures and plots).
  std::vector<Grid> fused, sensors;
  std::vector<std::vector<MeasureRow>> rows;
  int cycles = 0;
};

double pick(const MapQuality& q, const std::string& m) {
  return m == "OO" ? q.oo : m == "EE" ? q.ee : m == "OE" ? q.oe : q.eo;
}

std::string num(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string faultsYaml(const Experiment& e) {
  std::string y = "[";
  for (std::size_t i = 0; i < e.sensors.size(); ++i) {
    const auto& c = e.sensors[i];
    y += (i ? ", " : "") + std::string("{sensor: ") + c.sensor + ", mode: " + c.mode;
    if (c.mode == "shift") y += ", dx_cm: " + num(c.dx_cm, 17) + ", dy_cm: " + num(c.dy_cm, 17);
    y += "}";
  }
  return y + "]";
}

std::string conditionText(const Experiment& e, const std::string& sensor) {
  for (const auto& c : e.sensors) {
    if (c.sensor != sensor) continue;
    if (c.mode == "shift") return "shift " + num(c.dx_cm) + ", " + num(c.dy_cm);
    return c.mode;
  }
  return "regular";
}

std::string base64(const std::string& in) {
  static constexpr char kT[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (static_cast<std::uint8_t>(in[i]) << 16) |
                            (static_cast<std::uint8_t>(in[i + 1]) << 8) |
                            static_cast<std::uint8_t>(in[i + 2]);
    out += {kT[v >> 18], kT[(v >> 12) & 63], kT[(v >> 6) & 63], kT[v & 63]};
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = static_cast<std::uint8_t>(in[i]) << 16;
    out += {kT[v >> 18], kT[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const std::uint32_t v =
        (static_cast<std::uint8_t>(in[i]) << 16) | (static_cast<std::uint8_t>(in[i + 1]) << 8);
    out += {kT[v >> 18], kT[(v >> 12) & 63], kT[(v >> 6) & 63], '='};
  }
  return out;
}

// Line plot of one value per sensor over cycles, as a self-contained SVG.
std::string svgPlot(const std::string& title, const std::vector<std::string>& sensors,
                    const std::vector<std::vector<std::pair<int, double>>>& series) {
  const int w = 560, h = 220, l = 40, r = 110, t = 24, b = 28;
  double ymin = 0, ymax = 1;
  int xmax = 1;
  for (const auto& s : series)
    for (const auto& [x, y] : s) {
      ymin = std::min(ymin, y), ymax = std::max(ymax, y), xmax = std::max(xmax, x);
    }
  auto X = [&](double x) { return l + (w - l - r) * x / xmax; };
  auto Y = [&](double y) { return t + (h - t - b) * (1 - (y - ymin) / (ymax - ymin)); };
  static const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                   "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"11\">"
    << "<text x=\"" << l << "\" y=\"14\">" << title << "</text>"
    << "<line x1=\"" << l << "\" y1=\"" << Y(ymin) << "\" x2=\"" << w - r << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<text x=\"4\" y=\"" << Y(ymax) + 4 << "\">" << num(ymax, 3) << "</text><text x=\"4\" y=\""
    << Y(ymin) << "\">" << num(ymin, 3) << "</text><text x=\"" << w - r - 30 << "\" y=\"" << h - 8
    << "\">cycle " << xmax << "</text>";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* c = kColours[k % 8];
    s << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" points=\"";
    for (const auto& [x, y] : series[k]) s << X(x) << "," << Y(y) << " ";
    s << "\"/><text x=\"" << w - r + 8 << "\" y=\"" << t + 14 * k + 8 << "\" fill=\"" << c << "\">"
      << sensors[k] << "</text>";
  }
  s << "</svg>";
  return s.str();
}

}  // namespace

EvaluateResult evaluate(const Design& design, const EvaluateOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<const Experiment*> exps;
  for (const Experiment& e : design.experiments) {
    if (options.experiments.empty() ||
        std::find(options.experiments.begin(), options.experiments.end(), e.name) !=
            options.experiments.end()) {
      exps.push_back(&e);
    }
  }
  for (const std::string& n : options.experiments) {
    if (std::none_of(design.experiments.begin(), design.experiments.end(),
                     [&](const Experiment& e) { return e.name == n; })) {
      throw ConfigError("--experiments: the design has no experiment '" + n + "'");
    }
  }
  const int R = options.repetitions > 0 ? options.repetitions : design.repetitions;
  if (R < 2) throw ConfigError("--repetitions: at least 2 repetitions are needed");
  const std::size_t E = exps.size(), K = design.algorithms.size();
  const std::vector<std::string>& algs = design.algorithms;
  std::vector<std::string> ls_names;
  for (const auto& ls : design.base.logical_sensors) ls_names.push_back(ls.name);
  const Grid truth = truthMap(loadWorld(design.base.evaluation_world));

  // The fusion list of every run: the design's algorithms, in design order.
  YAML::Node fusion_list(YAML::NodeType::Sequence);
  for (const std::string& a : algs) {
    for (const InstanceConfig& f : design.base.fusion) {
      if (f.name == a) fusion_list.push_back(f.node.yaml());
    }
  }
  const std::string fusion_yaml = YAML::Dump(fusion_list);

  std::vector<RunOutcome> runs(E * static_cast<std::size_t>(R));
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : static_cast<int>(hw),
                                             static_cast<int>(runs.size())));
  const bool show = options.progress && ::isatty(STDERR_FILENO);
  auto worker = [&] {
    try {
      SearchPath sp;
      sp.cli = options.plugin_paths;
      sp.session = design.base.plugin_paths;
      PluginRegistry registry(sp.resolve());
      while (true) {
        const std::size_t job = next++;
        if (job >= runs.size()) break;
        {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error) break;
        }
        const Experiment& e = *exps[job / static_cast<std::size_t>(R)];
        const int r = static_cast<int>(job % static_cast<std::size_t>(R));
        ConfigNode root = ConfigNode::loadFile(design.base_session);
        root.override("session.seed", std::to_string(design.seed + static_cast<std::uint64_t>(r)));
        root.override("faults", faultsYaml(e));
        root.override("fusion", fusion_yaml);
        for (const auto& [k, v] : e.sets) root.override(k, v);
        Session session(parseSession(root), registry);
        const RunResult rr = session.run({});
        RunOutcome& out = runs[job];
        out.cycles = rr.cycles;
        for (const std::string& a : algs)
          out.quality.push_back(mapQuality(session.fusedGlobal(a).data(), truth.data()));
        for (const std::string& s : ls_names) {
          const Grid& g = session.sensorGlobal(s);
          std::vector<std::uint8_t> bin(static_cast<std::size_t>(truth.rows() * truth.cols()));
          for (int i = 0; i < truth.rows(); ++i)
            for (int j = 0; j < truth.cols(); ++j)
              bin[static_cast<std::size_t>(i * truth.cols() + j)] =
                  (i < g.rows() && j < g.cols() && g(i, j) > 0);
          out.ls_bin.push_back(std::move(bin));
          if (r == 0) out.sensors.push_back(g);
        }
        if (r == 0) {
          for (const std::string& a : algs) {
            out.fused.push_back(session.fusedGlobal(a));
            out.rows.push_back(session.measures(a));
          }
        }
        const std::size_t d = ++done;
        if (show) {
          const double el = std::chrono::duration<double>(Clock::now() - t0).count();
          const double rate = static_cast<double>(d) / std::max(el, 1e-9);
          std::fprintf(stderr, "\r%zu/%zu sessions  %.1f/s  ETA %.0f s   ", d, runs.size(), rate,
                       static_cast<double>(runs.size() - d) / std::max(rate, 1e-9));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (show) std::fprintf(stderr, "\n");
  if (error) std::rethrow_exception(error);
  auto run = [&](std::size_t e, int r) -> const RunOutcome& {
    return runs[e * static_cast<std::size_t>(R) + static_cast<std::size_t>(r)];
  };

  // --- measures.csv ---
  std::string csv = "experiment,repetition,algorithm,OO,EE,OE,EO\n";
  for (std::size_t e = 0; e < E; ++e)
    for (int r = 0; r < R; ++r)
      for (std::size_t a = 0; a < K; ++a) {
        const MapQuality& q = run(e, r).quality[a];
        csv += exps[e]->name + "," + std::to_string(r) + "," + algs[a] + "," + num(q.oo, 17) + "," +
               num(q.ee, 17) + "," + num(q.oe, 17) + "," + num(q.eo, 17) + "\n";
      }

  // --- SPEC 9.4: Friedman, multiple comparisons, subgroups per experiment and measure ---
  const CriticalValue crit = criticalValue(static_cast<int>(K), R, design.alpha);
  Json tests = Json::array();
  std::vector<int> top_count(K, 0);
  std::vector<double> total_rank(K, 0.0);
  struct Cell {
    FriedmanResult f;
    std::vector<std::string> letters;
  };
  std::map<std::pair<std::size_t, std::string>, Cell> cells;
  for (std::size_t e = 0; e < E; ++e) {
    for (const std::string& m : design.measures) {
      std::vector<std::vector<double>> scores(static_cast<std::size_t>(R), std::vector<double>(K));
      for (int r = 0; r < R; ++r)
        for (std::size_t a = 0; a < K; ++a)
          scores[static_cast<std::size_t>(r)][a] = pick(run(e, r).quality[a], m);
      Cell c{friedman(scores, lowerIsBetter(m)), {}};
      c.letters = subgroupLetters(c.f.rank_sums, crit.value);
      Json j{{"experiment", exps[e]->name},
             {"measure", m},
             {"statistic", c.f.statistic},
             {"p_value", c.f.p_value}};
      Json per = Json::object();
      for (std::size_t a = 0; a < K; ++a) {
        per[algs[a]] = {{"rank_sum", c.f.rank_sums[a]}, {"subgroups", c.letters[a]}};
        if (c.letters[a].find('A') != std::string::npos) ++top_count[a];
        total_rank[a] += c.f.rank_sums[a];
      }
      j["algorithms"] = per;
      tests.push_back(j);
      cells[{e, m}] = std::move(c);
    }
  }
  // The two best: most often in the top subgroup (ties: larger total rank sum).
  std::vector<std::size_t> order(K);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return top_count[a] != top_count[b] ? top_count[a] > top_count[b]
                                        : total_rank[a] > total_rank[b];
  });
  const std::size_t b1 = order[0], b2 = order[1];
  long wins = 0, losses = 0, ties = 0;
  for (std::size_t e = 0; e < E; ++e)
    for (const std::string& m : design.measures)
      for (int r = 0; r < R; ++r) {
        const double x = pick(run(e, r).quality[b1], m), y = pick(run(e, r).quality[b2], m);
        if (x == y) {
          ++ties;
        } else if ((x > y) != lowerIsBetter(m)) {
          ++wins;
        } else {
          ++losses;
        }
      }
  const double sign_p = signTestP(wins, losses);

  // --- SPEC 9.2: experiments differ, repetitions agree ---
  auto pairMax = [&](const RunOutcome& a, const RunOutcome& b) {
    long best = 0;
    for (std::size_t s = 0; s < ls_names.size(); ++s) {
      long diff = 0;
      for (std::size_t c = 0; c < a.ls_bin[s].size(); ++c) diff += a.ls_bin[s][c] != b.ls_bin[s][c];
      best = std::max(best, diff);
    }
    return best;
  };
  std::vector<long> between, within;
  for (std::size_t e1 = 0; e1 < E; ++e1) {
    for (std::size_t e2 = e1 + 1; e2 < E; ++e2)
      for (int r1 = 0; r1 < R; ++r1)
        for (int r2 = 0; r2 < R; ++r2) between.push_back(pairMax(run(e1, r1), run(e2, r2)));
    for (int r1 = 0; r1 < R; ++r1)
      for (int r2 = r1 + 1; r2 < R; ++r2) within.push_back(pairMax(run(e1, r1), run(e1, r2)));
  }
  auto minNonZero = [](const std::vector<long>& v) {
    long m = 0;
    for (const long x : v)
      if (x > 0 && (m == 0 || x < m)) m = x;
    return m;
  };
  auto maxOf = [](const std::vector<long>& v) {
    return v.empty() ? 0L : *std::max_element(v.begin(), v.end());
  };
  const bool have_volr = !between.empty() && !within.empty();
  const double v =
      have_volr
          ? volr(static_cast<double>(minNonZero(between)), static_cast<double>(maxOf(between)),
                 static_cast<double>(minNonZero(within)), static_cast<double>(maxOf(within)))
          : 0.0;

  // --- SPEC 9.3: repetitions needed ---
  Json reps = Json::object();
  std::map<std::string, int> reps_needed;
  for (const std::string& m : design.measures) {
    double s_max = 0, mean_max = 0;
    for (std::size_t e = 0; e < E; ++e)
      for (std::size_t a = 0; a < K; ++a) {
        double mean = 0, sq = 0;
        for (int r = 0; r < R; ++r) mean += pick(run(e, r).quality[a], m) / R;
        for (int r = 0; r < R; ++r) sq += std::pow(pick(run(e, r).quality[a], m) - mean, 2);
        s_max = std::max(s_max, std::sqrt(sq / (R - 1)));
        mean_max = std::max(mean_max, mean);
      }
    const int need = repetitionsNeeded(s_max, design.delta * mean_max, design.alpha, design.beta);
    reps_needed[m] = need;
    reps[m] = {{"max_sd", s_max},
               {"delta", design.delta * mean_max},
               {"needed", need},
               {"enough", need >= 0 && need <= R}};
  }

  // --- verdict ---
  std::ostringstream verdict;
  verdict << "Best: " << algs[b1] << " (top subgroup in " << top_count[b1] << " of "
          << E * design.measures.size() << " experiment × measure cases), then " << algs[b2] << " ("
          << top_count[b2] << "). Sign test " << algs[b1] << " vs " << algs[b2] << ": " << wins
          << " wins, " << losses << " losses, " << ties << " ties, two-sided p = " << num(sign_p, 3)
          << (sign_p <= design.alpha ? " (significant at α = " + num(design.alpha) + ")"
                                     : " (not significant at α = " + num(design.alpha) + ")")
          << ".";

  // --- outputs ---
  const fs::path out = options.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  fs::remove(out / "stats.json", ec);
  writeFileAtomic(out / "measures.csv", csv);
  writeFileAtomic(out / "maps" / "truth.png", encodeCountPng(truth, defaultPngScale(truth)));
  std::map<std::string, std::string> pngs;  // relative path → bytes (for the HTML)
  pngs["maps/truth.png"] = encodeCountPng(truth, defaultPngScale(truth));
  for (std::size_t e = 0; e < E; ++e) {
    const RunOutcome& o = run(e, 0);
    for (std::size_t a = 0; a < K; ++a) {
      const std::string rel = "maps/" + exps[e]->name + "/" + algs[a] + ".png";
      pngs[rel] = encodeCountPng(o.fused[a], defaultPngScale(o.fused[a]));
      writeFileAtomic(out / rel, pngs[rel]);
    }
    for (std::size_t s = 0; s < ls_names.size(); ++s) {
      const std::string rel = "maps/" + exps[e]->name + "/ls_" + ls_names[s] + ".png";
      pngs[rel] = encodeCountPng(o.sensors[s], defaultPngScale(o.sensors[s]));
      writeFileAtomic(out / rel, pngs[rel]);
    }
  }
  // Plots of what the adaptive algorithms trusted, per experiment (first repetition).
  std::map<std::string, std::string> svgs;
  for (std::size_t e = 0; e < E; ++e) {
    for (std::size_t a = 0; a < K; ++a) {
      const auto& rows = run(e, 0).rows[a];
      bool has_weight = false;
      std::string value_name;
      for (const auto& row : rows) {
        has_weight = has_weight || !std::isnan(row.report.weight);
        if (value_name.empty() && !row.report.values.empty())
          value_name = row.report.values.front().first;
      }
      if (!has_weight && value_name.empty()) continue;  // not adaptive
      std::vector<std::vector<std::pair<int, double>>> series(ls_names.size());
      for (const auto& row : rows) {
        double y = row.report.weight;
        if (!has_weight) {
          for (const auto& [n, x] : row.report.values)
            if (n == value_name) y = x;
        }
        series[static_cast<std::size_t>(row.sensor)].emplace_back(row.cycle, y);
      }
      const std::string what = has_weight ? "weight" : value_name;
      const std::string rel = "plots/" + exps[e]->name + "_" + algs[a] + ".svg";
      svgs[rel] =
          svgPlot("experiment " + exps[e]->name + ": " + algs[a] + " — " + what + " per sensor",
                  ls_names, series[0].empty() ? series : series);
      writeFileAtomic(out / rel, svgs[rel]);
    }
  }

  // report.md
  std::ostringstream md;
  md << "# Evaluation: " << design.name << "\n\n"
     << "Base session `" << design.base_session.filename().string() << "`, " << E
     << " experiments × " << R << " repetitions (seeds " << design.seed << "…"
     << design.seed + R - 1 << "), algorithms";
  for (const auto& a : algs) md << " " << a;
  md << ". Map measures against the truth map (SPEC 8); Friedman tests and multiple comparisons at "
        "α = "
     << num(design.alpha) << " (SPEC 9.4).\n\n## Verdict\n\n"
     << verdict.str() << "\n\n## Design\n\n| exp |";
  for (const auto& s : ls_names) md << " " << s << " |";
  md << " environment |\n|---|";
  for (std::size_t s = 0; s < ls_names.size(); ++s) md << "---|";
  md << "---|\n";
  for (const Experiment* e : exps) {
    md << "| " << e->name << " |";
    for (const auto& s : ls_names) md << " " << conditionText(*e, s) << " |";
    md << " " << e->environment << " |\n";
  }
  md << "\n## Multiple comparisons\n\nCritical rank-sum difference r = " << num(crit.value) << " ("
     << crit.method << ", achieved α = " << num(crit.achieved_alpha, 3) << ", k = " << K
     << ", n = " << R
     << "). Cells: rank sum and homogeneous subgroups (A = best group); Friedman p-value per "
        "row.\n\n";
  for (const std::string& m : design.measures) {
    md << "### " << m << (lowerIsBetter(m) ? " (lower is better)" : " (higher is better)")
       << "\n\n| exp |";
    for (const auto& a : algs) md << " " << a << " |";
    md << " Friedman χ² | p |\n|---|";
    for (std::size_t a = 0; a < K; ++a) md << "---|";
    md << "---|---|\n";
    for (std::size_t e = 0; e < E; ++e) {
      const Cell& c = cells[{e, m}];
      md << "| " << exps[e]->name << " |";
      for (std::size_t a = 0; a < K; ++a)
        md << " " << num(c.f.rank_sums[a]) << " " << c.letters[a] << " |";
      md << " " << num(c.f.statistic) << " | " << num(c.f.p_value, 3) << " |\n";
    }
    md << "\n";
  }
  md << "## Sign test\n\n| best | second | wins | losses | ties | p (two-sided, exact) "
        "|\n|---|---|---|---|---|---|\n| "
     << algs[b1] << " | " << algs[b2] << " | " << wins << " | " << losses << " | " << ties << " | "
     << num(sign_p, 3) << " |\n\n"
     << "Top-subgroup memberships:";
  for (std::size_t a = 0; a < K; ++a) md << " " << algs[a] << " " << top_count[a] << ";";
  md << "\n\n## Are experiments different and repetitions similar? (SPEC 9.2)\n\n";
  if (have_volr) {
    md << "Per-pair maximum over logical sensors of differing cells: between experiments "
       << minNonZero(between) << "–" << maxOf(between) << " (" << between.size()
       << " pairs), within experiments " << minNonZero(within) << "–" << maxOf(within) << " ("
       << within.size() << " pairs). VOLR = " << num(v, 3)
       << (v < 0 ? " < 0: experiments differ and repetitions agree.\n\n"
                 : " ≥ 0: **warning** — the ranges overlap, experiments are not clearly different "
                   "from repetitions.\n\n");
  } else {
    md << "Needs at least two experiments.\n\n";
  }
  md << "## Repetitions needed (SPEC 9.3, α = " << num(design.alpha) << ", β = " << num(design.beta)
     << ", Δ = " << num(design.delta)
     << " × largest mean)\n\n| measure | largest SD | Δ | R needed | enough? "
        "|\n|---|---|---|---|---|\n";
  for (const std::string& m : design.measures) {
    md << "| " << m << " | " << num(reps[m]["max_sd"].get<double>(), 3) << " | "
       << num(reps[m]["delta"].get<double>(), 3) << " | " << reps_needed[m] << " | "
       << (reps[m]["enough"].get<bool>() ? "yes" : "no") << " |\n";
  }
  md << "\n## Maps (first repetition)\n\nTruth: ![truth](maps/truth.png)\n\n";
  for (const Experiment* e : exps) {
    md << "### Experiment " << e->name << "\n\n| algorithm | global map |\n|---|---|\n";
    for (const auto& a : algs)
      md << "| " << a << " | ![" << a << "](maps/" << e->name << "/" << a << ".png) |\n";
    for (const auto& s : ls_names)
      md << "| " << s << " (LS) | ![" << s << "](maps/" << e->name << "/ls_" << s << ".png) |\n";
    for (const auto& a : algs) {
      const std::string rel = "plots/" + e->name + "_" + a + ".svg";
      if (svgs.count(rel)) md << "\n![" << a << " weights](" << rel << ")\n";
    }
    md << "\n";
  }
  const std::string report = md.str();
  writeFileAtomic(out / "report.md", report);

  // report.html: the same content, self-contained (images inline).
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << design.name
       << "</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em "
          "auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:2px "
          "6px}img{image-rendering:pixelated}</style></head><body>\n";
  std::istringstream lines(report);
  std::string line;
  bool in_table = false;
  auto inline_md = [&](std::string s) {
    // Images → inline data / SVG; **bold** → <b>; `code` → <code>.
    std::string o;
    for (std::size_t i = 0; i < s.size();) {
      if (s.compare(i, 2, "![") == 0) {
        const auto close = s.find("](", i), end = s.find(')', close);
        const std::string alt = s.substr(i + 2, close - i - 2),
                          src = s.substr(close + 2, end - close - 2);
        if (svgs.count(src)) {
          o += svgs[src];
        } else if (pngs.count(src)) {
          o += "<img alt=\"" + alt + "\" src=\"data:image/png;base64," + base64(pngs[src]) + "\">";
        }
        i = end + 1;
      } else if (s.compare(i, 2, "**") == 0) {
        const auto end = s.find("**", i + 2);
        o += "<b>" + s.substr(i + 2, end - i - 2) + "</b>";
        i = end + 2;
      } else if (s[i] == '`') {
        const auto end = s.find('`', i + 1);
        o += "<code>" + s.substr(i + 1, end - i - 1) + "</code>";
        i = end + 1;
      } else {
        o += s[i++];
      }
    }
    return o;
  };
  while (std::getline(lines, line)) {
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("| ", 0) == 0) {
      if (!in_table) html << "<table>";
      in_table = true;
      html << "<tr>";
      std::size_t p = 1;
      while (true) {
        const auto q = line.find(" |", p);
        if (q == std::string::npos) break;
        html << "<td>" << inline_md(line.substr(p + 1, q - p - 1)) << "</td>";
        p = q + 2;
      }
      html << "</tr>\n";
      continue;
    }
    if (in_table) html << "</table>\n";
    in_table = false;
    if (line.rfind("### ", 0) == 0) {
      html << "<h3>" << inline_md(line.substr(4)) << "</h3>\n";
    } else if (line.rfind("## ", 0) == 0) {
      html << "<h2>" << inline_md(line.substr(3)) << "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      html << "<h1>" << inline_md(line.substr(2)) << "</h1>\n";
    } else if (!line.empty()) {
      html << "<p>" << inline_md(line) << "</p>\n";
    }
  }
  if (in_table) html << "</table>\n";
  html << "</body></html>\n";
  writeFileAtomic(out / "report.html", html.str());

  Json stats;
  stats["design"] = design.name;
  stats["experiments"] = Json::array();
  for (const Experiment* e : exps) stats["experiments"].push_back(e->name);
  stats["repetitions"] = R;
  stats["algorithms"] = algs;
  stats["measures"] = design.measures;
  stats["critical_value"] = {{"value", crit.value},
                             {"achieved_alpha", crit.achieved_alpha},
                             {"method", crit.method},
                             {"k", K},
                             {"n", R},
                             {"alpha", design.alpha}};
  stats["tests"] = tests;
  stats["top_subgroup_counts"] = Json::object();
  for (std::size_t a = 0; a < K; ++a) stats["top_subgroup_counts"][algs[a]] = top_count[a];
  stats["sign_test"] = {{"best", algs[b1]}, {"second", algs[b2]}, {"wins", wins},
                        {"losses", losses}, {"ties", ties},       {"p_value", sign_p}};
  stats["volr"] = have_volr ? Json{{"between_min", minNonZero(between)},
                                   {"between_max", maxOf(between)},
                                   {"within_min", minNonZero(within)},
                                   {"within_max", maxOf(within)},
                                   {"comparisons_between", between.size() * ls_names.size()},
                                   {"comparisons_within", within.size() * ls_names.size()},
                                   {"volr", v},
                                   {"warning", v >= 0}}
                            : Json(nullptr);
  stats["repetitions_needed"] = reps;
  stats["verdict"] = verdict.str();
  writeFileAtomic(out / "stats.json", stats.dump(2) + "\n");

  EvaluateResult res;
  res.sessions = static_cast<int>(runs.size());
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  res.verdict = verdict.str();
  return res;
}

}  // namespace gridfuse
