// `annevo net export` as a user runs it: the built binary on .dot files, the
// generated files compiled with gcc and answering as `annevo net step` does;
// and every mistake a clear message, exit code 2 and no file written
// (docs/real-robot.md, "Exported C").
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>

#include "../ann/test_rtnn_random.h"
#include "../shell_quote.h"
#include "ann/nn_io.h"
#include "annevo/rng.h"
#include "c_golden.h"

namespace {

using namespace c_golden;

const std::string kAnnevo = std::string(ANNEVO_BINARY_DIR) + "/src/tools/annevo";
const std::string kNets = std::string(ANNEVO_SOURCE_DIR) + "/examples/nets/";

using test_util::shellQuote;

Result annevo(const std::vector<std::string>& args) {
  std::string cmd = shellQuote(kAnnevo);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shellQuote(a);
  }
  return shell(cmd);
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A C program that steps the exported net P through `inputs` (one vector per
// timestep) and prints the outputs as `annevo net step` does (%.17g, commas).
std::string stepProgram(const std::string& prefix, const std::vector<std::vector<double>>& inputs) {
  std::string c = "#include <stdio.h>\n#include \"" + prefix + ".h\"\n\nint main(void) {\n";
  c += "  " + prefix + "_state s;\n  " + prefix + "_real in[" + prefix + "_INPUTS + 1], out[" + prefix +
       "_OUTPUTS + 1];\n  int o;\n  " + prefix + "_reset(&s);\n";
  for (const auto& step : inputs) {
    for (std::size_t i = 0; i < step.size(); ++i)
      c += "  in[" + std::to_string(i) + "] = " + ann::formatExact(step[i]) + ";\n";
    c += "  " + prefix + "_step(&s, in, out);\n";
    c += "  for (o = 0; o < " + prefix + "_OUTPUTS; ++o) printf(o ? \",%.17g\" : \"%.17g\", out[o]);\n";
    c += "  printf(\"\\n\");\n";
  }
  c += "  return 0;\n}\n";
  return c;
}

class CExportCli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::exists(kAnnevo)) << "the annevo tool is not built: " << kAnnevo; }
  ScratchDir dir_;
};

// The shipped example nets and random nets: export, compile, run, and compare
// with `annevo net step` on the same inputs, character for character.
TEST_F(CExportCli, ExportedNetsPrintWhatNetStepPrints) {
  if (!haveTool("gcc")) GTEST_SKIP() << "gcc is not installed; not tested";
  std::vector<std::string> paths = {kNets + "xor.dot", kNets + "mlp.dot"};
  annevo::Rng rng(2026);
  while (paths.size() < 14) {
    ann::RTNN net = rtnn_test::randomNet(rng);
    if (net.incount() == 0) continue;  // net step needs an --input per timestep
    const std::size_t i = paths.size();
    const std::string path = dir_.file("random" + std::to_string(i) + ".dot");
    ann::writeFileAtomically(path, ann::NNOutput::toDot(net));
    paths.push_back(path);
  }
  for (std::size_t n = 0; n < paths.size(); ++n) {
    SCOPED_TRACE(paths[n]);
    const ann::RTNN net = ann::NNInput::readFromFile(paths[n]);
    std::vector<std::vector<double>> inputs;
    std::vector<std::string> stepArgs = {"net", "step", paths[n]};
    for (int t = 0; t < 8; ++t) {
      inputs.push_back(rtnn_test::randomInput(rng, net.incount()));
      std::string text;
      for (double v : inputs.back()) {
        if (!text.empty()) text += ',';
        text += ann::formatExact(v);
      }
      stepArgs.push_back(std::string("--input=").append(text));
    }
    const Result expected = annevo(stepArgs);
    ASSERT_EQ(expected.exitCode, 0) << expected.out;
    const std::string prefix = "net" + std::to_string(n);
    const Result exported = annevo({"net", "export", paths[n], "--prefix", prefix, "-o", dir_.path().string()});
    ASSERT_EQ(exported.exitCode, 0) << exported.out;
    EXPECT_EQ(exported.out, "");
    writeText(dir_.path() / (prefix + "_main.c"), stepProgram(prefix, inputs));
    const std::string exe = dir_.file(prefix + "_main");
    const Result build = shell("gcc " + kStrictFlags + " -I" + dir_.path().string() + " " + dir_.file(prefix + ".c") +
                               " " + dir_.file(prefix + "_main.c") + " -o " + exe + " -lm");
    ASSERT_EQ(build.exitCode, 0) << build.out;
    const Result run = shell(exe);
    ASSERT_EQ(run.exitCode, 0);
    EXPECT_EQ(run.out, expected.out);
  }
}

