// Offline evolution in swarmsim (mode=offline; src/sim/offline.h): the
// shipped scenario's files with 1 and 2 worker processes are the same bytes,
// another seed gives another run, a killed worker or an interrupt ends the
// run without leaving a worker behind, and bad parameters or flags are user
// errors naming what was wrong. Runs the built swarmsim.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../command_util.h"
#include "../shell_quote.h"
#include "ann/nn_io.h"

namespace {

namespace fs = std::filesystem;
using test_util::readFile;
using test_util::shellQuote;

const std::string kScenario = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/offline_obstacle_avoidance.xml";

fs::path scratch(const std::string& name) { return test_util::scratchDir("annevo_offline_", name); }

test_util::Result swarmsim(const std::string& args) {
  return test_util::runShell("timeout 300 " + shellQuote(SWARMSIM_EXE) + " " + args);
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// The shipped scenario with `from` replaced by `to` (each must be there), in `dir`.
fs::path variant(const fs::path& dir, const std::string& name,
                 const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = readFile(kScenario);
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos)
      ADD_FAILURE() << "not in the scenario: " << from;
    else
      text.replace(at, from.size(), to);
  }
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The pids of `parent`'s child processes.
std::vector<pid_t> childrenOf(pid_t parent) {
  std::ifstream in("/proc/" + std::to_string(parent) + "/task/" + std::to_string(parent) + "/children");
  std::vector<pid_t> out;
  for (pid_t p; in >> p;) out.push_back(p);
  return out;
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }

// swarmsim with 2 workers on the shipped scenario with long evaluations (it
// is still evolving when the test acts), into DIR/out, its output in
// DIR/log.txt; once both workers run, and 200 ms more.
struct LongRun {
  fs::path dir;
  pid_t host = -1;
  std::vector<pid_t> workers;

