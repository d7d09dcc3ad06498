// The benchmark runner (include/tasks/runner.h): N runs with derived seeds,
// evaluations to solve counted up to and including the first solver of a
// batch, the cap, results independent of the thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "annevo/error.h"
#include "annevo/rng.h"
#include "evo/factory.h"
#include "run_text.h"
#include "tasks/runner.h"

namespace {

// A task solved by a network whose first link weighs more than `threshold`
// (about 1 in 20 random-search networks with WeightRange 1 for 0.9). Fitness is that weight.
// Generalization is the link count (a stand-in score, to see it carried).
class FirstWeightTask final : public tasks::Task {
 public:
  explicit FirstWeightTask(double threshold) : threshold_(threshold) {}
  std::string name() const override { return "first-weight"; }
  evo::Problem problem() const override { return {2, 1, 1.0}; }
  tasks::Evaluation evaluate(const ann::RTNN& net) const override {
    const double w = net.links().empty() ? -1.0 : net.links()[0].weight;
    return {w, w > threshold_, 1};
  }
  std::optional<int> generalization(const ann::RTNN& net) const override { return static_cast<int>(net.linkcount()); }

 private:
  double threshold_;
};

// The index (from 1) of the first network of a random-search run with
// `seed` whose first weight passes `threshold`: the evaluations to solve.
std::uint64_t firstSolver(std::uint64_t seed, double threshold) {
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(
      "random-search", {{"PopulationSize", "1"}, {"WeightRange", "1"}}, FirstWeightTask(threshold).problem(), seed);
  for (std::uint64_t k = 1;; ++k) {
    const ann::RTNN& net = alg->nextRtnn(0.0);
    if (net.links()[0].weight > threshold) return k;
  }
}

tasks::RunConfig config(std::size_t runs, unsigned threads, std::string population = "7", annevo::ParamMap extra = {}) {
  annevo::ParamMap params = {{"PopulationSize", population}, {"WeightRange", "1"}};
  params.insert(extra.begin(), extra.end());
  tasks::RunConfig c{evo::AlgorithmSetup::fromText("random-search", params, FirstWeightTask(0.9).problem(), {"test"})};
  c.runs = runs;
  c.seed = 42;
  c.maxEvaluations = 10000;
  c.threads = threads;
  return c;
}

TEST(Runner, EvaluationsCountUpToAndIncludingTheFirstSolver) {
  const FirstWeightTask task(0.9);
  const std::vector<tasks::RunResult> results = tasks::runBenchmark(task, config(6, 1));
  ASSERT_EQ(results.size(), 6u);
  for (std::size_t r = 0; r < results.size(); ++r) {
    const tasks::RunResult& res = results[r];
    EXPECT_EQ(res.run, r);
    EXPECT_EQ(res.seed, annevo::deriveSeed(42, {r}));
    ASSERT_TRUE(res.solved);
    EXPECT_EQ(res.evaluations, firstSolver(res.seed, 0.9)) << "run " << r;
    EXPECT_EQ(res.generations, (res.evaluations - 1) / 7) << "generations completed before the winner's";
    ASSERT_TRUE(res.winner);
    EXPECT_GT(res.winner->links()[0].weight, 0.9);
    EXPECT_DOUBLE_EQ(res.bestFitness, res.winner->links()[0].weight);
    EXPECT_FALSE(res.generalization) << "not asked for";
  }
}

TEST(Runner, LaterSolversOfTheWinningBatchAreNotCounted) {
  // Threshold -1: every network solves; the batch's first one wins.
  const std::vector<tasks::RunResult> results = tasks::runBenchmark(FirstWeightTask(-1.0), config(3, 2, "50"));
  for (const tasks::RunResult& r : results) {
    EXPECT_TRUE(r.solved);
    EXPECT_EQ(r.evaluations, 1u);
    EXPECT_EQ(r.generations, 0u);
  }
}

TEST(Runner, UnsolvedRunsStopAtTheCapEvenInsideABatch) {
  tasks::RunConfig c = config(2, 1);
  c.maxEvaluations = 20;  // not a multiple of the batch size 7
  for (const tasks::RunResult& r : tasks::runBenchmark(FirstWeightTask(2.0), c)) {
    EXPECT_FALSE(r.solved);
    EXPECT_EQ(r.evaluations, 20u);
    EXPECT_EQ(r.generations, 2u);
    EXPECT_FALSE(r.winner);
    EXPECT_LT(r.bestFitness, 1.0);
    EXPECT_GT(r.bestFitness, 0.0);
  }
}

TEST(Runner, ResultsDoNotDependOnTheThreadCount) {
  const FirstWeightTask task(0.95);
  const std::vector<tasks::RunResult> one = tasks::runBenchmark(task, config(5, 1));
  for (unsigned threads : {2u, 3u, 8u}) {
    const std::vector<tasks::RunResult> many = tasks::runBenchmark(task, config(5, threads));
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t r = 0; r < one.size(); ++r) {
      EXPECT_EQ(many[r].seed, one[r].seed);
      EXPECT_EQ(many[r].evaluations, one[r].evaluations) << threads << " threads, run " << r;
      EXPECT_EQ(many[r].generations, one[r].generations);
      EXPECT_EQ(many[r].bestFitness, one[r].bestFitness);
      ASSERT_EQ(bool(many[r].winner), bool(one[r].winner));
      if (one[r].winner) {
        EXPECT_TRUE(many[r].winner->sameNetwork(*one[r].winner));
      }
    }
  }
}

