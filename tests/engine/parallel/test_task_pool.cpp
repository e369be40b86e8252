// The process's one scheduler: every index runs once, nested loops never run more threads than
// the pool was given, errors reach the caller, and one thread runs indices in order.
#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "engine/parallel/task_pool.h"

namespace atlas {
namespace {

// Counts the bodies running at once, and the most seen.
struct Occupancy {
  std::atomic<int> now{0}, most{0};
  void enter() {
    const int n = ++now;
    int m = most.load();
    while (n > m && !most.compare_exchange_weak(m, n)) {
    }
  }
  void leave() { --now; }
};

TEST(TaskPool, EveryIndexRunsExactlyOnce) {
  set_worker_threads(2);
  std::vector<std::atomic<int>> hits(1000);
  parallel_for(hits.size(), [&](size_t i) { ++hits[i]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  set_worker_threads(0);
}

TEST(TaskPool, NestedLoopsNeverExceedTheThreadCount) {
  for (int threads : {1, 2, 3}) {
    set_worker_threads(threads);
    Occupancy busy;
    std::atomic<int> inner_runs{0};
    std::mutex m;
    std::set<std::thread::id> ids;
    parallel_for(8, [&](size_t) {
      parallel_for(16, [&](size_t) {
        busy.enter();
        {
          std::lock_guard<std::mutex> lock(m);
          ids.insert(std::this_thread::get_id());
        }
        volatile double x = 0;
        for (int k = 0; k < 20000; ++k) x = x + k;
        ++inner_runs;
        busy.leave();
      });
    });
    EXPECT_EQ(inner_runs.load(), 8 * 16);
    EXPECT_LE(busy.most.load(), threads) << threads << " threads";
    EXPECT_LE(static_cast<int>(ids.size()), threads);
  }
  set_worker_threads(0);
}

TEST(TaskPool, OneThreadRunsIndicesInOrderOnTheCaller) {
  set_worker_threads(1);
  std::vector<size_t> order;
  const std::thread::id caller = std::this_thread::get_id();
  bool on_caller = true;
  parallel_for(50, [&](size_t i) {
    order.push_back(i);
    on_caller = on_caller && std::this_thread::get_id() == caller;
  });
  ASSERT_EQ(order.size(), 50u);
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
  EXPECT_TRUE(on_caller);
  set_worker_threads(0);
}

TEST(TaskPool, AnErrorReachesTheCallerAfterEveryIndexSettles) {
  set_worker_threads(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(parallel_for(100,
                            [&](size_t i) {
                              ++ran;
                              if (i == 3) throw std::runtime_error("index 3 failed");
                            }),
               std::runtime_error);
  EXPECT_GE(ran.load(), 4);
  // The pool still works afterwards.
  std::atomic<int> after{0};
  parallel_for(10, [&](size_t) { ++after; });
  EXPECT_EQ(after.load(), 10);
  EXPECT_THROW(set_worker_threads(-1), std::invalid_argument);
  set_worker_threads(0);
}

}  // namespace
}  // namespace atlas
