#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "multi_robot_guidance/util/parallel.h"

using namespace mrg;

TEST(Parallel, WorkerCountRule) {
  EXPECT_EQ(workerThreads(4, 2), 2);   // never more workers than tasks
  EXPECT_EQ(workerThreads(2, 10), 2);
  EXPECT_EQ(workerThreads(3, 0), 1);   // at least one
  EXPECT_GE(workerThreads(0, 1000), 1);
}

TEST(Parallel, EveryIndexExactlyOnce) {
  std::vector<std::atomic<int>> hits(1000);
  for (auto& h : hits) h = 0;
  EXPECT_EQ(parallelFor(hits.size(), 3, [&](size_t i) { ++hits[i]; }), 3);
  for (size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), 1) << i;
}

TEST(Parallel, OneWorkerRunsOnTheCallingThread) {
  const auto caller = std::this_thread::get_id();
  bool same = true;
  parallelFor(5, 1, [&](size_t) { same = same && std::this_thread::get_id() == caller; });
  EXPECT_TRUE(same);
}

TEST(Parallel, FirstErrorIsRethrownAndStopsNewTasks) {
  // One worker: after task 10 throws, no further index is started (deterministic).
  std::atomic<int> started{0};
  EXPECT_THROW(parallelFor(1000, 1,
                           [&](size_t i) {
                             ++started;
                             if (i == 10) throw std::runtime_error("task 10 failed");
                           }),
               std::runtime_error);
  EXPECT_EQ(started.load(), 11);
  // Several workers: the error still reaches the caller (how many other tasks ran before the
  // stop is up to the scheduler, so it is not asserted).
  EXPECT_THROW(parallelFor(1000, 2,
                           [&](size_t i) {
                             if (i == 10) throw std::runtime_error("task 10 failed");
                           }),
               std::runtime_error);
}