// Several jobs in one pool (an experiment file's rows): each job's results
// are runBenchmark's for that job alone, for any thread count, and jobDone
// reports every job exactly once with its complete results.
TEST(Runner, JobsInOnePoolGiveEachJobsOwnResults) {
  const FirstWeightTask easy(0.8), hard(0.97);
  tasks::RunConfig a = config(3, 1), b = config(5, 1, "3"), c = config(2, 1);
  c.seed = 7;
  const std::vector<tasks::BenchmarkJob> jobs{{&easy, a, {}}, {&hard, b, {}}, {&easy, c, {}}};
  for (unsigned threads : {1u, 2u, 5u}) {
    std::vector<int> reported(jobs.size(), 0);
    std::mutex m;
    const auto all =
        tasks::runBenchmarks(jobs, threads, {}, [&](std::size_t j, const std::vector<tasks::RunResult>& r) {
          std::lock_guard lock(m);
          ++reported[j];
          EXPECT_EQ(r.size(), jobs[j].config.runs);
          for (const tasks::RunResult& res : r) EXPECT_GT(res.evaluations, 0u) << "job " << j << " not complete";
        });
    ASSERT_EQ(all.size(), jobs.size());
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      EXPECT_EQ(reported[j], 1) << "job " << j;
      const std::vector<tasks::RunResult> alone = tasks::runBenchmark(*jobs[j].task, jobs[j].config);
      ASSERT_EQ(all[j].size(), alone.size());
      for (std::size_t r = 0; r < alone.size(); ++r) {
        EXPECT_EQ(all[j][r].run, r);
        EXPECT_EQ(all[j][r].seed, alone[r].seed);
        EXPECT_EQ(all[j][r].evaluations, alone[r].evaluations) << threads << " threads, job " << j << " run " << r;
        EXPECT_EQ(all[j][r].bestFitness, alone[r].bestFitness);
      }
    }
  }
  EXPECT_TRUE(tasks::runBenchmarks({}, 2).empty());
}