TEST_F(CExportCli, WritesExactlyTheTwoFilesWithTheChosenTypeAndTiming) {
  const Result r = annevo({"net", "export", kNets + "mlp.dot", "--prefix", "mlp", "--type", "q16", "--input-timing",
                           "immediate", "-o", dir_.path().string()});
  ASSERT_EQ(r.exitCode, 0) << r.out;
  EXPECT_EQ(filesIn(dir_.path()), (std::vector<std::string>{"mlp.c", "mlp.h"}));
  const std::string h = readText(dir_.path() / "mlp.h");
  EXPECT_NE(h.find("typedef int32_t mlp_real;"), std::string::npos);
  EXPECT_NE(h.find("#define mlp_INPUTS 3"), std::string::npos);
  EXPECT_NE(h.find("#define mlp_OUTPUTS 2"), std::string::npos);
  EXPECT_NE(h.find("void mlp_step(mlp_state *s, const mlp_real *in, mlp_real *out);"), std::string::npos);
  EXPECT_NE(h.find("input timing immediate"), std::string::npos);
  // Defaults: double, latched (as net step); an existing file is replaced.
  const Result d = annevo({"net", "export", kNets + "mlp.dot", "--prefix", "mlp", "-o", dir_.path().string()});
  ASSERT_EQ(d.exitCode, 0) << d.out;
  EXPECT_NE(readText(dir_.path() / "mlp.h").find("typedef double mlp_real;"), std::string::npos);
  EXPECT_NE(readText(dir_.path() / "mlp.h").find("input timing latched"), std::string::npos);
  EXPECT_EQ(filesIn(dir_.path()), (std::vector<std::string>{"mlp.c", "mlp.h"}));
}

TEST_F(CExportCli, MistakesAreClearErrorsAndWriteNothing) {
  const std::string out = dir_.file("out");
  fs::create_directories(out);
  const std::string broken = dir_.file("broken.dot");
  writeText(broken, "digraph {\n  annevo_format=1; incount=1; outcount=1;\n  0 [type=input];\n  1 [type=oops];\n}\n");
  const std::string syntax = dir_.file("syntax.dot");
  writeText(syntax, "digraph {\n  annevo_format=1; incount=1; outcount=1;\n  0 [type=input;\n}\n");
  const std::string heavy = dir_.file("heavy.dot");
  writeText(heavy,
            "digraph {\n  annevo_format=1; incount=1; outcount=1;\n  0 [type=input];\n"
            "  1 [type=output, activation=linear];\n  0 -> 1 [w=40000];\n}\n");
  const std::string mlp = kNets + "mlp.dot";
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{broken, "--prefix", "p", "-o", out}, "broken.dot: neuron '1': unknown type 'oops'"},
      {{syntax, "--prefix", "p", "-o", out}, "syntax.dot:4: Graphviz: syntax error"},
      {{dir_.file("missing.dot"), "--prefix", "p", "-o", out}, "missing.dot: cannot open"},
      {{mlp, "--prefix", "9lives", "-o", out}, "starts with a digit"},
      {{mlp, "--prefix", "robot-net", "-o", out}, "contains '-'"},
      {{mlp, "--prefix", "_net", "-o", out}, "reserved"},
      {{mlp, "--prefix", "", "-o", out}, "empty"},
      {{mlp, "--prefix", std::string(25, 'a'), "-o", out}, "at most 24"},
      {{mlp, "--prefix", "p", "--type", "int8", "-o", out}, "--type 'int8'"},
      {{mlp, "--prefix", "p", "--input-timing", "soon", "-o", out}, "--input-timing 'soon'"},
      {{mlp, "--prefix", "p", "-o", dir_.file("no/such")}, "not a folder"},
      {{mlp, "--prefix", "p", "-o", broken}, "not a folder"},
      {{mlp, "--prefix", "p", "-o", "/proc"}, "/proc/p.h: cannot create a temporary file"},
      {{heavy, "--prefix", "p", "--type", "q16", "-o", out}, "the weight of link 0->1 is 40000, outside the q16 range"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"net", "export"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = annevo(args);
    SCOPED_TRACE(r.out);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find(c.message), std::string::npos) << "expected: " << c.message;
    EXPECT_TRUE(filesIn(out).empty());
  }
  // A target that is a folder: neither file is written, an existing header
  // stays as it was.
  fs::create_directories(dir_.path() / "out" / "p.c");
  writeText(dir_.path() / "out" / "p.h", "old");
  const Result r = annevo({"net", "export", mlp, "--prefix", "p", "-o", out});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("p.c: is a directory; expected a regular file or a new file name"), std::string::npos) << r.out;
  EXPECT_EQ(readText(dir_.path() / "out" / "p.h"), "old");
  EXPECT_EQ(filesIn(out), (std::vector<std::string>{"p.c", "p.h"}));
}

TEST_F(CExportCli, HasHelp) {
  const Result r = annevo({"net", "export", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  for (const char* option : {"--prefix", "--type", "--input-timing", "--output"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

}  // namespace
