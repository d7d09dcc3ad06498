// The weight-only algorithms and their network (include/evo/recurrent_shape.h,
// cma_neuroes.h, cosyne.h): the fully recurrent shape against a direct
// computation, CoSyNE's permutation, burst mutation and batch sizes, and
// both algorithms on the double pole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "annevo/rng.h"
#include "evo/cma_neuroes.h"
#include "evo/cosyne.h"
#include "evo/factory.h"
#include "evo/recurrent_shape.h"
#include "tasks/registry.h"
#include "tasks/runner.h"

namespace {

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

TEST(RecurrentShape, CountsUnitsTimesInputsThresholdAndUnits) {
  // Double pole without velocities plus a bias input, one hidden unit:
  // 2 units x (4 inputs + threshold + 2 units) = 14; without thresholds 12;
  // Gomez's single unit (the output) without threshold: 5.
  const evo::Problem p{4, 1, 1.0};
  const auto sig = ann::Activation::Sigmoid;
  EXPECT_EQ(evo::RecurrentShape(p, {1, true}, sig, sig).parameters(), 14u);
  EXPECT_EQ(evo::RecurrentShape(p, {1, false}, sig, sig).parameters(), 12u);
  EXPECT_EQ(evo::RecurrentShape(p, {0, false}, sig, sig).parameters(), 5u);
}

// The slow twin: the fully recurrent net computed directly from the
// parameter layout, every unit from the inputs and the previous unit values.
TEST(RecurrentShape, TheRtnnIsTheFullyRecurrentNetComputedDirectly) {
  const evo::Problem p{3, 1, 1.0};
  for (const bool thresholds : {true, false}) {
    const evo::RecurrentShape shape(p, {2, thresholds}, ann::Activation::Tanh, ann::Activation::Sigmoid);
    annevo::Rng rng(7);
    std::vector<double> params(shape.parameters());
    for (double& w : params) w = rng.uniform(-2.0, 2.0);
    ann::RTNN net = shape.build(params);
    ASSERT_EQ(net.incount(), 3u);
    ASSERT_EQ(net.outcount(), 1u);
    EXPECT_EQ(net.hiddencount(), 3u) << "the output's twin and the two hidden units";
    const ann::CompiledNet model = ann::compile(net);
    ann::NetState state(model);

    std::vector<double> units(shape.units(), 0.0);  // previous values, outputs first
    for (int t = 0; t < 20; ++t) {
      const std::vector<double> in{std::sin(0.3 * t), std::cos(0.2 * t), 0.5};
      std::vector<double> next(units.size());
      for (std::size_t u = 0; u < units.size(); ++u) {
        const double* w = &params[u * shape.perUnit()];
        double sum = 0;
        for (std::size_t i = 0; i < 3; ++i) sum += w[i] * in[i];
        const double theta = thresholds ? w[3] : 0.0;
        const double* r = w + 3 + (thresholds ? 1 : 0);
        for (std::size_t v = 0; v < units.size(); ++v) sum += r[v] * units[v];
        next[u] = u == 0 ? logistic(sum - theta) : std::tanh(sum - theta);
      }
      units = next;
      double out = 0;
      ann::step(model, state, in, std::span<double>(&out, 1), ann::InputTiming::Immediate);
      EXPECT_NEAR(out, units[0], 1e-12) << "timestep " << t << " thresholds " << thresholds;
    }
  }
}

TEST(Cosyne, PermutationKeepsEverySubpopulationAPermutationAndLeavesTheOthers) {
  annevo::Rng rng(3);
  std::vector<double> w(40);
  for (std::size_t k = 0; k < w.size(); ++k) w[k] = static_cast<double>(k);
  std::vector<bool> eligible(40, true);
  for (std::size_t k = 30; k < 40; ++k) eligible[k] = false;  // the offspring
  for (const double p : {1.0, 0.5, 0.0}) {
    std::vector<double> permuted = w;
    evo::permuteMarked(permuted, eligible, p, rng);
    std::vector<double> sorted(permuted.begin(), permuted.begin() + 30);
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, std::vector<double>(w.begin(), w.begin() + 30)) << "p = " << p;
    EXPECT_EQ(std::vector<double>(permuted.begin() + 30, permuted.end()), std::vector<double>(w.begin() + 30, w.end()));
    std::size_t inPlace = 0;
    for (std::size_t k = 0; k < 30; ++k) inPlace += permuted[k] == w[k];
    if (p == 0.0) EXPECT_EQ(inPlace, 30u);
    if (p == 1.0) EXPECT_LT(inPlace, 10u) << "a uniform permutation of 30 leaves about one in place";
  }
}

// A fitness that ranks networks by their first weight: CoSyNE's state can
// be predicted from the one before.
std::vector<double> firstWeights(const std::vector<ann::RTNN>& nets) {
  std::vector<double> f;
  for (const ann::RTNN& n : nets) f.push_back(n.links().front().weight);
  return f;
}

