#include "output.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

namespace gridfuse::cli {

namespace {

namespace fs = std::filesystem;

// The staging folders of this process. One per process by nature (signals are process-wide).
struct Staging {
  std::mutex mutex;
  std::vector<fs::path> paths;
};

Staging& staging() {
  static Staging s;
  return s;
}

sigset_t interruptSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

void handleInterrupts() {
  const sigset_t set = interruptSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    {
      const std::lock_guard lock(staging().mutex);
      for (const fs::path& p : staging().paths) {
        std::error_code ec;
        fs::remove_all(p, ec);
      }
    }
    std::cerr << "\ninterrupted (signal " << sig << "); partial outputs removed\n";
    std::_Exit(128 + sig);
  }).detach();
}

std::unique_ptr<OutputDir> openOutput(const fs::path& target, const std::string& kind, bool force) {
  auto dir = std::make_unique<OutputDir>(target, kind, force);
  const std::lock_guard lock(staging().mutex);
  staging().paths.push_back(dir->staging());
  return dir;
}

}  // namespace gridfuse::cli
