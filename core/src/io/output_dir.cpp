#include "gridfuse/io/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>
#include <utility>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"
#include "gridfuse/version.hpp"

namespace gridfuse {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = ".gridfuse-run";
constexpr std::string_view kStagingTag = ".staging-";

bool processAlive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

// `.<name>.staging-` (built by appending: GCC 12 warns wrongly about `"." + name + ...`).
std::string stagingPrefix(const fs::path& folder) {
  std::string s(1, '.');
  s += folder.filename().string();
  s += kStagingTag;
  return s;
}

// Removes `.<name>.staging-<pid>` siblings of `target` whose process has gone.
void removeStaleStaging(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = stagingPrefix(target);
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(prefix, 0) != 0) continue;
    long pid = 0;
    try {
      pid = std::stol(n.substr(prefix.size()));
    } catch (const std::exception&) {
      continue;
    }
    if (pid > 0 && !processAlive(pid)) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

// Exchanges two paths atomically; false when the file system cannot.
bool exchange(const fs::path& a, const fs::path& b) {
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
}

}  // namespace

bool isPortableName(std::string_view name) {
  if (name.empty() || name.size() > 64 || name.front() == '.' || name.front() == '-') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

fs::path stagingPath(const fs::path& target, long pid) {
  fs::path t = target.lexically_normal();
  if (t.filename().empty()) t = t.parent_path();  // "out/" names the folder "out"
  return t.parent_path() / (stagingPrefix(t) + std::to_string(pid));
}

OutputDir::OutputDir(fs::path target, std::string kind, bool force)
    : target_(std::move(target)), kind_(std::move(kind)) {
  target_ = target_.lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();
  if (target_.empty() || target_ == "." || target_ == "..") {
    throw Error("output folder '" + target_.string() +
                "' cannot be replaced as a whole; name a folder below it");
  }
  std::error_code ec;
  const auto st = fs::status(target_, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw Error("output folder " + target_.string() + " exists and is not a folder");
  }
  if (fs::is_directory(st) && !force && !fs::is_empty(target_, ec) && !holdsRun(target_)) {
    throw ConfigError("output folder " + target_.string() +
                      " is not empty and holds no GridFuse run; choose another folder or pass "
                      "--force to replace it");
  }
  if (target_.has_parent_path()) {
    fs::create_directories(target_.parent_path(), ec);
    if (ec) {
      throw Error("cannot create folder " + target_.parent_path().string() + ": " + ec.message());
    }
  }
  removeStaleStaging(target_);
  staging_ = stagingPath(target_, ::getpid());
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) throw Error("cannot create folder " + staging_.string() + ": " + ec.message());
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDir::commit() {
  writeRunMarker(staging_, kind_);
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    fs::rename(staging_, target_, ec);
    if (ec)
      throw Error("cannot move " + staging_.string() + " to " + target_.string() + ": " +
                  ec.message());
    committed_ = true;
    return;
  }
  if (exchange(staging_, target_)) {
    committed_ = true;
    fs::remove_all(staging_, ec);  // now holds the earlier run
    return;
  }
  // No atomic exchange here (e.g. some network file systems): move the old folder aside first.
  const fs::path old = staging_.string() + "-old";
  fs::rename(target_, old, ec);
  if (ec) throw Error("cannot replace " + target_.string() + ": " + ec.message());
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code back;
    fs::rename(old, target_, back);
    throw Error("cannot move " + staging_.string() + " to " + target_.string() + ": " +
                ec.message());
  }
  committed_ = true;
  fs::remove_all(old, ec);
}

bool holdsRun(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / kMarker, ec) || fs::exists(dir / "manifest.json", ec) ||
         fs::exists(dir / "stats.json", ec);
}

void writeRunMarker(const fs::path& dir, const std::string& kind) {
  writeFileAtomic(dir / kMarker, "gridfuse " + std::string(version()) + " " + kind + "\n");
}

}  // namespace gridfuse
