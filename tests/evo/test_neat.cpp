// NEAT (thesis 4.3; include/evo/neat_genome.h, neat_species.h, neat.h):
// the thesis's figure 4.4 crossover, historical markings, distance,
// speciation, offspring allocation, mutation validity, determinism, XOR.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "evo/factory.h"
#include "evo/neat.h"
#include "run_text.h"
#include "tasks/registry.h"
#include "tasks/runner.h"

namespace {

using evo::ConnectionGene;
using evo::NeatGenome;
using evo::Problem;

ConnectionGene gene(int from, int to, double w, std::int64_t innovation, bool enabled = true) {
  ConnectionGene g;
  g.from = from;
  g.to = to;
  g.weight = w;
  g.enabled = enabled;
  g.innovation = innovation;
  return g;
}

// Figure 4.3/4.4 use nodes 1, 2 (inputs), 3, 4 (outputs), 5, 6 (hidden); our
// ids start at 0, so figure node k is id k - 1.
int fig(int node) { return node - 1; }

Problem twoByTwo() {
  Problem p;
  p.inputs = 2;
  p.outputs = 2;
  return p;
}

NeatGenome withNodes(std::vector<int> hiddenFigureNodes, std::vector<ConnectionGene> genes) {
  NeatGenome g;
  g.nodes = {{0, ann::NeuronType::Input},
             {1, ann::NeuronType::Input},
             {2, ann::NeuronType::Output},
             {3, ann::NeuronType::Output}};
  for (int h : hiddenFigureNodes) g.nodes.push_back({fig(h), ann::NeuronType::Hidden});
  g.genes = std::move(genes);
  return g;
}

// Parent 1 of figure 4.4 (the less fit one): innovations 1-6 and 9; its first
// gene (1 -> 3) is disabled, as in figure 4.3.
NeatGenome figureParent1() {
  return withNodes({5}, {gene(fig(1), fig(3), 0.35, 1, false), gene(fig(1), fig(4), 0.5, 2),
                         gene(fig(2), fig(3), -0.7, 3), gene(fig(2), fig(4), 0.66, 4), gene(fig(1), fig(5), -0.4, 5),
                         gene(fig(5), fig(3), 1.3, 6), gene(fig(2), fig(5), 0.4, 9)});
}

// Parent 2 (the fitter one): innovations 1-8 and 10. The thesis prints gene 10
// as 2 -> 6 again (a duplicate of gene 7); we use 1 -> 6, as in the NEAT paper's
// figure 4.
NeatGenome figureParent2() {
  return withNodes({5, 6},
                   {gene(fig(1), fig(3), 0.35, 1), gene(fig(1), fig(4), 0.3, 2), gene(fig(2), fig(3), -0.1, 3),
                    gene(fig(2), fig(4), 0.66, 4), gene(fig(1), fig(5), -0.2, 5), gene(fig(5), fig(3), 0.9, 6),
                    gene(fig(2), fig(6), 1.1, 7), gene(fig(6), fig(4), 0.7, 8), gene(fig(1), fig(6), 0.25, 10)});
}

TEST(NeatCrossover, Figure4_4_AveragedWeightsAndReenabledFirstGene) {
  evo::NeatCrossoverConfig config;
  config.averageWeightsProbability = 1.0;  // "connection weights were averaged"
  config.reenableProbability = 1.0;        // "the first gene was reenabled"
  annevo::Rng rng(7);
  const NeatGenome child = evo::neatCrossover(figureParent1(), 1.0, figureParent2(), 2.0, config, rng);

  // Matching genes 1-6 averaged; disjoint 7, 8 and excess 10 from the fitter
  // parent 2; parent 1's disjoint gene 9 is dropped.
  const std::vector<std::int64_t> innovations = {1, 2, 3, 4, 5, 6, 7, 8, 10};
  // Gene 6: (1.3 + 0.9) / 2 = 1.1 (the thesis's figure prints 1.2, which is no average of its parents).
  const std::vector<double> weights = {0.35, 0.4, -0.4, 0.66, -0.3, 1.1, 1.1, 0.7, 0.25};
  ASSERT_EQ(child.genes.size(), innovations.size());
  for (std::size_t k = 0; k < innovations.size(); ++k) {
    EXPECT_EQ(child.genes[k].innovation, innovations[k]);
    EXPECT_NEAR(child.genes[k].weight, weights[k], 1e-12) << "gene " << innovations[k];
    EXPECT_TRUE(child.genes[k].enabled) << "gene " << innovations[k];
  }
  EXPECT_EQ(child.genes[6].from, fig(2));
  EXPECT_EQ(child.genes[6].to, fig(6));
  EXPECT_EQ(child.hiddenIds(), (std::vector<int>{fig(5), fig(6)}));
  EXPECT_EQ(evo::checkNeatGenome(child, twoByTwo()), "");
}

TEST(NeatCrossover, GeneDisabledInAParentStaysDisabledWithoutReenabling) {
  evo::NeatCrossoverConfig config;
  config.reenableProbability = 0.0;
  annevo::Rng rng(3);
  const NeatGenome child = evo::neatCrossover(figureParent1(), 1.0, figureParent2(), 2.0, config, rng);
  EXPECT_FALSE(child.genes[0].enabled);
}

TEST(NeatCrossover, MatchingWeightsComeFromOneParentWhenNotAveraged) {
  evo::NeatCrossoverConfig config;
  config.averageWeightsProbability = 0.0;
  const NeatGenome a = figureParent1(), b = figureParent2();
  int fromA = 0, fromB = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    annevo::Rng rng(seed);
    const NeatGenome child = evo::neatCrossover(a, 1.0, b, 2.0, config, rng);
    const double w = child.genes[1].weight;  // innovation 2: 0.5 in a, 0.3 in b
    ASSERT_TRUE(w == 0.5 || w == 0.3);
    (w == 0.5 ? fromA : fromB)++;
  }
  EXPECT_GT(fromA, 5);
  EXPECT_GT(fromB, 5);
}

