#include "rct/batch/job_pool.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

namespace rct {

std::vector<std::size_t> longest_first(const std::vector<double>& cost) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

std::size_t run_jobs(const std::vector<std::size_t>& order, int jobs,
                     const std::function<void(std::size_t)>& job, const std::atomic<bool>* stop) {
  std::mutex m;
  std::exception_ptr failure;
  std::size_t next = 0;
  const auto worker = [&] {
    for (;;) {
      std::size_t i;
      {
        const std::lock_guard lock(m);
        if (next >= order.size() || failure || (stop && stop->load())) return;
        i = order[next++];
      }
      try {
        job(i);
      } catch (...) {
        const std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min(order.size(), std::size_t(std::max(1, jobs)));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  return next;
}

std::size_t run_jobs(std::size_t n, int jobs, const std::function<void(std::size_t)>& job,
                     const std::atomic<bool>* stop) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  return run_jobs(order, jobs, job, stop);
}

}  // namespace rct
