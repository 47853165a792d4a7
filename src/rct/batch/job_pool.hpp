// The one job pool of reproduce, sweep and calibrate: independent jobs on a few threads, each
// writing only its own result slot, so that results come out in plan order whatever the thread
// count.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

namespace rct {

/// The job indices 0..n-1 with the costliest first (ties in index order): a pool's wall time is
/// bound by its last job, so the long ones start first.
std::vector<std::size_t> longest_first(const std::vector<double>& cost);

/// Runs job(order[0]), job(order[1]), ... on up to `jobs` threads (in the calling thread when
/// jobs <= 1). Once a job throws, or `stop` is set (a SIGTERM), no new job starts; running jobs
/// finish. The first exception is rethrown after every thread has stopped. Returns how many jobs
/// were started.
std::size_t run_jobs(const std::vector<std::size_t>& order, int jobs,
                     const std::function<void(std::size_t)>& job,
                     const std::atomic<bool>* stop = nullptr);

/// run_jobs over 0..n-1 in index order.
std::size_t run_jobs(std::size_t n, int jobs, const std::function<void(std::size_t)>& job,
                     const std::atomic<bool>* stop = nullptr);

}  // namespace rct
