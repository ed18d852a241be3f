#include "gridfuse/session/outputs.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/grid_csv.hpp"
#include "gridfuse/io/map_server.hpp"

namespace gridfuse {

namespace fs = std::filesystem;

namespace {

std::string fmtNumber(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool hasFormat(const SessionConfig& c, const char* format) {
  return std::find(c.formats.begin(), c.formats.end(), format) != c.formats.end();
}

}  // namespace

std::string measuresCsv(const std::vector<MeasureRow>& rows,
                        const std::vector<std::string>& sensors) {
  std::vector<std::string> extra;
  for (const auto& r : rows) {
    for (const auto& [name, v] : r.report.values) {
      if (std::find(extra.begin(), extra.end(), name) == extra.end()) extra.push_back(name);
    }
  }
  std::string out = "cycle,sensor,TT,FF,TF,FT,UM,type2,weight";
  for (const auto& e : extra) out += "," + e;
  out += "\n";
  for (const auto& r : rows) {
    out += std::to_string(r.cycle) + "," + sensors[static_cast<std::size_t>(r.sensor)] + "," +
           fmtNumber(r.type1.tt) + "," + fmtNumber(r.type1.ff) + "," + fmtNumber(r.type1.tf) + "," +
           fmtNumber(r.type1.ft) + "," + fmtNumber(r.type1.um()) + "," + fmtNumber(r.type2) + "," +
           fmtNumber(r.report.weight);
    for (const auto& e : extra) {
      out += ",";
      for (const auto& [name, v] : r.report.values) {
        if (name == e) {
          out += fmtNumber(v);
          break;
        }
      }
    }
    out += "\n";
  }
  return out;
}

namespace {

// A decision map's map_server pair (trinary) and CSV, as `base`.{pgm,yaml,csv}.
void writeMap(const Grid& g, const fs::path& base, bool csv, bool pgm) {
  if (csv) writeGridCsvFile(base.string() + ".csv", g);
  if (pgm) {
    writeFileAtomic(base.string() + ".pgm", encodeMapPgm(g));
    writeFileAtomic(base.string() + ".yaml",
                    mapServerYaml(g.geometry(), base.filename().string() + ".pgm"));
  }
}

}  // namespace

WeightGrid layerProbability(const Layer& layer) {
  if (layer.kind != Layer::Kind::kLogOdds) return layer.grid;
  WeightGrid p(layer.grid.geometry());
  p.data() = 1.0f / (1.0f + (-layer.grid.data()).exp());
  return p;
}

std::string layerFileName(const Layer& layer) {
  return layer.kind == Layer::Kind::kLogOdds ? "probability" : layer.name;
}

std::vector<std::function<void()>> sessionDataJobs(const Session& session, const fs::path& out) {
  const SessionConfig& c = session.config();
  const bool csv = hasFormat(c, "csv"), pgm = hasFormat(c, "pgm");
  // Every file is a job of its own; they write different files from maps no one changes now. The
  // jobs outlive this call: they hold the session and the folder by address.
  const Session* const ses = &session;
  const fs::path* const dir = &out;
  std::vector<std::function<void()>> jobs;
  for (const std::string& f : session.fusionNames()) {
    jobs.emplace_back([=] { writeMap(ses->fusedGlobal(f), *dir / "global" / f, csv, pgm); });
    // Probability layers as CSV and map_server `scale` pairs; fractions (conflict) as CSV (their
    // pictures are drawn by the report); internal state is not written.
    for (const Layer& l : session.fusedLayers(f)) {
      if (l.kind == Layer::Kind::kState) continue;
      jobs.emplace_back([=, layer = &l] {
        const std::string name = f + "." + layerFileName(*layer);
        const fs::path base = *dir / "global" / name;
        // Only a log-odds layer is turned into probabilities; the others are written as they are.
        std::optional<WeightGrid> probability;
        const WeightGrid& values = layer->kind == Layer::Kind::kLogOdds
                                       ? probability.emplace(layerProbability(*layer))
                                       : layer->grid;
        if (csv) writeWeightCsvFile(base.string() + ".csv", values);
        if (pgm && layer->kind != Layer::Kind::kFraction) {
          writeFileAtomic(base.string() + ".pgm", encodeProbabilityPgm(values));
          writeFileAtomic(base.string() + ".yaml",
                          mapServerYaml(values.geometry(), name + ".pgm", MapMode::kScale));
        }
      });
    }
    jobs.emplace_back([=] {
      writeFileAtomic(*dir / "measures" / (f + ".csv"),
                      measuresCsv(ses->measures(f), ses->sensorNames()));
    });
  }
  for (const std::string& s : session.sensorNames())
    jobs.emplace_back([=] { writeMap(ses->sensorGlobal(s), *dir / "ls" / s, csv, pgm); });
  if (const auto truth = evaluationTruth(c)) {
    jobs.emplace_back([dir, t = *truth] { writeGridCsvFile(*dir / "truth.csv", t); });
  }
  return jobs;
}

void writeSessionData(const Session& session, const fs::path& out, TaskPool* pool) {
  TaskPool one(1);
  (pool != nullptr ? *pool : one).run(sessionDataJobs(session, out));
}

void writeManifest(const Session& session, const RunResult& result, const fs::path& out) {
  writeFileAtomic(out / "manifest.json", session.manifest(result));
}

std::function<void(const CycleView&)> cycleWriter(fs::path out,
                                                  std::vector<std::string> sensor_names) {
  return [out = std::move(out), names = std::move(sensor_names)](const CycleView& v) {
    char dir[16];
    std::snprintf(dir, sizeof dir, "%04d", v.cycle);
    const fs::path d = out / "cycles" / dir;
    for (const auto& [name, grid] : v.fused)
      writeGridCsvFile(d / ("fused_" + name + ".csv"), *grid);
    for (std::size_t k = 0; k < v.inputs.size(); ++k)
      writeGridCsvFile(d / ("ls_" + names[k] + ".csv"), v.inputs[k]);
  };
}

}  // namespace gridfuse
