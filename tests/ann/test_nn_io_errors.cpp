// NNInput on broken, truncated and hostile files: every one raises
// annevo::UserError naming the file (and the line when Graphviz gives one) and
// what is wrong — never a crash (docs/dot-format.md, "What the reader rejects").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "annevo/rng.h"

using ann::NNInput;

namespace {

// A valid file; each case below breaks one thing in it.
const std::string kHeader = "digraph {\n  annevo_format=1; incount=2; outcount=1;\n";
const std::string kNeurons =
    "  0 [type=input]; 1 [type=input];\n"
    "  2 [type=output, activation=sigmoid];\n"
    "  3 [type=hidden, activation=tanh, theta=0.5];\n";
const std::string kLinks = "  0 -> 3 [w=1.5];\n  1 -> 3 [w=-2];\n  3 -> 2 [w=0.25];\n";
std::string validNet() { return kHeader + kNeurons + kLinks + "}\n"; }

// Reads `text` as file "bad.dot" and checks the UserError: it names the file
// and contains every phrase in `phrases`; returns the error's line.
int expectRejected(const std::string& text, std::initializer_list<const char*> phrases) {
  try {
    NNInput::readFromString(text, "bad.dot");
  } catch (const annevo::UserError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "bad.dot") << what;
    EXPECT_EQ(what.rfind("bad.dot", 0), 0u) << what;
    for (const char* phrase : phrases) EXPECT_NE(what.find(phrase), std::string::npos) << "'" << phrase << "' in: " << what;
    return e.line();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a UserError: " << e.what() << "\nfor:\n" << text;
    return -1;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return -1;
}

}  // namespace

TEST(NnInputErrors, TheFixtureItselfIsValid) {
  EXPECT_EQ(NNInput::readFromString(validNet(), "ok.dot").linkcount(), 3u);
}

TEST(NnInputErrors, SyntaxErrorGivesGraphvizMessageAndLine) {
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "  0 -> ;\n}\n", {"Graphviz", "syntax error"}), 6);
  EXPECT_EQ(expectRejected("digraph {\n  0 [type=input\n}\n", {"syntax error"}), 3);
  EXPECT_EQ(expectRejected("digraph {\n  0 [label=\"unterminated]\n}\n", {"quoted string"}), 2);
}

// Exponents without quotes split into two tokens in DOT; Graphviz warns, and a
// warning is enough to reject the file.
TEST(NnInputErrors, BadlyDelimitedNumberIsRejected) {
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "  0 -> 3 [w=1e-5];\n}\n", {"badly delimited number", "quotes"}), 6);
}

TEST(NnInputErrors, EveryTruncationOfAValidFileIsRejected) {
  const std::string full = ann::NNOutput::toDot(NNInput::readFromString(validNet(), "ok.dot"));
  for (std::size_t len = 0; len + 1 < full.size(); ++len) {
    // The last byte is the newline after '}': dropping only it leaves a valid file.
    SCOPED_TRACE("prefix of " + std::to_string(len) + " bytes");
    expectRejected(full.substr(0, len), {});
  }
}

TEST(NnInputErrors, EmptyFile) {
  expectRejected("", {"empty file"});
  expectRejected("  \n\t\n", {"empty file"});
  expectRejected("// only a comment\n/* and another */\n", {"no graph found"});
}

TEST(NnInputErrors, BinaryGarbage) {
  EXPECT_EQ(expectRejected(std::string("digraph {\n\0\1\2}", 14), {"binary data", "NUL"}), 2);
  annevo::Rng rng(20261213);
  for (int k = 0; k < 300; ++k) {
    std::string junk(1 + rng.index(200), ' ');
    for (char& c : junk) c = static_cast<char>(rng.uniformInt(1, 255));  // no NUL: reaches Graphviz
    if (k % 3 == 0) junk = "digraph { " + junk;
    SCOPED_TRACE("garbage sample " + std::to_string(k));
    expectRejected(junk, {});
  }
}

// Hostile shapes: nesting deeper than Graphviz's parser stack, an endless
// quoted string; rejected, not a crash.
TEST(NnInputErrors, HostileNestingAndLongStrings) {
  expectRejected("digraph {" + std::string(20000, '{') + "0" + std::string(20000, '}') + "}", {"Graphviz"});
  expectRejected("digraph { 0 [label=\"" + std::string(100000, 'x') + "\"]; }", {});
  expectRejected("digraph { 0 [label=<" + std::string(5000, '<') + ">]; }", {});
}

