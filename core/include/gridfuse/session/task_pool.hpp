#pragma once

// A small fixed pool of threads for the independent parts of a cycle and of writing outputs.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// `threads` threads in all — the caller of `run` and `threads − 1` workers — running batches
/// of independent tasks. `run(n, task)` calls `task(0)` … `task(n − 1)`, each once, spread over
/// the threads, and returns when all have returned. Tasks must not depend on their order: a
/// result that may not depend on the number of threads is one each task writes to a place of its
/// own. A task that throws does not stop the others; once all have finished, the exception of
/// the lowest-numbered task that threw is rethrown, so which error is reported does not depend on
/// the scheduling either. With one thread every task runs on the caller, in order. Not
/// reentrant: a task must not call `run` on its own pool.
class GRIDFUSE_API TaskPool {
 public:
  /// How long a thread that waits (a worker for the next batch, the caller for the workers)
  /// spins before it sleeps.
  static constexpr std::chrono::microseconds kSpin{300};

  /// @param threads ≥ 1; 0 means one per core this process may run on (`allCores`).
  /// @param spin how long a waiting thread spins before it sleeps; 0 when there are more threads
  ///   than `allCores`.
  explicit TaskPool(int threads, std::chrono::microseconds spin = kSpin);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  [[nodiscard]] int threads() const { return threads_; }
  void run(std::size_t n, const std::function<void(std::size_t)>& task);
  /// `run` over a list: every job once.
  void run(const std::vector<std::function<void()>>& jobs) {
    run(jobs.size(), [&](std::size_t i) { jobs[i](); });
  }

  /// What `threads == 0` becomes: the cores in this process's CPU affinity mask (what `taskset`,
  /// Slurm or a container allow; elsewhere `std::thread::hardware_concurrency`), at least 1.
  [[nodiscard]] static int allCores();

 private:
  struct Shared;
  int threads_ = 1;
  std::unique_ptr<Shared> shared_;
};

}  // namespace gridfuse