// Known results (an earlier, shorter run of the same setting) are copied and
// not run again: the rest are run, and the whole equals a run from scratch.
// A job whose runs are all known is reported done without running anything.
TEST(Runner, KnownRunsAreCopiedAndTheRestRun) {
  const FirstWeightTask task(0.9);
  const tasks::RunConfig shorter = config(3, 1), longer = config(6, 1);
  const std::vector<tasks::RunResult> first = tasks::runBenchmark(task, shorter);
  const std::vector<tasks::RunResult> scratch = tasks::runBenchmark(task, longer);

  tasks::BenchmarkJob resumed{&task, longer, {}};
  for (const tasks::RunResult& r : first) resumed.known.push_back(r);
  resumed.known[1]->bestFitness = 42.0;  // a marker: copied, so run 1 is not run again
  tasks::BenchmarkJob complete{&task, shorter, resumed.known};
  std::vector<int> reported(2, 0);
  std::size_t runsCounted = 0;
  const auto all = tasks::runBenchmarks(
      {resumed, complete}, 2, [&](const tasks::Progress& p) { runsCounted = p.runs; },
      [&](std::size_t j, const std::vector<tasks::RunResult>&) { ++reported[j]; });
  EXPECT_EQ(reported, (std::vector<int>{1, 1}));
  EXPECT_EQ(runsCounted, 3u);  // only runs 3-5 of the first job were run
  ASSERT_EQ(all[0].size(), 6u);
  EXPECT_EQ(all[0][1].bestFitness, 42.0);
  for (std::size_t r = 0; r < 6; ++r) {
    EXPECT_EQ(all[0][r].run, r);
    EXPECT_EQ(all[0][r].seed, scratch[r].seed);
    EXPECT_EQ(all[0][r].evaluations, scratch[r].evaluations) << "run " << r;
    if (r != 1) {
      EXPECT_EQ(all[0][r].bestFitness, scratch[r].bestFitness) << "run " << r;
    }
  }
  EXPECT_EQ(all[1][1].bestFitness, 42.0);

  // A result with another run's seed is a programming error.
  tasks::BenchmarkJob wrong{&task, longer, {first[1]}};
  EXPECT_THROW(tasks::runBenchmarks({wrong}, 1), std::invalid_argument);
}

// A task that is not thread-safe (it keeps state in members) and records
// how many of its evaluations ever ran at once.
class StatefulTask final : public tasks::Task {
 public:
  std::string name() const override { return "stateful"; }
  evo::Problem problem() const override { return {2, 1, 1.0}; }
  tasks::Evaluation evaluate(const ann::RTNN& net) const override {
    const int now = ++inside_;
    for (int seen = mostAtOnce_.load(); now > seen && !mostAtOnce_.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // room for another thread to come in
    const double w = net.links().empty() ? -1.0 : net.links()[0].weight;
    --inside_;
    return {w, w > 0.95, 1};
  }
  bool threadSafe() const override { return false; }
  int mostAtOnce() const { return mostAtOnce_; }

 private:
  mutable std::atomic<int> inside_{0}, mostAtOnce_{0};
};

// The runner gives a task that is not thread-safe one thread, whatever it is
// asked for, in runBenchmark and in runOnce; the results are the same.
TEST(Runner, ATaskThatIsNotThreadSafeIsEvaluatedOnOneThread) {
  const StatefulTask task;
  const std::vector<tasks::RunResult> many = tasks::runBenchmark(task, config(6, 4, "16"));
  EXPECT_EQ(task.mostAtOnce(), 1);
  const tasks::RunResult one = testutil::runOnce(task, "random-search", {{"PopulationSize", "16"}}, 3, 500, 4);
  EXPECT_EQ(task.mostAtOnce(), 1);
  const std::vector<tasks::RunResult> serial = tasks::runBenchmark(task, config(6, 1, "16"));
  for (std::size_t r = 0; r < serial.size(); ++r) EXPECT_EQ(many[r].evaluations, serial[r].evaluations);
  EXPECT_GT(one.evaluations, 0u);
}

TEST(Runner, AnAbsurdThreadCountIsAUserErrorNotACrash) {
  EXPECT_EQ(tasks::resolveThreads(3), 3u);
  EXPECT_GE(tasks::resolveThreads(0), 1u);
  EXPECT_THROW(tasks::resolveThreads(tasks::kMaxThreads + 1), annevo::UserError);
  EXPECT_THROW(tasks::runBenchmark(FirstWeightTask(0.9), config(2, 100000)), annevo::UserError);
}

TEST(Runner, OneRunEvaluatingItsBatchesInParallelGivesTheSerialResult) {
  const FirstWeightTask task(0.99);
  const evo::ParamMap params = {{"PopulationSize", "64"}, {"WeightRange", "1"}};
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const tasks::RunResult serial = testutil::runOnce(task, "random-search", params, seed, 5000, 1);
    const tasks::RunResult parallel = testutil::runOnce(task, "random-search", params, seed, 5000, 3);
    EXPECT_EQ(serial.evaluations, firstSolver(seed, 0.99));
    EXPECT_EQ(parallel.evaluations, serial.evaluations);
    EXPECT_EQ(parallel.bestFitness, serial.bestFitness);
    ASSERT_TRUE(parallel.winner && serial.winner);
    EXPECT_TRUE(parallel.winner->sameNetwork(*serial.winner));
  }
}

