// The annevo tool's net commands, run as a user runs them: the built binary,
// its exit code, stdout and stderr (docs/dot-format.md; DESIGN.md "Bad input":
// clear message, exit code 2, no half-written output file).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../shell_quote.h"
#include "ann/nn_io.h"
#include "annevo/error.h"

namespace fs = std::filesystem;

namespace {

const std::string kAnnevo = std::string(ANNEVO_BINARY_DIR) + "/src/tools/annevo";
const std::string kXor = std::string(ANNEVO_SOURCE_DIR) + "/examples/nets/xor.dot";

struct Result {
  int exitCode = -1;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using test_util::shellQuote;

class NetCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kAnnevo)) << "the annevo tool is not built: " << kAnnevo;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // One folder per test and process: test runs of several build trees may
    // share /tmp.
    dir_ =
        fs::temp_directory_path() / (std::string("annevo_test_net_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs "annevo ARGS..." and captures everything.
  Result run(const std::vector<std::string>& args) {
    std::string cmd = shellQuote(kAnnevo);
    for (const auto& a : args) {
      cmd.push_back(' ');
      cmd.append(shellQuote(a));
    }
    const fs::path errFile = dir_ / "stderr.txt";
    cmd.append(" 2>");
    cmd.append(shellQuote(errFile.string()));
    Result r;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(pipe);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = slurp(errFile);
    fs::remove(errFile);
    return r;
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Names of the files in the scratch directory.
  std::vector<std::string> files() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

// One linear input -> linear output link of weight 0.1: the output after two
// timesteps is 0.1 * x, printed with 17 significant digits.
const char* kScaleNet = R"(digraph {
  annevo_format=1; incount=1; outcount=1;
  0 [type=input]; 1 [type=output, activation=linear];
  0 -> 1 [w=0.1];
})";

// Hidden neuron 3 is fed by the input but reaches no output: prune drops it.
const char* kDeadEndNet = R"(digraph {
  annevo_format=1; incount=1; outcount=1;
  0 [type=input]; 1 [type=output, activation=tanh];
  2 [type=hidden, activation=tanh]; 3 [type=hidden, activation=sigmoid];
  0 -> 2 [w=1]; 2 -> 1 [w=2]; 0 -> 3 [w=3]; 3 -> 3 [w=0.5];
})";

}  // namespace

TEST_F(NetCommands, InfoPrintsCountsAsOneJsonObject) {
  const Result r = run({"net", "info", kXor});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "{\"inputs\":2,\"outputs\":1,\"hidden\":2,\"links\":6}\n");
  EXPECT_EQ(r.err, "");
}

// Thesis 5.3.1: a constant input needs three timesteps to cross the XOR net.
TEST_F(NetCommands, StepPrintsOneOutputLinePerTimestep) {
  const Result r = run({"net", "step", kXor, "--input", "1,0", "--input", "1,0", "--input", "1,0", "--input", "1,1",
                        "--input", "1,1", "--input", "1,1"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "0\n0\n1\n1\n1\n0\n");
  const std::string scale = write("scale.dot", kScaleNet);
  const Result s = run({"net", "step", scale, "-i", "1", "--input=-3", "--input", "0x1p-1"});
  EXPECT_EQ(s.exitCode, 0) << s.err;
  EXPECT_EQ(s.out, "0\n0.10000000000000001\n-0.30000000000000004\n");
}

TEST_F(NetCommands, StepRejectsBadNumbersAndWrongCounts) {
  const Result count = run({"net", "step", kXor, "--input", "1,0", "--input", "1"});
  EXPECT_EQ(count.exitCode, 2);
  EXPECT_EQ(count.out, "");  // nothing printed before the mistake is found
  EXPECT_NE(count.err.find("--input #2 '1' has 1 values"), std::string::npos) << count.err;
  EXPECT_NE(count.err.find("has 2 inputs"), std::string::npos) << count.err;
  for (const char* bad : {"1,x", "1,nan", "1,", "1,,0", "1,inf"}) {
    const Result r = run({"net", "step", kXor, "--input", bad});
    EXPECT_EQ(r.exitCode, 2) << bad;
    EXPECT_NE(r.err.find("not a finite number"), std::string::npos) << bad << ": " << r.err;
  }
  const Result none = run({"net", "step", kXor});
  EXPECT_NE(none.exitCode, 0);
  EXPECT_NE(none.err.find("--input"), std::string::npos) << none.err;
}

TEST_F(NetCommands, BrokenNetworkFileNamesFileAndLine) {
  const std::string broken = write("broken.dot", "digraph {\n  annevo_format=1;\n  0 -> ;\n}\n");
  const Result r = run({"net", "info", broken});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("annevo: " + broken + ":3: "), std::string::npos) << r.err;
  const Result missing = run({"net", "info", (dir_ / "nope.dot").string()});
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.err.find("nope.dot: cannot open"), std::string::npos) << missing.err;
  const Result bad = run({"net", "step", write("bad.dot", "digraph { annevo_format=1; incount=1; outcount=0;\n"
                                                          "  0 [type=input]; 1 [type=hidden, activation=relu]; }"),
                          "--input", "1"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("unknown activation 'relu'"), std::string::npos) << bad.err;
}

