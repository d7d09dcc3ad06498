// NNOutput / NNInput (thesis 5.3.1): the .dot file format of docs/dot-format.md,
// hand-written files, generateGraph()'s subgraphs, rendering, atomic files.
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"

using ann::Activation;
using ann::NeuronType;
using ann::NNInput;
using ann::NNOutput;
using ann::RTNN;

namespace {

// The XOR net of examples/nets/xor.dot, built through the API.
RTNN xorNet() {
  RTNN net(2, 1, Activation::Binary);
  net.setTheta(2, 0.5);
  const int orUnit = net.addHiddenNeuron(Activation::Binary, 0.5);
  const int andUnit = net.addHiddenNeuron(Activation::Binary, 1.5);
  net.addLink(0, orUnit, 1.0);
  net.addLink(1, orUnit, 1.0);
  net.addLink(0, andUnit, 1.0);
  net.addLink(1, andUnit, 1.0);
  net.addLink(orUnit, 2, 1.0);
  net.addLink(andUnit, 2, -1.0);
  return net;
}

std::string sourcePath(const std::string& relative) { return std::string(ANNEVO_SOURCE_DIR) + "/" + relative; }

std::filesystem::path scratchDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("annevo_test_nn_io_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

double runConstant(RTNN& net, std::vector<double> input, int steps) {
  net.resetNeuronStates();
  std::vector<double> out(net.outcount());
  for (int t = 0; t < steps; ++t) net.timestep(input, out);
  return out[0];
}

}  // namespace

// The canonical text is the documented schema: graph attributes, one cluster per
// neuron type in the order inputs, outputs, hidden, then links in link order.
TEST(NnOutput, CanonicalTextFollowsTheDocumentedSchema) {
  const std::string text = NNOutput::toDot(xorNet());
  const std::string expected =
      "// annevo network (RTNN), file format 1: see docs/dot-format.md.\n"
      "// Exact values are in theta (neurons) and w (links); labels are rounded for display.\n"
      "digraph rtnn {\n"
      "  graph [annevo_format=\"1\", incount=\"2\", outcount=\"1\", rankdir=\"LR\", newrank=\"true\", "
      "remincross=\"false\", ranksep=\"1.1\", nodesep=\"0.35\", fontname=\"Helvetica\", fontsize=\"11\"];\n"
      "  node [fontname=\"Helvetica\", fontsize=\"11\"];\n"
      "  edge [fontname=\"Helvetica\", fontsize=\"9\", arrowsize=\"0.7\"];\n"
      "  subgraph cluster_inputs {\n"
      "    graph [label=\"inputs\", rank=\"same\", style=\"rounded,dashed\", color=\"#4a7ab5\"];\n"
      "    node [shape=\"box\", style=\"rounded,filled\", fillcolor=\"#d6e6f7\"];\n"
      "    0 [type=\"input\", activation=\"linear\", theta=\"0\", label=\"0\"];\n"
      "    1 [type=\"input\", activation=\"linear\", theta=\"0\", label=\"1\"];\n"
      "    1 -> 0 [style=\"invis\", annevo_layout=\"order\"];\n"
      "  }\n"
      "  subgraph cluster_outputs {\n"
      "    graph [label=\"outputs\", rank=\"same\", style=\"rounded,dashed\", color=\"#b5534a\"];\n"
      "    node [shape=\"doublecircle\", style=\"filled\", fillcolor=\"#f7dcd6\"];\n"
      "    2 [type=\"output\", activation=\"binary\", theta=\"0.5\", label=\"2\\nbinary\\nθ=0.5\"];\n"
      "  }\n"
      "  subgraph hidden {\n"
      "    node [shape=\"circle\", style=\"filled\", fillcolor=\"#eeeeee\"];\n"
      "    3 [type=\"hidden\", activation=\"binary\", theta=\"0.5\", order=\"0\", label=\"3\\nbinary\\nθ=0.5\"];\n"
      "    4 [type=\"hidden\", activation=\"binary\", theta=\"1.5\", order=\"1\", label=\"4\\nbinary\\nθ=1.5\"];\n"
      "  }\n"
      "  0 -> 3 [order=\"0\", w=\"1\", label=\"1\", color=\"#2e5d9a\", fontcolor=\"#2e5d9a\", penwidth=\"1.20\"];\n"
      "  1 -> 3 [order=\"1\", w=\"1\", label=\"1\", color=\"#2e5d9a\", fontcolor=\"#2e5d9a\", penwidth=\"1.20\"];\n"
      "  0 -> 4 [order=\"2\", w=\"1\", label=\"1\", color=\"#2e5d9a\", fontcolor=\"#2e5d9a\", penwidth=\"1.20\"];\n"
      "  1 -> 4 [order=\"3\", w=\"1\", label=\"1\", color=\"#2e5d9a\", fontcolor=\"#2e5d9a\", penwidth=\"1.20\"];\n"
      "  3 -> 2 [order=\"4\", w=\"1\", label=\"1\", color=\"#2e5d9a\", fontcolor=\"#2e5d9a\", penwidth=\"1.20\"];\n"
      "  4 -> 2 [order=\"5\", w=\"-1\", label=\"-1\", color=\"#c0392b\", fontcolor=\"#c0392b\", penwidth=\"1.20\"];\n"
      "}\n";
  EXPECT_EQ(text, expected);
}

// Labels are for people (rounded); the exact value sits in w / theta.
TEST(NnOutput, LabelsAreRoundedButDataIsExact) {
  RTNN net(1, 1, Activation::Tanh);
  net.setTheta(1, 0.1 + 0.2);
  net.addLink(0, 1, 1.0 / 3.0);
  const std::string text = NNOutput::toDot(net);
  EXPECT_NE(text.find("w=\"0.3333333333333333\", label=\"0.333\""), std::string::npos) << text;
  EXPECT_NE(text.find("theta=\"0.30000000000000004\", label=\"1\\ntanh\\nθ=0.3\""), std::string::npos) << text;
}

TEST(NnInput, HandWrittenXorExampleComputesXor) {
  RTNN net = NNInput::readFromFile(sourcePath("examples/nets/xor.dot"));
  EXPECT_TRUE(net.sameNetwork(xorNet()));
  EXPECT_EQ(runConstant(net, {0, 0}, 3), 0.0);
  EXPECT_EQ(runConstant(net, {0, 1}, 3), 1.0);
  EXPECT_EQ(runConstant(net, {1, 0}, 3), 1.0);
  EXPECT_EQ(runConstant(net, {1, 1}, 3), 0.0);
}

// Node defaults inside a subgraph ("node [type=hidden, activation=tanh]") apply
// to the nodes declared there, as Graphviz defines; theta defaults to 0.
TEST(NnInput, HandWrittenMlpWithSubgraphDefaults) {
  RTNN net = NNInput::readFromFile(sourcePath("examples/nets/mlp.dot"));
  EXPECT_EQ(net.incount(), 3u);
  EXPECT_EQ(net.outcount(), 2u);
  EXPECT_EQ(net.hiddencount(), 4u);
  EXPECT_EQ(net.linkcount(), 20u);
  EXPECT_EQ(net.neuron(4).activation, Activation::Sigmoid);
  EXPECT_EQ(net.neuron(4).theta, 0.25);
  EXPECT_EQ(net.neuron(3).theta, 0.0);
  EXPECT_EQ(net.neuron(5).activation, Activation::Tanh);
  EXPECT_EQ(net.neuron(5).theta, -0.5);
  EXPECT_EQ(net.weight(6, 3), -2.0);
  EXPECT_EQ(net.links().front().from, 0);
  EXPECT_EQ(net.links().front().to, 5);
  EXPECT_EQ(net.links().back().from, 8);
  EXPECT_EQ(net.links().back().to, 4);
  EXPECT_EQ(net.checkInvariants(), "");
}

// The smallest file: no labels, no order, no theta; inputs need no activation.
// Hidden neurons keep file order and their (gapped) ids; links keep file order.
TEST(NnInput, MinimalFileKeepsFileOrder) {
  const RTNN net = NNInput::readFromString(R"(digraph {
    annevo_format=1; incount=1; outcount=1;
    0 [type=input]; 1 [type=output, activation=linear];
    9 [type=hidden, activation=sigmoid]; 4 [type=hidden, activation=binary, theta="-0x1.8p+1"];
    4 -> 1 [w=2]; 0 -> 9 [w="1e-300"]; 9 -> 4 [w=-0.5]; 4 -> 4 [w="0.25"];
  })",
                                           "minimal.dot");
  ASSERT_EQ(net.neuroncount(), 4u);
  EXPECT_EQ(net.neurons()[2].id, 9);
  EXPECT_EQ(net.neurons()[3].id, 4);
  EXPECT_EQ(net.neuron(4).theta, -3.0);  // hex float
  ASSERT_EQ(net.linkcount(), 4u);
  EXPECT_EQ(net.links()[0].from, 4);
  EXPECT_EQ(net.links()[1].weight, 1e-300);
  EXPECT_EQ(net.links()[3].from, 4);  // self-loop
  EXPECT_EQ(net.links()[3].to, 4);
  EXPECT_EQ(net.neuron(0).activation, Activation::Linear);
}