  explicit LongRun(const std::string& name) : dir(scratch(name)) {
    const fs::path scenario = variant(dir, "long.xml", {{"value=\"5\"", "value=\"2000\""}});
    const fs::path out = dir / "out", log = dir / "log.txt";
    host = fork();
    if (host == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      execl(SWARMSIM_EXE, SWARMSIM_EXE, scenario.c_str(), "--workers", "2", "--output", out.c_str(), nullptr);
      _exit(127);
    }
    for (int i = 0; i < 600 && childrenOf(host).size() < 2; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    workers = childrenOf(host);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  // The host's exit code (-1 if it did not exit), after it ended.
  int wait() const {
    int status = 0;
    if (waitpid(host, &status, 0) != host || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
  }
  std::string log() const { return readFile(dir / "log.txt"); }
  std::string ended() const { return nlohmann::json::parse(readFile(dir / "out" / "manifest.json"))["ended"]; }
};

}  // namespace

TEST(OfflineEvolution, OneAndTwoWorkerProcessesWriteTheSameFiles) {
  const fs::path dir = scratch("workers");
  // Both into the same folder (the manifest records it), then moved aside.
  const std::string out = " --output " + shellQuote((dir / "out").string());
  const test_util::Result one = swarmsim(shellQuote(kScenario) + out + " --workers 1");
  ASSERT_EQ(one.exitCode, 0) << one.output;
  EXPECT_NE(one.output.find("offline evolution of 'avoider': 11 batches, 206 evaluation worlds"), std::string::npos)
      << one.output;
  fs::rename(dir / "out", dir / "one");
  const test_util::Result two = swarmsim(shellQuote(kScenario) + out + " --workers 2");
  ASSERT_EQ(two.exitCode, 0) << two.output;
  EXPECT_NE(two.output.find("on 2 processes"), std::string::npos) << two.output;
  fs::rename(dir / "out", dir / "two");

  const fs::path logs = "avoider";
  EXPECT_EQ(filesIn(dir / "one" / logs),
            (std::vector<std::string>{"best.dot", "best.png", "evaluations.csv", "generations.csv"}));
  EXPECT_EQ(filesIn(dir / "two" / logs), filesIn(dir / "one" / logs));
  for (const std::string& f : filesIn(dir / "one" / logs))
    EXPECT_EQ(readFile(dir / "two" / logs / f), readFile(dir / "one" / logs / f)) << f;
  EXPECT_EQ(nlohmann::json::parse(readFile(dir / "two" / "manifest.json"))["ended"], "finished");

  // 10 generations of 10 networks, then 3 re-evaluations of the best; the
  // time column counts the simulated seconds of every world so far (2 x 5 s
  // per network).
  const std::string evals = readFile(dir / "one" / logs / "evaluations.csv");
  EXPECT_EQ(count(evals, ",evolution,"), 100);
  EXPECT_EQ(count(evals, ",reevaluation,"), 3);
  EXPECT_NE(evals.find("\nr0,1,0,evolution,"), std::string::npos) << evals;
  EXPECT_NE(evals.find(",10\nr0,2,0,evolution,"), std::string::npos) << evals;
  EXPECT_EQ(evals.substr(evals.size() - 6), ",1030\n") << evals;
  const std::string gens = readFile(dir / "one" / logs / "generations.csv");
  EXPECT_EQ(count(gens, "\nr0,"), 10);
  EXPECT_NE(gens.find("\nr0,9,100,"), std::string::npos) << gens;
  // Evolution improves on the first generation (NEAT on this task).
  std::istringstream rows(gens);
  std::string line;
  std::vector<double> bestSoFar;
  std::getline(rows, line);
  while (std::getline(rows, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 8u) << line;
    bestSoFar.push_back(std::stod(cells[6]));
  }
  EXPECT_GT(bestSoFar.back(), bestSoFar.front());
  const ann::RTNN best = ann::NNInput::readFromFile((dir / "one" / logs / "best.dot").string());
  EXPECT_EQ(best.incount(), 9u);
  EXPECT_EQ(best.outcount(), 2u);

  // Another seed, another run.
  const test_util::Result other = swarmsim(shellQuote(kScenario) + out + " --seed 2 --quiet");
  ASSERT_EQ(other.exitCode, 0) << other.output;
  EXPECT_NE(readFile(dir / "out" / logs / "evaluations.csv"), evals);
}

TEST(OfflineEvolution, AKilledWorkerFailsTheRunAndLeavesNoWorkerBehind) {
  const LongRun run("killed");
  ASSERT_GT(run.host, 0);
  ASSERT_EQ(run.workers.size(), 2u) << run.log();
  ::kill(run.workers[0], SIGKILL);
  EXPECT_EQ(run.wait(), 3);
  const std::string log = run.log();
  EXPECT_NE(log.find("offline worker process was killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("the run is incomplete"), std::string::npos) << log;
  EXPECT_EQ(run.ended(), "failed");
  EXPECT_FALSE(alive(run.workers[1]));  // the other worker was stopped and waited for
}

TEST(OfflineEvolution, AnInterruptEndsTheRunAndItsWorkers) {
  const LongRun run("interrupt");
  ASSERT_GT(run.host, 0);
  ASSERT_EQ(run.workers.size(), 2u) << run.log();
  ::kill(run.host, SIGINT);
  EXPECT_EQ(run.wait(), 128 + SIGINT);
  EXPECT_NE(run.log().find("interrupted by signal 2 after"), std::string::npos) << run.log();
  EXPECT_EQ(run.ended(), "interrupted");
  for (pid_t w : run.workers) EXPECT_FALSE(alive(w)) << w;
}

TEST(OfflineEvolution, BadParametersAndFlagsAreUserErrors) {
  const fs::path dir = scratch("bad");
  const std::string out = " --output " + shellQuote((dir / "out").string());
  struct Case {
    std::string what;
    std::vector<std::pair<std::string, std::string>> edits;
    std::string flags;
    std::string message;
  };
  const std::string gen = "<Param name=\"stopEvolutionGeneration\" value=\"10\"/>";
  const std::vector<Case> cases = {
      {"no generation limit",
       {{gen, ""}},
       "",
       "parameter stopEvolutionGeneration = \"0\": expected at least 1 with mode=offline"},
      {"watching offline",
       {{gen, gen + "<Param name=\"evolve\" value=\"false\"/><Param name=\"network\" value=\"x.dot\"/>"}},
       "",
       "parameter evolve = \"false\": expected true with mode=offline"},
      {"an unknown mode", {{"value=\"offline\"", "value=\"offlne\""}}, "", "parameter mode = \"offlne\""},
      {"no evaluation",
       {{"<Param name=\"evaluations\" value=\"2\"/>", "<Param name=\"evaluations\" value=\"0\"/>"}},
       "",
       "parameter evaluations = \"0\""},
      {"less than a tick",
       {{"<Param name=\"evaluationTime\" value=\"5\"/>", "<Param name=\"evaluationTime\" value=\"0.001\"/>"}},
       "",
       "expected at least one time step (0.01 s) with mode=offline"},
      {"ticks of an unstepped world", {}, " --seconds 5", "--seconds: controller 'avoider' evolves offline"},
      {"a trace",
       {},
       " --trace " + shellQuote((dir / "t.csv").string()),
       "--trace: controller 'avoider' evolves offline"},
      {"two offline controllers",
       {{"</Scenario>",
         "<Robot type=\"epuck\" name=\"r1\" x=\"0.3\" y=\"0\"><Sensor type=\"infrared\" name=\"ir\"/></Robot>"
         "<Controller name=\"second\" type=\"Plugin:libann.so\" class=\"RobotController\" robotToControl=\"r1\">"
         "<Param name=\"mode\" value=\"offline\"/><Param name=\"stopEvolutionGeneration\" value=\"1\"/>"
         "</Controller></Scenario>"}},
       "",
       "controllers 'avoider' and 'second' both have mode=offline"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const fs::path file = variant(dir, "case" + std::to_string(n++) + ".xml", c.edits);
    fs::remove_all(dir / "out");
    const test_util::Result r = swarmsim(shellQuote(file.string()) + out + c.flags);
    EXPECT_EQ(r.exitCode, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(file.string()), std::string::npos) << c.what << ": " << r.output;  // names the file
  }
  // A parameter's message names its line.
  const fs::path file = variant(dir, "line.xml", {{gen, ""}});
  fs::remove_all(dir / "out");
  const test_util::Result r = swarmsim(shellQuote(file.string()) + out);
  EXPECT_TRUE(
      std::regex_search(r.output, std::regex(std::regex_replace(file.string(), std::regex("[.]"), "[.]") + ":[0-9]+:")))
      << r.output;
  // --workers without --seeds is for offline scenarios only.
  fs::remove_all(dir / "out");
  const test_util::Result online =
      swarmsim(shellQuote(std::string(ANNEVO_SOURCE_DIR) + "/scenarios/obstacle_avoidance.xml") + out + " --workers 2");
  EXPECT_EQ(online.exitCode, 2) << online.output;
  EXPECT_NE(online.output.find("--workers 2: expected --seeds, or a scenario with a controller in mode=offline"),
            std::string::npos)
      << online.output;
}
