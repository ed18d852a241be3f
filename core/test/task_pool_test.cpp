#include "gridfuse/session/task_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace gridfuse {
namespace {

TEST(TaskPool, RunsEveryTaskOnceBatchAfterBatch) {
  // Many batches of different sizes back to back: a worker late for one batch must not take
  // numbers of the next (each task would then run twice or not at all). Without spinning every
  // wait sleeps; with it most are spun out.
  for (const std::chrono::microseconds spin : {std::chrono::microseconds(0), TaskPool::kSpin}) {
    for (const int threads : {1, 2, 3, 5}) {
      TaskPool pool(threads, spin);
      EXPECT_EQ(pool.threads(), threads);
      for (std::size_t batch = 0; batch < 300; ++batch) {
        const std::size_t n = batch % 11;
        std::vector<std::atomic<int>> runs(n);
        pool.run(n, [&](std::size_t i) { runs[i].fetch_add(1); });
        for (std::size_t i = 0; i < n; ++i) {
          ASSERT_EQ(runs[i].load(), 1) << threads << " " << batch << " " << spin.count();
        }
      }
    }
  }
}

TEST(TaskPool, WakesWorkersThatSleptPastTheirSpin) {
  // Batches further apart than the spin: the workers have gone to sleep each time and must be
  // woken, and a caller that waits past its own spin for a slow task must be woken when it ends
  // (a lost wake-up hangs the batch; the test command's timeout then fails it).
  TaskPool pool(2, std::chrono::microseconds(50));
  for (int round = 0; round < 20; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::atomic<int> arrived{0};
    std::set<std::thread::id> ids;
    std::mutex m;
    pool.run(2, [&](std::size_t i) {
      arrived.fetch_add(1);
      while (arrived.load() < 2) std::this_thread::yield();
      if (i == 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(ids.size(), 2U) << round;
  }
}

TEST(TaskPool, SpreadsTasksOverItsThreads) {
  // Two tasks that each wait for the other can only finish on two threads at once.
  TaskPool pool(2);
  std::atomic<int> arrived{0};
  std::set<std::thread::id> ids;
  std::mutex m;
  pool.run(2, [&](std::size_t) {
    arrived.fetch_add(1);
    while (arrived.load() < 2) std::this_thread::yield();
    const std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2U);
}

TEST(TaskPool, OneThreadRunsInOrderOnTheCaller) {
  TaskPool pool(1);
  std::vector<std::size_t> order;
  const std::thread::id caller = std::this_thread::get_id();
  pool.run(5, [&](std::size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(TaskPool, RethrowsTheLowestNumberedFailureAfterAllFinished) {
  for (const int threads : {1, 2, 4}) {
    TaskPool pool(threads);
    for (int round = 0; round < 50; ++round) {
      std::atomic<int> finished{0};
      try {
        pool.run(8, [&](std::size_t i) {
          finished.fetch_add(1);
          if (i == 6 || i == 3) throw std::runtime_error("task " + std::to_string(i));
        });
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "task 3");
      }
      EXPECT_EQ(finished.load(), 8);
      // The pool is usable after a failed batch.
      std::atomic<int> after{0};
      pool.run(4, [&](std::size_t) { after.fetch_add(1); });
      EXPECT_EQ(after.load(), 4);
    }
  }
}

TEST(TaskPool, ZeroThreadsIsOnePerCore) {
  const TaskPool pool(0);
  EXPECT_EQ(pool.threads(), TaskPool::allCores());
  EXPECT_GE(pool.threads(), 1);
}

}  // namespace
}  // namespace gridfuse