// Files written on Windows (CRLF line ends) read the same.
TEST(NnInput, CrlfLineEndsReadTheSame) {
  std::string text = NNOutput::toDot(xorNet()), crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  EXPECT_TRUE(NNInput::readFromString(crlf, "windows.dot").sameNetwork(xorNet()));
}

// With order attributes, link order comes from them, whatever the file order
// (Graphviz tools like "dot -Tdot" regroup edges by tail node).
TEST(NnInput, OrderAttributeRestoresLinkOrder) {
  const RTNN net = NNInput::readFromString(R"(digraph {
    annevo_format=1; incount=2; outcount=1;
    0 [type=input]; 1 [type=input]; 2 [type=output, activation=linear];
    0 -> 2 [w=1, order=2]; 1 -> 2 [w=2, order=0]; 3 -> 2 [w=3, order=1];
    3 [type=hidden, activation=tanh];
  })",
                                           "order.dot");
  ASSERT_EQ(net.linkcount(), 3u);
  EXPECT_EQ(net.links()[0].from, 1);
  EXPECT_EQ(net.links()[1].from, 3);
  EXPECT_EQ(net.links()[2].from, 0);
  // Hidden neurons likewise: order is the position among the hidden neurons.
  const RTNN hidden = NNInput::readFromString(R"(digraph {
    annevo_format=1; incount=0; outcount=0;
    7 [type=hidden, activation=tanh, order=2]; 5 [type=hidden, activation=tanh, order=0];
    6 [type=hidden, activation=tanh, order=1];
  })",
                                              "hidden-order.dot");
  ASSERT_EQ(hidden.neuroncount(), 3u);
  EXPECT_EQ(hidden.neurons()[0].id, 5);
  EXPECT_EQ(hidden.neurons()[1].id, 6);
  EXPECT_EQ(hidden.neurons()[2].id, 7);
}

