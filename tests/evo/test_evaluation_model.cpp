// evaluationsAfter() (include/evo/algorithm.h): driven by ask()/tell() with
// random fitnesses, every algorithm's told networks at each completed
// generation lie in the range it states, and the range is a single number
// where the population model fixes the batch sizes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "annevo/rng.h"
#include "evo/factory.h"

namespace {

struct Case {
  std::string algorithm;
  evo::ParamMap params;
  bool exact;  // the model fixes every generation's size
  std::size_t generations = 60;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.algorithm;
  for (const auto& [k, v] : c.params) *os << " " << k << "=" << v;
}

class EvaluationModel : public testing::TestWithParam<Case> {};

TEST_P(EvaluationModel, ToldNetworksLieInTheStatedRangeAtEveryGeneration) {
  const Case& c = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto algorithm = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(c.algorithm, c.params, {}, seed);
    annevo::Rng fitness(seed + 100);
    std::uint64_t told = 0;
    bool spread = false;  // some generation's range is wider than one number
    for (int batch = 0; batch < 400 && algorithm->generation() < c.generations; ++batch) {
      const std::size_t before = algorithm->generation();
      const std::vector<ann::RTNN> nets = algorithm->ask();
      std::vector<double> f(nets.size());
      // Coarse fitness values: ties, plateaus and improvements all happen.
      for (double& v : f) v = static_cast<double>(fitness.index(5)) + 0.1 * static_cast<double>(batch / 10);
      algorithm->tell(f);
      told += nets.size();
      if (algorithm->generation() == before) continue;
      const auto range = algorithm->evaluationsAfter(algorithm->generation());
      EXPECT_LE(range.min, told) << "seed " << seed << ", generation " << algorithm->generation();
      EXPECT_GE(range.max, told) << "seed " << seed << ", generation " << algorithm->generation();
      if (c.exact) EXPECT_EQ(range.min, range.max) << "generation " << algorithm->generation();
      spread = spread || range.min != range.max;
    }
    EXPECT_GE(algorithm->generation(), 5u);
    if (!c.exact) EXPECT_TRUE(spread) << "a bounded model whose range never opened";
    EXPECT_EQ(algorithm->evaluationsAfter(0).max, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Algorithms, EvaluationModel,
    testing::Values(
        Case{"random-search", {{"PopulationSize", "7"}}, true}, Case{"gnarl-classic", {{"PopulationSize", "9"}}, true},
        Case{"gnarl-island", {{"PopulationSize", "6"}}, true}, Case{"neat", {{"PopulationSize", "15"}}, true},
        Case{"one-neat", {{"PopulationSize", "15"}}, true}, Case{"cosyne", {{"PopulationSize", "8"}}, true},
        Case{"cosyne", {{"PopulationSize", "8"}, {"Stagnation", "1"}}, true},
        Case{"cosyne", {{"PopulationSize", "8"}, {"Stagnation", "2"}}, true},
        Case{"eant", {{"mu", "2"}, {"lambda", "3"}, {"N", "3"}, {"PopulationSize", "11"}}, false},
        Case{"eant", {{"mu", "2"}, {"lambda", "3"}, {"N", "3"}, {"M", "1"}, {"PopulationSize", "11"}}, true},
        Case{"eant", {{"mu", "2"}, {"lambda", "3"}, {"N", "1"}, {"M", "0"}, {"PopulationSize", "11"}}, true},
        // Every member young enough to stay: the population doubles.
        Case{"eant", {{"mu", "2"}, {"lambda", "3"}, {"N", "1"}, {"PopulationSize", "11"}}, false, 8},
        Case{"eant",
             {{"mu", "2"}, {"lambda", "3"}, {"N", "3"}, {"PopulationSize", "11"}, {"Exploitation", "cma-es"}},
             false},
        Case{"cma-es", {{"PopulationSize", "4"}, {"StallGenerations", "2"}}, false},
        Case{"cma-es", {{"PopulationSize", "4"}, {"Restarts", "0"}}, true},
        Case{"cma-es", {{"PopulationSize", "4"}, {"PopulationIncrease", "1"}}, true}),
    [](const testing::TestParamInfo<Case>& info) {
      return std::to_string(info.index) + "_" + [&] {
        std::string n = info.param.algorithm;
        for (char& ch : n)
          if (ch == '-') ch = '_';
        return n;
      }();
    });

}  // namespace