TEST(Runner, GeneralizationIsScoredForSolvedRunsWhenAsked) {
  tasks::RunConfig c = config(3, 2, "7", {{"Hidden", "2"}});
  c.computeGeneralization = true;
  for (const tasks::RunResult& r : tasks::runBenchmark(FirstWeightTask(0.9), c)) {
    ASSERT_TRUE(r.solved);
    EXPECT_EQ(r.generalization, 2 * 2 + 2 * 1 + 2 * 1);  // link count of the winner
  }
}

TEST(Runner, ProgressReportsEveryRunAndEveryEvaluation) {
  std::vector<tasks::Progress> seen;
  const std::vector<tasks::RunResult> results =
      tasks::runBenchmark(FirstWeightTask(0.9), config(4, 2), [&](const tasks::Progress& p) { seen.push_back(p); });
  ASSERT_FALSE(seen.empty());
  std::uint64_t total = 0;
  for (const tasks::RunResult& r : results) total += r.evaluations;
  EXPECT_EQ(seen.back().runsDone, 4u);
  EXPECT_EQ(seen.back().runs, 4u);
  EXPECT_EQ(seen.back().evaluations, total);
}

TEST(Runner, UnknownAlgorithmAndBadParametersAreUserErrorsBeforeAnyRun) {
  // The algorithm's parameters are checked once, when the setup is made; a
  // RunConfig always holds a checked one.
  const evo::Problem problem = FirstWeightTask(0.9).problem();
  EXPECT_THROW(evo::AlgorithmSetup::fromText("hill-climbing", {}, problem, {"test"}), annevo::UserError);
  EXPECT_THROW(evo::AlgorithmSetup::fromText("random-search", {{"PopulationSize", "-3"}}, problem, {"test"}),
               annevo::UserError);
  // A combination is checked when the configs are read.
  EXPECT_THROW(
      evo::AlgorithmSetup::fromText("random-search", {{"Hidden", "0"}, {"DirectLinks", "false"}}, problem, {"test"}),
      annevo::UserError);
}

// NEAT's protocol: evaluate() never solves; the runner tests one champion
// per batch. Fitness is the first weight; the champion test passes when it
// exceeds `threshold`. Counts its champion tests.
class ChampionTask final : public tasks::Task {
 public:
  explicit ChampionTask(double threshold) : threshold_(threshold) {}
  std::string name() const override { return "champion"; }
  evo::Problem problem() const override { return {2, 1, 1.0}; }
  tasks::Evaluation evaluate(const ann::RTNN& net) const override { return {net.links()[0].weight, false, 1}; }
  bool testsChampion() const override { return true; }
  tasks::Evaluation championTest(const ann::RTNN& net) const override {
    ++tests_;
    return {0.0, net.links()[0].weight > threshold_, 1};
  }
  int tests() const { return tests_.load(); }

 private:
  double threshold_;
  mutable std::atomic<int> tests_{0};
};

