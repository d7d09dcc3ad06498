// Receiving a network from another robot (AbstractEvolutionAlgorithm::receive,
// docs/swarm-evolution.md): per algorithm, a taken network really enters what
// the next selection sees; a refused one changes nothing; the same receptions
// give the same run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "evo/eant.h"
#include "evo/factory.h"
#include "evo/gnarl.h"
#include "evo/neat.h"
#include "evo/one_neat.h"

namespace {

using ann::Activation;
using ann::RTNN;

const evo::Problem kProblem{3, 1, 1.0};

std::unique_ptr<evo::AbstractEvolutionAlgorithm> make(const std::string& name, std::uint64_t seed = 7,
                                                      std::string population = "6") {
  evo::ParamMap params{{"HiddenActivation", "tanh"}, {"OutputActivation", "tanh"}};
  if (name != "eant") params["PopulationSize"] = population;  // EANT's must hold mu * lambda
  return evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(name, params, kProblem, seed);
}

// A network no algorithm would make by chance: one tanh hidden neuron, weights
// 0.375, -0.625, 0.8125, 0.4375 (exact in binary, so / and * by a weight scale
// give them back).
RTNN foreignNet() {
  RTNN net(kProblem.inputs, kProblem.outputs, Activation::Tanh);
  const int h = net.addHiddenNeuron(Activation::Tanh, 0.0, 5000);
  net.addLink(0, h, 0.375);
  net.addLink(1, h, -0.625);
  net.addLink(h, 3, 0.8125);
  net.addLink(2, 3, 0.4375);
  return net;
}

// The outputs of `net` over a fixed input sequence (behaviour, whatever the ids).
std::vector<double> response(RTNN net) {
  net.resetNeuronStates();
  std::vector<double> out;
  double y = 0.0;
  for (int t = 0; t < 8; ++t) {
    const double in[3] = {std::sin(t * 0.7), std::cos(t * 1.3), t % 2 ? 1.0 : -0.5};
    net.timestep(in, std::span<double>(&y, 1));
    out.push_back(y);
  }
  return out;
}

bool behavesLike(const RTNN& a, const RTNN& b) {
  const std::vector<double> ra = response(a), rb = response(b);
  for (std::size_t i = 0; i < ra.size(); ++i)
    if (std::abs(ra[i] - rb[i]) > 1e-12) return false;
  return true;
}

// Fitness of a network in these tests: a deterministic function of its weights.
double score(const RTNN& net) {
  double s = 0.0;
  for (const ann::Link& l : net.links()) s += std::abs(l.weight);
  return 0.5 / (1.0 + s);  // in (0, 0.5]: below the 0.9 the foreign net is sent with
}

std::vector<double> scores(const std::vector<RTNN>& batch) {
  std::vector<double> f;
  for (const RTNN& n : batch) f.push_back(score(n));
  return f;
}

// Runs `generations` ask/tell rounds; before the tell of round `at` the
// foreign net is offered (at < 0: never). Returns every network asked, as text.
std::vector<std::vector<double>> run(const std::string& name, int generations, int at, double senderFitness = 0.9) {
  auto a = make(name);
  std::vector<std::vector<double>> seen;
  for (int g = 0; g < generations; ++g) {
    const std::vector<RTNN> batch = a->ask();
    if (g == at) EXPECT_TRUE(a->receive(foreignNet(), senderFitness, 12));
    for (const RTNN& n : batch) seen.push_back(response(n));
    a->tell(scores(batch));
  }
  return seen;
}

TEST(Receive, IslandGnarlEvaluatesAMigrantNextAndDropsItsWorst) {
  auto a = make("gnarl-island");
  auto& island = dynamic_cast<evo::GnarlIsland&>(*a);
  // Evaluate a few members so the population carries fitnesses.
  for (int i = 0; i < 8; ++i) a->tell(scores(a->ask()));
  const std::vector<RTNN> batch = a->ask();
  ASSERT_TRUE(a->receive(foreignNet(), 0.9, 3));
  EXPECT_EQ(a->receivedCount(), 1u);
  a->tell(scores(batch));
  EXPECT_EQ(island.population().size(), 6u);
  // The migrant is the next network evaluated, carrying its sender's fitness.
  ASSERT_TRUE(island.population().front().fitness.has_value());
  EXPECT_EQ(*island.population().front().fitness, 0.9);
  EXPECT_TRUE(island.population().front().net.sameNetwork(foreignNet()));
  EXPECT_TRUE(a->ask().front().sameNetwork(foreignNet()));
}

TEST(Receive, ClassicGnarlRanksAReceivedNetAmongTheParents) {
  // A good sender's net survives as a parent and has an offspring.
  auto a = make("gnarl-classic");
  auto& gnarl = dynamic_cast<evo::GnarlClassic&>(*a);
  std::vector<RTNN> batch = a->ask();
  ASSERT_TRUE(a->receive(foreignNet(), 0.9, 40));
  a->tell(scores(batch));
  ASSERT_EQ(gnarl.population().size(), 6u);
  EXPECT_TRUE(gnarl.population().front().net.sameNetwork(foreignNet()));  // the best parent
  EXPECT_EQ(*gnarl.population().front().fitness, 0.9);
  // Survivors are not evaluated again: the next batch is the three offspring.
  EXPECT_EQ(a->ask().size(), 3u);

  // A poor sender's net is ranked too, and not selected.
  auto b = make("gnarl-classic");
  auto& poor = dynamic_cast<evo::GnarlClassic&>(*b);
  batch = b->ask();
  ASSERT_TRUE(b->receive(foreignNet(), -1.0, 40));
  b->tell(scores(batch));
  ASSERT_EQ(poor.population().size(), 6u);
  for (const auto& m : poor.population()) EXPECT_FALSE(m.net.sameNetwork(foreignNet()));
}

TEST(Receive, NeatAndOneNeatSpeciateTheReceivedNetIntoTheNextGeneration) {
  for (const std::string name : {"neat", "one-neat"}) {
    SCOPED_TRACE(name);
    auto a = make(name);
    std::vector<RTNN> batch = a->ask();
    ASSERT_EQ(batch.size(), 6u);
    ASSERT_TRUE(a->receive(foreignNet(), 0.9, 1));
    a->tell(scores(batch));
    batch = a->ask();
    // One more member for one generation: the received net, as it behaves.
    ASSERT_EQ(batch.size(), 7u);
    EXPECT_EQ(std::count_if(batch.begin(), batch.end(), [](const RTNN& n) { return behavesLike(n, foreignNet()); }),
              1);
    std::size_t members = 0, species = 0;
    if (name == "neat") {
      for (const evo::NeatSpecies& s : dynamic_cast<evo::Neat&>(*a).species()) members += s.members.size();
      species = dynamic_cast<evo::Neat&>(*a).species().size();
    } else {
      for (const evo::NeatSpecies& s : dynamic_cast<evo::OneNeat&>(*a).species()) members += s.members.size();
      species = dynamic_cast<evo::OneNeat&>(*a).species().size();
    }
    EXPECT_EQ(members, 7u);  // it is in a species
    EXPECT_GE(species, 1u);
    // The generation after is PopulationSize again.
    a->tell(scores(batch));
    EXPECT_EQ(a->ask().size(), 6u);
  }
}

TEST(Receive, OneNeatKeepsTheSendersNeuronIds) {
  auto a = make("one-neat");
  std::vector<RTNN> batch = a->ask();
  ASSERT_TRUE(a->receive(foreignNet(), 0.9, 1));
  a->tell(scores(batch));
  batch = a->ask();
  EXPECT_EQ(std::count_if(batch.begin(), batch.end(),
                          [](const RTNN& n) {
                            return n.hasNeuron(5000) && n.linkcount() == 4 && n.weight(5000, 3) == 0.8125 &&
                                   behavesLike(n, foreignNet());
                          }),
            1);
}

std::unique_ptr<evo::AbstractEvolutionAlgorithm> makeEant(evo::ParamMap params) {
  params["HiddenActivation"] = "tanh";
  params["OutputActivation"] = "tanh";
  return evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm("eant", params, kProblem, 7);
}

// The members of an EANT population that are the foreign net (as it behaves).
std::size_t foreignMembers(const evo::AbstractEvolutionAlgorithm& a) {
  std::size_t n = 0;
  for (const evo::EANT::Member& m : dynamic_cast<const evo::Eant&>(a).population().members())
    n += behavesLike(m.genome.toRtnn(Activation::Tanh, Activation::Tanh), foreignNet());
  return n;
}

// Networks of a batch with the foreign net's structure (1 hidden neuron, 4
// links; EANT's own initial genomes here have 7 links).
std::size_t withForeignShape(const std::vector<RTNN>& batch) {
  return static_cast<std::size_t>(std::count_if(
      batch.begin(), batch.end(), [](const RTNN& n) { return n.hiddencount() == 1 && n.linkcount() == 4; }));
}

TEST(Receive, EantRanksAReceivedNetAmongTheParents) {
  // Defaults: mu 10, lambda 20, PopulationSize 230, ES exploitation.
  auto a = makeEant({});
  const std::vector<RTNN> batch = a->ask();
  ASSERT_EQ(batch.size(), 230u);
  EXPECT_EQ(withForeignShape(batch), 0u);
  ASSERT_TRUE(a->receive(foreignNet(), 0.9, 40));
  EXPECT_EQ(foreignMembers(*a), 0u);  // not before the next selection
  a->tell(scores(batch));
  // It is the best member now, with its sender's fitness, not evaluated
  // again, a new structure (age 0, one generation lived) ...
  const auto& members = dynamic_cast<const evo::Eant&>(*a).population().members();
  ASSERT_EQ(members.size(), 230u);
  EXPECT_TRUE(behavesLike(members.front().genome.toRtnn(Activation::Tanh, Activation::Tanh), foreignNet()));
  EXPECT_EQ(members.front().fitness, 0.9);
  EXPECT_TRUE(members.front().evaluated);
  EXPECT_EQ(members.front().age, 1u);
  EXPECT_EQ(foreignMembers(*a), 1u);
  // ... and a parent: lambda of the next batch are its mutated offspring.
  const std::vector<RTNN> next = a->ask();
  ASSERT_EQ(next.size(), 200u);
  EXPECT_EQ(withForeignShape(next), 20u);
  for (const RTNN& n : next)
    if (withForeignShape({n}) == 1) {
      EXPECT_FALSE(behavesLike(n, foreignNet()));
    }

  // A poor sender's net is ranked too, and not selected.
  auto b = makeEant({});
  const std::vector<RTNN> other = b->ask();
  ASSERT_TRUE(b->receive(foreignNet(), -1.0, 40));
  b->tell(scores(other));
  EXPECT_EQ(foreignMembers(*b), 0u);
  EXPECT_EQ(withForeignShape(b->ask()), 0u);
}

// True if `net` has links with all four weights of the foreign net (EANT's
// own weights are drawn from U[-1, 1]; structural mutation keeps weights).
bool carriesForeignWeights(const RTNN& net) {
  for (const double w : {0.375, -0.625, 0.8125, 0.4375})
    if (std::none_of(net.links().begin(), net.links().end(), [w](const ann::Link& l) { return l.weight == w; }))
      return false;
  return true;
}

TEST(Receive, EantProtectsAReceivedStructureInExplorationForMGenerations) {
  // Every generation explores (N = 1): the best half survives, and members
  // younger than M generations. A poor received net survives with M = 80 and
  // has a structurally mutated clone;
  // with M = 1 it is dropped.
  for (const std::string M : {"80", "1"}) {
    SCOPED_TRACE("M = " + M);
    auto a = makeEant({{"N", "1"}, {"M", M}, {"mu", "2"}, {"lambda", "3"}, {"PopulationSize", "10"}});
    const std::vector<RTNN> batch = a->ask();
    ASSERT_TRUE(a->receive(foreignNet(), -1.0, 40));
    a->tell(scores(batch));
    const auto& members = dynamic_cast<const evo::Eant&>(*a).population().members();
    EXPECT_EQ(std::count_if(members.begin(), members.end(),
                            [](const evo::EANT::Member& m) { return m.evaluated && m.fitness == -1.0; }),
              M == "80" ? 1 : 0);
    const std::vector<RTNN> next = a->ask();  // the clones
    EXPECT_EQ(std::count_if(next.begin(), next.end(), carriesForeignWeights), M == "80" ? 1 : 0);
  }
}

TEST(Receive, EantWithCmaEsGivesAReceivedBestNetAStrategy) {
  // The first exploitation generation starts one CMA-ES per best-mu member
  // (sigma CmaStepSize): the received net, the best, is one of them.
  auto a = makeEant({{"Exploitation", "cma-es"}, {"mu", "3"}, {"lambda", "4"}, {"PopulationSize", "20"}});
  const std::vector<RTNN> batch = a->ask();
  ASSERT_TRUE(a->receive(foreignNet(), 0.9, 40));
  a->tell(scores(batch));
  const std::vector<RTNN> next = a->ask();
  ASSERT_EQ(next.size(), 12u);
  EXPECT_EQ(withForeignShape(next), 4u);
}

TEST(Receive, TheSameReceptionsGiveTheSameRunAndChangeIt) {
  for (const std::string name : {"gnarl-classic", "gnarl-island", "neat", "one-neat", "eant"}) {
    SCOPED_TRACE(name);
    const int rounds = name == "gnarl-island" ? 30 : 6;
    const auto with = run(name, rounds, 2), again = run(name, rounds, 2), without = run(name, rounds, -1);
    EXPECT_EQ(with, again);
    EXPECT_NE(with, without);
  }
}

TEST(Receive, RefusedNetworksChangeNothing) {
  RTNN wrongShape(4, 1, Activation::Tanh);
  wrongShape.addLink(0, 4, 1.0);
  RTNN nanWeight = foreignNet();  // EANT cannot convert it (a genome's weights are finite)
  nanWeight.setWeight(0, 5000, std::nan(""));
  for (const evo::AlgorithmInfo& info : evo::EvolutionAlgorithmFactory::algorithms()) {
    SCOPED_TRACE(info.name);
    auto a = make(info.name);
    auto b = make(info.name);
    for (int g = 0; g < 4; ++g) {
      const std::vector<RTNN> batch = a->ask(), other = b->ask();
      EXPECT_FALSE(a->receive(wrongShape, 0.9, 1));
      EXPECT_FALSE(a->receive(foreignNet(), std::nan(""), 1));
      if (info.name == "eant") {
        EXPECT_FALSE(a->receive(nanWeight, 0.9, 1));
      }
      ASSERT_EQ(batch.size(), other.size());
      for (std::size_t i = 0; i < batch.size(); ++i) EXPECT_TRUE(batch[i].sameNetwork(other[i]));
      a->tell(scores(batch));
      b->tell(scores(other));
    }
    EXPECT_EQ(a->receivedCount(), 0u);
  }
}

TEST(Receive, FixedShapeAndPopulationFreeAlgorithmsRefuse) {
  for (const std::string name : {"random-search", "cma-es", "cosyne"}) {
    SCOPED_TRACE(name);
    auto a = make(name);
    a->ask();
    EXPECT_FALSE(a->receive(foreignNet(), 0.9, 1));
    EXPECT_EQ(a->receivedCount(), 0u);
  }
}

TEST(Receive, AtMostAPopulationWaits) {
  std::vector<std::unique_ptr<evo::AbstractEvolutionAlgorithm>> algorithms;
  algorithms.push_back(make("gnarl-island", 7, "3"));
  algorithms.push_back(makeEant({{"mu", "1"}, {"lambda", "2"}, {"PopulationSize", "3"}}));
  for (const auto& a : algorithms) {
    SCOPED_TRACE(a->name());
    a->ask();
    EXPECT_TRUE(a->receive(foreignNet(), 0.9, 1));
    EXPECT_TRUE(a->receive(foreignNet(), 0.8, 1));
    EXPECT_TRUE(a->receive(foreignNet(), 0.7, 1));
    EXPECT_FALSE(a->receive(foreignNet(), 0.6, 1));
    EXPECT_EQ(a->receivedCount(), 3u);
  }
}

}  // namespace