TEST(Cosyne, EachGenerationKeepsTheBestMAsAPermutationAndAddsTwoQChildren) {
  // No mutation, no burst: after a generation each subpopulation holds a
  // permutation of its m best weights (by their networks' fitness) followed
  // by the 2q children.
  const evo::Problem p{4, 1, 1.0};
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(
      "cosyne", {{"MutationProbability", "0"}, {"Stagnation", "0"}}, p, 11);
  auto& cosyne = dynamic_cast<evo::Cosyne&>(*alg);
  const std::size_t m = 30, q = cosyne.parents();
  EXPECT_EQ(q, 7u);
  for (int g = 0; g < 5; ++g) {
    const std::vector<ann::RTNN> nets = alg->ask();
    EXPECT_EQ(nets.size(), g == 0 ? m : m + 2 * q) << "generation " << g;
    const std::vector<double> f = firstWeights(nets);
    std::vector<std::size_t> order(f.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] > f[b]; });
    std::vector<std::vector<double>> expected(cosyne.shape().parameters());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      for (std::size_t r = 0; r < m; ++r) expected[i].push_back(cosyne.subpopulation(i)[order[r]]);
      std::sort(expected[i].begin(), expected[i].end());
    }
    alg->tell(f);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const std::vector<double>& sub = cosyne.subpopulation(i);
      ASSERT_EQ(sub.size(), m + 2 * q);
      std::vector<double> survivors(sub.begin(), sub.begin() + static_cast<std::ptrdiff_t>(m));
      std::sort(survivors.begin(), survivors.end());
      EXPECT_EQ(survivors, expected[i]) << "subpopulation " << i << ", generation " << g;
    }
  }
}

TEST(Cosyne, StagnationBurstsEveryWeightAroundTheBestNetwork) {
  const evo::Problem p{4, 1, 1.0};
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm("cosyne", {{"Stagnation", "3"}}, p, 5);
  auto& cosyne = dynamic_cast<evo::Cosyne&>(*alg);
  // The same fitness for everyone: the phase's best never grows.
  std::vector<double> best;
  for (int g = 0; g < 3; ++g) {
    const std::vector<ann::RTNN> nets = alg->ask();
    if (g == 0) {
      for (std::size_t i = 0; i < cosyne.shape().parameters(); ++i) best.push_back(cosyne.subpopulation(i)[0]);
    }
    alg->tell(std::vector<double>(nets.size(), 1.0));
  }
  EXPECT_EQ(cosyne.bursts(), 1u);
  for (std::size_t i = 0; i < best.size(); ++i)
    for (double w : cosyne.subpopulation(i)) EXPECT_LE(std::fabs(w - best[i]), 10.0) << "Cauchy cut at 10";
}

TEST(Cosyne, TruncatedCauchyStaysWithinTen) {
  annevo::Rng rng(1);
  int beyondScale = 0;
  for (int k = 0; k < 20000; ++k) {
    const double v = evo::truncatedCauchy(0.3, rng);
    ASSERT_LE(std::fabs(v), 10.0);
    beyondScale += std::fabs(v) > 0.3;
  }
  EXPECT_NEAR(beyondScale / 20000.0, 0.5, 0.03) << "half a Cauchy's mass lies beyond its scale";
}

// Both algorithms solve the double pole without velocities as Gomez et al.
// set it up (variant cosyne), a few runs each, fixed seeds.
TEST(WeightEvolution, CmaEsAndCosyneBalanceTheNonMarkovDoublePole) {
  tasks::TaskOptions o;
  o.variant = "cosyne";
  const auto task = tasks::makeTask("dpnv", o);
  for (const char* algorithm : {"cma-es", "cosyne"}) {
    tasks::RunConfig c{evo::AlgorithmSetup::fromText(algorithm, {}, task->problem(), {"algorithm"})};
    c.runs = 3;
    c.seed = 1;
    c.maxEvaluations = 20000;
    c.threads = 1;
    const tasks::Summary s = tasks::summarize(tasks::runBenchmark(*task, c));
    EXPECT_GE(s.solved, 2u) << algorithm;
  }
}

TEST(WeightEvolution, CmaEsRestartsWithALargerPopulationWhenStuck) {
  const evo::Problem p{4, 1, 1.0};
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm("cma-es", {}, p, 2);
  const std::size_t first = alg->ask().size();
  EXPECT_EQ(first, 4u + static_cast<std::size_t>(std::floor(3.0 * std::log(14.0)))) << "14 parameters";
  alg->tell(std::vector<double>(first, 0.0));
  std::size_t size = first;
  for (int g = 0; g < 200 && size == first; ++g) {
    const std::size_t n = alg->ask().size();
    size = n;
    alg->tell(std::vector<double>(n, 0.0));
  }
  EXPECT_EQ(size, 2 * first);
  EXPECT_EQ(dynamic_cast<const evo::CmaNeuroEs&>(*alg).strategy().restarts(), 1u);
}

TEST(WeightEvolution, CmaEsRestartsWhenItsBestStallsForStallGenerations) {
  // A flat fitness: the best never improves after the first generation, so
  // StallGenerations = 5 restarts the run after 6 generations, long before
  // the tutorial's criteria; PopulationIncrease 1 keeps lambda.
  const evo::Problem p{4, 1, 1.0};
  auto alg = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(
      "cma-es", {{"StallGenerations", "5"}, {"PopulationIncrease", "1"}}, p, 2);
  const auto& cma = dynamic_cast<const evo::CmaNeuroEs&>(*alg);
  for (int g = 0; g < 7; ++g) {
    EXPECT_EQ(cma.strategy().restarts(), g < 6 ? 0u : 1u) << "generation " << g;
    const std::size_t n = alg->ask().size();
    EXPECT_EQ(n, 11u) << "4 + floor(3 ln 14), 14 parameters";
    alg->tell(std::vector<double>(n, 0.0));
  }
  EXPECT_EQ(cma.strategy().restarts(), 1u);
  EXPECT_EQ(cma.strategy().lastStop(), evo::CmaEsStop::NoProgress);
}

}  // namespace