// Graphviz's own laid-out dot output (positions, sizes, regrouped edges) reads
// back to the same network.
TEST(NnOutput, LaidOutDotReadsBackToTheSameNetwork) {
  RTNN net = NNInput::readFromFile(sourcePath("examples/nets/mlp.dot"));
  const std::string laidOut = NNOutput::outputToBuffer(net, "dot", true);
  EXPECT_NE(laidOut.find("pos="), std::string::npos);
  EXPECT_TRUE(NNInput::readFromString(laidOut, "laid-out.dot").sameNetwork(net));
}

// Thesis 5.3.1 generateGraph(): one subgraph per neuron type; inputs and
// outputs are clusters, each on one rank, so they are drawn together.
TEST(NnOutput, GenerateGraphHasOneSubgraphPerNeuronType) {
  RTNN net = NNInput::readFromFile(sourcePath("examples/nets/mlp.dot"));
  ann::GraphPtr g = NNOutput::generateGraph(net);
  ASSERT_TRUE(g);
  EXPECT_EQ(agnnodes(g.get()), 9);
  EXPECT_EQ(agnedges(g.get()), 20 + 2 + 1);  // links, then the layout edges of 3 inputs and 2 outputs
  struct Expect {
    const char* name;
    int nodes;
    const char* rank;
  };
  for (const Expect& e : {Expect{"cluster_inputs", 3, "same"}, Expect{"cluster_outputs", 2, "same"},
                          Expect{"hidden", 4, ""}}) {
    Agraph_t* sub = agsubg(g.get(), const_cast<char*>(e.name), 0);
    ASSERT_NE(sub, nullptr) << e.name;
    EXPECT_EQ(agnnodes(sub), e.nodes) << e.name;
    const char* rank = agget(sub, const_cast<char*>("rank"));
    EXPECT_STREQ(rank == nullptr ? "" : rank, e.rank) << e.name;
  }
  Agnode_t* n5 = agnode(g.get(), const_cast<char*>("5"), 0);
  ASSERT_NE(n5, nullptr);
  EXPECT_STREQ(agget(n5, const_cast<char*>("type")), "hidden");
  EXPECT_STREQ(agget(n5, const_cast<char*>("theta")), "-0.5");
}

