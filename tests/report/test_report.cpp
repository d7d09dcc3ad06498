// annevo report without a browser (include/report/report.h): what the page
// holds for a run folder, a folder of runs and a benchmark; --figures; and
// bad input through the command: a clear error, exit code 2, no report.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "report/inputs.h"
#include "report/report.h"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("annevo_test_report_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A run folder as swarmsim writes it: one controller, its logs and best
// network (named), and a scene in which a food ball is eaten.
fs::path runFolder(const fs::path& dir, double scale = 1.0) {
  write(dir / "forager/evaluations.csv",
        "robot,evaluation,generation,phase,fitness,neurons,links,time\n"
        "r0,1,0,evolution," +
            std::to_string(0.5 * scale) +
            ",4,3,20\n"
            "r0,2,0,evolution," +
            std::to_string(1.5 * scale) +
            ",4,3,40\n"
            "r0,3,1,evolution," +
            std::to_string(1.0 * scale) +
            ",5,4,60\n"
            "r0,4,1,reevaluation,1.4,4,3,80\n");
  write(dir / "forager/generations.csv",
        "robot,generation,evaluations,best,mean,median,bestSoFar,time\nr0,0,2,1.5,1,1,1.5,40\n");
  ann::RTNN net(2, 2);
  net.addLink(0, 2, 0.5);
  net.addLink(1, 3, -0.5);
  ann::NNOutput::outputToFile(net, (dir / "forager/best.dot").string(), "dot", false,
                              {{"ir0", "bias"}, {"wheel.left", "wheel.right"}});
  write(
      dir / "scene.jsonl",
      R"({"format":"annevo-scene","version":1,"scenario":"t.xml","time_step":0.01,"every":10,"seed":3,"floor":{"width":0.8,"length":0.8}}
{"tick":0,"t":0,"add":[{"id":0,"kind":"robot","shape":"cylinder","size":[0.0375,0.0375,0.045],"color":[0.2,0.6,0.3],"z":0.03,"pose":[0,0,0],"name":"r0","type":"epuck"},{"id":1,"kind":"object","shape":"sphere","size":[0.015,0.015,0.015],"color":[0.5,0,0.5],"z":0.015,"pose":[0.1,0,0]}]}
{"tick":10,"t":0.1,"move":[[0,0.05,0,0]]}
{"tick":20,"t":0.2,"remove":[1],"move":[[0,0.1,0,0]]}
)");
  return dir;
}

report::Report build(const fs::path& input) {
  report::ReportOptions o;
  o.input = input.string();
  return report::buildReport(o);
}

// The exit code of `annevo ARGS` and what it printed on stderr.
std::pair<int, std::string> runAnnevo(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const int status = std::system((std::string(ANNEVO_EXE) + " " + args + " > /dev/null 2> " + err.string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
}

}  // namespace

TEST(Report, RunFolderPageHoldsChartsNetworkReplayAndScriptInline) {
  const fs::path dir = runFolder(scratch("run") / "food");
  const report::Report r = build(dir);
  EXPECT_EQ(r.title, "swarmsim run food");
  // Fitness over time and over evaluations, as inline SVG and as figures.
  ASSERT_EQ(r.figures.size(), 2u);
  EXPECT_EQ(r.figures[0].name, "fitness_time");
  EXPECT_EQ(r.figures[1].name, "fitness_evaluations");
  EXPECT_EQ(count(r.html, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\""), 2u);
  // The best network drawn with its names.
  EXPECT_NE(r.html.find(">wheel.right<"), std::string::npos);
  EXPECT_NE(r.html.find("inputs: ir0, bias; outputs: wheel.left, wheel.right"), std::string::npos);
  // The replay's data and the player.
  EXPECT_NE(r.html.find("id=\"replay-canvas\""), std::string::npos);
  EXPECT_NE(r.html.find("\"died\":2"), std::string::npos);  // the eaten food
  EXPECT_NE(r.html.find("1 objects of which 1 were removed"), std::string::npos);
  // Self-contained: the script and style are in the page, nothing is loaded.
  EXPECT_NE(r.html.find("window.annevoReport"), std::string::npos);
  for (const char* external : {"src=\"http", "href=\"http", "<link ", "src=\"//", "import("})
    EXPECT_EQ(r.html.find(external), std::string::npos) << external;
  // The same bytes every time (two runs of the command; Graphviz numbers its
  // SVG ids per process).
  for (const char* name : {"a.html", "b.html"})
    EXPECT_EQ(
        runAnnevo("report " + dir.string() + " -o " + (dir.parent_path() / name).string(), dir.parent_path()).first, 0);
  EXPECT_EQ(slurp(dir.parent_path() / "a.html"), slurp(dir.parent_path() / "b.html"));
}

TEST(Report, FolderOfRunsShowsABandOverRuns) {
  const fs::path dir = scratch("runs");
  runFolder(dir / "seed1", 1.0);
  runFolder(dir / "seed2", 2.0);
  fs::create_directories(dir / "not-a-run");
  const report::Report r = build(dir);
  EXPECT_EQ(r.title, "swarmsim runs in annevo_test_report_runs");
  EXPECT_NE(r.html.find("Fitness over simulated time, 2 runs"), std::string::npos);
  EXPECT_NE(r.html.find("min-max over runs"), std::string::npos);
  EXPECT_NE(r.html.find("<path class=\"band\""), std::string::npos);
  EXPECT_NE(r.html.find("<td>seed2</td>"), std::string::npos);
}

TEST(Report, BenchmarkJsonGivesTheTableBoxPlotAndSolvedFraction) {
  const fs::path dir = scratch("bench");
  write(dir / "exp.json", R"({"file": "e.json", "title": "Table X", "source": "thesis", "columns": ["p"],
    "rows": [
      {"columns": {"p": "1"}, "setting": {"task": "spv", "max_evaluations": 1000},
       "reference": {"min": 10, "max": 90, "mean": 40, "median": 35},
       "runs": [{"seed": 1, "solved": true, "evaluations": 20}, {"seed": 2, "solved": true, "evaluations": 60},
                {"seed": 3, "solved": false, "evaluations": 1000}]},
      {"columns": {"p": "2"}, "setting": {"task": "spv", "max_evaluations": 1000},
       "runs": [{"seed": 1, "solved": true, "evaluations": 30}]}
    ], "complete": false})");
  const report::Report r = build(dir / "exp.json");
  EXPECT_EQ(r.title, "Table X");
  ASSERT_EQ(r.figures.size(), 2u);
  EXPECT_EQ(r.figures[0].name, "evaluations_to_solve");
  EXPECT_EQ(r.figures[1].name, "solved_fraction");
  EXPECT_NE(r.html.find("<td>p=1</td><td class=\"num\">2/3</td><td class=\"num\">20</td><td class=\"num\">40</td>"
                        "<td class=\"num\">40</td><td class=\"num\">60</td><td class=\"num\">10</td>"),
            std::string::npos);
  EXPECT_NE(r.html.find("incomplete: the experiment was interrupted"), std::string::npos);
  EXPECT_NE(r.html.find("thesis (min-max)"), std::string::npos);
}