TEST(NnInputErrors, NotAnAnnevoNetwork) {
  expectRejected("digraph { a -> b }", {"annevo_format is missing"});
  expectRejected("digraph { annevo_format=2; incount=0; outcount=0; }", {"unsupported annevo_format '2'"});
  expectRejected("graph { annevo_format=1; incount=0; outcount=0; a -- b }", {"undirected"});
  expectRejected(validNet() + "digraph { }\n", {"more than one graph"});
  expectRejected(validNet() + "trailing junk {\n", {"syntax error"});
}

TEST(NnInputErrors, MissingOrBadCounts) {
  expectRejected("digraph { annevo_format=1; outcount=1; }", {"incount is missing"});
  expectRejected("digraph { annevo_format=1; incount=2; }", {"outcount is missing"});
  expectRejected("digraph { annevo_format=1; incount=\"-1\"; outcount=1; }", {"incount='-1'", "non-negative integer"});
  expectRejected("digraph { annevo_format=1; incount=two; outcount=1; }", {"incount='two'"});
  const std::string neuronsAndLinks = kNeurons + kLinks + "}\n";
  expectRejected("digraph { annevo_format=1; incount=3; outcount=1;\n" + neuronsAndLinks,
                 {"incount=3 but the file has 2 input neurons"});
  expectRejected("digraph { annevo_format=1; incount=2; outcount=2;\n" + neuronsAndLinks,
                 {"outcount=2 but the file has 1 output neurons"});
}

TEST(NnInputErrors, MissingOrUnknownActivationAndType) {
  expectRejected(kHeader + "  0 [type=input]; 1 [type=input]; 2 [type=output];\n}\n",
                 {"neuron '2'", "no activation", "binary, linear, sigmoid or tanh"});
  expectRejected(kHeader + kNeurons + "  4 [type=hidden, activation=relu];\n}\n",
                 {"neuron '4'", "unknown activation 'relu'"});
  expectRejected(kHeader + kNeurons + "  4 [type=bias, activation=linear];\n}\n", {"neuron '4'", "unknown type 'bias'"});
  expectRejected(kHeader + kNeurons + "  4 [activation=linear];\n}\n", {"neuron '4' has no type"});
}

TEST(NnInputErrors, IdsMustBeIntegersUniqueAndInTheirRange) {
  expectRejected(kHeader + kNeurons + "  h1 [type=hidden, activation=tanh];\n}\n",
                 {"neuron 'h1'", "non-negative integers"});
  expectRejected(kHeader + kNeurons + "  \"-4\" [type=hidden, activation=tanh];\n}\n", {"neuron '-4'"});
  expectRejected(kHeader + kNeurons + "  4.5 [type=hidden, activation=tanh];\n}\n", {"neuron '4.5'"});
  expectRejected(kHeader + kNeurons + "  03 [type=hidden, activation=tanh];\n}\n", {"neuron id 3 appears twice"});
  // The largest id is 2147483646: 2147483647 is too large, with that reason.
  expectRejected(kHeader + kNeurons + "  2147483647 [type=hidden, activation=tanh];\n}\n",
                 {"neuron id 2147483647 is too large (ids go up to 2147483646"});
  expectRejected(kHeader + kNeurons + "  99999999999999999999 [type=hidden, activation=tanh];\n}\n", {"too large"});
  EXPECT_EQ(NNInput::readFromString(kHeader + kNeurons + "  2147483646 [type=hidden, activation=tanh];\n" + kLinks +
                                        "  2147483646 -> 2 [w=1];\n}\n",
                                    "ok.dot")
                .hiddencount(),
            2u);
  expectRejected(kHeader + "  0 [type=input]; 5 [type=input]; 2 [type=output, activation=linear];\n}\n",
                 {"input neuron 5", "input ids must be 0..1"});
  expectRejected(kHeader + "  0 [type=input]; 1 [type=input]; 7 [type=output, activation=linear];\n}\n",
                 {"output neuron 7", "output ids must be 2..2"});
  expectRejected(kHeader + "  0 [type=input]; 2 [type=hidden, activation=linear]; 1 [type=input];"
                           " 3 [type=output, activation=linear];\n}\n",
                 {"hidden neuron 2", "ids 0..2 belong to the input and output neurons"});
}

