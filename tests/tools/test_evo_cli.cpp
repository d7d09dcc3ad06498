// annevo algorithms | benchmark | experiment, run as a user runs them
// (src/tools/annevo/evo_commands.cpp; docs/experiments.md).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../command_util.h"
#include "ann/nn_io.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using test_util::readFile;
using test_util::Result;

using test_util::runAnnevo;

// A fresh, empty directory for one test.
fs::path scratch(const std::string& name) { return test_util::scratchDir("annevo_evo_cli_", name); }

TEST(EvoCli, RandomSearchSolvesSinglePoleWithVelocitiesInEveryRun) {
  const fs::path dir = scratch("spv");
  const Result r =
      runAnnevo("benchmark --task spv --algorithm random-search --runs 10 --json " + (dir / "out.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("solved 10/10"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("min "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("median "), std::string::npos) << r.output;

  const json j = json::parse(readFile(dir / "out.json"));
  EXPECT_EQ(j["task"], "spv");
  EXPECT_EQ(j["algorithm"], "random-search");
  EXPECT_EQ(j["params"]["WeightRange"], "30");  // defaults are filled in
  ASSERT_EQ(j["runs"].size(), 10u);
  std::uint64_t lo = ~0ull, hi = 0;
  for (const json& run : j["runs"]) {
    EXPECT_TRUE(run["solved"].get<bool>());
    EXPECT_EQ(run["best_fitness"], 100000.0);      // held 100,000 steps
    EXPECT_TRUE(run["generalization"].is_null());  // "steps" fitness: not scored
    lo = std::min(lo, run["evaluations"].get<std::uint64_t>());
    hi = std::max(hi, run["evaluations"].get<std::uint64_t>());
  }
  EXPECT_EQ(j["summary"]["solved"], 10);
  EXPECT_EQ(j["summary"]["runs"], 10);
  EXPECT_EQ(j["summary"]["min"], lo);
  EXPECT_EQ(j["summary"]["max"], hi);
}

TEST(EvoCli, DoublePoleWithoutVelocitiesRunsToTheCap) {
  const fs::path dir = scratch("dpnv");
  const Result r = runAnnevo("benchmark --task dpnv --algorithm random-search --runs 2 --max-evaluations 300 --json " +
                          (dir / "out.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("solved 0/2"), std::string::npos) << r.output;
  const json j = json::parse(readFile(dir / "out.json"));
  for (const json& run : j["runs"]) EXPECT_EQ(run["evaluations"], 300);
  EXPECT_TRUE(j["summary"]["mean"].is_null());
}

TEST(EvoCli, ResultsAreTheSameOnOneAndOnTwoThreads) {
  const fs::path dir = scratch("threads");
  for (const char* t : {"1", "2"}) {
    const Result r = runAnnevo(std::string("benchmark --task spv --algorithm random-search --runs 6 --seed 5 --threads ") +
                            t + " --param PopulationSize=20 --json " + (dir / (std::string(t) + ".json")).string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  // Everything but the CPU seconds (json "timing"), which are not results.
  auto results = [&](const std::string& file) {
    json j = json::parse(readFile(dir / file));
    EXPECT_TRUE(j.contains("timing"));
    j.erase("timing");
    return j.dump(2);
  };
  const std::string one = results("1.json"), two = results("2.json");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two);
  // And a single long run evaluating its batches on two threads.
  for (const char* t : {"1", "2"}) {
    ASSERT_EQ(runAnnevo(std::string("benchmark --task dpv --algorithm random-search --runs 1 --max-evaluations 3000 "
                                 "--threads ") +
                     t + " --json " + (dir / (std::string("single") + t + ".json")).string())
                  .exitCode,
              0);
  }
  EXPECT_EQ(results("single1.json"), results("single2.json"));
}

// --net-steps gives the network more timesteps per action (the thesis's
// timing is one); it reaches the task, is recorded, and is range-checked.
TEST(EvoCli, NetStepsReachTheTaskAndAreChecked) {
  const fs::path dir = scratch("netsteps");
  for (const char* n : {"1", "3"}) {
    const Result r = runAnnevo(std::string("benchmark --task dpv --algorithm random-search --runs 2 --seed 2 "
                                        "--max-evaluations 300 --input-timing latched --net-steps ") +
                            n + " --json " + (dir / (std::string(n) + ".json")).string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  const json one = json::parse(readFile(dir / "1.json")), three = json::parse(readFile(dir / "3.json"));
  EXPECT_EQ(three["net_steps"], 3);
  EXPECT_EQ(one["net_steps"], 1);
  EXPECT_NE(one["runs"], three["runs"]);  // the same networks behave differently with more steps
  const Result bad = runAnnevo("benchmark --task dpnv --algorithm random-search --runs 1 --net-steps 0");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("--net-steps = \"0\": expected an integer in [1, 100]"), std::string::npos) << bad.output;
}

// --input-timing reaches the task (the same random nets hold the double pole
// differently), is recorded (immediate by default), and a bad value is refused.
TEST(EvoCli, InputTimingReachesTheTaskAndIsChecked) {
  const fs::path dir = scratch("inputtiming");
  for (const char* t : {"", "latched"}) {
    const std::string name = *t ? t : "default";
    const Result r = runAnnevo(std::string("benchmark --task dpv --algorithm random-search --runs 2 --seed 2 "
                                        "--max-evaluations 300 ") +
                            (*t ? std::string("--input-timing ") + t + " " : std::string()) + "--json " +
                            (dir / (name + ".json")).string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  const json def = json::parse(readFile(dir / "default.json")), latched = json::parse(readFile(dir / "latched.json"));
  EXPECT_EQ(def["input_timing"], "immediate");
  EXPECT_EQ(latched["input_timing"], "latched");
  EXPECT_NE(def["runs"], latched["runs"]);
  const Result bad = runAnnevo("benchmark --task dpnv --algorithm random-search --runs 1 --input-timing soon");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("input-timing"), std::string::npos) << bad.output;
}

// --bias-input, --rk4-steps-per-action and --max-force reach the task (the
// same random nets hold the double pole differently), are recorded with
// their defaults, are range-checked, and a literature variant refuses them.
TEST(EvoCli, PoleEasingsReachTheTaskAndAreChecked) {
  const fs::path dir = scratch("easings");
  const std::vector<std::pair<std::string, std::string>> runs{{"default", ""},
                                                              {"bias", "--bias-input true "},
                                                              {"fast", "--rk4-steps-per-action 1 "},
                                                              {"force", "--max-force 3 "}};
  std::map<std::string, json> out;
  for (const auto& [name, flags] : runs) {
    const Result r = runAnnevo("benchmark --task dpv --algorithm random-search --runs 2 --seed 2 --output-scale 10 "
                               "--max-evaluations 300 " +
                               flags + "--json " + (dir / (name + ".json")).string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    out[name] = json::parse(readFile(dir / (name + ".json")));
  }
  EXPECT_EQ(out["default"]["bias_input"], false);
  EXPECT_EQ(out["default"]["rk4_steps_per_action"], 2);
  EXPECT_EQ(out["default"]["max_force"], 10.0);
  EXPECT_EQ(out["bias"]["bias_input"], true);
  EXPECT_EQ(out["fast"]["rk4_steps_per_action"], 1);
  EXPECT_EQ(out["force"]["max_force"], 3.0);
  for (const char* name : {"bias", "fast", "force"}) EXPECT_NE(out[name]["runs"], out["default"]["runs"]) << name;
  // The summary line names every pole-task setting that is not the thesis's, and none that is.
  const std::string base = "benchmark --task dpv --algorithm random-search --runs 1 --max-evaluations 10 ";
  const Result thesis = runAnnevo(base);
  ASSERT_EQ(thesis.exitCode, 0) << thesis.output;
  const std::string line = thesis.output.substr(0, thesis.output.find('\n'));
  for (const char* word : {"net steps", "input timing", "bias input", "RK4 steps", "max force"})
    EXPECT_EQ(line.find(word), std::string::npos) << line;
  const Result eased = runAnnevo(base +
                                 "--net-steps 2 --input-timing latched --bias-input true --rk4-steps-per-action 1 "
                                 "--max-force 0");
  ASSERT_EQ(eased.exitCode, 0) << eased.output;
  EXPECT_NE(eased.output.find(", net steps 2, input timing latched, bias input, 1 RK4 steps per action, "
                              "max force unbounded\n"),
            std::string::npos)
      << eased.output;
  const std::string refused = "benchmark --task dpnv --algorithm random-search --runs 1 ";
  const std::vector<std::pair<std::string, std::string>> bad{
      {"--rk4-steps-per-action 0", "--rk4-steps-per-action = \"0\": expected an integer in [1, 100]"},
      {"--max-force -1", "--max-force = \"-1\""},
      {"--max-force inf", "--max-force = \"inf\""},
      {"--max-force nan", "--max-force = \"nan\""},
      {"--bias-input maybe", "--bias-input = \"maybe\""},
      {"--variant neat --bias-input true", "has its own bias input"},
      {"--variant cosyne --max-force 0", "maxForce = 0: the cosyne variant maps the output"},
      {"--variant neat --rk4-steps-per-action 1", "the neat variant acts every 0.02 s"}};
  for (const auto& [flags, message] : bad) {
    const Result r = runAnnevo(refused + flags);
    EXPECT_EQ(r.exitCode, 2) << flags << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << flags << ": " << r.output;
  }
}

TEST(EvoCli, GruauFitnessReportsGeneralization) {
  const Result r = runAnnevo("benchmark --task spv --algorithm random-search --runs 2 --fitness gruau");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("generalization"), std::string::npos) << r.output;
}

// --min-generalization: a solved run's winner holds at least that many of the
// 625 starts; the value is recorded and range-checked.
TEST(EvoCli, MinGeneralizationIsTheSolvedThreshold) {
  const fs::path dir = scratch("mingen");
  for (const char* n : {"0", "400"}) {
    const Result r = runAnnevo(std::string("benchmark --task spv --algorithm random-search --runs 4 --fitness gruau "
                                        "--max-evaluations 3000 --min-generalization ") +
                            n + " --json " + (dir / (std::string(n) + ".json")).string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
  }
  const json none = json::parse(readFile(dir / "0.json")), many = json::parse(readFile(dir / "400.json"));
  EXPECT_EQ(none["min_generalization"], 0);
  EXPECT_EQ(many["min_generalization"], 400);
  int solvedNone = 0;
  for (const json& run : none["runs"]) solvedNone += run["solved"].get<bool>();
  for (const json& run : many["runs"]) {
    if (!run["solved"].get<bool>()) continue;
    EXPECT_GE(run["generalization"].get<int>(), 400);
  }
  EXPECT_GT(solvedNone, 0);
  EXPECT_NE(none["runs"], many["runs"]);
  const Result bad =
      runAnnevo("benchmark --task spv --algorithm random-search --runs 1 --fitness gruau --min-generalization 700");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("--min-generalization = \"700\": expected an integer in [0, 625]"), std::string::npos)
      << bad.output;
}

TEST(EvoCli, SavedWinnersAreNetworksThatReadBack) {
  const fs::path dir = scratch("winners");
  const Result r = runAnnevo("benchmark --task spv --algorithm random-search --runs 3 --save-winners " +
                          (dir / "nets").string() + " --json " + (dir / "out.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json j = json::parse(readFile(dir / "out.json"));
  for (const json& run : j["runs"]) {
    const fs::path file = dir / "nets" / ("winner-seed-" + std::to_string(run["seed"].get<std::uint64_t>()) + ".dot");
    ASSERT_TRUE(fs::exists(file)) << file;
    const ann::RTNN net = ann::NNInput::readFromFile(file.string());
    EXPECT_EQ(net.incount(), 4u);
    EXPECT_EQ(net.outcount(), 1u);
  }
}

TEST(EvoCli, BadFlagsAndParametersAreRejectedWithAMessage) {
  const fs::path dir = scratch("bad");
  const std::string base = "benchmark --task spv --algorithm random-search --runs 2 ";
  const std::pair<std::string, std::string> cases[] = {
      {base + "--param NoSuch=1", "NoSuch"},
      {base + "--param Hidden=many", "Hidden"},
      {base + "--param PopulationSize=0", "PopulationSize"},
      {base + "--param Hidden", "NAME=VALUE"},
      {base + "--param DirectLinks=false", "DirectLinks"},
      {base + "--runs 0", "--runs"},
      {base + "--max-evaluations 0", "--max-evaluations"},
      {base + "--fitness best", "--fitness"},
      {base + "--output-scale -1", "--output-scale = \"-1\": expected a finite number in [1e-09, 1000000000]"},
      {base + "--output-scale nan", "--output-scale = \"nan\""},
      {base + "--param WeightRange=nan", "parameter WeightRange = \"nan\": expected a finite number"},
      {base + "--seed 18446744073709551616", "--seed"},
      {base + "--seed -1", "--seed"},
      {"benchmark --task spv --algorithm neat --runs 3000000000",
       "--runs = \"3000000000\": expected an integer in [1, 1000000]"},
      {base + "--no-such-flag", "--no-such-flag"},
      {base + "--threads 100000", "--threads"},
      {base + "--initial-angle 1e9", "--initial-angle = \"1e9\": expected a finite number in [-1.5, 1.5]"},
      {"experiment --threads 100000 " + std::string(ANNEVO_SOURCE_DIR) + "/experiments/table_6_3.json", "--threads"},
      {base + "--json " + (dir / "missing" / "out.json").string(), "does not exist"},
      {"benchmark --task cartpole --algorithm random-search", "cartpole"},
      {"benchmark --task spv --algorithm hill-climb", "hill-climb"},
      {"benchmark --algorithm random-search", "--task"},
  };
  for (const auto& [args, needle] : cases) {
    const Result r = runAnnevo(args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;  // a user's mistake, whoever finds it
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  }
  // Nothing half-written for a rejected run.
  EXPECT_NE(runAnnevo(base + "--param NoSuch=1 --json " + (dir / "x.json").string()).exitCode, 0);
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

TEST(EvoCli, AlgorithmsListsEveryParameter) {
  const Result text = runAnnevo("algorithms");
  ASSERT_EQ(text.exitCode, 0) << text.output;
  EXPECT_NE(text.output.find("random-search"), std::string::npos);
  EXPECT_NE(text.output.find("WeightRange"), std::string::npos);

  const Result r = runAnnevo("algorithms --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json j = json::parse(r.output);
  ASSERT_TRUE(j.is_array());
  bool found = false;
  for (const json& a : j) {
    EXPECT_FALSE(a["description"].get<std::string>().empty());
    for (const json& p : a["params"]) {
      EXPECT_TRUE(p.contains("name") && p.contains("type") && p.contains("default") && p.contains("description"));
      EXPECT_NE(text.output.find(p["name"].get<std::string>()), std::string::npos);
    }
    if (a["name"] != "random-search") continue;
    found = true;
    for (const json& p : a["params"]) {
      if (p["name"] == "Hidden") {
        EXPECT_EQ(p["type"], "int");
        EXPECT_EQ(p["default"], "0");
        EXPECT_EQ(p["min"], 0);
      }
      if (p["name"] == "Recurrent") {
        EXPECT_EQ(p["choices"], json({"none", "self", "full"}));
      }
    }
  }
  EXPECT_TRUE(found);
}

const char* kExperiment = R"({
  "title": "Random search, weight range",
  "source": "test",
  "task": "spv",
  "algorithm": "random-search",
  "runs": 3,
  "seed": 2,
  "max_evaluations": 5000,   // comments are allowed
  "params": {"PopulationSize": "20"},
  "columns": ["WeightRange", "output_scale"],
  "rows": [
    {"params": {"WeightRange": "10"}, "reference": {"min": 1, "max": 9, "mean": 50, "median": 4}},
    {"params": {"WeightRange": "1"}, "output_scale": 10}
  ]
})";

TEST(EvoCli, ExperimentPrintsOneLinePerRowBesideTheReference) {
  const fs::path dir = scratch("experiment");
  std::ofstream(dir / "exp.json") << kExperiment;
  const Result r = runAnnevo("experiment " + (dir / "exp.json").string() + " --markdown " + (dir / "t.md").string() +
                          " --json " + (dir / "t.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("Random search, weight range"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mean/ref"), std::string::npos) << r.output;
  const std::string md = readFile(dir / "t.md");
  EXPECT_NE(md.find("| WeightRange | output_scale | solved |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 10 | 1 | 3/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 10 | 3/3 |"), std::string::npos) << md;

  const json j = json::parse(readFile(dir / "t.json"));
  ASSERT_EQ(j["rows"].size(), 2u);
  // A linear net with weights w and output scale s drives the cart with w x s:
  // the two rows draw the same forces, so they are the same runs.
  EXPECT_EQ(j["rows"][0]["summary"], j["rows"][1]["summary"]);
  const double ratio = j["rows"][0]["mean_ratio"];
  EXPECT_DOUBLE_EQ(ratio, j["rows"][0]["summary"]["mean"].get<double>() / 50.0);
  EXPECT_TRUE(j["rows"][1]["mean_ratio"].is_null());
  EXPECT_EQ(j["rows"][1]["setting"]["output_scale"], 10.0);
  EXPECT_EQ(j["rows"][1]["setting"]["params"]["PopulationSize"], "20");

  // --runs overrides the file.
  const Result one = runAnnevo("experiment " + (dir / "exp.json").string() + " --runs 1");
  ASSERT_EQ(one.exitCode, 0) << one.output;
  EXPECT_NE(one.output.find("1/1"), std::string::npos) << one.output;
}

// --reuse copies the runs an earlier --json output already did: going from 2
// to 5 runs per row runs only 3 more, and the result is that of 5 runs from
// scratch. Only rows with equal settings are reused; a solved run is reused
// under another cap too, since it stops at the same network.
TEST(EvoCli, ExperimentReuseCopiesEarlierRunsAndGivesTheSameTable) {
  const fs::path dir = scratch("reuse");
  std::ofstream(dir / "exp.json") << kExperiment;
  const std::string exp = (dir / "exp.json").string();
  ASSERT_EQ(runAnnevo("experiment " + exp + " --runs 2 --json " + (dir / "two.json").string()).exitCode, 0);
  const Result scratchRun = runAnnevo("experiment " + exp + " --runs 5 --json " + (dir / "five.json").string() +
                                   " --markdown " + (dir / "five.md").string());
  ASSERT_EQ(scratchRun.exitCode, 0) << scratchRun.output;
  const Result resumed = runAnnevo("experiment " + exp + " --runs 5 --reuse " + (dir / "two.json").string() + " --json " +
                                (dir / "resumed.json").string() + " --markdown " + (dir / "resumed.md").string());
  ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("--reuse: 4 of 10 runs copied from"), std::string::npos) << resumed.output;
  const json five = json::parse(readFile(dir / "five.json")), again = json::parse(readFile(dir / "resumed.json"));
  EXPECT_EQ(again["complete"], true);
  ASSERT_EQ(again["rows"].size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(again["rows"][r]["runs"], five["rows"][r]["runs"]) << "row " << r;
    EXPECT_EQ(again["rows"][r]["summary"], five["rows"][r]["summary"]) << "row " << r;
    EXPECT_EQ(again["rows"][r]["reused_runs"], 2);
  }
  EXPECT_NE(readFile(dir / "resumed.md").find("4 of the 10 runs were copied from `two.json`"), std::string::npos);

  // Another cap: the solved runs are still copied. Another parameter: nothing is.
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to, int runs) {
    std::string text = kExperiment;
    text.replace(text.find(from), from.size(), to);
    std::ofstream(dir / name) << text;
    return runAnnevo("experiment " + (dir / name).string() + " --runs " + std::to_string(runs) + " --reuse " +
                  (dir / "five.json").string());
  };
  const Result other = variant("capped.json", "5000", "6000", 3);
  ASSERT_EQ(other.exitCode, 0) << other.output;
  EXPECT_NE(other.output.find("--reuse: 6 of 6 runs copied"), std::string::npos) << other.output;
  const Result none = variant("changed.json", "\"PopulationSize\": \"20\"", "\"PopulationSize\": \"21\"", 1);
  ASSERT_EQ(none.exitCode, 0) << none.output;
  EXPECT_NE(none.output.find("--reuse: 0 of 2 runs copied"), std::string::npos) << none.output;

  // Writing over the experiment file or the --reuse file is refused before any run.
  const Result overInput = runAnnevo("experiment " + exp + " --json " + exp);
  EXPECT_NE(overInput.exitCode, 0);
  EXPECT_NE(overInput.output.find("--json would overwrite the experiment file"), std::string::npos) << overInput.output;
  const std::string fivePath = (dir / "five.json").string(), fiveBefore = readFile(fivePath);
  const Result overReuse = runAnnevo("experiment " + exp + " --reuse " + fivePath + " --json " + fivePath);
  EXPECT_NE(overReuse.exitCode, 0);
  EXPECT_NE(overReuse.output.find("--json would overwrite the --reuse file"), std::string::npos) << overReuse.output;
  EXPECT_EQ(readFile(exp), kExperiment);
  EXPECT_EQ(readFile(fivePath), fiveBefore);

  // A file that is not an experiment's output is rejected, naming it.
  std::ofstream(dir / "bad.json") << "{\"rows\": [{\"setting\": {}, \"runs\": []}]}";
  const Result bad = runAnnevo("experiment " + exp + " --reuse " + (dir / "bad.json").string());
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("bad.json"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("max_evaluations"), std::string::npos) << bad.output;
  std::ofstream(dir / "broken.json") << "{\n  \"rows\": [\n";
  const Result broken = runAnnevo("experiment " + exp + " --reuse " + (dir / "broken.json").string());
  EXPECT_NE(broken.exitCode, 0);
  EXPECT_NE(broken.output.find("broken.json"), std::string::npos) << broken.output;
}

TEST(EvoCli, ExperimentCheckValidatesWithoutRunning) {
  const fs::path dir = scratch("check");
  std::ofstream(dir / "exp.json") << kExperiment;
  const Result r = runAnnevo("experiment --check " + (dir / "exp.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("2 rows OK"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("solved"), std::string::npos) << r.output;
}

TEST(EvoCli, EveryShippedExperimentFileIsValid) {
  std::size_t files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(ANNEVO_SOURCE_DIR) / "experiments")) {
    if (e.path().extension() != ".json") continue;
    ++files;
    const Result r = runAnnevo("experiment --check " + e.path().string());
    EXPECT_EQ(r.exitCode, 0) << r.output;
  }
  EXPECT_GE(files, 1u);
}

TEST(EvoCli, MalformedExperimentFilesAreRejectedNamingTheFile) {
  const fs::path dir = scratch("bad_experiment");
  const std::pair<std::string, std::string> cases[] = {
      {"{\n  \"task\": \"spv\",\n  \"rows\": [ , ]\n}", ":3: invalid JSON"},
      {R"({"task": "spv", "algorithm": "random-search", "colour": 1, "rows": [{}]})", "unknown key \"colour\""},
      {R"({"task": "spv", "algorithm": "random-search", "runs": "3x", "rows": [{}]})",
       "rows[0]: key runs = \"3x\": expected an integer"},
      {R"({"task": "spv", "algorithm": "gnarl-clasic", "rows": [{}]})",
       "key algorithm = \"gnarl-clasic\": expected one of"},
      {R"({"task": "spv", "algorithm": "random-search", "rows": [{}, {"params": {"Hidden": "-1"}}]})",
       "rows[1].params: parameter Hidden = \"-1\""},
      {R"({"task": "spv", "algorithm": "random-search", "rows": [{"bogus": 1}]})", "rows[0]: unknown key \"bogus\""},
      {R"({"task": "spv", "algorithm": "random-search", "columns": ["Foo"], "rows": [{}]})", "column \"Foo\""},
      {R"({"task": "spv", "algorithm": "random-search", "rows": []})", "rows"},
      {R"({"algorithm": "random-search", "rows": [{}]})", "missing key task"},
      {R"({"task": "spv", "algorithm": "random-search", "rows": [{"params": {"WeightRange": "nan"}}]})",
       "parameter WeightRange = \"nan\""},
  };
  int k = 0;
  for (const auto& [text, needle] : cases) {
    const fs::path file = dir / ("bad" + std::to_string(k++) + ".json");
    std::ofstream(file) << text;
    const Result r = runAnnevo("experiment " + file.string());
    EXPECT_EQ(r.exitCode, 2) << text << "\n" << r.output;
    EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << text << "\n" << r.output;
  }
  const Result missing = runAnnevo("experiment " + (dir / "none.json").string());
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.output.find("cannot open"), std::string::npos) << missing.output;
}

}  // namespace

// A tampered --reuse file is caught where it can be: the structure of every
// run (seed of the row, at least one evaluation, no more generations than
// evaluations, an unsolved run at the cap) and a re-run of one copied run per
// row with this build. The output names the file and its SHA-256.
TEST(EvoCli, ExperimentReuseChecksTheFileAndRecordsItsHash) {
  const fs::path dir = scratch("reuse_tampered");
  std::ofstream(dir / "exp.json") << kExperiment;
  const std::string exp = (dir / "exp.json").string();
  const fs::path earlier = dir / "earlier.json";
  ASSERT_EQ(runAnnevo("experiment " + exp + " --runs 3 --json " + earlier.string()).exitCode, 0);
  const json good = json::parse(readFile(earlier));

  const Result ok = runAnnevo("experiment " + exp + " --runs 3 --reuse " + earlier.string() + " --json " +
                           (dir / "again.json").string());
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_NE(ok.output.find("2 re-run and matched"), std::string::npos) << ok.output;
  FILE* p = popen(("sha256sum " + earlier.string()).c_str(), "r");
  char hash[65] = {0};
  ASSERT_TRUE(p && std::fread(hash, 1, 64, p) == 64);
  pclose(p);
  const json again = json::parse(readFile(dir / "again.json"));
  EXPECT_EQ(again["reused_from"], earlier.string());
  EXPECT_EQ(again["reused_sha256"], std::string(hash));
  EXPECT_NE(ok.output.find(std::string("sha256 ") + hash), std::string::npos) << ok.output;

  auto tampered = [&](const std::string& name, const std::function<void(json&)>& change) {
    json j = good;
    change(j["rows"][0]["runs"][0]);
    std::ofstream(dir / name) << j.dump(2);
    return runAnnevo("experiment " + exp + " --runs 3 --reuse " + (dir / name).string());
  };
  // Fewer evaluations than the run took: only the re-run can tell.
  const Result fewer =
      tampered("fewer.json", [](json& run) { run["evaluations"] = run["evaluations"].get<std::uint64_t>() - 1; });
  EXPECT_EQ(fewer.exitCode, 2) << fewer.output;
  EXPECT_NE(fewer.output.find("fewer.json: --reuse: row 1 (random-search), run 0"), std::string::npos) << fewer.output;
  EXPECT_NE(fewer.output.find("this build re-running it gives solved true"), std::string::npos) << fewer.output;

  const Result unsolved = tampered("unsolved.json", [](json& run) { run["solved"] = false; });
  EXPECT_EQ(unsolved.exitCode, 2) << unsolved.output;
  EXPECT_NE(unsolved.output.find("expected an unsolved run to use the row's whole max_evaluations (5000)"),
            std::string::npos)
      << unsolved.output;
  const Result generations = tampered("generations.json", [](json& run) { run["generations"] = 1000000; });
  EXPECT_EQ(generations.exitCode, 2) << generations.output;
  EXPECT_NE(generations.output.find("expected at least one evaluation per completed generation"), std::string::npos)
      << generations.output;
  const Result seed = tampered("seed.json", [](json& run) { run["seed"] = 12345; });
  EXPECT_EQ(seed.exitCode, 2) << seed.output;
  EXPECT_NE(seed.output.find("seed 12345 is not the seed of any of the row's 3 runs"), std::string::npos)
      << seed.output;
  const Result zero = tampered("zero.json", [](json& run) {
    run["evaluations"] = 0;
    run["generations"] = 0;
  });
  EXPECT_EQ(zero.exitCode, 2) << zero.output;
  EXPECT_NE(zero.output.find("expected at least one evaluated network"), std::string::npos) << zero.output;
}

// Every algorithm's runs in a --reuse file must fit its population model: the
// evaluations a run can have after the generations it completed
// (docs/experiments.md, "--reuse"). A run other than the re-run one, with its
// evaluations lowered (an unsolved one also marked solved, since an unsolved
// run must be at the cap), is refused before anything runs, naming the file,
// the row and run, what was found and the range expected.
TEST(EvoCli, ExperimentReuseRefusesEvaluationsOutsideTheAlgorithmsPopulationModel) {
  const fs::path dir = scratch("reuse_model");
  const std::string exp = (dir / "all.json").string();
  std::ofstream(exp) << R"({
  "title": "every algorithm", "task": "spv", "runs": 3, "seed": 5, "max_evaluations": 700,
  "rows": [
    {"algorithm": "random-search", "params": {"PopulationSize": "5"}},
    {"algorithm": "gnarl-classic", "params": {"PopulationSize": "15"}},
    {"algorithm": "gnarl-island", "params": {"PopulationSize": "10"}},
    {"algorithm": "neat", "params": {"PopulationSize": "20"}},
    {"algorithm": "one-neat", "params": {"PopulationSize": "20"}},
    {"algorithm": "eant", "params": {"mu": "2", "lambda": "3", "N": "3", "PopulationSize": "12"}},
    {"algorithm": "eant", "params": {"mu": "2", "lambda": "3", "N": "3", "PopulationSize": "12",
                                     "Exploitation": "cma-es"}},
    {"algorithm": "cma-es", "params": {"PopulationSize": "6"}},
    {"algorithm": "cosyne", "params": {"PopulationSize": "8"}}
  ]
})";
  const fs::path earlier = dir / "earlier.json";
  const Result first = runAnnevo("experiment " + exp + " --json " + earlier.string());
  ASSERT_EQ(first.exitCode, 0) << first.output;
  const json good = json::parse(readFile(earlier));
  ASSERT_EQ(good["rows"].size(), 9u);

  // The untampered file passes: every real run fits.
  const Result ok = runAnnevo("experiment " + exp + " --reuse " + earlier.string());
  ASSERT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_NE(ok.output.find("27 of 27 runs copied"), std::string::npos) << ok.output;

  for (std::size_t r = 0; r < good["rows"].size(); ++r) {
    // The run with the most generations among runs 1 and 2 (run 0 is re-run).
    const json& runs = good["rows"][r]["runs"];
    const std::size_t k = runs[2]["generations"] > runs[1]["generations"] ? 2 : 1;
    const std::uint64_t generations = runs[k]["generations"].get<std::uint64_t>();
    const std::string algorithm = good["rows"][r]["setting"]["algorithm"];
    ASSERT_GE(generations, 2u) << "row " << r << " (" << algorithm << "): no run long enough to tamper with";
    json j = good;
    j["rows"][r]["runs"][k]["evaluations"] = generations;  // one network per generation
    j["rows"][r]["runs"][k]["solved"] = true;
    const std::string name = "lowered" + std::to_string(r) + ".json";
    std::ofstream(dir / name) << j.dump(2);
    const Result bad = runAnnevo("experiment " + exp + " --reuse " + (dir / name).string());
    EXPECT_EQ(bad.exitCode, 2) << algorithm << "\n" << bad.output;
    const std::string where = name + ": --reuse: rows[" + std::to_string(r) + "].runs[" + std::to_string(k) +
                              "]: a solved run with " + std::to_string(generations) + " generations and " +
                              std::to_string(generations) + " evaluations; " + algorithm +
                              " with this setting evaluates ";
    EXPECT_NE(bad.output.find(where), std::string::npos) << where << "\n" << bad.output;
    EXPECT_EQ(bad.output.find("runs copied"), std::string::npos) << bad.output;  // refused before any run
  }

  // Random search's range is exact: a solved run that completed g generations
  // of 5 evaluated 5 g + 1 to 5 g + 5 networks.
  const json& runs = good["rows"][0]["runs"];
  std::size_t k = 1;
  for (; k < runs.size() && !(runs[k]["solved"] && runs[k]["generations"] > 0); ++k) {
  }
  ASSERT_LT(k, runs.size()) << "no solved random-search run after the first generation";
  const std::uint64_t g = runs[k]["generations"].get<std::uint64_t>();
  EXPECT_GT(runs[k]["evaluations"].get<std::uint64_t>(), 5 * g);
  EXPECT_LE(runs[k]["evaluations"].get<std::uint64_t>(), 5 * g + 5);
  auto withEvaluations = [&](std::uint64_t evaluations) {
    json j = good;
    j["rows"][0]["runs"][k]["evaluations"] = evaluations;
    std::ofstream(dir / "edge.json") << j.dump(2);
    return runAnnevo("experiment " + exp + " --reuse " + (dir / "edge.json").string());
  };
  const std::string range = std::to_string(5 * g + 1) + " to " + std::to_string(5 * g + 5) + " networks";
  const Result below = withEvaluations(5 * g), above = withEvaluations(5 * g + 6);
  EXPECT_EQ(below.exitCode, 2) << below.output;
  EXPECT_NE(below.output.find(range), std::string::npos) << range << "\n" << below.output;
  EXPECT_EQ(above.exitCode, 2) << above.output;
  EXPECT_NE(above.output.find(range), std::string::npos) << range << "\n" << above.output;
  EXPECT_EQ(withEvaluations(5 * g + 1).exitCode, 0);  // inside: only a re-run could tell
}