TEST(NeatCrossover, EqualFitnessTakesDisjointAndExcessGenesFromEitherParentAtRandom) {
  const NeatGenome a = figureParent1(), b = figureParent2();
  int with9 = 0, with10 = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    annevo::Rng rng(seed);
    const NeatGenome child = evo::neatCrossover(a, 1.0, b, 1.0, {}, rng);
    ASSERT_EQ(evo::checkNeatGenome(child, twoByTwo()), "");
    for (const ConnectionGene& g : child.genes) {
      with9 += g.innovation == 9;
      with10 += g.innovation == 10;
    }
  }
  EXPECT_GT(with9, 60);
  EXPECT_LT(with9, 140);
  EXPECT_GT(with10, 60);
  EXPECT_LT(with10, 140);
}

TEST(NeatInnovations, SameLinkInOneGenerationGetsTheSameNumber) {
  evo::InnovationRecord record(4, 5);
  const auto first = record.link(0, 3);
  EXPECT_EQ(record.link(1, 2), first + 1);
  EXPECT_EQ(record.link(0, 3), first);  // another genome, same mutation
  record.forgetMutations();             // next generation (NEAT paper)
  EXPECT_GT(record.link(0, 3), first + 1);
}

TEST(NeatInnovations, SplittingTheSameConnectionGivesTheSameNodeAndNumbers) {
  const Problem p = twoByTwo();
  annevo::Rng rng(1);
  NeatGenome a = evo::minimalNeatGenome(p, 1.0, rng), b = evo::minimalNeatGenome(p, 1.0, rng);
  // Leave one enabled gene (innovation 2: 0 -> 3) so that add-node must split it.
  for (NeatGenome* g : {&a, &b})
    for (ConnectionGene& c : g->genes) c.enabled = c.innovation == 2;
  evo::InnovationRecord record(4, 5);
  ASSERT_TRUE(evo::mutateNeatAddNode(a, record, rng));
  ASSERT_TRUE(evo::mutateNeatAddNode(b, record, rng));
  EXPECT_EQ(a.hiddenIds(), std::vector<int>{4});
  EXPECT_EQ(b.hiddenIds(), std::vector<int>{4});
  ASSERT_EQ(a.genes.size(), 6u);
  for (std::size_t k = 0; k < a.genes.size(); ++k) {
    EXPECT_EQ(a.genes[k].innovation, b.genes[k].innovation);
    EXPECT_EQ(a.genes[k].from, b.genes[k].from);
    EXPECT_EQ(a.genes[k].to, b.genes[k].to);
  }
  // 4.3.4: old link disabled, in -> new weight 1, new -> out the old weight.
  const ConnectionGene& old = a.genes[1];
  EXPECT_FALSE(old.enabled);
  EXPECT_EQ(a.genes[4].from, 0);
  EXPECT_EQ(a.genes[4].to, 4);
  EXPECT_EQ(a.genes[4].weight, 1.0);
  EXPECT_EQ(a.genes[5].from, 4);
  EXPECT_EQ(a.genes[5].to, 3);
  EXPECT_EQ(a.genes[5].weight, old.weight);
  EXPECT_EQ(a.genes[4].innovation, 5);
  EXPECT_EQ(a.genes[5].innovation, 6);
  // Re-enabled and split again in the same genome: a new node, new numbers.
  a.genes[1].enabled = true;
  for (ConnectionGene& c : a.genes) c.enabled = c.innovation == 2;
  ASSERT_TRUE(evo::mutateNeatAddNode(a, record, rng));
  EXPECT_EQ(a.hiddenIds(), (std::vector<int>{4, 5}));
  EXPECT_EQ(evo::checkNeatGenome(a, p), "");
}

