// EANT genomes from RTNNs (evo::EANT::Genome::fromRtnn, docs/eant.md
// "Genomes from an RTNN"): the decoded network of the converted genome
// computes bit for bit what the RTNN computes, for random networks and for
// networks GNARL, NEAT and EANT made; the genome is a valid CGE genome of the
// documented shape; networks with non-finite numbers are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "annevo/rng.h"
#include "evo/eant.h"
#include "evo/factory.h"

namespace {

using namespace evo::EANT;
using ann::Activation;
using ann::InputTiming;
using ann::RTNN;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Steps both networks from zero states on the same 100 random input vectors;
// success if every output of every step has the same bits.
::testing::AssertionResult sameOutputs(RTNN a, RTNN b, InputTiming timing, std::uint64_t seed) {
  a.resetNeuronStates();
  b.resetNeuronStates();
  annevo::Rng rng(seed);
  std::vector<double> in(a.incount()), ya(a.outcount()), yb(b.outcount());
  for (int t = 0; t < 100; ++t) {
    for (double& x : in) x = rng.uniform(-2.0, 2.0);
    a.timestep(in, ya, timing);
    b.timestep(in, yb, timing);
    for (std::size_t o = 0; o < ya.size(); ++o)
      if (!sameBits(ya[o], yb[o]))
        return ::testing::AssertionFailure() << "step " << t << " output " << o << ": " << ya[o] << " vs " << yb[o];
  }
  return ::testing::AssertionSuccess();
}

// Hidden neurons with a path to an output (the ones a genome keeps).
std::size_t liveHidden(const RTNN& net) {
  std::set<int> live;
  for (std::size_t o = 0; o < net.outcount(); ++o) live.insert(static_cast<int>(net.incount() + o));
  for (bool grew = true; grew;) {
    grew = false;
    for (const ann::Link& l : net.links())
      if (live.count(l.to) && net.neuron(l.from).type == ann::NeuronType::Hidden && live.insert(l.from).second)
        grew = true;
  }
  return live.size() - net.outcount();
}

// Converts `net`, decodes the genome with the net's activations, and checks
// the genome's shape and the decoded outputs with both input timings.
void expectExactConversion(const RTNN& net, std::uint64_t seed) {
  const Activation output = net.neuron(static_cast<int>(net.incount())).activation;
  Activation hidden = Activation::Tanh;
  for (const ann::Neuron& n : net.neurons())
    if (n.type == ann::NeuronType::Hidden) hidden = n.activation;
  std::string why;
  const std::optional<Genome> g = Genome::fromRtnn(net, 0.25, &why);
  ASSERT_TRUE(g) << why;
  ASSERT_EQ(g->validate(), "");
  EXPECT_EQ(g->linkOrder(), LinkOrder::Genes);
  // Every live hidden neuron once as a node gene, every other link a jumper
  // or input gene: as many connections as the RTNN's live links.
  EXPECT_EQ(g->nodeCount(), net.outcount() + liveHidden(net));
  for (const AnyGene& gene : g->genes()) EXPECT_EQ(base(gene).learningRate, 0.25);
  const RTNN decoded = g->toRtnn(hidden, output);
  EXPECT_EQ(decoded.checkInvariants(), "");
  EXPECT_EQ(decoded.hiddencount(), liveHidden(net));
  EXPECT_EQ(decoded.linkcount(), g->size() - net.outcount());  // every gene but the outputs' is a link
  EXPECT_TRUE(sameOutputs(net, decoded, InputTiming::Latched, seed));
  EXPECT_TRUE(sameOutputs(net, decoded, InputTiming::Immediate, seed + 1));
}

// A random RTNN: hidden neurons with scattered ids and thresholds, links of
// every kind the RTNN allows (input -> any, hidden -> any, self-loops,
// cycles) added in random order; some hidden neurons may be dead.
RTNN randomNet(annevo::Rng& rng, Activation hidden, Activation output) {
  const std::size_t inputs = 1 + rng.index(4), outputs = 1 + rng.index(3), hiddenCount = rng.index(12);
  RTNN net(inputs, outputs, output);
  for (std::size_t o = 0; o < outputs; ++o) net.setTheta(static_cast<int>(inputs + o), rng.uniform(-1.0, 1.0));
  std::vector<int> ids;
  for (std::size_t h = 0; h < hiddenCount; ++h)
    ids.push_back(net.addHiddenNeuron(hidden, rng.uniform(-1.0, 1.0), static_cast<int>(100 + 7 * h + rng.index(5))));
  std::vector<int> all;
  for (const ann::Neuron& n : net.neurons()) all.push_back(n.id);
  const std::size_t tries = rng.index(4 * all.size() + 1);
  for (std::size_t k = 0; k < tries; ++k) {
    const int from = all[rng.index(all.size())], to = all[rng.index(all.size())];
    if (net.canLink(from, to)) net.addLink(from, to, rng.uniform(-3.0, 3.0));
  }
  return net;
}

TEST(EantFromRtnn, RandomNetworksConvertExactly) {
  annevo::Rng rng(20261222);
  const Activation kinds[] = {Activation::Tanh, Activation::Sigmoid, Activation::Linear};
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE("network " + std::to_string(k));
    const RTNN net = randomNet(rng, kinds[k % 3], kinds[(k / 3) % 3]);
    ASSERT_EQ(net.checkInvariants(), "");
    expectExactConversion(net, static_cast<std::uint64_t>(k));
  }
}

