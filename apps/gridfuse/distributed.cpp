// gridfuse evaluate --executor slurm, and the hidden evaluate-task that each array task runs.
//
// Everything lives in <out>/slurm/: plan.json (what was asked: design, overrides, experiments,
// repetitions, plugin folders), submissions/<i>.json (the sessions of each sbatch call), job.sh,
// results/<session>.outcome (one per finished session, written atomically) and logs/. The merge
// decodes every outcome and writes the same files as the local executor, with slurm/ beside them
// (hard links) so that a later --resume finds it.

#include "distributed.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/eval/outcome_file.hpp"
#include "gridfuse/eval/outputs.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/io/output_dir.hpp"
#include "gridfuse/report/evaluation_report.hpp"
#include "gridfuse/version.hpp"

extern char** environ;

namespace gridfuse::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

fs::path work(const fs::path& out) { return out / "slurm"; }
fs::path resultFile(const fs::path& out, std::size_t session) {
  return work(out) / "results" / (std::to_string(session) + ".outcome");
}

Json requestJson(const EvaluationRequest& r) {
  Json paths = Json::array();
  for (const auto& p : r.options.plugin_paths) paths.push_back(fs::absolute(p).string());
  return {{"design", fs::absolute(r.design).string()},
          {"overrides", r.overrides},
          {"experiments", r.options.experiments},
          {"repetitions", r.options.repetitions},
          {"plugin_paths", paths}};
}

EvaluationRequest requestFrom(const Json& j) {
  EvaluationRequest r;
  r.design = j.at("design").get<std::string>();
  r.overrides = j.at("overrides").get<std::vector<std::string>>();
  r.options.experiments = j.at("experiments").get<std::vector<std::string>>();
  r.options.repetitions = j.at("repetitions").get<int>();
  for (const auto& p : j.at("plugin_paths"))
    r.options.plugin_paths.emplace_back(p.get<std::string>());
  return r;
}

Json readJson(const fs::path& file) {
  try {
    return Json::parse(readWholeFile(file, "evaluation plan"));
  } catch (const Json::exception& e) {
    throw DataError(file.string() + ": not a GridFuse evaluation plan (" + e.what() + ")");
  }
}

// The design and its sessions, as planned (the plan refers into the design's experiments).
struct Planned {
  Design design;
  EvaluationRuns plan;
};

std::unique_ptr<Planned> planned(const EvaluationRequest& r) {
  auto p = std::make_unique<Planned>(Planned{loadDesign(r.design, r.overrides), {}});
  p->plan = planDesign(p->design, r.options);
  return p;
}

std::string sessionName(const EvaluationRuns& plan, std::size_t k) {
  const auto R = static_cast<std::size_t>(plan.repetitions);
  return "session " + std::to_string(k) + " (experiment " + plan.experiments[k / R]->name +
         ", repetition " + std::to_string(k % R) + ")";
}

std::vector<std::size_t> missingSessions(const fs::path& out, std::size_t sessions) {
  std::vector<std::size_t> missing;
  std::error_code ec;
  for (std::size_t k = 0; k < sessions; ++k) {
    if (!fs::is_regular_file(resultFile(out, k), ec)) missing.push_back(k);
  }
  return missing;
}

// Words of `text` as a POSIX shell would split them (quotes and backslashes; no expansions).
std::vector<std::string> shellWords(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == quote) {
        quote = 0;
      } else if (c == '\\' && quote == '"' && i + 1 < text.size()) {
        word += text[++i];
      } else {
        word += c;
      }
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == '\\' && i + 1 < text.size()) {
      word += text[++i];
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote != 0) throw ConfigError("--slurm-args: unterminated quote in '" + text + "'");
  if (in_word) words.push_back(word);
  return words;
}

// Runs a program (looked up on PATH) and returns its exit status and standard output; its
// standard error goes to ours.
std::pair<int, std::string> runProgram(const std::vector<std::string>& args) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw Error("cannot create a pipe for " + args[0]);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    throw Error("cannot run " + args[0] + ": " + std::strerror(rc) +
                (rc == ENOENT ? " (is Slurm installed and on PATH?)" : ""));
  }
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

fs::path selfExecutable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the gridfuse executable (/proc/self/exe)");
  return exe;
}

