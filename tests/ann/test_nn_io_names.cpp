// Names of input and output neurons in .dot files (docs/dot-format.md
// "Names"): they read back, show in pictures, keep the inputs and outputs in
// id order in every layout, and files without names still read.
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "annevo/rng.h"

using ann::Activation;
using ann::NeuronNames;
using ann::NNInput;
using ann::NNOutput;
using ann::RTNN;

namespace {

// A robot-sized net: 12 inputs, 2 outputs, hidden neurons, many crossing links.
RTNN crossingNet(std::uint64_t seed) {
  annevo::Rng rng(seed);
  RTNN net(12, 2, Activation::Tanh);
  std::vector<int> hidden;
  for (int h = 0; h < 5; ++h) hidden.push_back(net.addHiddenNeuron(Activation::Tanh, 0.0));
  for (int k = 0; k < 40; ++k) {
    const bool fromInput = rng.bernoulli(0.7);
    const int from = fromInput ? static_cast<int>(rng.index(12)) : hidden[rng.index(hidden.size())];
    const int to = rng.bernoulli(0.5) ? 12 + static_cast<int>(rng.index(2)) : hidden[rng.index(hidden.size())];
    if (!net.hasLink(from, to)) net.addLink(from, to, rng.normal(0.0, 1.0));
  }
  return net;
}

NeuronNames robotNames() {
  NeuronNames n;
  for (int i = 0; i < 8; ++i) n.inputs.push_back("ir" + std::to_string(i));
  n.inputs.insert(n.inputs.end(), {"food.left", "food.centre", "food.right", "bias"});
  n.outputs = {"wheel.left", "wheel.right"};
  return n;
}

// The y coordinate Graphviz gave node `id` in a laid-out dot text.
std::vector<double> nodeY(const std::string& laidOut, int count) {
  Agraph_t* g = agmemread(laidOut.c_str());
  EXPECT_NE(g, nullptr);
  std::vector<double> ys;
  for (int id = 0; id < count; ++id) {
    Agnode_t* n = agnode(g, const_cast<char*>(std::to_string(id).c_str()), 0);
    double x = 0, y = 0;
    EXPECT_EQ(std::sscanf(agget(n, const_cast<char*>("pos")), "%lf,%lf", &x, &y), 2);
    ys.push_back(y);
  }
  agclose(g);
  return ys;
}

}  // namespace

TEST(NnNames, NamesReadBackAndReSaveToTheSameBytes) {
  const RTNN net = crossingNet(1);
  const std::string text = NNOutput::toDot(net, robotNames());
  EXPECT_NE(text.find("0 [type=\"input\", activation=\"linear\", theta=\"0\", name=\"ir0\", label=\"ir0\"]"),
            std::string::npos)
      << text;
  NeuronNames back;
  const RTNN loaded = NNInput::readFromString(text, "named.dot", &back);
  EXPECT_TRUE(loaded.sameNetwork(net));
  EXPECT_EQ(back, robotNames());
  EXPECT_EQ(NNOutput::toDot(loaded, back), text);
}

TEST(NnNames, FilesWithoutNamesStillRead) {
  NeuronNames names{{"stale"}, {"stale"}};
  const RTNN net = NNInput::readFromFile(std::string(ANNEVO_SOURCE_DIR) + "/examples/nets/xor.dot", &names);
  EXPECT_EQ(net.incount(), 2u);
  EXPECT_TRUE(names.empty());
  // Some neurons named, others not: the unnamed ones read back as "".
  const std::string partial =
      "digraph { annevo_format=1; incount=2; outcount=1;\n"
      "  0 [type=input, name=x]; 1 [type=input]; 2 [type=output, activation=linear, name=y]; 0 -> 2 [w=1]; }\n";
  NNInput::readFromString(partial, "partial.dot", &names);
  EXPECT_EQ(names, (NeuronNames{{"x", ""}, {"y"}}));
}