// The networks an algorithm asks to be evaluated over `generations`
// generations on a 3-input, 2-output problem (fitness: a deterministic
// function of the weights).
std::vector<RTNN> madeBy(const std::string& name, evo::ParamMap params, int generations) {
  params["HiddenActivation"] = "tanh";
  params["OutputActivation"] = "sigmoid";
  auto a = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(name, params, evo::Problem{3, 2, 1.0}, 11);
  std::vector<RTNN> all;
  for (int g = 0; g < generations; ++g) {
    const std::vector<RTNN> batch = a->ask();
    std::vector<double> fitness;
    for (const RTNN& n : batch) {
      double s = static_cast<double>(n.hiddencount());
      for (const ann::Link& l : n.links()) s += std::sin(3.0 * l.weight);
      fitness.push_back(s);
      all.push_back(n);
    }
    a->tell(fitness);
  }
  return all;
}

void expectAllExact(const std::vector<RTNN>& nets, std::size_t minHidden) {
  std::size_t withHidden = 0;
  for (std::size_t k = 0; k < nets.size(); ++k) {
    SCOPED_TRACE("network " + std::to_string(k));
    withHidden += nets[k].hiddencount() >= minHidden;
    expectExactConversion(nets[k], k);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(withHidden, nets.size() / 4);  // the test saw grown structures
}

TEST(EantFromRtnn, GnarlMadeNetworksConvertExactly) {
  expectAllExact(madeBy("gnarl-classic", {{"PopulationSize", "20"}}, 40), 2);
}

TEST(EantFromRtnn, NeatMadeNetworksConvertExactly) {
  expectAllExact(madeBy("neat", {{"PopulationSize", "20"}}, 40), 1);
}

TEST(EantFromRtnn, EantMadeNetworksConvertExactly) {
  // Exploration every second generation, so structures grow and get jumpers.
  const std::vector<RTNN> nets =
      madeBy("eant", {{"mu", "3"}, {"lambda", "4"}, {"PopulationSize", "16"}, {"N", "2"}}, 24);
  expectAllExact(nets, 3);
}

// The output of `net` after 3 steps of inputs all 1.
double afterThreeSteps(RTNN net) {
  const std::vector<double> in(net.incount(), 1.0);
  std::vector<double> out(net.outcount());
  for (int t = 0; t < 3; ++t) net.timestep(in, out);
  return out[0];
}

TEST(EantFromRtnn, ALinkOrderTheSumsDependOnIsKept) {
  // Output 2 sums input 0, input 1, hidden 3 in this order: with inputs 1,
  // (1e17 - 1e17) + 1 = 1, while summing the tree link first (the thesis's
  // toRtnn order) gives (1 + 1e17) - 1e17 = 0.
  RTNN net(2, 1, Activation::Linear);
  const int h = net.addHiddenNeuron(Activation::Linear, -1.0, 3);  // state 1: no inputs, threshold -1
  net.addLink(0, 2, 1e17);
  net.addLink(1, 2, -1e17);
  net.addLink(h, 2, 1.0);
  const Genome g = *Genome::fromRtnn(net, 0.5);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_TRUE(std::holds_alternative<InputGene>(g.genes()[1]));
  EXPECT_TRUE(std::holds_alternative<InputGene>(g.genes()[2]));
  EXPECT_TRUE(std::holds_alternative<NodeGene>(g.genes()[3]));
  EXPECT_EQ(afterThreeSteps(net), 1.0);
  EXPECT_EQ(afterThreeSteps(g.toRtnn(Activation::Linear, Activation::Linear)), 1.0);
  EXPECT_TRUE(sameOutputs(net, g.toRtnn(Activation::Linear, Activation::Linear), InputTiming::Latched, 1));
  // The same genes decoded in the thesis's order give 0: the order matters.
  const RTNN thesisOrder = Genome::fromGenes(2, 1, g.genes()).toRtnn(Activation::Linear, Activation::Linear);
  EXPECT_EQ(afterThreeSteps(thesisOrder), 0.0);
}

TEST(EantFromRtnn, JumpersAreForwardFromDeeperNodesElseRecurrent) {
  // a and b feed output 1 (depth 1), c feeds a (depth 2). c -> b goes from
  // depth 2 to 1: forward; a -> c from 1 to 2 and b -> b: recurrent. d has
  // no path to the output and is left out.
  RTNN net(1, 1, Activation::Tanh);
  const int a = net.addHiddenNeuron(Activation::Tanh, 0.125, 10);
  const int b = net.addHiddenNeuron(Activation::Tanh, -0.25, 20);
  const int c = net.addHiddenNeuron(Activation::Tanh, 0.5, 30);
  const int d = net.addHiddenNeuron(Activation::Tanh, 0.0, 40);
  net.addLink(0, c, 0.5);
  net.addLink(c, a, 0.75);
  net.addLink(a, 1, -1.5);
  net.addLink(b, 1, 0.625);
  net.addLink(c, b, 0.375);
  net.addLink(a, c, -0.875);
  net.addLink(b, b, 0.25);
  net.addLink(a, d, 1.0);
  const Genome g = *Genome::fromRtnn(net, 0.5);
  ASSERT_EQ(g.validate(), "");
  EXPECT_EQ(g.nodeCount(), 4u);  // the output, a, c, b (prefix order); not d
  std::vector<std::pair<int, int>> forward, recurrent;
  for (const AnyGene& gene : g.genes())
    if (const auto* j = std::get_if<JumperGene>(&gene))
      (j->jType == JumperType::Forward ? forward : recurrent).emplace_back(j->sourceId, j->targetId);
  EXPECT_EQ(forward, (std::vector<std::pair<int, int>>{{2, 3}}));            // c -> b
  EXPECT_EQ(recurrent, (std::vector<std::pair<int, int>>{{1, 2}, {3, 3}}));  // a -> c, b -> b
  const int depths[] = {0, 1, 2, 1};
  const double thresholds[] = {0.0, 0.125, 0.5, -0.25};
  for (int id = 0; id < 4; ++id) {
    EXPECT_EQ(g.node(id).depth, depths[id]) << id;
    EXPECT_EQ(g.node(id).threshold, thresholds[id]) << id;
  }
  expectExactConversion(net, 5);
}

TEST(EantFromRtnn, OffspringOfAConvertedGenomeStayValidAndKeepItsThresholds) {
  annevo::Rng rng(3);
  StructuralConfig structural;
  for (int k = 0; k < 50; ++k) {
    Genome g = *Genome::fromRtnn(randomNet(rng, Activation::Tanh, Activation::Tanh), 0.5);
    std::vector<double> thresholds;
    for (std::size_t id = 0; id < g.nodeCount(); ++id) thresholds.push_back(g.node(static_cast<int>(id)).threshold);
    for (int m = 0; m < 10; ++m) {
      g = g.mutatedClone(m % 2 == 0, rng, 0.01, structural);
      ASSERT_EQ(g.validate(), "");
      EXPECT_EQ(g.linkOrder(), LinkOrder::Genes);
      EXPECT_EQ(g.toRtnn(Activation::Tanh, Activation::Tanh).checkInvariants(), "");
    }
    for (std::size_t id = 0; id < thresholds.size(); ++id)
      EXPECT_EQ(g.node(static_cast<int>(id)).threshold, thresholds[id]);  // new nodes get 0, old ones keep theirs
  }
}

TEST(EantFromRtnn, NonFiniteWeightsOrThresholdsAreRefused) {
  RTNN net(2, 1, Activation::Tanh);
  net.addLink(0, 2, std::numeric_limits<double>::quiet_NaN());
  std::string why;
  EXPECT_FALSE(Genome::fromRtnn(net, 0.5, &why));
  EXPECT_NE(why.find("link 0 -> 2 has a weight that is not finite"), std::string::npos) << why;
  RTNN theta(2, 1, Activation::Tanh);
  theta.setTheta(2, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(Genome::fromRtnn(theta, 0.5, &why));
  EXPECT_NE(why.find("neuron 2 has a threshold that is not finite"), std::string::npos) << why;
}

}  // namespace
