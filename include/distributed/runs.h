// The runs of `annevo benchmark` and `annevo experiment` over the ranks of
// an MPI job (docs/cluster.md).
//
// Every rank runs the same command line and so builds the same jobs. Rank 0
// (RunDispatcher, a tasks::RunExecutor) hands one run at a time to the
// worker ranks (serveRuns) and to one thread of its own, and the next run to
// whichever finishes first (dynamic scheduling: a slow run keeps only its own
// rank busy). Its main thread does the messages and the callbacks; rank 0's
// run thread does no MPI. Each rank evaluates a run's batches on `threads`
// threads. A run depends only on its job and seed, so the results are those
// of one process with any thread count.
//
// Over distributed::dispatch: a task is (job, run) as two uint64, an answer
// the run's RunResult (encodeRun).
// Numbers go as their bytes: the ranks must share one byte order and double
// format (every cluster of one CPU family does).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "distributed/cluster.h"
#include "tasks/runner.h"

namespace distributed {

// The threads a rank gives one run: --threads, where 0 (all cores) means 1
// in an MPI job (MPI's usual layout: one rank per core).
unsigned threadsPerRank(const Cluster& cluster, unsigned threads);

// A run's result as bytes and back, exactly (doubles bit for bit, the
// winner's neurons and links in order). decodeRun throws std::runtime_error
// on bytes that are not a whole encoding.
std::string encodeRun(const tasks::RunResult& result);
tasks::RunResult decodeRun(const std::string& bytes);

// Rank 0's executor. Its destructor stops the worker ranks (kStop), so
// create it for a command's runs even if there may be none to do.
class RunDispatcher final : public tasks::RunExecutor {
 public:
  explicit RunDispatcher(Cluster& cluster);
  ~RunDispatcher() override;
  void execute(const std::vector<tasks::BenchmarkJob>& jobs, const std::vector<tasks::PendingRun>& pending,
               unsigned threads, const std::function<void(std::uint64_t)>& evaluations,
               const std::function<void(std::size_t, tasks::RunResult&&)>& finished) override;

 private:
  Cluster& cluster_;
};

// A worker rank: runs what rank 0 sends until kStop.
void serveRuns(Cluster& cluster, const std::vector<tasks::BenchmarkJob>& jobs, unsigned threads);

}  // namespace distributed
