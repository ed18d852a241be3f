// results.sqlite: an evaluation's scores with its factors, queryable across designs.

#include "gridfuse/eval/results_db.hpp"

#include <sqlite3.h>
#include <unistd.h>
#include <cmath>

#include <algorithm>
#include <memory>
#include <set>
#include <string>

#include "gridfuse/error.hpp"
#include "gridfuse/version.hpp"

namespace gridfuse {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE designs (id INTEGER PRIMARY KEY, name TEXT NOT NULL, file TEXT, gridfuse_version TEXT,
  repetitions INTEGER, seed INTEGER, measures TEXT);
CREATE TABLE algorithms (id INTEGER PRIMARY KEY, design_id INTEGER NOT NULL REFERENCES designs(id),
  name TEXT NOT NULL, plugin TEXT, params TEXT);
CREATE TABLE sessions (id INTEGER PRIMARY KEY, design_id INTEGER NOT NULL REFERENCES designs(id),
  experiment TEXT NOT NULL, repetition INTEGER NOT NULL, seed INTEGER, cycles INTEGER,
  environment TEXT);
CREATE TABLE results (session_id INTEGER NOT NULL REFERENCES sessions(id),
  algorithm_id INTEGER NOT NULL REFERENCES algorithms(id), measure TEXT NOT NULL, value REAL);
CREATE INDEX results_by_session ON results(session_id);
)sql";

// The view over whatever factor columns `sessions` has.
std::string flatView(const std::vector<std::string>& factors) {
  std::string cols;
  for (const auto& f : factors) cols += ", s.\"" + f + "\"";
  return "DROP VIEW IF EXISTS results_flat; CREATE VIEW results_flat AS SELECT d.name AS design, "
         "s.experiment, s.repetition, s.seed, a.name AS algorithm, r.measure, r.value, s.cycles, "
         "s.environment" +
         cols +
         " FROM results r JOIN sessions s ON s.id = r.session_id JOIN algorithms a ON a.id = "
         "r.algorithm_id JOIN designs d ON d.id = s.design_id;";
}

class Db {
 public:
  explicit Db(const fs::path& file) : file_(file) {
    if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) fail("cannot open");
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql) {
    char* msg = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
      const std::string m = msg != nullptr ? msg : "unknown error";
      sqlite3_free(msg);
      throw Error(file_.string() + ": " + m);
    }
  }

  // A prepared statement; bind 1-based, step, reset.
  class Statement {
   public:
    Statement(Db& db, const std::string& sql) : db_(db) {
      if (sqlite3_prepare_v2(db.db_, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) db.fail(sql);
    }
    ~Statement() { sqlite3_finalize(s_); }
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    Statement& bind(int i, const std::string& v) {
      sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
      return *this;
    }
    Statement& bind(int i, double v) {
      sqlite3_bind_double(s_, i, v);
      return *this;
    }
    Statement& bind(int i, std::int64_t v) {
      sqlite3_bind_int64(s_, i, v);
      return *this;
    }
    /// Runs the statement: true while it yields rows.
    bool step() {
      const int rc = sqlite3_step(s_);
      if (rc == SQLITE_ROW) return true;
      if (rc != SQLITE_DONE) db_.fail("statement failed");
      return false;
    }
    void run() {
      step();
      sqlite3_reset(s_);
    }
    [[nodiscard]] std::string text(int col) const {
      const auto* t = sqlite3_column_text(s_, col);
      return t != nullptr ? reinterpret_cast<const char*>(t) : "";
    }
    [[nodiscard]] std::int64_t integer(int col) const { return sqlite3_column_int64(s_, col); }

   private:
    Db& db_;
    sqlite3_stmt* s_ = nullptr;
  };

  [[nodiscard]] std::int64_t lastId() const { return sqlite3_last_insert_rowid(db_); }
  [[nodiscard]] std::vector<std::string> columns(const std::string& schema,
                                                 const std::string& table) {
    std::vector<std::string> out;
    Statement s(*this, "PRAGMA " + schema + ".table_info(" + table + ")");
    while (s.step()) out.push_back(s.text(1));
    return out;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file_.string() + ": " + what + ": " + sqlite3_errmsg(db_));
  }

 private:
  fs::path file_;
  sqlite3* db_ = nullptr;
};

