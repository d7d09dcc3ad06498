// The benchmark and experiment model (include/tasks/experiment.h;
// docs/experiments.md): one table of setting keys, experiment files read and
// checked with the line of every key, rows prepared once, result files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "annevo/error.h"
#include "tasks/experiment.h"

namespace {

namespace fs = std::filesystem;

// An experiment file written to a scratch folder.
std::string experimentFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "annevo_experiment_model";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

// The error reading and preparing an experiment file raises, or "(no error)".
std::string errorOf(const std::string& text) {
  try {
    tasks::prepareRows(tasks::readExperiment(experimentFile("bad.json", text)));
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kTable = R"({
  "title": "a small table",
  "task": "spv",
  "algorithm": "random-search",
  "runs": 3,
  "max_evaluations": 500,
  // rows override the top level
  "params": {"PopulationSize": "10"},
  "columns": ["WeightRange", "output_scale", "net_steps"],
  "rows": [
    {"params": {"WeightRange": 3}},
    {"params": {"WeightRange": "10"}, "output_scale": 2.5, "net_steps": 2,
     "reference": {"mean": 100, "solved": 30}}
  ]
})";

}  // namespace

TEST(Experiment, RowsInheritTheTopLevelAndOverrideIt) {
  const tasks::Experiment ex = tasks::readExperiment(experimentFile("table.json", kTable));
  ASSERT_EQ(ex.rows.size(), 2u);
  EXPECT_EQ(ex.title, "a small table");
  const tasks::Setting& a = ex.rows[0].setting;
  EXPECT_EQ(a.task, "spv");
  EXPECT_EQ(a.runs, 3u);
  EXPECT_EQ(a.maxEvaluations, 500u);
  EXPECT_EQ(a.taskOptions.outputScale, 1.0);
  EXPECT_EQ(a.params, (annevo::ParamMap{{"PopulationSize", "10"}, {"WeightRange", "3"}}));
  const tasks::Setting& b = ex.rows[1].setting;
  EXPECT_EQ(b.taskOptions.outputScale, 2.5);
  EXPECT_EQ(b.taskOptions.netStepsPerAction, 2);
  EXPECT_EQ(b.params.at("WeightRange"), "10");
  EXPECT_EQ(tasks::referenceValue(ex.rows[1].reference, "mean"), 100.0);
  EXPECT_EQ(tasks::referenceValue(ex.rows[0].reference, "mean"), std::nullopt);
}

TEST(Experiment, ColumnsShowSettingsAndParametersAsInTheTable) {
  const tasks::Experiment ex = tasks::readExperiment(experimentFile("table.json", kTable));
  const std::vector<tasks::Benchmark> rows = tasks::prepareRows(ex);
  EXPECT_EQ(tasks::columnValue(rows[0], "WeightRange"), "3");
  EXPECT_EQ(tasks::columnValue(rows[0], "output_scale"), "1");
  EXPECT_EQ(tasks::columnValue(rows[0], "net_steps"), "default");  // the task's own default
  EXPECT_EQ(tasks::columnValue(rows[1], "output_scale"), "2.5");
  EXPECT_EQ(tasks::columnValue(rows[1], "net_steps"), "2");
  // Every algorithm parameter is recorded, defaults filled in.
  const nlohmann::json setting = rows[0].settingJson();
  EXPECT_EQ(setting["params"]["PopulationSize"], "10");
  EXPECT_TRUE(setting["params"].contains("HiddenActivation"));
  // And every setting that defines the task, the task's defaults filled in.
  EXPECT_EQ(setting["net_steps"], 1);
  EXPECT_EQ(setting["variant"], "annevo");
  EXPECT_EQ(setting["long_test"], "all");
  EXPECT_EQ(setting["initial_angle"], 0.07);
  EXPECT_EQ(setting["min_generalization"], 200);
  EXPECT_EQ(rows[1].settingJson()["net_steps"], 2);
}

TEST(Experiment, OverridesFromTheCommandLineReplaceEveryRowsValue) {
  const tasks::Experiment ex = tasks::readExperiment(experimentFile("table.json", kTable), {{"runs", "1"}});
  for (const tasks::ExperimentRow& row : ex.rows) EXPECT_EQ(row.setting.runs, 1u);
}