TEST(Report, FiguresAreWrittenAsSvgAndPng) {
  const fs::path dir = scratch("figures");
  runFolder(dir / "run");
  report::ReportOptions o;
  o.input = (dir / "run").string();
  o.output = (dir / "report.html").string();
  o.figuresDir = (dir / "figures").string();
  const auto written = report::writeReport(o);
  EXPECT_EQ(written.size(), 5u);
  for (const char* name : {"fitness_time", "fitness_evaluations"}) {
    const std::string svg = slurp(dir / "figures" / (std::string(name) + ".svg"));
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    const std::string png = slurp(dir / "figures" / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    // Twice the SVG's size (760 x 360): width and height in the IHDR chunk.
    auto be32 = [&](std::size_t at) {
      return (unsigned(static_cast<unsigned char>(png[at])) << 24) |
             (unsigned(static_cast<unsigned char>(png[at + 1])) << 16) |
             (unsigned(static_cast<unsigned char>(png[at + 2])) << 8) |
             unsigned(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 1520u);
    EXPECT_EQ(be32(20), 720u);
  }
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

// Bad input: a clear message naming the file (and line), exit code 2, and no
// report written (an existing one is left as it was).
TEST(ReportCommand, BadInputIsAUserErrorAndWritesNothing) {
  const fs::path dir = scratch("bad");
  runFolder(dir / "good");
  write(dir / "report.html", "the previous report");
  fs::create_directories(dir / "empty");
  runFolder(dir / "corrupt-csv");
  write(dir / "corrupt-csv/forager/evaluations.csv", "robot,evaluation,generation,phase,fitness\nr0,1,0,evolution\n");
  runFolder(dir / "corrupt-scene");
  write(dir / "corrupt-scene/scene.jsonl",
        "{\"format\":\"annevo-scene\",\"version\":1,\"time_step\":0.01,\"every\":1,"
        "\"floor\":{\"width\":1,\"length\":1}}\n{\"t\":0,\"add\":[{\"id\":0}]}\n");
  write(dir / "broken.json", "{\"rows\": [ {\"setting\": }\n");
  write(dir / "other.json", "{\"hello\": 1}\n");
  struct Case {
    std::string args, expected;
  };
  const std::string out = " -o " + (dir / "report.html").string();
  const std::vector<Case> cases = {
      {(dir / "empty").string() + out, "empty: neither a swarmsim run folder"},
      {(dir / "missing").string() + out, "missing: no such file or folder"},
      {(dir / "corrupt-csv").string() + out,
       "corrupt-csv/forager/evaluations.csv:2: a row of 4 fields; expected 5 as in the header"},
      {(dir / "corrupt-scene").string() + out, "corrupt-scene/scene.jsonl:2: body kind '' (expected world"},
      {(dir / "broken.json").string() + out, "broken.json:1: invalid JSON"},
      {(dir / "other.json").string() + out, "other.json: expected the --json output of annevo benchmark"},
      {(dir / "good").string() + " -o " + (dir / "no/such/folder/r.html").string(), "-o: the folder"},
      {(dir / "good").string() + " -o " + dir.string(),
       "-o: is a directory; expected a regular file or a new file name"},
  };
  for (const Case& c : cases) {
    const auto [code, err] = runAnnevo("report " + c.args, dir);
    EXPECT_EQ(code, 2) << c.args << "\n" << err;
    EXPECT_NE(err.find(c.expected), std::string::npos) << err;
    EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
    EXPECT_EQ(slurp(dir / "report.html"), "the previous report") << c.args;
  }
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  // And the good folder does write it.
  const auto [code, err] = runAnnevo("report " + (dir / "good").string() + out, dir);
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(slurp(dir / "report.html").find("<!DOCTYPE html>"), std::string::npos);
}
