// bench_offline — what stepping worlds in parallel and evaluating networks
// in worker processes cost on this machine (docs/cluster.md, "Offline
// evolution: figures").
//
//   build/bench/bench_offline [REPEATS] [TICKS]     (defaults 3 and 20000)
//
// 1. ODE's quickstep lock. dWorldQuickStep runs under one process-wide lock
//    (ODE's random state is process-wide; docs/swarmsim.md, "Determinism and
//    parallel worlds"). World-steps per second of scenarios/obstacle_avoidance.xml
//    (one e-puck evolving online, the world an offline evaluation steps) and
//    scenarios/swarm_food_gathering.xml (4 e-pucks, contacts) for
//      a. 1 world on 1 thread;
//      b. 2 worlds on 2 threads of one process (sim::stepInParallel, the lock);
//      c. 2 worlds in 2 processes (fork; no lock shared).
//    Wall and CPU time; repeats interleaved (a, b, c, a, b, c, ...).
// 2. Per network sent to a worker process (sim::WorkerPool, one worker):
//      - the round trip alone: the .dot text of scenarios/nets/wall_follower.dot
//        out, 8 bytes back, the work doing nothing;
//      - the CPU seconds of one offline evaluation of that network in
//        scenarios/offline_obstacle_avoidance.xml (a fresh world, 500 ticks)
//        in this process and through the worker (both processes): the
//        difference is what sending costs in a real run;
//      - building a fresh world alone (wall).
// Prints figures; never passes or fails on time.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config.h"
#include "offline.h"
#include "simulation.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

sim::Scenario scenarioOf(const std::string& file) {
  sim::GetConfig config;
  config.parseFile(file);
  return config.scenario();
}

struct Figure {
  double wall = 0, cpu = 0;  // s
};

Figure oneWorld(const sim::Scenario& s, std::uint64_t ticks) {
  sim::Simulation world(s, sim::RunOptions{"", 1});
  const double c0 = cpuSeconds(RUSAGE_SELF);
  const auto t0 = Clock::now();
  world.run(ticks);
  return {since(t0), cpuSeconds(RUSAGE_SELF) - c0};
}

Figure twoThreads(const sim::Scenario& s, std::uint64_t ticks) {
  sim::Simulation a(s, sim::RunOptions{"", 1}), b(s, sim::RunOptions{"", 2});
  const double c0 = cpuSeconds(RUSAGE_SELF);
  const auto t0 = Clock::now();
  sim::stepInParallel({&a, &b}, ticks, 2);
  return {since(t0), cpuSeconds(RUSAGE_SELF) - c0};
}