TEST(NeatDistance, Equation4_6OnTheFigureParents) {
  // Against parent 2 (max innovation 10), parent 1's gene 9 is disjoint; against
  // parent 1 (max 9), parent 2's 7 and 8 are disjoint and 10 is excess.
  const evo::GeneComparison c = evo::compareNeatGenomes(figureParent1(), figureParent2(), 20);
  EXPECT_EQ(c.matching, 6u);
  EXPECT_EQ(c.disjoint, 3u);
  EXPECT_EQ(c.excess, 1u);
  // |0.5-0.3| + |-0.7+0.1| + |-0.4+0.2| + |1.3-0.9| = 1.4 over 6 matching genes.
  EXPECT_NEAR(c.weightDifference, 1.4 / 6.0, 1e-12);
  EXPECT_EQ(c.n, 1.0);              // both smaller than 20 genes
  evo::CompatibilityConfig config;  // c1 = c2 = 1, c3 = 0.4
  EXPECT_NEAR(evo::neatDistance(figureParent1(), figureParent2(), config), 1.0 + 3.0 + 0.4 * 1.4 / 6.0, 1e-12);
  // N = genes of the larger genome once they are not small.
  EXPECT_EQ(evo::compareNeatGenomes(figureParent1(), figureParent2(), 5).n, 9.0);
  EXPECT_EQ(evo::neatDistance(figureParent2(), figureParent2(), config), 0.0);
}

