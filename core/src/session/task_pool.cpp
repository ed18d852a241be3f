#include "gridfuse/session/task_pool.hpp"

#if defined(__linux__)
#include <sched.h>
#endif

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace gridfuse {

// One batch at a time: the caller publishes it under the mutex and bumps `generation`; every
// thread (caller included) takes task numbers from `next` until they run out. The caller returns
// once every worker has checked out of the batch, so no worker is still taking numbers when the
// next batch resets them.
struct TaskPool::Shared {
  std::mutex mutex;
  std::condition_variable wake, done;
  std::uint64_t generation = 0;  // guarded by `mutex`, as are the three below
  bool stopping = false;
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t n = 0;
  std::size_t busy = 0;  // workers not yet checked out of the current batch
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors;  // one per task, each written by the thread running it
  std::vector<std::thread> workers;

  // Runs tasks of the batch (`task`, `n`) until none is left.
  void drain(const std::function<void(std::size_t)>& f, std::size_t count) {
    for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        f(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  }

  void work() {
    std::uint64_t seen = 0;
    while (true) {
      const std::function<void(std::size_t)>* f = nullptr;
      std::size_t count = 0;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stopping || generation != seen; });
        if (stopping) return;
        seen = generation;
        f = task;
        count = n;
      }
      drain(*f, count);
      const std::lock_guard lock(mutex);
      if (--busy == 0) done.notify_one();
    }
  }
};

int TaskPool::allCores() {
#if defined(__linux__)
  // The cores this process may run on (taskset, Slurm, containers), not all the machine has.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

TaskPool::TaskPool(int threads)
    : threads_(threads <= 0 ? allCores() : threads), shared_(std::make_unique<Shared>()) {
  shared_->workers.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int t = 1; t < threads_; ++t)
    shared_->workers.emplace_back([s = shared_.get()] { s->work(); });
}

TaskPool::~TaskPool() {
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->stopping = true;
  }
  shared_->wake.notify_all();
  for (std::thread& t : shared_->workers) t.join();
}

void TaskPool::run(std::size_t n, const std::function<void(std::size_t)>& task) {
  if (n == 0) return;
  Shared& s = *shared_;
  if (s.workers.empty() || n == 1) {
    std::exception_ptr first;
    for (std::size_t i = 0; i < n; ++i) {
      try {
        task(i);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
    return;
  }
  {
    const std::lock_guard lock(s.mutex);
    s.task = &task;
    s.n = n;
    s.busy = s.workers.size();
    s.next.store(0);
    s.errors.assign(n, nullptr);
    ++s.generation;
  }
  s.wake.notify_all();
  s.drain(task, n);
  {
    std::unique_lock lock(s.mutex);
    s.done.wait(lock, [&] { return s.busy == 0; });
    s.task = nullptr;
  }
  for (const std::exception_ptr& e : s.errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace gridfuse
