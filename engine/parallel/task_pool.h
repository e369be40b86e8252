// The process's one scheduler: a fixed set of worker threads that every parallel stage shares
// (work items of a run, perturbation trials, the refinement's concurrent halves), so nested
// parallelism never runs more threads than the pool was given.
#pragma once

#include <cstddef>
#include <functional>

namespace atlas {

/// Sets how many threads run work at once, the calling thread included (n >= 1; 0 means one per
/// core). Call it before any parallel_for, or between them; it waits for nothing in flight.
void set_worker_threads(int n);

/// How many threads run work at once (the calling thread included).
int worker_threads();

/// Runs body(i) for every i in [0, n) on the pool's threads and the calling thread, and returns
/// when all have finished. May be called from inside a body (nested loops share the same
/// threads; a caller works on its own loop's indices while it waits). With one thread the indices
/// run in order on the caller. The first exception a body throws is rethrown here once every
/// index has finished or been skipped. Results must not depend on which thread ran an index.
void parallel_for(size_t n, const std::function<void(size_t)>& body);

}  // namespace atlas