// Two children build their worlds, say so, wait for the start, step, and
// report their CPU seconds.
Figure twoProcesses(const sim::Scenario& s, std::uint64_t ticks) {
  int ready[2], go[2];
  if (pipe(ready) != 0 || pipe(go) != 0) std::abort();
  std::vector<pid_t> pids;
  std::fflush(nullptr);
  for (std::uint64_t k = 1; k <= 2; ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      sim::Simulation world(s, sim::RunOptions{"", k});
      char c = 'r';
      if (write(ready[1], &c, 1) != 1 || read(go[0], &c, 1) != 1) _exit(1);
      timespec c0{}, c1{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      world.run(ticks);
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
      const double cpu =
          static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
      if (write(ready[1], &cpu, sizeof cpu) != sizeof cpu) _exit(1);
      _exit(0);
    }
    pids.push_back(pid);
  }
  char c = 0;
  for (int k = 0; k < 2; ++k)
    if (read(ready[0], &c, 1) != 1) std::abort();
  const auto t0 = Clock::now();
  if (write(go[1], "gg", 2) != 2) std::abort();
  Figure f;
  for (int k = 0; k < 2; ++k) {
    double cpu = 0;
    if (read(ready[0], &cpu, sizeof cpu) != sizeof cpu) std::abort();
    f.cpu += cpu;
  }
  f.wall = since(t0);
  for (pid_t p : pids) waitpid(p, nullptr, 0);
  for (int fd : {ready[0], ready[1], go[0], go[1]}) close(fd);
  return f;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void lockCost(const std::string& name, const std::string& file, int repeats, std::uint64_t ticks) {
  const sim::Scenario s = scenarioOf(file);
  std::vector<double> one, threads, processes, oneCpu, threadsCpu, processesCpu;
  const std::string before = loadAverage();
  for (int r = 0; r < repeats; ++r) {
    const Figure a = oneWorld(s, ticks), b = twoThreads(s, ticks), c = twoProcesses(s, ticks);
    one.push_back(ticks / a.wall);
    threads.push_back(2 * ticks / b.wall);
    processes.push_back(2 * ticks / c.wall);
    oneCpu.push_back(ticks / a.cpu);
    threadsCpu.push_back(2 * ticks / b.cpu);
    processesCpu.push_back(2 * ticks / c.cpu);
  }
  const double o = median(one), t = median(threads), p = median(processes);
  std::printf("%s, %llu ticks per world, %d repeats, load average %s -> %s\n", name.c_str(),
              static_cast<unsigned long long>(ticks), repeats, before.c_str(), loadAverage().c_str());
  std::printf("  world-steps/s (median; per CPU second in parentheses):\n");
  std::printf("    1 world, 1 thread        %9.0f (%9.0f)\n", o, median(oneCpu));
  std::printf("    2 worlds, 2 threads      %9.0f (%9.0f)  %.2fx of 1 world\n", t, median(threadsCpu), t / o);
  std::printf("    2 worlds, 2 processes    %9.0f (%9.0f)  %.2fx of 1 world\n", p, median(processesCpu), p / o);
  std::printf("    threads / processes: %.2f (per CPU second %.2f)\n", t / p,
              median(threadsCpu) / median(processesCpu));
}

void perNetwork(const std::string& source, int repeats) {
  const sim::Scenario s = scenarioOf(source + "/scenarios/offline_obstacle_avoidance.xml");
  std::ifstream in(source + "/scenarios/nets/wall_follower.dot");
  std::stringstream text;
  text << in.rdbuf();
  const sim::OfflineEvolution::Evaluation e{text.str(), 7};
  const distributed::Work nothing = [](const std::string&) { return std::string(8, '\0'); };
  const distributed::Work evaluate = [&](const std::string& network) {
    const double score = sim::evaluateOffline(s, "avoider", {network, e.worldSeed});
    std::string out(8, '\0');
    std::memcpy(out.data(), &score, 8);
    return out;
  };
  const volatile std::sig_atomic_t go = 0;
  std::vector<std::string> answers;
  std::printf("per network sent to 1 worker process (.dot text of %zu bytes), load average %s\n", e.network.size(),
              loadAverage().c_str());
  for (int r = 0; r < repeats; ++r) {
    constexpr int kTrips = 5000, kEvaluations = 200;
    const std::vector<std::string> trips(kTrips, e.network);
    // CPU of both sides: this process's, and the worker's once waited for.
    const double self0 = cpuSeconds(RUSAGE_SELF), children0 = cpuSeconds(RUSAGE_CHILDREN);
    auto t0 = Clock::now();
    {
      sim::WorkerPool empty(1, nothing);
      for (const std::string& t : trips) empty.run({t}, answers, go);  // one at a time: a round trip each
    }
    const double trip = since(t0) / kTrips;
    const double tripCpu = (cpuSeconds(RUSAGE_SELF) - self0 + cpuSeconds(RUSAGE_CHILDREN) - children0) / kTrips;

    t0 = Clock::now();
    for (int k = 0; k < kEvaluations; ++k) sim::Simulation world(s, sim::RunOptions{"", 7});
    const double build = since(t0) / kEvaluations;

    double c0 = cpuSeconds(RUSAGE_SELF);
    for (int k = 0; k < kEvaluations; ++k) evaluate(e.network);
    const double here = (cpuSeconds(RUSAGE_SELF) - c0) / kEvaluations;
    c0 = cpuSeconds(RUSAGE_SELF) + cpuSeconds(RUSAGE_CHILDREN);
    {
      sim::WorkerPool worker(1, evaluate);
      for (int k = 0; k < kEvaluations; ++k) worker.run({e.network}, answers, go);
    }
    const double there = (cpuSeconds(RUSAGE_SELF) + cpuSeconds(RUSAGE_CHILDREN) - c0) / kEvaluations;
    std::printf(
        "  round trip %.1f us wall, %.1f us of CPU (both sides); building a fresh world %.2f ms; CPU of an "
        "evaluation %.2f ms in this process, %.2f ms through the worker (both sides)\n",
        1e6 * trip, 1e6 * tripCpu, 1e3 * build, 1e3 * here, 1e3 * there);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  const std::uint64_t ticks = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20000;
  if (repeats < 1 || ticks < 1) {
    std::fprintf(stderr, "usage: bench_offline [REPEATS >= 1] [TICKS >= 1]\n");
    return 2;
  }
  const std::string source = ANNEVO_SOURCE_DIR;
  lockCost("obstacle_avoidance.xml (1 e-puck)", source + "/scenarios/obstacle_avoidance.xml", repeats, ticks);
  lockCost("swarm_food_gathering.xml (4 e-pucks)", source + "/scenarios/swarm_food_gathering.xml", repeats, ticks / 4);
  perNetwork(source, repeats);
  return 0;
}
