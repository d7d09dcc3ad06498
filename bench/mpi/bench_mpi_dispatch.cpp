// bench_mpi_dispatch — what handing one run to another MPI rank costs
// (src/distributed; docs/cluster.md).
//
//   mpirun -np 2 build/bench/bench_mpi_dispatch [RUNS]     (default 20000)
//
// A trivial task (every network solves at once, one evaluation per run)
// makes a run's own work a few microseconds, so a worker rank's time per run
// is the dispatch: rank 0 noticing the result (its poll sleeps at most
// 200 us), decoding it, the callbacks, the next kTask, the worker noticing it.
// First the same runs in this process alone (rank 0, tasks::runBenchmarks on
// one thread) give the run's own cost; then the runs go through
// RunDispatcher, rank 0's run thread taking its share. Prints the runs each
// rank did and the microseconds per run dispatched to a worker:
// (wall time / runs of that worker) - (one run alone).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "distributed/runs.h"
#include "evo/factory.h"
#include "tasks/task.h"

namespace {

std::atomic<std::uint64_t> evaluated{0};  // runs done by this process (one evaluation each)

class SolvedAtOnce final : public tasks::Task {
 public:
  std::string name() const override { return "solved-at-once"; }
  evo::Problem problem() const override { return evo::Problem{3, 1, 1.0}; }
  tasks::Evaluation evaluate(const ann::RTNN&) const override {
    evaluated.fetch_add(1);
    return {1.0, true, 1};
  }
};

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  distributed::Cluster& cluster = distributed::Cluster::join(argc, argv);
  const std::size_t runs = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 20000;
  if (runs == 0) {
    std::fprintf(stderr, "bench_mpi_dispatch: RUNS must be a positive number\n");
    return 2;
  }
  const SolvedAtOnce task;
  tasks::RunConfig config{evo::AlgorithmSetup::fromText("random-search", {{"PopulationSize", "1"}}, task.problem(),
                                                        annevo::ParamOrigin{"bench"})};
  config.runs = runs;
  config.maxEvaluations = 1;
  const std::vector<tasks::BenchmarkJob> jobs{{&task, config, {}}};

  if (!cluster.root()) {
    const std::uint64_t before = evaluated.load();
    distributed::serveRuns(cluster, jobs, 1);
    cluster.send(0, 99, std::to_string(evaluated.load() - before));
    return cluster.leave(0);
  }

  auto start = std::chrono::steady_clock::now();
  tasks::runBenchmarks(jobs, 1);
  const double alone = seconds(start) / static_cast<double>(runs);
  std::printf("one process:  %zu runs, %.2f us per run\n", runs, 1e6 * alone);
  if (!cluster.distributed()) {
    std::printf("(not under mpirun: no dispatch measured)\n");
    return cluster.leave(0);
  }

  const std::uint64_t before = evaluated.load();
  start = std::chrono::steady_clock::now();
  {
    distributed::RunDispatcher dispatcher(cluster);
    tasks::runBenchmarks(jobs, 1, {}, {}, &dispatcher);
  }
  const double wall = seconds(start);
  std::printf("%d ranks:      %zu runs in %.3f s; rank 0 did %llu\n", cluster.size(), runs, wall,
              static_cast<unsigned long long>(evaluated.load() - before));
  for (int w = 1; w < cluster.size(); ++w) {
    const distributed::Message m = cluster.receive();
    const double done = std::strtod(m.bytes.c_str(), nullptr);
    if (done <= 0) {
      std::printf("rank %d did no run\n", m.source);
      continue;
    }
    std::printf("rank %d did %.0f: %.1f us per run dispatched (%.1f us per run there, less %.2f us of work)\n",
                m.source, done, 1e6 * (wall / done - alone), 1e6 * wall / done, 1e6 * alone);
  }
  return cluster.leave(0);
}