TEST(Experiment, ErrorsNameTheFileTheLineAndTheKey) {
  // A value out of range: the line of the key.
  std::string msg =
      errorOf("{\n  \"task\": \"spv\",\n  \"algorithm\": \"neat\",\n  \"runs\": -2,\n  \"rows\": [{}]\n}");
  EXPECT_NE(msg.find("bad.json:4: rows[0]: key runs = \"-2\": expected an integer in [1, 1000000]"), std::string::npos)
      << msg;
  // A parameter of a row: its own line.
  msg = errorOf(
      "{\"task\": \"spv\", \"algorithm\": \"random-search\",\n \"rows\": [\n  {\"params\": {\n   \"WeightRange\": "
      "\"nan\"}}]}");
  EXPECT_NE(msg.find("bad.json:4: rows[0].params: parameter WeightRange = \"nan\""), std::string::npos) << msg;
  // Unknown keys, missing task, duplicate keys, a number beyond a double.
  EXPECT_NE(
      errorOf("{\"task\": \"spv\", \"algorithm\": \"neat\", \"runz\": 3, \"rows\": [{}]}").find("unknown key \"runz\""),
      std::string::npos);
  EXPECT_NE(errorOf("{\"algorithm\": \"neat\", \"rows\": [{}]}").find("missing key task"), std::string::npos);
  msg = errorOf("{\"task\": \"spv\",\n \"algorithm\": \"neat\",\n \"task\": \"xor\", \"rows\": [{}]}");
  EXPECT_NE(msg.find("bad.json:3: key \"task\" given twice (lines 1 and 3)"), std::string::npos) << msg;
  msg = errorOf("{\"task\": \"spv\", \"algorithm\": \"neat\",\n \"seed\": 1e400, \"rows\": [{}]}");
  EXPECT_NE(msg.find("bad.json:2: number 1e400 is outside the range of a double"), std::string::npos) << msg;
  // Terminal escapes in a title would be printed raw.
  msg = errorOf("{\"title\": \"\\u001b[2Jcleared\", \"task\": \"spv\", \"algorithm\": \"neat\", \"rows\": [{}]}");
  EXPECT_NE(msg.find("control character"), std::string::npos) << msg;
  // Syntax errors name the line.
  msg = errorOf("{\n\"task\": \"spv\",,\n}");
  EXPECT_NE(msg.find("bad.json:2: invalid JSON"), std::string::npos) << msg;
}

TEST(Experiment, AColumnMustNameASettingOrAParameter) {
  const std::string file =
      experimentFile("columns.json", R"({"task": "spv", "algorithm": "neat", "columns": ["Nonsense"], "rows": [{}]})");
  const tasks::Experiment ex = tasks::readExperiment(file);
  try {
    tasks::prepareRows(ex);
    FAIL() << "no error";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("column \"Nonsense\""), std::string::npos) << e.what();
  }
}

TEST(Experiment, RowResultsAndTheMarkdownTableCarryOursBesideTheReference) {
  const tasks::Experiment ex = tasks::readExperiment(experimentFile("table.json", kTable));
  const std::vector<tasks::Benchmark> rows = tasks::prepareRows(ex);
  std::vector<tasks::RunResult> results(2);
  results[0].solved = true, results[0].evaluations = 150, results[0].seed = 11;
  results[1].solved = true, results[1].evaluations = 250, results[1].seed = 12;
  const tasks::RowResult r = tasks::rowResult(ex, rows[1], 1, results, std::nullopt);
  // columns, solved, min, max, mean, median, ref min, ref max, ref mean, ref median, mean/ref
  EXPECT_EQ(r.cells, (std::vector<std::string>{"10", "2.5", "2", "2/2", "150", "250", "200", "200", "-", "-", "100",
                                               "-", "2.00"}));
  EXPECT_EQ(r.json["mean_ratio"], 2.0);
  EXPECT_EQ(r.json["runs"].size(), 2u);
  const std::string md = tasks::experimentMarkdown(ex, {r.cells}, "");
  EXPECT_NE(md.find("## a small table"), std::string::npos) << md;
  EXPECT_NE(md.find("| 10 | 2.5 | 2 | 2/2 | 150 | 250 | 200 | 200 | - | - | 100 | - | 2.00 |"), std::string::npos)
      << md;
}