// What Graphviz merges or accepts silently is refused with its lines.
TEST(NnInputErrors, ANeuronDeclaredTwiceNamesBothLines) {
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "  3 [activation=linear];\n" + kLinks + "}\n",
                           {"neuron '3' is declared twice (lines 5 and 6)"}),
            6);
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "  subgraph s {\n    \"2\";\n  }\n" + kLinks + "}\n",
                           {"neuron '2' is declared twice (lines 4 and 7)"}),
            7);
}

TEST(NnInputErrors, ADefaultDeclaresNoNeuron) {
  const std::string text =
      "digraph {\n  annevo_format=1; incount=2; outcount=1;\n  0 [type=input]; 1 [type=input];\n"
      "  2 [type=output, activation=sigmoid];\n  node [type=hidden, activation=tanh];\n"
      "  0 -> 5 [w=1];\n  5 -> 2 [w=1];\n}\n";
  EXPECT_EQ(expectRejected(text, {"link 0 -> 5: neuron '5' is not declared", "default declares no neuron"}), 6);
  // Declared after its edges is declared.
  EXPECT_EQ(NNInput::readFromString(kHeader + kLinks + kNeurons + "}\n", "ok.dot").linkcount(), 3u);
}

TEST(NnInputErrors, LineMarkersAreRefusedSoLinesStayTheFiles) {
  // Graphviz would report the syntax error below as other.dot:100.
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "# 99 \"other.dot\"\n  0 -> ;\n}\n",
                           {"a line starting with '#'", "preprocessor line marker"}),
            6);
  // '#' inside strings and comments is fine.
  EXPECT_EQ(NNInput::readFromString(
                kHeader + kNeurons + "  // # not a marker\n  0 -> 3 [w=1.5, color=\"#ff0000\"];\n}\n", "ok.dot")
                .linkcount(),
            1u);
}

TEST(NnInputErrors, LinksMustRespectR1R2R3) {
  expectRejected(kHeader + kNeurons + "  0 -> 9 [w=1];\n}\n", {"neuron '9'", "not declared"});
  expectRejected(kHeader + kNeurons + "  3 -> 0 [w=1];\n}\n", {"link 3 -> 0", "ends at input neuron 0"});
  expectRejected(kHeader + kNeurons + "  2 -> 3 [w=1];\n}\n", {"link 2 -> 3", "starts at output neuron 2"});
  expectRejected(kHeader + kNeurons + kLinks + "  1 -> 3 [w=7];\n}\n", {"link 1 -> 3 appears twice"});
  expectRejected("strict " + validNet(), {"strict digraph"});
}

TEST(NnInputErrors, SubgraphEndpointsAreRejectedWithTheirLine) {
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "  {0 1} -> 3 [w=1];\n}\n", {"subgraph endpoint"}), 6);
  EXPECT_EQ(expectRejected(kHeader + kNeurons + "\n  3 -> {2} [w=1];\n}\n", {"subgraph endpoint"}), 7);
  expectRejected(kHeader + kNeurons + "  3 -> subgraph s { 2 } [w=1];\n}\n", {"subgraph endpoint"});
  // Braces and arrows inside strings and comments are not edges.
  EXPECT_EQ(NNInput::readFromString(kHeader + kNeurons + "  // {0 1} -> 3\n  0 -> 3 [w=1.5, label=\"} -> {\"];\n" +
                                        "  1 -> 3 [w=-2];\n  3 -> 2 [w=0.25];\n}\n",
                                    "ok.dot")
                .linkcount(),
            3u);
}

