#pragma once
// Independent tasks over worker threads (goals solved in parallel, episodes grouped by goal):
// one place for the thread count rule and for stopping and rethrowing on the first error.
#include <cstddef>
#include <functional>

namespace mrg {

// The worker count for `threads` (0 or less: one per core), at most `tasks`, at least 1.
int workerThreads(int threads, size_t tasks);

// Calls task(i) for every i in [0, count), workers taking the indices in increasing order from
// a shared counter; with one worker everything runs on the calling thread. After a task throws,
// no new index is started, and the first exception is rethrown here once every worker has
// stopped. Returns the number of workers used.
int parallelFor(size_t count, int threads, const std::function<void(size_t)>& task);

}  // namespace mrg
