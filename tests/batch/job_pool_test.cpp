// The job pool: results in their own slots whatever the thread count, the costliest first, the
// first failure rethrown with no job started after it, and a stop request honoured.
#include "rct/batch/job_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace rct {
namespace {

TEST(JobPool, LongestFirstKeepsTiesInIndexOrder) {
  EXPECT_EQ(longest_first({1.0, 3.0, 2.0, 3.0}), (std::vector<std::size_t>{1, 3, 2, 0}));
  EXPECT_TRUE(longest_first({}).empty());
}

TEST(JobPool, EveryJobRunsOnceInItsSlotWhateverTheThreadCount) {
  for (int jobs : {1, 2, 8}) {
    std::vector<int> slot(100, 0);
    EXPECT_EQ(run_jobs(slot.size(), jobs, [&](std::size_t i) { slot[i] += int(i) * int(i); }),
              100u);
    for (std::size_t i = 0; i < slot.size(); ++i) EXPECT_EQ(slot[i], int(i * i)) << jobs;
  }
}

TEST(JobPool, OneThreadRunsTheJobsInTheGivenOrder) {
  std::vector<std::size_t> seen;
  run_jobs(std::vector<std::size_t>{2, 0, 1}, 1, [&](std::size_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{2, 0, 1}));
}

TEST(JobPool, TheFirstFailureIsRethrownAndNoJobStartsAfterIt) {
  std::atomic<int> started{0};
  try {
    run_jobs(1000, 1, [&](std::size_t i) {
      ++started;
      if (i == 3) throw std::runtime_error("job 3 failed");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 3 failed");
  }
  EXPECT_EQ(started.load(), 4);
  // On several threads the running ones finish, and far fewer than all start. The other jobs
  // take 100 us each, so that starting all of them would take half a second: with trivial jobs
  // a loaded machine can deschedule the failing thread between its throw and the pool's record
  // of it for as long as the others need to start every job (CI saw exactly that).
  started = 0;
  EXPECT_THROW(run_jobs(20000, 4,
                        [&](std::size_t i) {
                          ++started;
                          if (i == 10) throw std::logic_error("x");
                          std::this_thread::sleep_for(std::chrono::microseconds(100));
                        }),
               std::logic_error);
  EXPECT_LT(started.load(), 20000);
}

TEST(JobPool, AStopRequestStartsNoNewJob) {
  std::atomic<bool> stop{false};
  std::atomic<int> ran{0};
  std::mutex m;  // the count and the stop move together, so no job counts past 5 unseen
  const std::size_t started = run_jobs(
      50, 2,
      [&](std::size_t) {
        const std::lock_guard lock(m);
        if (++ran == 5) stop = true;
      },
      &stop);
  EXPECT_GE(ran.load(), 5);
  EXPECT_LE(ran.load(), 6);  // at most the other thread's job in flight
  EXPECT_EQ(started, std::size_t(ran.load()));
}

}  // namespace
}  // namespace rct