// Submits `sessions` as one job array; returns the job id.
std::string submit(const fs::path& out, const Planned& p, const std::vector<std::size_t>& sessions,
                   const SlurmOptions& slurm) {
  const fs::path dir = work(out);
  int index = 0;
  while (fs::exists(dir / "submissions" / (std::to_string(index) + ".json"))) ++index;
  const std::size_t per_task = slurm.sessions_per_task > 0
                                   ? static_cast<std::size_t>(slurm.sessions_per_task)
                                   : std::max<std::size_t>(1, (sessions.size() + 999) / 1000);
  const std::size_t tasks = (sessions.size() + per_task - 1) / per_task;
  writeFileAtomic(dir / "submissions" / (std::to_string(index) + ".json"),
                  Json{{"sessions", sessions}, {"sessions_per_task", per_task}}.dump() + "\n");
  const fs::path script = dir / "job.sh";
  writeFileAtomic(script,
                  "#!/bin/sh\n# One array task of a GridFuse evaluation (written by gridfuse " +
                      std::string(version()) + ").\nexec " + quoted(selfExecutable().string()) +
                      " evaluate-task " + quoted(fs::absolute(out).string()) +
                      " \"$1\" \"$SLURM_ARRAY_TASK_ID\"\n");
  fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
  std::vector<std::string> args{"sbatch", "--parsable", "--job-name=gridfuse-" + p.design.name,
                                "--output=" + (fs::absolute(dir) / "logs" / "%A_%a.out").string(),
                                "--array=0-" + std::to_string(tasks - 1)};
  if (slurm.wait) args.emplace_back("--wait");
  for (auto& w : shellWords(slurm.slurm_args)) args.push_back(std::move(w));
  args.push_back(script.string());
  args.push_back(std::to_string(index));
  std::cout << "submitting " << sessions.size() << " of " << p.plan.runs.size() << " sessions as "
            << tasks << " array task" << (tasks == 1 ? "" : "s") << " (sbatch " << args[4] << ")\n"
            << std::flush;
  const auto [status, text] = runProgram(args);
  std::string job = text.substr(0, text.find_first_of(";\n"));
  if (job.empty()) {
    throw Error("sbatch exited with status " + std::to_string(status) +
                " and did not submit the array");
  }
  std::cout << "job " << job << (slurm.wait ? " finished" : " submitted")
            << (status == 0 ? "" : " (some tasks failed: see " + (dir / "logs").string() + ")")
            << "\n";
  return job;
}

// Reads every session's outcome and writes the outputs beside slurm/, as the local executor does.
int merge(const fs::path& out, Planned& p, const std::string& how_to_resume) {
  const auto missing = missingSessions(out, p.plan.runs.size());
  if (!missing.empty()) {
    std::string names;
    for (std::size_t i = 0; i < std::min<std::size_t>(missing.size(), 10); ++i) {
      names += "\n  " + sessionName(p.plan, missing[i]);
    }
    if (missing.size() > 10)
      names += "\n  ... and " + std::to_string(missing.size() - 10) + " more";
    throw Error(std::to_string(missing.size()) + " of " + std::to_string(p.plan.runs.size()) +
                " sessions have no results in " + (work(out) / "results").string() + ":" + names +
                "\nsubmit them again with: " + how_to_resume);
  }
  for (std::size_t k = 0; k < p.plan.runs.size(); ++k) {
    const fs::path f = resultFile(out, k);
    p.plan.runs[k] = decodeOutcome(readWholeFile(f, "session outcome"), f.string());
  }
  const Analysis analysis = analyse(p.design, p.plan);
  OutputDir dir(out, "evaluate", false);
  report::writeEvaluationOutputs(p.design, p.plan, analysis, dir.staging());
  // slurm/ goes along as hard links: until the swap, the evaluation's state stays where it was,
  // whatever interrupts the merge.
  fs::copy(work(out), dir.staging() / "slurm",
           fs::copy_options::recursive | fs::copy_options::create_hard_links);
  dir.commit();
  std::cout << "design " << p.design.name << ": " << p.plan.runs.size() << " sessions merged\n"
            << analysis.verdict << "\n"
            << "report:   " << (out / "report.md").string() << " and report.html\n"
            << "stats:    " << (out / "stats.json").string() << "\n"
            << "measures: " << (out / "measures.csv").string() << "\n"
            << "database: " << (out / "results.sqlite").string() << "\n";
  return kOk;
}

}  // namespace

std::string planText(const Design& design, const EvaluationRuns& plan) {
  std::string text = "session  experiment  repetition  seed\n";
  const auto R = static_cast<std::size_t>(plan.repetitions);
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    text += std::to_string(k) + "  " + plan.experiments[k / R]->name + "  " +
            std::to_string(k % R) + "  " + std::to_string(design.seed + k % R) + "\n";
  }
  return text + std::to_string(plan.runs.size()) + " sessions (" +
         std::to_string(plan.experiments.size()) + " experiments x " +
         std::to_string(plan.repetitions) + " repetitions) of design " + design.name + "\n";
}

