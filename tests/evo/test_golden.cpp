// Golden values (STYLE.md 4): one single-pole run (spv, seed 1) of every
// algorithm with its default parameters, pinned by its evaluation count, its
// generations and whether it solved. Any change to an algorithm, a task or the
// random streams that moves a result fails here; update a value only on
// purpose, saying in the commit why the run changed.
#include <gtest/gtest.h>

#include <map>

#include "evo/factory.h"
#include "run_text.h"
#include "tasks/registry.h"

namespace {

struct Golden {
  bool solved;
  std::uint64_t evaluations;
  std::size_t generations;
  annevo::ParamMap params = {};  // defaults but these
};

// The spv task maps the output linearly to the force: algorithms whose
// default output is a sigmoid (in [0, 1], for the literature's force mapping)
// run with the output activations named.
const std::map<std::string, Golden>& goldens() {
  static const std::map<std::string, Golden> g = {
      {"eant", {true, 677, 3}},
      {"gnarl-classic", {true, 881, 6}},
      {"gnarl-island", {true, 1108, 4}},
      // The thesis-era defaults (NEAT's own are the paper's sigmoid units).
      {"neat", {true, 344, 2, {{"HiddenActivation", "linear"}, {"OutputActivation", "linear"}, {"WeightScale", "1"}}}},
      {"one-neat", {true, 752, 3}},
      {"random-search", {true, 24, 0}},
      {"cma-es", {true, 168, 15, {{"OutputActivation", "tanh"}}}},
      {"cosyne", {true, 250, 5, {{"OutputActivation", "tanh"}}}},
  };
  return g;
}

}  // namespace

TEST(Golden, EveryAlgorithmHasAPinnedRun) {
  for (const evo::AlgorithmInfo& a : evo::EvolutionAlgorithmFactory::algorithms())
    EXPECT_TRUE(goldens().count(a.name)) << a.name << " has no golden run";
}

TEST(Golden, OneSinglePoleRunPerAlgorithmIsUnchanged) {
  const auto task = tasks::makeTask("spv", {});
  for (const auto& [name, golden] : goldens()) {
    const tasks::RunResult r = testutil::runOnce(*task, name, golden.params, /*seed=*/1, /*maxEvaluations=*/20000);
    // On purpose only: the new value is in the message.
    const std::string now = "now {" + std::string(r.solved ? "true" : "false") + ", " + std::to_string(r.evaluations) +
                            ", " + std::to_string(r.generations) + "}";
    EXPECT_EQ(r.solved, golden.solved) << name << ": " << now;
    EXPECT_EQ(r.evaluations, golden.evaluations) << name << ": " << now;
    EXPECT_EQ(r.generations, golden.generations) << name << ": " << now;
  }
}
