// tasks::runBenchmark — N independent runs of (task, algorithm, parameters),
// the experiments of thesis chapter 6 (each repeated 30 times; tables report
// min, max, mean and median evaluations to solve).
//
// Algorithm of one run (docs/evolution-framework.md, "The runner"):
//  1. The run's seed is annevo::deriveSeed(baseSeed, {runIndex}); the
//     algorithm is made by the checked evo::AlgorithmSetup with that seed.
//  2. Loop: ask() a batch; evaluate its networks (in parallel when the run has
//     several threads); scan the batch in order. The first network (lowest
//     index) that solves the task ends the run: evaluations to solve counts
//     every network up to and including it; later networks of that batch are
//     not counted, even if they were evaluated. Otherwise tell() the fitnesses.
//  3. A run also ends, unsolved, when maxEvaluations networks were counted
//     (a batch that would pass the cap is cut at the cap).
//  4. With computeGeneralization, a solved run's winner is scored by
//     Task::generalization (e.g. the 625 starting states of Gruau et al. 1996).
//  5. A task that testsChampion() (NEAT's protocol) never reports a solver
//     from evaluate(): after each batch the runner picks its champion, the
//     network with the highest fitness (lowest index on ties) among those
//     counted that was not champion-tested before in this run (the same
//     network again, e.g. an elitist copy, is skipped, as NEAT tests the
//     best species whose fitness improved), and runs Task::championTest() on
//     it. If it passes it is the winner: evaluations to solve count the
//     networks up to and including it. The test itself is not an evaluation
//     (NEAT's and CoSyNE's counting).
//
// CPU time: every run measures the CPU seconds of its own thread and of its
// evaluations on helper threads, so the figure is the run's work whatever the
// thread count (RunResult::cpuSeconds; it does not affect any result).
//
// Threads: runs are spread over the threads; when there are fewer runs than
// threads, each run evaluates its batches over its share of threads. A task
// that is not threadSafe() gets one thread (for every job, when several jobs
// run in one pool: they share the workers).
// Results are stored by run index and every run depends only on its seed, so
// the results are the same for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "evo/factory.h"
#include "tasks/task.h"

namespace tasks {

// What to run: checked once where the user wrote it (max evaluations >= 1,
// the algorithm's parameters), never again below.
struct RunConfig {
  evo::AlgorithmSetup algorithm;          // algorithm, parameters and problem
  std::size_t runs = 30;                  // thesis chapter 6: every experiment repeated 30 times
  std::uint64_t seed = 1;                 // base seed; run r uses deriveSeed(seed, {r})
  std::uint64_t maxEvaluations = 200000;  // per-run cap
  unsigned threads = 0;                   // 0: all cores
  bool computeGeneralization = false;     // score solved runs' winners with Task::generalization
};

struct RunResult {
  std::size_t run = 0;
  std::uint64_t seed = 0;  // the derived seed the algorithm got
  bool solved = false;
  std::uint64_t evaluations = 0;      // networks evaluated up to and including the winner (or the cap)
  std::size_t generations = 0;        // generations completed before the run ended
  double bestFitness = 0.0;           // best fitness among the counted networks
  std::optional<ann::RTNN> winner;    // the solving network (solved runs only)
  std::optional<int> generalization;  // Task::generalization(winner), when asked and available
  double cpuSeconds = 0.0;            // CPU time of the run (all its threads); not a result
};

// Statistics over the runs; evaluation statistics are over solved runs only.
struct Summary {
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::optional<std::uint64_t> minEvaluations, maxEvaluations;
  std::optional<double> meanEvaluations;
  std::optional<double> medianEvaluations;  // mean of the two middle values for an even count
  std::size_t generalized = 0;              // solved runs with a generalization score
  std::optional<double> meanGeneralization;
  std::optional<int> minGeneralization, maxGeneralization;
  double cpuSeconds = 0.0;                    // all runs
  std::optional<double> cpuSecondsPerSolved;  // cpuSeconds / solved (every run's work, solved or not)
};

Summary summarize(const std::vector<RunResult>& results);

struct Progress {
  std::size_t runsDone = 0;
  std::size_t runs = 0;
  std::uint64_t evaluations = 0;  // networks evaluated so far, all runs
};
// Called (serialised, from worker threads) after every batch and every run.
using ProgressCallback = std::function<void(const Progress&)>;

// One run with its own seed, evaluating batches on `threads` threads.
RunResult runOnce(const Task& task, const evo::AlgorithmSetup& algorithm, std::uint64_t seed,
                  std::uint64_t maxEvaluations, unsigned threads = 1, bool computeGeneralization = false);

// config.runs runs; results in run order.
std::vector<RunResult> runBenchmark(const Task& task, const RunConfig& config, const ProgressCallback& progress = {});

// Several benchmarks (e.g. the rows of an experiment file) as one pool of
// (job, run) pairs, so no thread idles at the end of a job while another job
// still has runs to do. Every job's config.threads is ignored: `threads`
// counts for all. Results per job in run order, the same as runBenchmark's
// for each job alone, for any thread count. `jobDone(j, results)` is called
// (serialised, from a worker thread) once all runs of job j have finished,
// with job j's results; `progress` after every batch and run with the totals
// over all jobs.
//
// `known[r]`, when set, is run r's result from an earlier identical run (say,
// an experiment file run before with fewer runs): run r is not run again and
// its result is copied. Since a run depends only on its settings and seed,
// the results are those of running it. A job whose runs are all known is
// reported done before any run starts; `progress` counts only the runs done.
struct BenchmarkJob {
  const Task* task = nullptr;
  RunConfig config;
  std::vector<std::optional<RunResult>> known;  // by run index; may be shorter than config.runs
};
//
// `executor`, when given, does the runs instead of this process's threads
// (e.g. distributed::RunDispatcher, over the ranks of an MPI job); the
// bookkeeping (known runs, jobDone, progress) stays here.
struct PendingRun {
  std::size_t job = 0;
  std::size_t run = 0;
};
class RunExecutor;
//
// `runDone(j, result)`, when given, is called (serialised) for every run of
// job j that ran to its end (result.run is its index), before jobDone.
std::vector<std::vector<RunResult>> runBenchmarks(
    const std::vector<BenchmarkJob>& jobs, unsigned threads, const ProgressCallback& progress = {},
    const std::function<void(std::size_t job, const std::vector<RunResult>&)>& jobDone = {},
    RunExecutor* executor = nullptr, const std::function<void(std::size_t job, const RunResult& result)>& runDone = {});

// Run `p.run` of job `p.job` exactly as runBenchmarks does it (the run's
// derived seed, the job's cap and generalization), evaluating its batches on
// `threads` threads; result.run is set. What an executor calls for each run.
RunResult runPending(const std::vector<BenchmarkJob>& jobs, PendingRun p, unsigned threads);

// Who does the runs runBenchmarks has to do. execute() does every run of
// `pending` and calls, serialised, `evaluations(n)` (progress: n networks
// counted) any number of times and `finished(k, result)` once for each
// pending[k] that ran to its end. A run that threw is not finished; the
// first such exception is rethrown once no run is in progress any more.
class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual void execute(const std::vector<BenchmarkJob>& jobs, const std::vector<PendingRun>& pending, unsigned threads,
                       const std::function<void(std::uint64_t)>& evaluations,
                       const std::function<void(std::size_t, RunResult&&)>& finished) = 0;
};

// The thread count `threads` stands for (0: all cores, at least 1); more than
// kMaxThreads is a UserError (a typo, not a machine).
inline constexpr unsigned kMaxThreads = 256;
unsigned resolveThreads(unsigned threads);

}  // namespace tasks