TEST(NnInputErrors, WeightsAndThresholdsMustBeFiniteNumbers) {
  expectRejected(kHeader + kNeurons + "  0 -> 3;\n}\n", {"link 0 -> 3 has no weight"});
  expectRejected(kHeader + kNeurons + "  0 -> 3 [w=heavy];\n}\n", {"link 0 -> 3", "'heavy'", "not a number"});
  expectRejected(kHeader + kNeurons + "  0 -> 3 [w=\"1.5x\"];\n}\n", {"'1.5x'", "not a number"});
  for (const char* nonFinite : {"nan", "NaN", "inf", "-inf", "infinity"})
    expectRejected(kHeader + kNeurons + "  0 -> 3 [w=\"" + nonFinite + "\"];\n}\n", {"link 0 -> 3", "not finite"});
  expectRejected(kHeader + kNeurons + "  0 -> 3 [w=\"1e999\"];\n}\n", {"'1e999'", "too large for a double"});
  expectRejected(kHeader + kNeurons + "  0 -> 3 [w=\"1e-400\"];\n}\n", {"'1e-400'", "underflows", "read as 0"});
  expectRejected(kHeader + kNeurons + "  0 -> 3 [w=\"-0x1p-1100\"];\n}\n", {"underflows"});
  EXPECT_EQ(NNInput::readFromString(kHeader + kNeurons + "  0 -> 3 [w=\"5e-324\"];\n}\n", "ok.dot").linkcount(), 1u);
  expectRejected(kHeader + "  0 [type=input]; 1 [type=input]; 2 [type=output, activation=linear, theta=nan];\n}\n",
                 {"neuron '2'", "theta 'nan'", "not finite"});
  expectRejected(kHeader + "  0 [type=input]; 1 [type=input]; 2 [type=output, activation=linear, theta=x];\n}\n",
                 {"theta 'x'", "not a number"});
}

TEST(NnInputErrors, OrderAttributesMustBeAPermutation) {
  const std::string head = kHeader + kNeurons;
  expectRejected(head + "  0 -> 3 [w=1, order=0];\n  1 -> 3 [w=1];\n}\n", {"only 1 of 2 links have an order"});
  expectRejected(head + "  0 -> 3 [w=1, order=0];\n  1 -> 3 [w=1, order=0];\n}\n", {"another link has order 0"});
  expectRejected(head + "  0 -> 3 [w=1, order=2];\n  1 -> 3 [w=1, order=0];\n}\n", {"order '2'", "0..1"});
  // Hidden neurons: the same rules for their order among the hidden neurons.
  const std::string inOut = kHeader + "  0 [type=input]; 1 [type=input]; 2 [type=output, activation=linear];\n";
  expectRejected(inOut + "  3 [type=hidden, activation=tanh, order=0]; 4 [type=hidden, activation=tanh];\n}\n",
                 {"only 1 of 2 hidden neurons have an order"});
  expectRejected(inOut + "  3 [type=hidden, activation=tanh, order=1]; 4 [type=hidden, activation=tanh, order=1];\n}\n",
                 {"hidden neuron 4", "another hidden neuron has order 1"});
  expectRejected(inOut + "  3 [type=hidden, activation=tanh, order=x]; 4 [type=hidden, activation=tanh, order=1];\n}\n",
                 {"hidden neuron 3", "order 'x'"});
}

TEST(NnInputErrors, FilesThatCannotBeRead) {
  const auto dir = std::filesystem::temp_directory_path() / "annevo_test_nn_io_errors";
  std::filesystem::create_directories(dir);
  const std::string missing = (dir / "no-such.dot").string();
  try {
    NNInput::readFromFile(missing);
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  try {
    NNInput::readFromFile(dir.string());
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), dir.string());
  }
  // A broken file on disk is reported under its path.
  const std::string broken = (dir / "broken.dot").string();
  std::ofstream(broken) << "digraph {\n\n  0 -> ;\n}\n";
  try {
    NNInput::readFromFile(broken);
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), broken);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(std::string(e.what()).rfind(broken + ":3: ", 0), 0u) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// cgraph keeps global error and lexer state; an error must not leak into the
// next read (line numbers restart, no stale message, no leftover text).
TEST(NnInputErrors, ErrorsDoNotLeakIntoTheNextRead) {
  for (int round = 0; round < 3; ++round) {
    expectRejected("digraph {\n\n\n  0 -> ;\n}\n", {"syntax error"});
    expectRejected(validNet() + "digraph { }\n", {"more than one graph"});
    EXPECT_EQ(NNInput::readFromString(validNet(), "ok.dot").linkcount(), 3u);
    EXPECT_EQ(expectRejected("digraph {\n  0 -> ;\n}\n", {"syntax error"}), 2);
  }
}