TEST(NeatSpeciation, SimilarGenomesShareASpeciesOthersFoundNewOnes) {
  const NeatGenome a = figureParent2();
  NeatGenome close = a;
  close.genes[0].weight += 0.5;            // distance 0.4 * 0.5 / 9
  const NeatGenome far = figureParent1();  // distance 4.09 > 3
  std::vector<evo::NeatSpecies> species;
  int nextId = 0;
  const std::vector<NeatGenome> population = {a, far, close, far};
  auto distance = [](const NeatGenome& x, const NeatGenome& y) { return evo::neatDistance(x, y, {}); };
  evo::speciate(species, std::vector<NeatGenome>{}, population, distance, 3.0, nextId, 0);
  ASSERT_EQ(species.size(), 2u);
  EXPECT_EQ(species[0].members, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(species[1].members, (std::vector<std::size_t>{1, 3}));
  // Next generation: represented by the previous generation's genomes; a
  // species that finds no member dies.
  evo::speciate(species, std::vector<NeatGenome>{far, a}, std::vector<NeatGenome>{far, far}, distance, 3.0, nextId, 1);
  ASSERT_EQ(species.size(), 1u);
  EXPECT_EQ(species[0].id, 0);
  EXPECT_EQ(species[0].members, (std::vector<std::size_t>{0, 1}));
}

TEST(NeatOffspring, AllocationIsProportionalAndSumsToThePopulationSize) {
  EXPECT_EQ(evo::allocateOffspring(std::vector<double>{1, 1, 1}, 10), (std::vector<std::size_t>{4, 3, 3}));
  EXPECT_EQ(evo::allocateOffspring(std::vector<double>{3, 1}, 8), (std::vector<std::size_t>{6, 2}));
  EXPECT_EQ(evo::allocateOffspring(std::vector<double>{0, 0}, 5), (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(evo::allocateOffspring(std::vector<double>{0, 2.5}, 7), (std::vector<std::size_t>{0, 7}));
  annevo::Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<double> shares(1 + rng.index(30));
    for (double& s : shares) s = rng.bernoulli(0.2) ? 0.0 : rng.uniform(0.0, 100.0);
    const std::size_t total = 1 + rng.index(500);
    const auto counts = evo::allocateOffspring(shares, total);
    ASSERT_EQ(std::accumulate(counts.begin(), counts.end(), std::size_t{0}), total);
  }
}

TEST(NeatOffspring, PlanKeepsChampionsOfLargeSpeciesAndFillsThePopulation) {
  // Species 0: members 0-6 (7 > 5: champion kept), species 1: members 7-9.
  std::vector<evo::NeatSpecies> species(2);
  species[0].members = {0, 1, 2, 3, 4, 5, 6};
  species[1].id = 1;
  species[1].members = {7, 8, 9};
  const std::vector<double> fitness = {1, 2, 9, 3, 4, 5, 6, 1, 1, 1};
  evo::PopulationProgress progress;
  annevo::Rng rng(5);
  const auto plans = evo::planReproduction(species, fitness, 10, 0, progress, {}, rng);
  ASSERT_EQ(plans.size(), 10u);
  // Mean fitness 30/7 vs 1: quotas 8.1 and 1.9 -> 8 and 2.
  std::size_t champions = 0;
  for (const auto& plan : plans) {
    if (plan.kind == evo::OffspringPlan::Kind::Champion) {
      ++champions;
      EXPECT_EQ(plan.mother, 2u);
    }
  }
  EXPECT_EQ(champions, 1u);  // species 1 has 3 members: no champion copy
  // Parents of species 0 are its best floor(0.2 * 7) + 1 = 2 members (2 and 6).
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_TRUE(plans[k].mother == 2 || plans[k].mother == 6);
  }
  EXPECT_EQ(species[0].bestFitness, 9.0);
  EXPECT_EQ(progress.bestFitness, 9.0);
}

TEST(NeatOffspring, StagnantSpeciesStopReproducing) {
  std::vector<evo::NeatSpecies> species(2);
  species[0].members = {0, 1};
  species[1].members = {2, 3};
  species[1].bestFitness = 100.0;  // never improves on its record
  species[1].lastImprovement = 0;
  evo::PopulationProgress progress;
  evo::ReproductionConfig config;
  config.populationDropoffAge = 0;
  annevo::Rng rng(1);
  const std::vector<double> fitness = {60, 2, 50, 50};  // species 1 does not hold the best
  const auto plans = evo::planReproduction(species, fitness, 4, 15, progress, config, rng);
  for (const auto& plan : plans) EXPECT_LT(plan.mother, 2u);
}

TEST(NeatMutation, StructuralMutationsKeepGenomesValidOver100000Mutations) {
  Problem p;
  p.inputs = 3;
  p.outputs = 2;
  annevo::Rng rng(2024);
  evo::InnovationRecord record(5, 7);
  evo::NeatMutationConfig config;
  std::vector<NeatGenome> pool;
  for (int k = 0; k < 20; ++k) pool.push_back(evo::minimalNeatGenome(p, 1.0, rng));
  evo::CommonConfig common;
  for (int step = 0; step < 100000; ++step) {
    NeatGenome& g = pool[rng.index(pool.size())];
    switch (rng.index(4)) {
      case 0:
        evo::mutateNeatAddNode(g, record, rng);
        break;
      case 1:
        evo::mutateNeatAddLink(g, record, config, rng);
        break;
      case 2:
        evo::mutateNeatWeights(g, config, rng);
        break;
      default: {
        const NeatGenome& other = pool[rng.index(pool.size())];
        g = evo::neatCrossover(g, rng.uniform(), other, rng.uniform(), {}, rng);
      }
    }
    if (step % 1000 == 0) record.forgetMutations();
    if (g.genes.size() > 40) g = evo::minimalNeatGenome(p, 1.0, rng);
    ASSERT_EQ(evo::checkNeatGenome(g, p), "") << "after mutation " << step;
    if (step % 10 == 0) {
      const ann::RTNN net = evo::decodeNeatGenome(g, p, common, 1.0);
      ASSERT_EQ(net.checkInvariants(), "") << "after mutation " << step;
    }
  }
}

TEST(NeatMutation, FeedForwardOnlyNeverClosesACycle) {
  Problem p;
  p.inputs = 2;
  p.outputs = 1;
  annevo::Rng rng(9);
  evo::InnovationRecord record(3, 3);
  evo::NeatMutationConfig config;
  config.allowRecurrent = false;
  NeatGenome g = evo::minimalNeatGenome(p, 1.0, rng);
  for (int k = 0; k < 300; ++k) {
    if (rng.bernoulli(0.3))
      evo::mutateNeatAddNode(g, record, rng);
    else
      evo::mutateNeatAddLink(g, record, config, rng);
  }
  // Topological order exists: repeatedly remove nodes without incoming genes.
  std::vector<ConnectionGene> genes = g.genes;
  std::vector<int> nodes;
  for (const auto& n : g.nodes) nodes.push_back(n.id);
  while (!nodes.empty()) {
    auto source = std::find_if(nodes.begin(), nodes.end(), [&](int n) {
      return std::none_of(genes.begin(), genes.end(), [n](const ConnectionGene& c) { return c.to == n; });
    });
    ASSERT_NE(source, nodes.end()) << "cycle found";
    const int n = *source;
    std::erase_if(genes, [n](const ConnectionGene& c) { return c.from == n; });
    nodes.erase(source);
  }
}

TEST(NeatDecode, EnabledGenesBecomeLinksWithScaledWeights) {
  evo::CommonConfig common;
  common.hiddenActivation = ann::Activation::Sigmoid;
  common.outputActivation = ann::Activation::Sigmoid;
  const ann::RTNN net = evo::decodeNeatGenome(figureParent1(), twoByTwo(), common, 4.9);
  EXPECT_EQ(net.hiddencount(), 1u);
  EXPECT_EQ(net.linkcount(), 6u);  // gene 1 is disabled
  EXPECT_FALSE(net.hasLink(fig(1), fig(3)));
  EXPECT_DOUBLE_EQ(net.weight(fig(5), fig(3)), 1.3 * 4.9);
  EXPECT_EQ(net.neuron(fig(5)).activation, ann::Activation::Sigmoid);
}

std::unique_ptr<evo::AbstractEvolutionAlgorithm> xorNeat(std::uint64_t seed) {
  const auto task = tasks::makeTask("xor", {});
  return evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(
      "neat", {{"HiddenActivation", "sigmoid"}, {"OutputActivation", "sigmoid"}, {"WeightScale", "4.9"}},
      task->problem(), seed);
}

TEST(NeatRun, SameSeedSameRunAndOnlineEqualsBatch) {
  const auto task = tasks::makeTask("xor", {});
  auto batch = xorNeat(42), again = xorNeat(42), online = xorNeat(42);
  double last = 0.0;
  for (int generation = 0; generation < 8; ++generation) {
    const auto nets = batch->ask();
    const auto nets2 = again->ask();
    ASSERT_EQ(nets.size(), 150u);  // NEAT paper population
    std::vector<double> fitness;
    for (std::size_t k = 0; k < nets.size(); ++k) {
      ASSERT_TRUE(nets[k].sameNetwork(nets2[k])) << "generation " << generation << " network " << k;
      fitness.push_back(task->evaluate(nets[k]).fitness);
    }
    // Online: one network at a time, handing in the fitness of the previous one.
    for (std::size_t k = 0; k < nets.size(); ++k) {
      const ann::RTNN& net = online->nextRtnn(last);
      ASSERT_TRUE(net.sameNetwork(nets[k])) << "online, generation " << generation << " network " << k;
      last = fitness[k];
    }
    batch->tell(fitness);
    again->tell(fitness);
  }
  EXPECT_EQ(batch->generation(), 8u);
}

TEST(NeatRun, DifferentSeedsDiffer) {
  auto a = xorNeat(1), b = xorNeat(2);
  EXPECT_FALSE(a->ask()[0].sameNetwork(b->ask()[0]));
}

TEST(NeatRun, SolvesXorWithSeveralSeedsWithTheShippedDefaults) {
  // The defaults are the NEAT paper's (sigmoid units, WeightScale 4.9).
  const auto task = tasks::makeTask("xor", {});
  for (std::uint64_t seed : {1, 2, 3}) {
    const tasks::RunResult r = testutil::runOnce(*task, "neat", {}, seed, 60000);
    EXPECT_TRUE(r.solved) << "seed " << seed << " best fitness " << r.bestFitness;
    if (r.solved) {
      EXPECT_TRUE(task->evaluate(*r.winner).solved);
      EXPECT_GT(r.winner->hiddencount(), 0u);  // XOR needs a hidden neuron
    }
  }
}

TEST(NeatParams, RejectsBadValuesByName) {
  const Problem p;
  try {
    evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm("neat", {{"AddNodeProbability", "1.5"}}, p, 1);
    FAIL() << "no error";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("AddNodeProbability"), std::string::npos);
  }
  EXPECT_THROW(evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm("neat", {{"InnovationMemory", "forever"}}, p, 1),
               annevo::UserError);
}

}  // namespace