TEST(Runner, TheChampionOfEachBatchIsTestedAndCountedUpToItsIndex) {
  // Random search, batches of 7: the first batch whose largest first weight
  // passes 0.9 wins, counted up to that network's index in its batch.
  const ChampionTask task(0.9);
  const tasks::RunResult r =
      testutil::runOnce(task, "random-search", {{"PopulationSize", "7"}, {"WeightRange", "1"}}, 3, 10000);
  ASSERT_TRUE(r.solved);
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(
      "random-search", {{"PopulationSize", "7"}, {"WeightRange", "1"}}, task.problem(), 3);
  std::uint64_t expected = 0;
  for (std::uint64_t before = 0;; before += 7) {
    const std::vector<ann::RTNN> batch = alg->ask();
    std::size_t best = 0;
    for (std::size_t i = 1; i < batch.size(); ++i)
      if (batch[i].links()[0].weight > batch[best].links()[0].weight) best = i;
    if (batch[best].links()[0].weight > 0.9) {
      expected = before + best + 1;
      break;
    }
    alg->tell(std::vector<double>(batch.size(), 0.0));
  }
  EXPECT_EQ(r.evaluations, expected);
  EXPECT_GT(r.winner->links()[0].weight, 0.9);
  EXPECT_EQ(r.generations, (expected - 1) / 7);
}

TEST(Runner, TheSameNetworkIsNotChampionTestedTwice) {
  // WeightRange 0: every network of every batch is the same; its one test
  // fails, and it is never tested again.
  const ChampionTask task(0.5);
  const tasks::RunResult r =
      testutil::runOnce(task, "random-search", {{"PopulationSize", "5"}, {"WeightRange", "0"}}, 1, 500);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.evaluations, 500u);
  EXPECT_EQ(task.tests(), 1);
}

TEST(Runner, EveryRunMeasuresItsCpuTime) {
  const std::vector<tasks::RunResult> results = tasks::runBenchmark(FirstWeightTask(0.9), config(4, 2));
  for (const tasks::RunResult& r : results) EXPECT_GT(r.cpuSeconds, 0.0);
  const tasks::Summary s = tasks::summarize(results);
  ASSERT_TRUE(s.cpuSecondsPerSolved);
  EXPECT_DOUBLE_EQ(*s.cpuSecondsPerSolved, s.cpuSeconds / static_cast<double>(s.solved));
}

TEST(Summary, StatisticsAreOverSolvedRunsWithTheMedianOfAnEvenCount) {
  std::vector<tasks::RunResult> runs(5);
  const std::uint64_t evals[] = {400, 100, 300, 200, 9999};
  for (std::size_t r = 0; r < 5; ++r) {
    runs[r].evaluations = evals[r];
    runs[r].solved = r != 4;  // the capped run is not in the statistics
    if (r < 2) runs[r].generalization = 200 + static_cast<int>(r) * 100;
  }
  const tasks::Summary s = tasks::summarize(runs);
  EXPECT_EQ(s.runs, 5u);
  EXPECT_EQ(s.solved, 4u);
  EXPECT_EQ(s.minEvaluations, 100u);
  EXPECT_EQ(s.maxEvaluations, 400u);
  EXPECT_EQ(s.meanEvaluations, 250.0);
  EXPECT_EQ(s.medianEvaluations, 250.0);
  EXPECT_EQ(s.generalized, 2u);
  EXPECT_EQ(s.meanGeneralization, 250.0);
  EXPECT_EQ(s.minGeneralization, 200);
  EXPECT_EQ(s.maxGeneralization, 300);

  runs.pop_back();
  runs.pop_back();  // three solved: 400, 100, 300
  EXPECT_EQ(tasks::summarize(runs).medianEvaluations, 300.0);
}

TEST(Summary, NoSolvedRunLeavesTheStatisticsEmpty) {
  std::vector<tasks::RunResult> runs(3);
  const tasks::Summary s = tasks::summarize(runs);
  EXPECT_EQ(s.solved, 0u);
  EXPECT_FALSE(s.minEvaluations);
  EXPECT_FALSE(s.meanEvaluations);
  EXPECT_FALSE(s.medianEvaluations);
}

}  // namespace
