#include "gridfuse/report/session_report.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <functional>
#include <latch>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/report/figure.hpp"
#include "gridfuse/session/outputs.hpp"
#include "gridfuse/session/task_pool.hpp"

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

namespace {

// The pictures of a finished run: `global/<fusion>.png` (and the fraction layers') and
// `ls/<sensor>.png` when `png` is among the session's formats, and `truth.png` with an evaluation
// world, all in one frame around every map (`MapFrame::around`, a scan of each): `frame`, run
// once, and the `jobs`, a picture each, which wait until it has run (so they may be tasks of its
// batch, handed out after it).
class SessionPictures {
 public:
  SessionPictures(const Session& session, const fs::path& out)
      : session_(session),
        out_(out),
        png_(hasFormat(session.config(), "png")),
        truth_(evaluationTruth(session.config())) {}

  void frame() {
    // However it ends, the pictures may go on (without a frame they draw nothing).
    struct Framed {
      std::latch& latch;
      ~Framed() { latch.count_down(); }
    } framed{framed_};
    if (!png_ && !truth_) return;
    std::vector<const Grid*> maps, known;
    for (const std::string& f : session_.fusionNames()) maps.push_back(&session_.fusedGlobal(f));
    for (const std::string& s : session_.sensorNames()) maps.push_back(&session_.sensorGlobal(s));
    if (truth_) known.push_back(&*truth_);
    if (maps.empty() && known.empty()) return;
    frame_ = MapFrame::around(maps, known, session_.path());
  }

  [[nodiscard]] std::vector<std::function<void()>> jobs() const {
    std::vector<std::function<void()>> jobs;
    if (png_) {
      for (const std::string& f : session_.fusionNames()) {
        jobs.emplace_back([this, f] {
          draw(session_.fusedGlobal(f), fs::path("global") / (f + ".png"), "fusion " + f);
        });
        for (const Layer& l : session_.fusedLayers(f)) {
          if (l.kind != Layer::Kind::kFraction) continue;
          jobs.emplace_back([this, f, layer = &l] {
            if (!framed()) return;
            writeFileAtomic(
                out_ / "global" / (f + "." + layer->name + ".png"),
                drawFractionMap(layer->grid, *frame_,
                                {"fusion " + f + ": " + layer->name, {}, session_.path()},
                                layer->name));
          });
        }
      }
      for (const std::string& s : session_.sensorNames()) {
        jobs.emplace_back([this, s] {
          draw(session_.sensorGlobal(s), fs::path("ls") / (s + ".png"), "logical sensor " + s);
        });
      }
    }
    // The truth map goes with summary.md whatever the formats.
    if (truth_) {
      jobs.emplace_back([this] { draw(*truth_, "truth.png", "truth map", Background::kKnown); });
    }
    return jobs;
  }

 private:
  // Whether there is a frame, once `frame` has run.
  [[nodiscard]] bool framed() const {
    framed_.wait();
    return frame_.has_value();
  }

  void draw(const Grid& grid, const fs::path& file, const std::string& title,
            Background background = Background::kEvidence) const {
    if (!framed()) return;
    writeFileAtomic(out_ / file, drawCountMap(grid, *frame_, {title, background, session_.path()}));
  }

  const Session& session_;
  const fs::path& out_;
  bool png_;
  std::optional<Grid> truth_;
  std::optional<MapFrame> frame_;
  mutable std::latch framed_{1};
};

}  // namespace

void writeSessionOutputs(const Session& session, RunResult& result, const fs::path& out,
                         int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  // One batch of long jobs (a file each; a thread that waits sleeps at once): the pictures'
  // frame first, whose scan of every map takes a thread while the others encode the data files,
  // then the pictures, which wait for the frame (handed out after it, so they never hold up the
  // thread that computes it).
  TaskPool pool(threads, std::chrono::microseconds(0));
  SessionPictures pictures(session, out);
  std::vector<std::function<void()>> jobs{[&] { pictures.frame(); }};
  for (std::function<void()>& j : sessionDataJobs(session, out)) jobs.push_back(std::move(j));
  for (std::function<void()>& j : pictures.jobs()) jobs.push_back(std::move(j));
  pool.run(jobs);
  writeFileAtomic(out / "summary.md", sessionSummary(session, result));
  result.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeManifest(session, result, out);
}

}  // namespace gridfuse::report