TEST(NnOutput, RendersPngAndSvgWithIdLabels) {
  RTNN net = xorNet();
  const std::string png = NNOutput::outputToBuffer(net, "png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string svg = NNOutput::outputToBuffer(net, "svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  for (const char* title : {"<title>cluster_inputs</title>", "<title>cluster_outputs</title>",
                            ">inputs</text>", ">outputs</text>"})
    EXPECT_NE(svg.find(title), std::string::npos) << title;
  for (int id = 0; id < 5; ++id)
    EXPECT_NE(svg.find(">" + std::to_string(id) + "</text>"), std::string::npos) << "label of neuron " << id;
}

TEST(NnOutput, UnknownFormatIsAUserError) {
  EXPECT_THROW(NNOutput::outputToBuffer(xorNet(), "jpeg"), annevo::UserError);
  EXPECT_EQ(NNOutput::formatFromExtension("a/b.PNG"), std::optional<std::string>("png"));
  EXPECT_EQ(NNOutput::formatFromExtension("b.svg"), std::optional<std::string>("svg"));
  EXPECT_EQ(NNOutput::formatFromExtension("b.dot"), std::optional<std::string>("dot"));
  EXPECT_EQ(NNOutput::formatFromExtension("b.jpg"), std::nullopt);
  EXPECT_EQ(NNOutput::formatFromExtension("b"), std::nullopt);
}

TEST(NnOutput, FilesAreWrittenAtomically) {
  const auto dir = scratchDir("atomic");
  const std::string path = (dir / "net.dot").string();
  NNOutput::outputToFile(xorNet(), path);
  NNOutput::outputToFile(xorNet(), (dir / "net.png").string(), "png");
  EXPECT_TRUE(NNInput::readFromFile(path).sameNetwork(xorNet()));
  // Only the two outputs, no temporary files left beside them.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"net.dot", "net.png"}));
  // A failed write names the file and leaves the old contents.
  const auto sizeBefore = std::filesystem::file_size(path);
  try {
    NNOutput::outputToFile(xorNet(), path, "gif");
    FAIL() << "expected UserError";
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("unknown output format 'gif'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::filesystem::file_size(path), sizeBefore);
  try {
    NNOutput::outputToFile(xorNet(), (dir / "missing" / "net.dot").string());
    FAIL() << "expected UserError";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/net.dot"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(NnIoNumbers, ExactFormattingAndStrictParsing) {
  for (double v : {0.1, -0.0, 5e-324, 1.7976931348623157e308, -1e-300, 1.0 / 3.0, 123456789.0}) {
    const auto back = ann::parseFinite(ann::formatExact(v));
    ASSERT_TRUE(back) << ann::formatExact(v);
    EXPECT_EQ(std::memcmp(&*back, &v, sizeof v), 0) << ann::formatExact(v);
  }
  EXPECT_EQ(ann::formatExact(-0.0), "-0");
  EXPECT_EQ(ann::parseFinite("+2"), 2.0);
  EXPECT_EQ(ann::parseFinite("0x1.8p-1"), 0.75);
  EXPECT_EQ(ann::parseFinite("-0X1P+2"), -4.0);
  for (const char* bad : {"", " 1", "1 ", "--1", "+-1", "0x", "1e999", "nan", "inf", "-infinity", "1,5", "abc",
                          "1e", "0x1.8q"})
    EXPECT_FALSE(ann::parseFinite(bad)) << "'" << bad << "'";
}

// Graphviz is not thread-safe; NNInput/NNOutput guard it, so threads may save
// and load at once.
TEST(NnIo, ConcurrentSaveAndLoadFromThreads) {
  const RTNN reference = NNInput::readFromFile(sourcePath("examples/nets/mlp.dot"));
  std::vector<int> ok(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) {
        const RTNN back = NNInput::readFromString(NNOutput::toDot(reference), "thread.dot");
        bool good = back.sameNetwork(reference);
        try {
          NNInput::readFromString("digraph { a -> }", "bad.dot");
          good = false;
        } catch (const annevo::UserError& e) {
          good = good && e.line() == 1;
        }
        if (i % 25 == 0) good = good && NNOutput::outputToBuffer(reference, "svg").find("<svg") != std::string::npos;
        ok[t] += good ? 1 : 0;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok, std::vector<int>(4, 50));
}
