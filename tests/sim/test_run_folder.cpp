// A swarmsim run folder (docs/swarmsim.md): a second run into a folder that
// holds files is refused unless --force, for --output and for --seeds; its
// CSV files follow RFC 4180 and have their headers on disk from the start.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../files_test_util.h"
#include "report/inputs.h"

namespace fs = std::filesystem;
using annevo::test::Folder;

namespace {

using Result = annevo::test::CommandResult;

using annevo::test::swarmsim;

const std::string kArena = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/epuck_arena.xml";

using annevo::test::contentOf;

}  // namespace

TEST(RunFolder, ASecondRunIntoTheSameFolderIsRefusedAndTheFirstIsKept) {
  Folder dir;
  const std::string run = kArena + " --steps 5 --quiet --output " + dir.file("run");
  ASSERT_EQ(swarmsim(run).code, 0);
  const std::string manifest = contentOf(dir.file("run/manifest.json"));
  ASSERT_FALSE(manifest.empty());

  EXPECT_EXIT2_WITH(swarmsim(run + " --seed 9"), dir.file("run") +
                                                     ": --output: the folder is not empty (1 entry, e.g. "
                                                     "manifest.json: an earlier run?); expected a new "
                                                     "or empty folder, or --force");
  EXPECT_EQ(contentOf(dir.file("run/manifest.json")), manifest) << "the refused run touched the first run's files";

  // --force writes into it; an existing empty folder needs no --force.
  ASSERT_EQ(swarmsim(run + " --seed 9 --force").code, 0);
  EXPECT_NE(contentOf(dir.file("run/manifest.json")).find("\"seed\": 9"), std::string::npos);
  fs::create_directory(dir.file("empty"));
  EXPECT_EQ(swarmsim(kArena + " --steps 5 --quiet --output " + dir.file("empty")).code, 0);
}

TEST(RunFolder, SeedsIntoAFolderThatHoldsFilesAreRefusedUnlessForced) {
  Folder dir;
  const std::string seeds = kArena + " --steps 5 --seeds 1-2 --output " + dir.file("many");
  ASSERT_EQ(swarmsim(seeds).code, 0);
  EXPECT_EXIT2_WITH(swarmsim(seeds), dir.file("many") + ": --output: the folder is not empty (2 entries, e.g. seed-1");
  const Result forced = swarmsim(seeds + " --force");
  EXPECT_EQ(forced.code, 0) << forced.output;  // every seed's own folder is written into too
  EXPECT_TRUE(fs::is_regular_file(dir.file("many/seed-2/manifest.json")));
}

// --- CSV (RFC 4180) ---------------------------------------------------------------

namespace {

// Two e-pucks whose names need quoting in CSV, each evolving with a log;
// with `exchange` they send each other networks (migrations.csv).
std::string quotingScenario(int ticksPerDriver, bool exchange = false) {
  std::string controllers;
  for (const auto& [name, robot] : {std::pair{"first", "r,0"}, std::pair{"second", "a&quot;b"}})
    controllers +=
        std::string("<Controller name=\"") + name +
        "\" type=\"Plugin:libann.so\" class=\"RobotController\" robotToControl=\"" + robot +
        "\"><Param name=\"algorithm\" value=\"" + (exchange ? "gnarl-island" : "random-search") +
        "\"/><Param name=\"PopulationSize\" "
        "value=\"2\"/><Param name=\"fitness\" value=\"obstacle-avoidance\"/><Param name=\"inputs\" "
        "value=\"ir,bias\"/><Param name=\"ticksPerDriver\" value=\"" +
        std::to_string(ticksPerDriver) + "\"/>" +
        (exchange ? "<Param name=\"exchange\" value=\"true\"/><Param name=\"exchangeInterval\" value=\"1\"/>" : "") +
        "</Controller>\n";
  const std::string rab = exchange ? R"(<Sensor type="range-and-bearing" range="0.8" bytes="1024"/>)" : "";
  return R"(<Scenario>
  <World timeStep="0.01" duration="10" seed="1"/>
  <Map width="1" length="1" wallHeight="0.08"/>
  <Robot type="epuck" name="r,0" x="-0.2" y="0"><Sensor type="infrared" name="ir"/>)" +
         rab + R"(</Robot>
  <Robot type="epuck" name="a&quot;b" x="0.2" y="0" yaw="180"><Sensor type="infrared" name="ir"/>)" +
         rab + R"(</Robot>
  <Plugin name="libann.so"/>
)" + controllers +
         "</Scenario>\n";
}

std::string pluginFlags() { return " --allow-plugin " + std::string(ANN_PLUGIN); }

}  // namespace

