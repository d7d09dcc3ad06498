// swarmsim with a controller in offline mode (sim/offline.h; docs/swarmsim.md,
// "Offline evolution").
//
// The host world (built from the scenario as for an online run) is never
// stepped: its offline controller runs the algorithm. Every evaluation of a
// batch is a fresh world built from the scenario's start with the
// evaluation's seed, stepped evaluationTicks() ticks; nothing of it is
// written. The evaluations of a batch run
//   - in this process, one after another (--workers 1);
//   - on N worker processes forked from this one after the scenario was
//     loaded (--workers N): ODE keeps process-wide state, so two worlds never
//     share a process; networks go to them as .dot text over a socket pair,
//     scores come back as the bytes of a double;
//   - over the ranks of an MPI job (distributed::dispatch): rank 0 hands the
//     next evaluation to whichever rank is free, one thread of its own
//     evaluating too; the other ranks serve (serveRank).
// An evaluation's score depends only on the scenario, the network and the
// world's seed, so the files of a run are the same whichever way it ran.
#pragma once

#include <sys/types.h>

#include <csignal>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "config.h"
#include "distributed/dispatch.h"
#include "sim/offline.h"
#include "simulation.h"

namespace sim {

// N worker processes forked from this one (see above), each doing work(task)
// for the tasks sent to it. The destructor closes their sockets (they exit),
// kills those still working and waits for all of them.
class WorkerPool {
 public:
  WorkerPool(unsigned count, const distributed::Work& work);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // answers[k] = work(tasks[k]), the next task to whichever worker is free;
  // false when `stop` became nonzero first. std::runtime_error when a worker
  // died or its work threw.
  bool run(const std::vector<std::string>& tasks, std::vector<std::string>& answers,
           const volatile std::sig_atomic_t& stop);

 private:
  struct Worker {
    pid_t pid;
    int fd;
    std::optional<std::size_t> busy;  // the task it works on
  };
  static std::string died(Worker& w);  // what became of a worker whose socket closed
  std::vector<Worker> workers_;
};

// The controller of `world` that evolves offline and its name, or nullptr
// when every controller runs online. UserError when more than one does.
OfflineEvolution* offlineController(Simulation& world, std::string* name);

// The score of one evaluation (see above).
double evaluateOffline(const Scenario& scenario, const std::string& controllerName,
                       const OfflineEvolution::Evaluation& evaluation);

struct OfflineSummary {
  std::uint64_t batches = 0;
  std::uint64_t worlds = 0;  // evaluations (fresh worlds) done
  unsigned evaluators = 1;   // processes or ranks that evaluated
  bool interrupted = false;  // `stop` became nonzero: the batch under way was dropped
};

// Runs the offline evolution of `controller` (the host world's, named
// `controllerName`) to its end: begin(), then batch after batch. Checks
// `stop` (a signal's number, 0 = go on) between evaluations on one machine,
// between batches in an MPI job. `afterBatch`, when given, is called after
// every batch was told (e.g. for a progress line).
OfflineSummary runOffline(const Scenario& scenario, const std::string& controllerName, OfflineEvolution& controller,
                          unsigned workers, const volatile std::sig_atomic_t& stop,
                          const std::function<void(const OfflineSummary&)>& afterBatch = {});

// An MPI worker rank of a swarmsim run that is not --seeds: evaluates what
// rank 0 sends (the scenario read on the first evaluation) until rank 0
// stops the workers (distributed::stopWorkers, which every rank 0 of such a
// run sends at its end). Returns 0.
int serveRank(const std::string& scenarioFile, const PluginTrust& trust);

}  // namespace sim