TEST(NnNames, PicturesShowTheNames) {
  const std::string svg = NNOutput::outputToBuffer(crossingNet(2), "svg", false, robotNames());
  for (const char* name : {">ir0<", ">ir7<", ">food.left<", ">bias<", ">wheel.left<", ">wheel.right<"})
    EXPECT_NE(svg.find(name), std::string::npos) << name;
}

// The inputs are drawn top to bottom in id order, and so are the outputs,
// however the links cross (without the layout edges dot reorders them).
TEST(NnNames, InputsAndOutputsKeepTheirOrderInEveryLayout) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::string laidOut = NNOutput::outputToBuffer(crossingNet(seed), "dot", true, robotNames());
    const std::vector<double> y = nodeY(laidOut, 14);
    for (int id = 1; id < 12; ++id) EXPECT_GT(y[id - 1], y[id]) << "seed " << seed << ", input " << id;
    EXPECT_GT(y[12], y[13]) << "seed " << seed << ", outputs";
    // The laid-out file still reads back to the same network and names.
    NeuronNames names;
    EXPECT_TRUE(NNInput::readFromString(laidOut, "laid-out.dot", &names).sameNetwork(crossingNet(seed)));
    EXPECT_EQ(names, robotNames());
  }
}

TEST(NnNames, BadNamesAndLayoutEdgesAreUserErrors) {
  const std::string head = "digraph { annevo_format=1; incount=2; outcount=1;\n";
  // The neurons, with extra attributes for neurons 0, 1 and 3 (one node statement each).
  auto neurons = [](const std::string& a0, const std::string& a1, const std::string& a3) {
    return "  0 [type=input" + a0 + "]; 1 [type=input" + a1 + "]; 2 [type=output, activation=linear];\n" +
           "  3 [type=hidden, activation=tanh" + a3 + "];\n";
  };
  const std::string nodes = neurons("", "", "");
  struct Case {
    std::string body, expected;
  };
  const std::vector<Case> cases = {
      {neurons("", "", ", name=h"), "hidden neuron 3: name='h' (names are for inputs and outputs"},
      {neurons(", name=a", ", name=a", ""), "name 'a' is also the name of neuron 0"},
      {neurons(", name=\"a\\\\b\"", "", ""), "holds a '\"' or '\\'"},
      {neurons(", name=\"" + std::string(65, 'n') + "\"", "", ""), "longer than 64 bytes"},
      {"  1 -> 3 [annevo_layout=order];\n", "layout edge 1 -> 3 must join two inputs or two outputs"},
      {"  1 -> 0 [annevo_layout=order, w=1];\n", "layout edge 1 -> 0 has a weight w"},
      {"  1 -> 0 [annevo_layout=sideways];\n", "annevo_layout='sideways' (expected \"order\")"},
      {"  1 -> 0;\n", "link 1 -> 0 ends at input neuron 0"},
  };
  for (const Case& c : cases) {
    try {
      // A case that declares the neurons itself replaces `nodes`.
      const bool declares = c.body.find("type=input") != std::string::npos;
      NNInput::readFromString(head + (declares ? "" : nodes) + c.body + "}\n", "bad.dot");
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const annevo::UserError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("bad.dot: ", 0), 0u) << e.what();
    }
  }
}

TEST(NnNames, TheWriterRefusesNamesThatWouldNotReadBack) {
  const RTNN net(2, 1);
  EXPECT_THROW(NNOutput::toDot(net, {{"a"}, {}}), std::invalid_argument);         // one name for two inputs
  EXPECT_THROW(NNOutput::toDot(net, {{"a", "a"}, {}}), std::invalid_argument);    // twice
  EXPECT_THROW(NNOutput::toDot(net, {{"a", "b\n"}, {}}), std::invalid_argument);  // control character
  EXPECT_NO_THROW(NNOutput::toDot(net, {{"a", ""}, {"out"}}));                    // "" = unnamed
  EXPECT_EQ(ann::neuronNameProblem("θ1.left"), std::nullopt);
}
