// What `annevo benchmark` and `annevo experiment` leave beside their results:
// the run manifest (OUT.manifest.json), the partial result of an interrupted
// experiment and its --resume (docs/experiments.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../command_util.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_util::readFile;
using test_util::Result;

using test_util::runAnnevo;

fs::path scratch(const std::string& name) { return test_util::scratchDir("annevo_run_records_", name); }

std::string sha256sum(const fs::path& file) {
  const Result r = test_util::runShell("sha256sum " + file.string());
  return r.output.substr(0, 64);
}

constexpr const char* kExperiment = R"({
  "title": "two rows",
  "task": "spv", "algorithm": "random-search", "runs": 3, "seed": 7,
  "columns": ["WeightRange"],
  "rows": [
    {"params": {"WeightRange": "10"}},
    {"params": {"WeightRange": "30"}, "seed": 9}
  ]
})";

TEST(RunManifest, BenchmarkWritesItBesideTheJson) {
  const fs::path dir = scratch("benchmark");
  const Result r = runAnnevo("benchmark --task spv --algorithm random-search --runs 2 --seed 11 --json " +
                             (dir / "out.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json m = json::parse(readFile(dir / "out.manifest.json"));
  EXPECT_EQ(m["program"], "annevo");
  ASSERT_GE(m["command"].size(), 2u);
  EXPECT_EQ(m["command"][1], "benchmark");
  EXPECT_EQ(m["command"].back(), (dir / "out.json").string());
  EXPECT_EQ(m["seed"], 11);
  EXPECT_EQ(m["ended"], "finished");
  EXPECT_TRUE(m.contains("end"));
  EXPECT_LE(m["start"].get<std::string>(), m["end"].get<std::string>());
  EXPECT_FALSE(m["gitCommit"].get<std::string>().empty());
  EXPECT_FALSE(m["annevoVersion"].get<std::string>().empty());
  EXPECT_TRUE(m["files"].empty());

  // A --json name without .json gets NAME.manifest.json; no --json, no manifest.
  ASSERT_EQ(
      runAnnevo("benchmark --task spv --algorithm random-search --runs 1 --json " + (dir / "plain").string()).exitCode,
      0);
  EXPECT_TRUE(fs::is_regular_file(dir / "plain.manifest.json"));
  const fs::path bare = scratch("bare");
  ASSERT_EQ(test_util::runShell("cd " + bare.string() + " && " + std::string(ANNEVO_BINARY_DIR) +
                                "/src/tools/annevo benchmark --task spv --algorithm random-search --runs 1")
                .exitCode,
            0);
  EXPECT_TRUE(fs::is_empty(bare));
}

TEST(RunManifest, ExperimentNamesItsFilesWithTheirHashesAndEverySeed) {
  const fs::path dir = scratch("experiment");
  std::ofstream(dir / "exp.json") << kExperiment;
  ASSERT_EQ(runAnnevo("experiment " + (dir / "exp.json").string() + " --json " + (dir / "a.json").string()).exitCode,
            0);
  const Result r = runAnnevo("experiment " + (dir / "exp.json").string() + " --runs 4 --reuse " +
                             (dir / "a.json").string() + " --json " + (dir / "b.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json m = json::parse(readFile(dir / "b.manifest.json"));
  EXPECT_EQ(m["ended"], "finished");
  EXPECT_EQ(m["seeds"], json::array({7, 9}));
  ASSERT_EQ(m["files"].size(), 2u);
  EXPECT_EQ(m["files"][0]["role"], "experiment");
  EXPECT_EQ(m["files"][0]["path"], fs::absolute(dir / "exp.json").lexically_normal().string());
  EXPECT_EQ(m["files"][0]["sha256"], sha256sum(dir / "exp.json"));
  EXPECT_EQ(m["files"][1]["role"], "reuse");
  EXPECT_EQ(m["files"][1]["sha256"], sha256sum(dir / "a.json"));
  const json command = m["command"];
  EXPECT_NE(std::find(command.begin(), command.end(), "--reuse"), command.end());
}

TEST(RunManifest, AManifestThatCannotBeWrittenIsRefusedBeforeAnyRun) {
  const fs::path dir = scratch("blocked");
  std::ofstream(dir / "exp.json") << kExperiment;
  fs::create_directory(dir / "out.manifest.json");
  const Result r = runAnnevo("experiment " + (dir / "exp.json").string() + " --json " + (dir / "out.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("out.manifest.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

}  // namespace

// --resume continues only the experiment and build that wrote the file.
TEST(ExperimentResume, AFileOfAnotherExperimentOrACompleteOneIsRefused) {
  const fs::path dir = scratch("resume_refused");
  std::ofstream(dir / "exp.json") << kExperiment;
  const std::string exp = (dir / "exp.json").string();
  ASSERT_EQ(runAnnevo("experiment " + exp + " --json " + (dir / "done.json").string()).exitCode, 0);
  const json done = json::parse(readFile(dir / "done.json"));
  EXPECT_FALSE(done.contains("resume"));  // the complete file is the file of an uninterrupted run
  Result r = runAnnevo("experiment " + exp + " --resume " + (dir / "done.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("done.json: --resume: the experiment is complete"), std::string::npos) << r.output;

  // A partial file as an interrupted run leaves it: row 1's runs 0 and 2 finished.
  json partial = done;
  partial["complete"] = false;
  partial["rows"] = json::array();
  json runs = json::array();
  for (int k : {0, 2}) {
    json run = done["rows"][1]["runs"][k];
    run["row"] = 1;
    run["run"] = k;
    run["cpu_seconds"] = 0.5;
    runs.push_back(run);
  }
  const json ownManifest = json::parse(readFile(dir / "done.manifest.json"));
  json settings = json::array({done["rows"][0]["setting"], done["rows"][1]["setting"]});
  partial["resume"] = {{"git_commit", ownManifest["gitCommit"]}, {"settings", settings}, {"runs", runs}};
  auto write = [&](const json& j) { std::ofstream(dir / "partial.json") << j.dump(2); };
  write(partial);
  r = runAnnevo("experiment " + exp + " --resume " + (dir / "partial.json").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("--resume: 2 of 6 runs finished before"), std::string::npos) << r.output;
  json resumed = json::parse(readFile(dir / "partial.json"));
  json expected = done;
  for (json* j : {&resumed, &expected})
    for (json& row : (*j)["rows"]) row.erase("timing");
  EXPECT_EQ(resumed, expected);
  EXPECT_EQ(json::parse(readFile(dir / "partial.manifest.json"))["files"][1]["role"], "resume");

  // Other flags (--runs), a tampered seed, another build, --reuse beside it.
  write(partial);
  r = runAnnevo("experiment " + exp + " --runs 4 --resume " + (dir / "partial.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("was written for another experiment: row 0's setting differs"), std::string::npos)
      << r.output;
  json tampered = partial;
  tampered["resume"]["runs"][0]["seed"] = 12345;
  write(tampered);
  r = runAnnevo("experiment " + exp + " --resume " + (dir / "partial.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("resume.runs[0]: seed 12345 is not the seed of row 1 run 0"), std::string::npos) << r.output;
  json foreign = partial;
  foreign["resume"]["git_commit"] = "0123abc";
  write(foreign);
  r = runAnnevo("experiment " + exp + " --resume " + (dir / "partial.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("written by the build of commit 0123abc"), std::string::npos) << r.output;
  r = runAnnevo("experiment " + exp + " --resume " + (dir / "partial.json").string() + " --reuse " +
                (dir / "done.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  r = runAnnevo("experiment " + exp + " --resume " + (dir / "missing.json").string());
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_NE(r.output.find("missing.json"), std::string::npos) << r.output;
}