TEST(RunFolder, RobotNamesWithCommasAndQuotesKeepEveryCsvRowIntact) {
  Folder dir;
  std::ofstream(dir.file("q.xml")) << quotingScenario(10, true);
  const Result r = swarmsim(dir.file("q.xml") + pluginFlags() + " --steps 100 --quiet --output " + dir.file("run") +
                            " --trace " + dir.file("trace.csv"));
  ASSERT_EQ(r.code, 0) << r.output;
  // parseCsv requires as many fields in every row as in the header.
  const report::CsvTable trace = report::parseCsv(contentOf(dir.file("trace.csv")), "trace.csv");
  ASSERT_EQ(trace.rows.size(), 2u * 101u);
  EXPECT_EQ(trace.rows[0][trace.column("robot")], "r,0");
  EXPECT_EQ(trace.rows[1][trace.column("robot")], "a\"b");
  EXPECT_NE(contentOf(dir.file("trace.csv")).find(",\"a\"\"b\","), std::string::npos);
  for (const auto& [folder, robot] : {std::pair{"first", "r,0"}, std::pair{"second", "a\"b"}}) {
    for (const char* log : {"evaluations.csv", "generations.csv"}) {
      const std::string file = dir.file(std::string("run/") + folder + "/" + log);
      const report::CsvTable t = report::parseCsv(contentOf(file), file);
      ASSERT_FALSE(t.rows.empty()) << file;
      for (const auto& row : t.rows) EXPECT_EQ(row[t.column("robot")], robot) << file;
    }
  }
  const std::string migrations = dir.file("run/migrations.csv");
  const report::CsvTable m = report::parseCsv(contentOf(migrations), migrations);
  ASSERT_FALSE(m.rows.empty()) << contentOf(migrations);
  for (const auto& row : m.rows) {
    const std::string sender = row[m.column("sender")], receiver = row[m.column("receiver")];
    EXPECT_TRUE((sender == "r,0" && receiver == "a\"b") || (sender == "a\"b" && receiver == "r,0"))
        << sender << " -> " << receiver;
  }
  // annevo report reads the folder (its reader is the same CSV reader).
  const report::RunFolder in = report::readRunFolder(dir.file("run"));
  ASSERT_EQ(in.controllers.size(), 2u);
  EXPECT_EQ(in.controllers[0].evaluations.at(0).robot, "r,0");
  EXPECT_EQ(in.controllers[1].evaluations.at(0).robot, "a\"b");
}

// The logs' headers are on disk before the first row: a run killed with
// SIGKILL before its first evaluation ended leaves files a CSV reader takes.
TEST(RunFolder, ARunKilledBeforeItsFirstRowLeavesParseableLogs) {
  Folder dir;
  std::ofstream(dir.file("q.xml")) << quotingScenario(1000000);
  const std::string out = dir.file("run");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string scenario = dir.file("q.xml");
    execl(SWARMSIM_EXE, SWARMSIM_EXE, scenario.c_str(), "--allow-plugin", ANN_PLUGIN, "--seconds", "100000", "--quiet",
          "--output", out.c_str(), nullptr);
    _exit(127);
  }
  const std::string log = out + "/first/evaluations.csv";
  bool written = false;
  for (int i = 0; i < 1000 && !written; ++i) {  // up to 10 s
    std::error_code ec;
    written = fs::exists(out + "/second/generations.csv", ec) && fs::file_size(log, ec) > 0 &&
              fs::file_size(out + "/second/generations.csv", ec) > 0;
    if (!written) usleep(10000);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(written) << "no header in the logs after 10 s";
  EXPECT_TRUE(WIFSIGNALED(status));
  for (const char* f : {"first/evaluations.csv", "first/generations.csv", "second/evaluations.csv"}) {
    const std::string file = out + "/" + f;
    const report::CsvTable t = report::parseCsv(contentOf(file), file);
    EXPECT_TRUE(t.rows.empty()) << file;
    EXPECT_TRUE(t.has("robot")) << file;
  }
}

// --gui runs the requested length and exits (under Xvfb, as
// scenarios/watch_saved_network.xml shows), leaving complete outputs.
TEST(RunFolder, TheWindowEndsWithTheRunUnderXvfb) {
  if (annevo::test::runCommand("which xvfb-run").code != 0) GTEST_SKIP() << "no xvfb-run";
  Folder dir;
  const std::string scenario = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/watch_saved_network.xml";
  const Result r = annevo::test::runCommand("xvfb-run -a " + std::string(SWARMSIM_EXE) + " " + scenario +
                                            " --steps 30 --gui --output " + dir.file("run"));
  ASSERT_EQ(r.code, 0) << r.output;  // runCommand's timeout gives 124 for a window that stays open
  EXPECT_NE(r.output.find("swarmsim: 30 ticks"), std::string::npos) << r.output;
  EXPECT_NE(contentOf(dir.file("run/manifest.json")).find("\"ended\": \"finished\""), std::string::npos);
  const report::CsvTable log = report::parseCsv(contentOf(dir.file("run/watcher/evaluations.csv")), "evaluations.csv");
  EXPECT_TRUE(log.has("fitness"));
}
