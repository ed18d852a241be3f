#include "gridfuse/session/task_pool.hpp"

#if defined(__linux__)
#include <sched.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace gridfuse {

namespace {

// The CPU's "this is a spin loop" hint: it slows the loop down and leaves more of the core to
// its other hyperthread.
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins on `ready` for up to `window`, checking the clock every 64 rounds; whether it became
// true.
template <typename Ready>
bool spinUntil(const Ready& ready, std::chrono::microseconds window) {
  if (window.count() <= 0) return ready();
  const auto until = std::chrono::steady_clock::now() + window;
  while (true) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() >= until) return ready();
  }
}

}  // namespace

// One batch at a time: the caller publishes it and bumps `generation`; every thread (caller
// included) takes task numbers from `next` until they run out. The caller returns once every
// worker has checked out of the batch, so no worker is still taking numbers when the next batch
// resets them.
//
// Waiting spins before it sleeps: a cycle runs its batches tens of microseconds apart, and waking
// a sleeping thread (a futex call; on a virtual machine an interrupt between its cores) can cost
// more than a small batch's work. A thread sleeps only once `spin` has passed; whoever ends a wait
// takes the mutex and notifies only when the other side has said it sleeps. Each sleeper
// announces itself before it checks its condition, and each waker changes the condition before
// it checks for sleepers (all sequentially consistent), so one of the two always sees the other.
struct TaskPool::Shared {
  std::chrono::microseconds spin{0};
  std::mutex mutex;
  std::condition_variable wake, done;
  std::atomic<std::uint64_t> generation{0};
  std::atomic<bool> stopping{false};
  std::atomic<int> sleepers{0};              // workers asleep on `wake` or about to be
  std::atomic<bool> caller_sleeping{false};  // the caller asleep on `done` or about to be
  // The batch: written by the caller before it bumps `generation`, read by the workers after
  // they see the bump, rewritten only once every worker has checked out.
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t n = 0;
  std::atomic<std::size_t> busy{0};  // workers not yet checked out of the current batch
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
    const auto ready = [&] { return stopping.load() || generation.load() != seen; };
    while (true) {
      if (!spinUntil(ready, spin)) {
        std::unique_lock lock(mutex);
        sleepers.fetch_add(1);
        wake.wait(lock, ready);
        sleepers.fetch_sub(1);
      }
      if (stopping.load()) return;
      seen = generation.load();
      drain(*task, n);
      if (busy.fetch_sub(1) == 1 && caller_sleeping.load()) {
        const std::lock_guard lock(mutex);
        done.notify_one();
      }
    }
  }

  // Publishes a batch of `count` tasks to the workers.
  void start(const std::function<void(std::size_t)>& f, std::size_t count) {
    task = &f;
    n = count;
    errors.assign(count, nullptr);
    next.store(0);
    busy.store(workers.size());
    generation.fetch_add(1);
    if (sleepers.load() > 0) {
      const std::lock_guard lock(mutex);
      wake.notify_all();
    }
  }

  // Waits until every worker has checked out of the batch.
  void finish() {
    const auto ready = [&] { return busy.load() == 0; };
    if (spinUntil(ready, spin)) return;
    std::unique_lock lock(mutex);
    caller_sleeping.store(true);
    done.wait(lock, ready);
    caller_sleeping.store(false);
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

TaskPool::TaskPool(int threads, std::chrono::microseconds spin)
    : threads_(threads <= 0 ? allCores() : threads), shared_(std::make_unique<Shared>()) {
  // Spinning pays only while every thread has a core of its own: on fewer cores a spinning
  // worker would hold up the very thread it waits for.
  shared_->spin = threads_ <= allCores() ? spin : std::chrono::microseconds(0);
  shared_->workers.reserve(static_cast<std::size_t>(threads_ - 1));
  for (int t = 1; t < threads_; ++t)
    shared_->workers.emplace_back([s = shared_.get()] { s->work(); });
}

TaskPool::~TaskPool() {
  shared_->stopping.store(true);
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->wake.notify_all();
  }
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
  s.start(task, n);
  s.drain(task, n);
  s.finish();
  s.task = nullptr;
  for (const std::exception_ptr& e : s.errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace gridfuse
