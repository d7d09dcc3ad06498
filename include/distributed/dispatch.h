// distributed::dispatch / serve — items of work over the ranks of an MPI job
// (what RunDispatcher and swarmsim --seeds use).
//
// Rank 0 hands item k (0..count-1, in order) as the bytes task(k) to every
// worker rank and to one thread of its own, and the next item to whichever
// finishes first (dynamic scheduling: a slow item keeps only its own rank
// busy). work(bytes) does an item (on rank 0's thread, or in serve() on a
// worker) and returns its answer as bytes; accept(k, answer) gets every
// answer on rank 0's calling thread, the only one that talks to other
// ranks (MPI_THREAD_FUNNELED). An item whose work threw is not accepted: the
// first such exception (a worker's as std::runtime_error naming the rank) is
// rethrown once no item is in progress any more, and no new item starts
// after it. accept() throwing counts the same.
//
// Messages: kTask (the task bytes), kResult (the answer), kError (work threw:
// its message), kStop (stopWorkers: serve() returns).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "distributed/cluster.h"

namespace distributed {

inline constexpr int kTask = 1, kResult = 2, kError = 3, kStop = 4;

using Work = std::function<std::string(const std::string& task)>;

void dispatch(Cluster& cluster, std::size_t count, const std::function<std::string(std::size_t)>& task,
              const Work& work, const std::function<void(std::size_t, const std::string&)>& accept);

// A worker rank: does what rank 0 sends until stopWorkers.
void serve(Cluster& cluster, const Work& work);

// Rank 0: every worker's serve() returns.
void stopWorkers(Cluster& cluster);

}  // namespace distributed
