#include "gridfuse/report/session_report.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <functional>
#include <sstream>

#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/report/figure.hpp"
#include "gridfuse/session/outputs.hpp"

namespace gridfuse::report {

namespace fs = std::filesystem;

namespace {

bool hasFormat(const SessionConfig& c, const char* format) {
  return std::find(c.formats.begin(), c.formats.end(), format) != c.formats.end();
}

// One decimal: distances in cm to the millimetre.
std::string fixed1(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 1);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string sessionSummary(const Session& session, const RunResult& result) {
  const SessionConfig& c = session.config();
  const std::optional<Grid> truth = evaluationTruth(c);
  std::ostringstream md;
  md << "# Session " << c.name << "\n\n"
     << "- cycles: " << result.cycles << "\n- distance: " << fixed1(result.distance_cm) << " cm\n"
     << "- ended by: " << result.end_reason << "\n- seed: " << c.seed << "\n"
     << "- logical sensors: " << session.sensorNames().size()
     << ", fusion algorithms: " << session.fusionNames().size() << "\n\n";
  auto qualityRow = [&](const std::string& name, const Grid& g, const std::string& link) {
    md << "| " << name << " |";
    if (truth) {
      const MapQuality q = mapQuality(g.data(), truth->data());
      char buf[128];
      std::snprintf(buf, sizeof buf, " %.3f | %.3f | %.3f | %.3f |", q.oo, q.ee, q.oe, q.eo);
      md << buf;
    }
    md << " " << (link.empty() ? "" : "![" + name + "](" + link + ")") << " |\n";
  };
  auto header = [&](const char* what) {
    md << "| " << what << " |" << (truth ? " OO ↑ | EE ↑ | OE ↓ | EO ↓ |" : "") << " map |\n|---|"
       << (truth ? "---|---|---|---|" : "") << "---|\n";
  };
  const std::vector<std::string> fusions = session.fusionNames();
  if (truth && fusions.size() + session.sensorNames().size() > 0) {
    md << "Map quality against the truth map of " << c.evaluation_world.filename().string()
       << " (OO, EE, OE, EO over the first " << truth->rows() << " x " << truth->cols()
       << " cells).\n\n";
  }
  const bool png = hasFormat(c, "png");
  if (!fusions.empty()) {
    header("fusion");
    for (const auto& f : fusions)
      qualityRow(f, session.fusedGlobal(f), png ? "global/" + f + ".png" : "");
    md << "\n";
  }
  header("logical sensor");
  for (const auto& s : session.sensorNames())
    qualityRow(s, session.sensorGlobal(s), png ? "ls/" + s + ".png" : "");
  if (truth) md << "\nTruth map: ![truth](truth.png)\n";
  return md.str();
}

void writeSessionPictures(const Session& session, const fs::path& out, TaskPool* pool) {
  const bool png = hasFormat(session.config(), "png");
  const std::optional<Grid> truth = evaluationTruth(session.config());
  if (!png && !truth) return;
  // One frame for every picture of the run: the maps and the truth lay side by side.
  std::vector<const Grid*> maps, known;
  for (const std::string& f : session.fusionNames()) maps.push_back(&session.fusedGlobal(f));
  for (const std::string& s : session.sensorNames()) maps.push_back(&session.sensorGlobal(s));
  if (truth) known.push_back(&*truth);
  if (maps.empty() && known.empty()) return;
  const std::span<const Pose2D> path = session.path();
  const MapFrame frame = MapFrame::around(maps, known, path);
  // Every picture is a job of its own.
  std::vector<std::function<void()>> jobs;
  if (png) {
    for (const std::string& f : session.fusionNames()) {
      jobs.emplace_back([&, f] {
        writeFileAtomic(out / "global" / (f + ".png"),
                        drawCountMap(session.fusedGlobal(f), frame, {"fusion " + f, {}, path}));
      });
      for (const Layer& l : session.fusedLayers(f)) {
        if (l.kind != Layer::Kind::kFraction) continue;
        jobs.emplace_back([&, f] {
          writeFileAtomic(
              out / "global" / (f + "." + l.name + ".png"),
              drawFractionMap(l.grid, frame, {"fusion " + f + ": " + l.name, {}, path}, l.name));
        });
      }
    }
    for (const std::string& s : session.sensorNames()) {
      jobs.emplace_back([&, s] {
        writeFileAtomic(out / "ls" / (s + ".png"), drawCountMap(session.sensorGlobal(s), frame,
                                                                {"logical sensor " + s, {}, path}));
      });
    }
  }
  // The truth map goes with summary.md whatever the formats.
  if (truth) {
    jobs.emplace_back([&] {
      writeFileAtomic(out / "truth.png",
                      drawCountMap(*truth, frame, {"truth map", Background::kKnown, path}));
    });
  }
  TaskPool one(1);
  (pool != nullptr ? *pool : one).run(jobs);
}

void writeSessionOutputs(const Session& session, RunResult& result, const fs::path& out,
                         int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  // Two batches of long jobs (a file each): a thread that waits sleeps at once.
  TaskPool pool(threads, std::chrono::microseconds(0));
  writeSessionData(session, out, &pool);
  writeSessionPictures(session, out, &pool);
  writeFileAtomic(out / "summary.md", sessionSummary(session, result));
  result.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeManifest(session, result, out);
}

}  // namespace gridfuse::report