std::string quoteIdent(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A temporary file beside `target` that becomes `target` on commit().
class StagedFile {
 public:
  explicit StagedFile(fs::path target) : target_(std::move(target)), temp_(target_) {
    temp_.replace_filename(std::string(".").append(target_.filename().string()).append(".tmp-"));
    temp_ += std::to_string(::getpid());
    if (!target_.parent_path().empty()) fs::create_directories(target_.parent_path());
    fs::remove(temp_);
  }
  ~StagedFile() {
    std::error_code ec;
    if (!done_) fs::remove(temp_, ec);
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  [[nodiscard]] const fs::path& path() const { return temp_; }
  void commit() {
    fs::rename(temp_, target_);
    done_ = true;
  }

 private:
  fs::path target_, temp_;
  bool done_ = false;
};

}  // namespace

void writeResultsDatabase(const Design& design, const EvaluationRuns& runs, const fs::path& file) {
  StagedFile staged(file);
  {
    Db db(staged.path());
    db.exec(kSchema);
    std::vector<std::string> factors;
    for (const auto& s : runs.sensors) {
      factors.push_back("sensor_" + s);
      db.exec("ALTER TABLE sessions ADD COLUMN " + quoteIdent(factors.back()) + " TEXT;");
    }
    db.exec(flatView(factors));
    db.exec("BEGIN;");
    std::string measures;
    for (const auto& m : design.measures) measures += (measures.empty() ? "" : ",") + m;
    Db::Statement(db,
                  "INSERT INTO designs (id, name, file, gridfuse_version, repetitions, seed, "
                  "measures) VALUES (1, ?, ?, ?, ?, ?, ?)")
        .bind(1, design.name)
        .bind(2, design.file.string())
        .bind(3, std::string(version()))
        .bind(4, std::int64_t{runs.repetitions})
        .bind(5, static_cast<std::int64_t>(design.seed))
        .bind(6, measures)
        .run();
    Db::Statement alg(db,
                      "INSERT INTO algorithms (id, design_id, name, plugin, params) VALUES (?, 1, "
                      "?, ?, ?)");
    for (std::size_t a = 0; a < design.algorithms.size(); ++a) {
      std::string plugin, params;
      for (const auto& f : design.base.fusion) {
        if (f.name != design.algorithms[a]) continue;
        plugin = f.plugin;
        if (f.params.defined()) params = YAML::Dump(f.params.yaml());
      }
      alg.bind(1, static_cast<std::int64_t>(a + 1))
          .bind(2, design.algorithms[a])
          .bind(3, plugin)
          .bind(4, params)
          .run();
    }
    std::string cols = "id, design_id, experiment, repetition, seed, cycles, environment";
    std::string marks = "?, 1, ?, ?, ?, ?, ?";
    for (const auto& f : factors) {
      cols += ", " + quoteIdent(f);
      marks += ", ?";
    }
    Db::Statement ses(db, "INSERT INTO sessions (" + cols + ") VALUES (" + marks + ")");
    Db::Statement res(db,
                      "INSERT INTO results (session_id, algorithm_id, measure, value) VALUES (?, "
                      "?, ?, ?)");
    std::int64_t id = 0;
    for (std::size_t e = 0; e < runs.experiments.size(); ++e) {
      const Experiment& ex = *runs.experiments[e];
      for (int r = 0; r < runs.repetitions; ++r) {
        const RunOutcome& o = runs.at(e, r);
        ses.bind(1, ++id)
            .bind(2, ex.name)
            .bind(3, std::int64_t{r})
            .bind(4, static_cast<std::int64_t>(design.seed + static_cast<std::uint64_t>(r)))
            .bind(5, std::int64_t{o.cycles})
            .bind(6, ex.environment);
        for (std::size_t s = 0; s < runs.sensors.size(); ++s) {
          ses.bind(static_cast<int>(7 + s), conditionText(ex, runs.sensors[s]));
        }
        ses.run();
        for (std::size_t a = 0; a < design.algorithms.size(); ++a) {
          const MapQuality& q = o.quality[a];
          std::vector<std::string_view> names(kLabMeasures.begin(), kLabMeasures.end());
          if (design.heldout)
            names.insert(names.end(), kHeldOutMeasures.begin(), kHeldOutMeasures.end());
          for (const std::string_view m : names) {
            const double v = *measureField(q, m);
            if (std::isnan(v)) continue;  // a held-out measure the map does not define
            res.bind(1, id)
                .bind(2, static_cast<std::int64_t>(a + 1))
                .bind(3, std::string(m))
                .bind(4, v)
                .run();
          }
        }
      }
    }
    db.exec("COMMIT;");
  }
  staged.commit();
}

int mergeResultsDatabases(const std::vector<fs::path>& sources, const fs::path& target) {
  StagedFile staged(target);
  int designs = 0;
  {
    Db db(staged.path());
    db.exec(kSchema);
    std::set<std::string> factors;
    const std::set<std::string> fixed{"id",   "design_id", "experiment", "repetition",
                                      "seed", "cycles",    "environment"};
    for (const fs::path& src : sources) {
      if (!fs::is_regular_file(src)) throw Error(src.string() + ": no such results database");
      std::string quoted;
      for (const char c : src.string()) quoted += c == '\'' ? std::string("''") : std::string(1, c);
      std::vector<std::string> src_cols;
      try {
        db.exec("ATTACH DATABASE '" + quoted + "' AS src;");
        src_cols = db.columns("src", "sessions");
        if (src_cols.empty() || db.columns("src", "results").empty()) throw Error("");
      } catch (const Error&) {
        throw Error(src.string() + ": not a GridFuse results database (no sessions/results)");
      }
      std::string cols;
      for (const auto& c : src_cols) {
        if (fixed.count(c) == 0 && factors.insert(c).second) {
          db.exec("ALTER TABLE sessions ADD COLUMN " + quoteIdent(c) + " TEXT;");
        }
        if (c != "id" && c != "design_id") cols += ", " + quoteIdent(c);
      }
      db.exec("BEGIN;");
      // Offsets keep every id unique: new id = old id + the largest id so far.
      db.exec(
          "CREATE TEMP TABLE off AS SELECT (SELECT IFNULL(MAX(id), 0) FROM designs) AS d, (SELECT "
          "IFNULL(MAX(id), 0) FROM algorithms) AS a, (SELECT IFNULL(MAX(id), 0) FROM sessions) AS "
          "s;");
      db.exec(
          "INSERT INTO designs SELECT id + (SELECT d FROM off), name, file, gridfuse_version, "
          "repetitions, seed, measures FROM src.designs;"
          "INSERT INTO algorithms SELECT id + (SELECT a FROM off), design_id + (SELECT d FROM "
          "off), name, plugin, params FROM src.algorithms;"
          "INSERT INTO sessions (id, design_id" +
          cols + ") SELECT id + (SELECT s FROM off), design_id + (SELECT d FROM off)" + cols +
          " FROM src.sessions;"
          "INSERT INTO results SELECT session_id + (SELECT s FROM off), algorithm_id + (SELECT a "
          "FROM off), measure, value FROM src.results;");
      {
        Db::Statement n(db, "SELECT COUNT(*) FROM src.designs");
        n.step();
        designs += static_cast<int>(n.integer(0));
      }
      db.exec("DROP TABLE off; COMMIT;");
      db.exec("DETACH DATABASE src;");
    }
    db.exec(flatView({factors.begin(), factors.end()}));
  }
  staged.commit();
  return designs;
}

}  // namespace gridfuse