int evaluateOnSlurm(const EvaluationRequest& request, const SlurmOptions& slurm) {
  auto p = planned(request);
  const fs::path out = slurm.out.empty() ? fs::path("out") / p->design.name : slurm.out;
  const fs::path dir = work(out);
  const std::string resume = "gridfuse evaluate " + request.design.string() + " --out " +
                             out.string() + " --executor slurm --resume";
  std::error_code ec;
  if (fs::exists(dir / "plan.json", ec)) {
    if (slurm.force) {
      fs::remove_all(dir);
    } else if (!slurm.resume) {
      throw Error(out.string() + " holds a Slurm evaluation of this kind already: --resume " +
                  "continues it, --force starts it over");
    } else if (readJson(dir / "plan.json").at("request") != requestJson(request)) {
      throw Error(out.string() + " holds a Slurm evaluation planned with other settings (" +
                  (dir / "plan.json").string() +
                  "): resume it with the same design, --set, --experiments and --repetitions, or "
                  "start over with --force");
    }
  } else if (slurm.resume) {
    throw Error("nothing to resume in " + out.string() + " (no " + (dir / "plan.json").string() +
                ")");
  } else if (fs::exists(out, ec) && !fs::is_empty(out, ec) && !holdsRun(out) && !slurm.force) {
    throw Error(out.string() +
                " is not empty and holds no GridFuse run; choose another --out or "
                "pass --force");
  }
  if (!fs::exists(dir / "plan.json", ec)) {
    for (const char* sub : {"results", "logs", "submissions"}) fs::create_directories(dir / sub);
    writeRunMarker(out, "evaluate");
    writeFileAtomic(dir / "plan.json", Json{{"gridfuse", version()},
                                            {"request", requestJson(request)},
                                            {"sessions", p->plan.runs.size()}}
                                               .dump(2) +
                                           "\n");
  }
  const auto missing = missingSessions(out, p->plan.runs.size());
  if (slurm.resume) {
    std::cout << missing.size() << " of " << p->plan.runs.size()
              << " sessions have no results yet\n";
  }
  if (!missing.empty()) {
    submit(out, *p, missing, slurm);
    if (!slurm.wait) {
      std::cout << "when the job has finished, merge with: " << resume << "\n";
      return kOk;
    }
  }
  return merge(out, *p, resume);
}

int evaluateTask(const fs::path& out, int submission, int task) {
  const fs::path dir = work(out);
  const Json plan_json = readJson(dir / "plan.json");
  EvaluationRequest request = requestFrom(plan_json.at("request"));
  const Json sub = readJson(dir / "submissions" / (std::to_string(submission) + ".json"));
  const auto sessions = sub.at("sessions").get<std::vector<std::size_t>>();
  const auto per_task = sub.at("sessions_per_task").get<std::size_t>();
  const std::size_t first = static_cast<std::size_t>(task) * per_task;
  if (task < 0 || first >= sessions.size()) {
    throw Error("task " + std::to_string(task) + " is not part of submission " +
                std::to_string(submission) + " (" + std::to_string(sessions.size()) +
                " sessions, " + std::to_string(per_task) + " per task)");
  }
  auto p = planned(request);
  if (p->plan.runs.size() != plan_json.at("sessions").get<std::size_t>()) {
    throw Error("the design " + request.design.string() + " no longer plans " +
                plan_json.at("sessions").dump() + " sessions (it changed since the submission)");
  }
  std::vector<std::size_t> mine;
  for (std::size_t i = first; i < std::min(sessions.size(), first + per_task); ++i) {
    std::error_code ec;
    if (!fs::is_regular_file(resultFile(out, sessions[i]), ec)) mine.push_back(sessions[i]);
  }
  const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
  request.options.jobs = cpus != nullptr ? std::max(1, std::atoi(cpus)) : 1;
  runSessions(p->design, request.options, p->plan, mine, [&](std::size_t k) {
    writeFileAtomic(resultFile(out, k), encodeOutcome(p->plan.runs[k]));
    p->plan.runs[k] = RunOutcome{};
    std::cout << sessionName(p->plan, k) << ": done\n" << std::flush;
  });
  return kOk;
}

namespace {

class EvaluateTaskCommand final : public Command {
 public:
  explicit EvaluateTaskCommand(CLI::App& parent)
      : app_(parent.add_subcommand("evaluate-task",
                                   "One array task of `evaluate --executor slurm` (internal)")) {
    app_->group("");  // not listed in --help
    app_->add_option("out", out_, "The evaluation's output folder")->required();
    app_->add_option("submission", submission_, "Submission number")->required();
    app_->add_option("task", task_, "Array task id ($SLURM_ARRAY_TASK_ID)")->required();
  }
  CLI::App* app() const override { return app_; }
  int run() override { return evaluateTask(out_, submission_, task_); }

 private:
  CLI::App* app_;
  std::string out_;
  int submission_ = 0, task_ = 0;
};

}  // namespace

std::unique_ptr<Command> makeEvaluateTaskCommand(CLI::App& parent) {
  return std::make_unique<EvaluateTaskCommand>(parent);
}

}  // namespace gridfuse::cli
