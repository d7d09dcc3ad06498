// The benchmark runner (include/tasks/runner.h).
#include "tasks/runner.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_set>

#include "annevo/error.h"
#include "annevo/rng.h"
#include "evo/factory.h"

namespace tasks {

namespace {

// A fixed set of helper threads that, together with the calling thread, run
// fn(0..n-1) for one batch at a time. Used to evaluate the networks of one
// batch in parallel; each index writes only its own result slot.
class BatchPool {
 public:
  explicit BatchPool(unsigned helpers) {
    for (unsigned h = 0; h < helpers; ++h) threads_.emplace_back([this] { helperLoop(); });
  }
  ~BatchPool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  BatchPool(const BatchPool&) = delete;
  BatchPool& operator=(const BatchPool&) = delete;

  unsigned helpers() const { return static_cast<unsigned>(threads_.size()); }

  // Runs fn(i) for every i in [0, n) and returns when all are done; rethrows
  // the first exception any call threw.
  void forEach(std::size_t n, const std::function<void(std::size_t)>& fn) {
    {
      std::lock_guard lock(mutex_);
      job_ = &fn;
      count_ = n;
      next_.store(0);
      active_ = threads_.size();
      error_ = nullptr;
      ++epoch_;
    }
    wake_.notify_all();
    drain(fn, n);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void drain(const std::function<void(std::size_t)>& fn, std::size_t n) {
    for (std::size_t i = next_.fetch_add(1); i < n; i = next_.fetch_add(1)) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }

  void helperLoop() {
    std::uint64_t seen = 0;
    for (;;) {
      const std::function<void(std::size_t)>* job = nullptr;
      std::size_t n = 0;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || epoch_ != seen; });
        if (stop_) return;
        seen = epoch_;
        job = job_;
        n = count_;
      }
      drain(*job, n);
      std::lock_guard lock(mutex_);
      if (--active_ == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::size_t active_ = 0;
  std::uint64_t epoch_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

// CPU seconds the calling thread has used.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A fingerprint of a network's structure and parameters (runner.h step 5:
// the same network is not champion-tested twice).
std::uint64_t fingerprint(const ann::RTNN& net) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  auto mix = [&h](std::uint64_t v) { h = annevo::deriveSeed(h, {v}); };
  auto bits = [](double d) {
    std::uint64_t b = 0;
    std::memcpy(&b, &d, sizeof b);
    return b;
  };
  for (const ann::Neuron& n : net.neurons()) {
    mix(static_cast<std::uint64_t>(n.id) << 8 | static_cast<std::uint64_t>(n.activation));
    mix(bits(n.theta));
  }
  for (const ann::Link& l : net.links()) {
    mix(static_cast<std::uint64_t>(static_cast<std::uint32_t>(l.from)) << 32 | static_cast<std::uint32_t>(l.to));
    mix(bits(l.weight));
  }
  return h;
}

// One run (runner.h, steps 1-5). `onBatch` gets the networks counted per batch.
RunResult runWith(const Task& task, const evo::AlgorithmSetup& setup, std::uint64_t seed, std::uint64_t maxEvaluations,
                  BatchPool* pool, bool computeGeneralization, const std::function<void(std::uint64_t)>& onBatch) {
  assert(maxEvaluations >= 1);  // checked where the user wrote it
  const double cpuStart = threadCpuSeconds();
  const std::thread::id runThread = std::this_thread::get_id();
  std::atomic<double> helperCpu{0.0};  // evaluations done on helper threads
  RunResult result;
  result.seed = seed;
  const std::unique_ptr<evo::AbstractEvolutionAlgorithm> algorithm = setup.make(seed);

  bool anyCounted = false;
  std::vector<Evaluation> evals;
  std::vector<double> fitness;
  std::unordered_set<std::uint64_t> tested;  // champions tested (step 5)
  while (result.evaluations < maxEvaluations) {
    std::vector<ann::RTNN> batch = algorithm->ask();
    const std::size_t counted =
        static_cast<std::size_t>(std::min<std::uint64_t>(batch.size(), maxEvaluations - result.evaluations));

    // Evaluate the batch (up to the cap). Serially we may stop at the first
    // solver; in parallel all are evaluated. The scan below is the same.
    evals.assign(counted, Evaluation{});
    if (pool && pool->helpers() > 0 && counted > 1) {
      pool->forEach(counted, [&](std::size_t i) {
        if (std::this_thread::get_id() == runThread) {
          evals[i] = task.evaluate(batch[i]);
          return;
        }
        const double t0 = threadCpuSeconds();
        evals[i] = task.evaluate(batch[i]);
        const double used = threadCpuSeconds() - t0;
        for (double old = helperCpu.load(); !helperCpu.compare_exchange_weak(old, old + used);) {
        }
      });
    } else {
      for (std::size_t i = 0; i < counted; ++i) {
        evals[i] = task.evaluate(batch[i]);
        if (evals[i].solved) break;
      }
    }

    // Scan in order: the earliest solver of the batch wins.
    std::size_t used = counted;
    std::optional<std::size_t> winner;
    for (std::size_t i = 0; i < counted; ++i) {
      if (!anyCounted || evals[i].fitness > result.bestFitness) result.bestFitness = evals[i].fitness;
      anyCounted = true;
      if (evals[i].solved) {
        winner = i;
        used = i + 1;
        break;
      }
    }
    // Step 5: the batch's champion not tested before gets the success test.
    if (task.testsChampion() && counted > 0) {
      std::optional<std::size_t> champion;
      std::uint64_t championPrint = 0;
      for (std::size_t i = 0; i < counted; ++i) {
        if (champion && !(evals[i].fitness > evals[*champion].fitness)) continue;
        const std::uint64_t print = fingerprint(batch[i]);
        if (tested.count(print)) continue;
        champion = i;
        championPrint = print;
      }
      if (champion) {
        tested.insert(championPrint);
        if (task.championTest(batch[*champion]).solved) {
          winner = *champion;
          used = *champion + 1;
        }
      }
    }
    result.evaluations += used;
    if (onBatch) onBatch(used);

    if (winner) {
      result.solved = true;
      result.winner = std::move(batch[*winner]);
      break;
    }
    if (counted < batch.size()) break;  // cut at the cap: the batch is not told
    fitness.resize(counted);
    for (std::size_t i = 0; i < counted; ++i) fitness[i] = evals[i].fitness;
    algorithm->tell(fitness);
  }
  result.generations = algorithm->generation();
  if (computeGeneralization && result.winner) result.generalization = task.generalization(*result.winner);
  result.cpuSeconds = threadCpuSeconds() - cpuStart + helperCpu.load();
  return result;
}

}  // namespace

unsigned resolveThreads(unsigned threads) {
  if (threads > kMaxThreads)
    throw annevo::UserError("threads = " + std::to_string(threads) + ": expected 0 (all cores) to " +
                            std::to_string(kMaxThreads));
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

RunResult runOnce(const Task& task, const evo::AlgorithmSetup& algorithm, std::uint64_t seed,
                  std::uint64_t maxEvaluations, unsigned threads, bool computeGeneralization) {
  unsigned t = resolveThreads(threads);
  if (!task.threadSafe()) t = 1;
  std::optional<BatchPool> pool;
  if (t > 1) pool.emplace(t - 1);
  return runWith(task, algorithm, seed, maxEvaluations, pool ? &*pool : nullptr, computeGeneralization, {});
}

std::vector<RunResult> runBenchmark(const Task& task, const RunConfig& config, const ProgressCallback& progress) {
  auto all = runBenchmarks({BenchmarkJob{&task, config, {}}}, config.threads, progress);
  return std::move(all.front());
}

RunResult runPending(const std::vector<BenchmarkJob>& jobs, PendingRun p, unsigned threads) {
  const RunConfig& config = jobs.at(p.job).config;
  RunResult result = runOnce(*jobs[p.job].task, config.algorithm, annevo::deriveSeed(config.seed, {p.run}),
                             config.maxEvaluations, threads, config.computeGeneralization);
  result.run = p.run;
  return result;
}

namespace {

// The default executor: this process's threads. `outer` workers take whole
// runs; each evaluates its batches on `inner` threads (itself plus inner - 1
// helpers).
class ThreadExecutor final : public RunExecutor {
 public:
  void execute(const std::vector<BenchmarkJob>& jobs, const std::vector<PendingRun>& pending, unsigned threads,
               const std::function<void(std::uint64_t)>& evaluations,
               const std::function<void(std::size_t, RunResult&&)>& finished) override {
    const unsigned outer = static_cast<unsigned>(std::min<std::size_t>(threads, pending.size()));
    const unsigned inner = std::max(1u, threads / outer);
    std::mutex mutex;  // serialises the callbacks
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(pending.size());
    auto worker = [&] {
      std::optional<BatchPool> pool;
      if (inner > 1) pool.emplace(inner - 1);
      for (std::size_t k = next.fetch_add(1); k < pending.size(); k = next.fetch_add(1)) {
        const auto [j, r] = pending[k];
        const RunConfig& config = jobs[j].config;
        try {
          RunResult result =
              runWith(*jobs[j].task, config.algorithm, annevo::deriveSeed(config.seed, {r}), config.maxEvaluations,
                      pool ? &*pool : nullptr, config.computeGeneralization, [&](std::uint64_t n) {
                        std::lock_guard lock(mutex);
                        evaluations(n);
                      });
          result.run = r;
          std::lock_guard lock(mutex);
          finished(k, std::move(result));
        } catch (...) {
          errors[k] = std::current_exception();
        }
      }
    };
    if (outer == 1) {
      worker();
    } else {
      std::vector<std::thread> workers;
      for (unsigned w = 0; w < outer; ++w) workers.emplace_back(worker);
      for (std::thread& t : workers) t.join();
    }
    for (const std::exception_ptr& e : errors)
      if (e) std::rethrow_exception(e);
  }
};

}  // namespace

std::vector<std::vector<RunResult>> runBenchmarks(
    const std::vector<BenchmarkJob>& jobs, unsigned threadCount, const ProgressCallback& progress,
    const std::function<void(std::size_t, const std::vector<RunResult>&)>& jobDone, RunExecutor* executor,
    const std::function<void(std::size_t, const RunResult&)>& runDone) {
  std::vector<PendingRun> pending;  // job-major
  std::vector<std::vector<RunResult>> results(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const RunConfig& config = jobs[j].config;
    results[j].resize(config.runs);
    for (std::size_t r = 0; r < config.runs; ++r) {
      if (r < jobs[j].known.size() && jobs[j].known[r]) {
        if (jobs[j].known[r]->seed != annevo::deriveSeed(config.seed, {r}))
          throw std::invalid_argument("runBenchmarks: known result of run " + std::to_string(r) +
                                      " has another seed than the run");
        results[j][r] = *jobs[j].known[r];
        results[j][r].run = r;
      } else {
        pending.push_back({j, r});
      }
    }
  }
  std::vector<std::size_t> remaining(jobs.size(), 0);
  for (const PendingRun& p : pending) ++remaining[p.job];
  if (jobDone)
    for (std::size_t j = 0; j < jobs.size(); ++j)
      if (remaining[j] == 0) jobDone(j, results[j]);
  if (pending.empty()) return results;

  unsigned threads = resolveThreads(threadCount);
  for (std::size_t j = 0; j < jobs.size(); ++j)
    if (remaining[j] > 0 && !jobs[j].task->threadSafe()) threads = 1;  // every evaluation on this thread

  Progress state;
  state.runs = pending.size();
  auto evaluations = [&](std::uint64_t n) {
    state.evaluations += n;
    if (progress) progress(state);
  };
  auto finished = [&](std::size_t k, RunResult&& result) {
    const std::size_t j = pending[k].job;
    results[j][pending[k].run] = std::move(result);
    ++state.runsDone;
    if (runDone) runDone(j, results[j][pending[k].run]);
    if (--remaining[j] == 0 && jobDone) jobDone(j, results[j]);
    if (progress) progress(state);
  };
  ThreadExecutor local;
  (executor ? *executor : static_cast<RunExecutor&>(local)).execute(jobs, pending, threads, evaluations, finished);
  return results;
}

Summary summarize(const std::vector<RunResult>& results) {
  Summary s;
  s.runs = results.size();
  std::vector<std::uint64_t> evals;
  std::vector<int> gen;
  for (const RunResult& r : results) {
    if (!r.solved) continue;
    evals.push_back(r.evaluations);
    if (r.generalization) gen.push_back(*r.generalization);
  }
  s.solved = evals.size();
  if (!evals.empty()) {
    std::sort(evals.begin(), evals.end());
    s.minEvaluations = evals.front();
    s.maxEvaluations = evals.back();
    double sum = 0;
    for (std::uint64_t e : evals) sum += static_cast<double>(e);
    s.meanEvaluations = sum / static_cast<double>(evals.size());
    const std::size_t m = evals.size() / 2;
    s.medianEvaluations = evals.size() % 2 ? static_cast<double>(evals[m])
                                           : 0.5 * (static_cast<double>(evals[m - 1]) + static_cast<double>(evals[m]));
  }
  for (const RunResult& r : results) s.cpuSeconds += r.cpuSeconds;
  if (s.solved > 0) s.cpuSecondsPerSolved = s.cpuSeconds / static_cast<double>(s.solved);
  s.generalized = gen.size();
  if (!gen.empty()) {
    s.minGeneralization = *std::min_element(gen.begin(), gen.end());
    s.maxGeneralization = *std::max_element(gen.begin(), gen.end());
    double sum = 0;
    for (int g : gen) sum += g;
    s.meanGeneralization = sum / static_cast<double>(gen.size());
  }
  return s;
}

}  // namespace tasks