TEST_F(NetCommands, PruneRemovesDeadEndsAndSavesAtomically) {
  const std::string in = write("net.dot", kDeadEndNet);
  const std::string out = (dir_ / "pruned.dot").string();
  const Result r = run({"net", "prune", in, "-o", out});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "{\"removed\":1,\"hidden\":1,\"links\":2}\n");
  ann::RTNN expected = ann::NNInput::readFromString(kDeadEndNet, "net.dot");
  expected.prune();
  EXPECT_TRUE(ann::NNInput::readFromFile(out).sameNetwork(expected));
  EXPECT_EQ(slurp(out), ann::NNOutput::toDot(expected));
  EXPECT_EQ(files(), (std::vector<std::string>{"net.dot", "pruned.dot"}));  // no temporary left
  // A failing run leaves the existing output as it was.
  const std::string before = slurp(out);
  const Result fail = run({"net", "prune", write("bad.dot", "digraph {"), "-o", out});
  EXPECT_EQ(fail.exitCode, 2);
  EXPECT_EQ(slurp(out), before);
}

TEST_F(NetCommands, RenderPicksTheFormatFromTheExtension) {
  const fs::path png = dir_ / "xor.png", svg = dir_ / "xor.svg", dot = dir_ / "xor.dot";
  for (const fs::path& p : {png, svg, dot}) {
    const Result r = run({"net", "render", kXor, "-o", p.string()});
    EXPECT_EQ(r.exitCode, 0) << p << ": " << r.err;
  }
  EXPECT_EQ(slurp(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  EXPECT_NE(slurp(dot).find("pos="), std::string::npos);  // laid out
  EXPECT_TRUE(ann::NNInput::readFromFile(dot.string()).sameNetwork(ann::NNInput::readFromFile(kXor)));
  // Unknown extension: an error naming the file, and no file.
  const Result jpg = run({"net", "render", kXor, "-o", (dir_ / "xor.jpg").string()});
  EXPECT_EQ(jpg.exitCode, 2);
  EXPECT_NE(jpg.err.find("xor.jpg"), std::string::npos) << jpg.err;
  EXPECT_NE(jpg.err.find(".png, .svg or .dot"), std::string::npos) << jpg.err;
  const Result nodir = run({"net", "render", kXor, "-o", (dir_ / "no" / "such" / "x.png").string()});
  EXPECT_EQ(nodir.exitCode, 2);
  EXPECT_NE(nodir.err.find("x.png"), std::string::npos) << nodir.err;
  EXPECT_EQ(files(), (std::vector<std::string>{"xor.dot", "xor.png", "xor.svg"}));
}

TEST_F(NetCommands, EveryCommandHasHelp) {
  for (const char* cmd : {"info", "step", "prune", "render"}) {
    const Result r = run({"net", cmd, "--help"});
    EXPECT_EQ(r.exitCode, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("NET"), std::string::npos) << cmd;
  }
  const Result net = run({"net", "--help"});
  EXPECT_EQ(net.exitCode, 0);
  for (const char* cmd : {"info", "step", "prune", "render"}) EXPECT_NE(net.out.find(cmd), std::string::npos) << cmd;
}

namespace {

// A chain input -> h2 -> h3 -> ... -> output of `neurons` neurons, or (dense)
// every hidden neuron linked to every other: Graphviz's dot layout segfaults
// on the first from about 2·10^4 neurons and takes minutes on the second.
std::string bigNet(int neurons, bool dense) {
  std::ostringstream dot;
  dot << "digraph {\n  annevo_format=1; incount=1; outcount=1;\n  0 [type=input]; 1 [type=output, activation=tanh];\n";
  for (int i = 2; i < neurons; ++i) dot << "  " << i << " [type=hidden, activation=tanh];\n";
  int order = 0;
  auto link = [&](int a, int b) { dot << "  " << a << " -> " << b << " [order=" << order++ << ", w=0.5];\n"; };
  if (dense) {
    link(0, 2);
    for (int a = 2; a < neurons; ++a)
      for (int b = 2; b < neurons; ++b)
        if (a != b) link(a, b);
    link(neurons - 1, 1);
  } else {
    for (int i = 2, prev = 0; i <= neurons; prev = i, ++i) link(prev, i == neurons ? 1 : i);
  }
  dot << "}\n";
  return dot.str();
}

}  // namespace

TEST_F(NetCommands, RenderRefusesAHugeChainQuicklyAndSaysWhy) {
  const std::string net = write("chain.dot", bigNet(50000, false));
  const auto start = std::chrono::steady_clock::now();
  const Result r = run({"net", "render", net, "-o", (dir_ / "chain.png").string()});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("too large to draw (50000 neurons, 49999 links)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at most 5000 neurons and 20000 links"), std::string::npos) << r.err;
  EXPECT_EQ(files(), std::vector<std::string>{"chain.dot"}) << "no picture, no temporary file";
}

TEST_F(NetCommands, RenderOfADenseNetIsStoppedByTheLayoutLimitsNotByACrash) {
  // 28 hidden neurons, every pair linked: under the caps, but the layout alone
  // would take over a minute; the layout process is stopped at its limits.
  const std::string net = write("dense.dot", bigNet(30, true));
  const auto start = std::chrono::steady_clock::now();
  const Result r = run({"net", "render", net, "-o", (dir_ / "dense.svg").string()});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(50));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("Graphviz's dot layout of this network (30 neurons, 758 links)"), std::string::npos) << r.err;
  // Stopped at a limit (CPU or wall time, whichever comes first on a loaded
  // machine) or failed in the child: never a crash of the caller, never minutes.
  EXPECT_TRUE(r.err.find("was stopped") != std::string::npos || r.err.find("crashed") != std::string::npos ||
              r.err.find("failed") != std::string::npos)
      << r.err;
  EXPECT_EQ(files(), std::vector<std::string>{"dense.dot"});
  // The same process goes on drawing a small network.
  const Result ok = run({"net", "render", kXor, "-o", (dir_ / "xor.png").string()});
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_EQ(slurp(dir_ / "xor.png").substr(1, 3), "PNG");
}

TEST(NetRender, AnOversizedNetIsAUserErrorAndTheCallerGoesOn) {
  // In-process: a chain over the cap is refused with an exception, then a
  // small net is laid out (in the child process) and drawn as before.
  const ann::RTNN huge = ann::NNInput::readFromString(bigNet(6000, false), "huge.dot");
  EXPECT_THROW(ann::NNOutput::outputToBuffer(huge, "svg", true), annevo::UserError);
  const std::string svg = ann::NNOutput::outputToBuffer(ann::NNInput::readFromString(kScaleNet, "s.dot"), "svg", true);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
}
