// The published results (docs/results) must regenerate from the shipped
// files with this build (ctest label results). For every result file
// docs/results/data/NAME.json, written by `annevo experiment FILE --json`:
//  - RecordedSetting: the experiment file it names, read by this build, gives
//    row for row the setting recorded (every key and every algorithm
//    parameter recorded, defaults filled in), so a changed default or a
//    changed file shows here;
//  - PageTable: the page's table is what the recorded runs print (the
//    `--markdown` table, or the figures a page script prints);
//  - Index: docs/results/README.md gives the file's solved runs;
//  - Rerun: a few cheap recorded runs (among the first runs of the first and
//    the last row), re-run with the recorded seed and cap, give exactly the
//    recorded result (a run depends only on its setting and seed); so does,
//    for each pole-task easing a file uses (bias_input, rk4_steps_per_action,
//    max_force), its cheapest run among the first runs of those rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "annevo/number_text.h"
#include "annevo/rng.h"
#include "tasks/experiment.h"
#include "tasks/runner.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = ANNEVO_SOURCE_DIR;
const fs::path kResults = kSource / "docs/results";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// How a result file's page shows it.
enum class PageKind {
  Table,     // the `annevo experiment --markdown` table of the file
  Script,    // the table lines printed by a script in docs/results from the file
  Summaries  // a hand-made table: every row's runs, solved, min, max, mean,
             // median, sd and generations (summaryCells)
};

struct Published {
  std::string data;  // docs/results/data/NAME.json
  std::string page;  // docs/results/PAGE.md
  PageKind kind;
  std::string script;  // PageKind::Script
};

// Every result file and the page made from it. A new file in data/ must be
// added here (AllResultFilesAreChecked).
const std::vector<Published>& published() {
  static const std::vector<Published> list = {
      {"table_6_3", "eant_table_6_3", PageKind::Table, ""},
      {"table_6_4", "eant_table_6_4", PageKind::Table, ""},
      {"table_A_1_1", "eant_table_A_1_1", PageKind::Table, ""},
      {"table_A_1_2", "eant_table_A_1_2", PageKind::Table, ""},
      {"table_A_1_3", "eant_table_A_1_3", PageKind::Table, ""},
      {"table_A_2_1", "gnarl_A_2_1", PageKind::Table, ""},
      {"table_A_2_2", "gnarl_A_2_2", PageKind::Table, ""},
      {"table_A_2_2_keep", "gnarl_A_2_2", PageKind::Table, ""},
      {"table_A_2_2_cap300k", "gnarl_A_2_2", PageKind::Table, ""},
      {"table_A_2_3", "gnarl_A_2_3", PageKind::Table, ""},
      {"table_6_9", "one_neat_6_9", PageKind::Table, ""},
      {"random_search_spv", "random_search_spv", PageKind::Table, ""},
      {"random_search_spv_latched", "random_search_spv", PageKind::Table, ""},
      {"dpnv_random_search", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_cosyne", "efficiency", PageKind::Script, "efficiency.py"},
      {"dpnv_cosyne_others", "efficiency", PageKind::Script, "efficiency.py"},
      {"dpnv_cosyne_causes", "efficiency", PageKind::Script, "efficiency.py"},
      {"dpnv_cosyne_grid", "efficiency_grid", PageKind::Table, ""},
      {"dpnv_cosyne_damping", "efficiency", PageKind::Script, "efficiency.py"},
      {"dpnv_neat", "efficiency", PageKind::Script, "efficiency.py"},
      {"dpnv_neat_others", "efficiency", PageKind::Script, "efficiency.py"},
      {"eant_exploitation", "efficiency", PageKind::Script, "efficiency.py"},
      {"neat_paper", "neat", PageKind::Summaries, ""},
      {"neat_paper_variants", "neat", PageKind::Summaries, ""},
      {"dpnv_neat_net_steps", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_neat_net_steps", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_neat_net_steps_20", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_neat_factors", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_neat_factors", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_random_search", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_random_search_net_steps", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_random_search_net_steps", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"table_A_2_1_latched", "gnarl_A_2_1", PageKind::Script, "unsolved.py"},
      {"table_A_2_3_latched", "gnarl_A_2_3", PageKind::Script, "unsolved.py"},
      {"dpnv_bias", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_bias", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_random_search_easings", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_random_search_easings", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_easings", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_easings", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
      {"dpnv_thesis_net_steps", "dpnv-difficulty", PageKind::Table, ""},
      {"dpnv_thesis_net_steps", "dpnv-difficulty", PageKind::Script, "unsolved.py"},
  };
  return list;
}

// A second showing of a file already in the list (its unsolved runs, by
// unsolved.py): only its page is checked again.
bool secondShowing(const Published& p) {
  for (const Published& q : published()) {
    if (q.data == p.data) return q.page != p.page || q.kind != p.kind || q.script != p.script;
  }
  return false;
}

// For test names and failure messages.
void PrintTo(const Published& p, std::ostream* os) { *os << "data/" << p.data << ".json -> " << p.page << ".md"; }

json loadData(const std::string& name) { return json::parse(readFile(kResults / "data" / (name + ".json"))); }

// The recorded runs of a row of a result file.
std::vector<tasks::RunResult> recordedRuns(const json& row) {
  std::vector<tasks::RunResult> runs;
  for (const json& j : row.at("runs")) {
    tasks::RunResult r;
    r.run = runs.size();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.solved = j.at("solved").get<bool>();
    r.evaluations = j.at("evaluations").get<std::uint64_t>();
    r.generations = j.at("generations").get<std::size_t>();
    r.bestFitness = j.at("best_fitness").get<double>();
    if (!j.at("generalization").is_null()) r.generalization = j.at("generalization").get<int>();
    runs.push_back(r);
  }
  return runs;
}

// The experiment file a result file names, read and prepared by this build.
struct Prepared {
  tasks::Experiment experiment;
  std::vector<tasks::Benchmark> rows;
};
Prepared prepareFor(const json& data) {
  Prepared p;
  p.experiment = tasks::readExperiment((kSource / data.at("file").get<std::string>()).string());
  p.rows = tasks::prepareRows(p.experiment);
  return p;
}

// The lines of `text` that are table lines ("| ...").
std::vector<std::string> tableLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("|", 0) == 0) lines.push_back(line);
  return lines;
}

// True when `block` occurs in `lines` as consecutive lines.
bool containsBlock(const std::vector<std::string>& lines, const std::vector<std::string>& block) {
  return std::search(lines.begin(), lines.end(), block.begin(), block.end()) != lines.end();
}

std::string withThousands(long long v) {
  std::string digits = std::to_string(v), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

// The cells a hand-made table (PageKind::Summaries) gives for a row of a
// result file, over its solved runs: "| runs | solved | min | max | mean |
// median | sd | mean generations |" ("-" for each figure when none solved),
// then "| generalization mean (min-max) |" for a task that measures it. The
// sd is the population standard deviation of the evaluations; figures are
// rounded to whole numbers.
std::string summaryCells(const json& row) {
  const json& s = row.at("summary");
  std::string cells = "| " + withThousands(s.at("runs").get<long long>()) + " | " +
                      withThousands(s.at("solved").get<long long>()) + " |";
  std::vector<double> evaluations, generations, generalization;
  for (const json& run : row.at("runs")) {
    if (!run.at("solved").get<bool>()) continue;
    evaluations.push_back(run.at("evaluations").get<double>());
    generations.push_back(run.at("generations").get<double>());
    if (!run.at("generalization").is_null()) generalization.push_back(run.at("generalization").get<double>());
  }
  if (evaluations.empty()) return cells + " - | - | - | - | - | - |";
  const auto meanOf = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / v.size();
  };
  const double mean = meanOf(evaluations);
  double squares = 0;
  for (double x : evaluations) squares += (x - mean) * (x - mean);
  const auto whole = [](double v) { return " " + withThousands(std::llround(v)) + " |"; };
  cells += whole(s.at("min").get<double>()) + whole(s.at("max").get<double>()) + whole(s.at("mean").get<double>()) +
           whole(s.at("median").get<double>()) + whole(std::sqrt(squares / evaluations.size())) +
           whole(meanOf(generations));
  if (!generalization.empty())
    cells += " " + withThousands(std::llround(meanOf(generalization))) + " (" +
             withThousands(std::llround(*std::min_element(generalization.begin(), generalization.end()))) + "-" +
             withThousands(std::llround(*std::max_element(generalization.begin(), generalization.end()))) + ") |";
  return cells;
}

class Results : public testing::TestWithParam<Published> {};

TEST_P(Results, RecordedSettingIsTheExperimentFiles) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  const Prepared p = prepareFor(data);
  ASSERT_EQ(p.rows.size(), data.at("rows").size()) << data.at("file") << " has another number of rows";
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const json now = p.rows[r].settingJson(), &recorded = data["rows"][r].at("setting");
    // The number of runs may be set on the command line (--runs); the runs
    // recorded are what count.
    EXPECT_EQ(recorded.at("runs").get<std::size_t>(), data["rows"][r].at("runs").size()) << "row " << r;
    // Every key and parameter recorded must have its recorded value; keys and
    // parameters added since (absent from older files) must keep the old
    // behaviour by default, which the re-runs below check.
    const std::string where = data.at("file").get<std::string>() + " row " + std::to_string(r) + ": ";
    for (const auto& [key, value] : recorded.items()) {
      if (key == "runs" || key == "params") continue;
      EXPECT_TRUE(now.contains(key)) << where << "setting key " << key << " is gone";
      if (now.contains(key)) EXPECT_EQ(now[key], value) << where << "setting key " << key;
    }
    for (const auto& [name, value] : recorded.at("params").items()) {
      EXPECT_TRUE(now["params"].contains(name)) << where << "parameter " << name << " is gone";
      if (now["params"].contains(name))
        EXPECT_EQ(now["params"][name], value) << where << "parameter " << name << " (recorded " << value
                                              << "; name it in the experiment file if the default changed)";
    }
    for (std::size_t i = 0; i < data["rows"][r]["runs"].size(); ++i)
      ASSERT_EQ(data["rows"][r]["runs"][i].at("seed").get<std::uint64_t>(),
                annevo::deriveSeed(p.rows[r].setting.seed, {i}))
          << "row " << r << " run " << i;
  }
}

TEST_P(Results, PageShowsTheRecordedRuns) {
  const Published& pub = GetParam();
  const json data = loadData(pub.data);
  const std::vector<std::string> page = tableLines(readFile(kResults / (pub.page + ".md")));
  ASSERT_FALSE(page.empty()) << pub.page << ".md has no table";
  if (pub.kind == PageKind::Table) {
    const Prepared p = prepareFor(data);
    std::vector<std::vector<std::string>> table;
    for (std::size_t r = 0; r < p.rows.size(); ++r)
      table.push_back(tasks::rowResult(p.experiment, p.rows[r], r, recordedRuns(data["rows"][r]), std::nullopt).cells);
    const std::vector<std::string> expected = tableLines(tasks::experimentMarkdown(p.experiment, table, ""));
    EXPECT_TRUE(containsBlock(page, expected))
        << pub.page << ".md does not show the table of data/" << pub.data << ".json; expected:\n"
        << tasks::experimentMarkdown(p.experiment, table, "");
  } else if (pub.kind == PageKind::Script) {
    const std::string command = "python3 '" + (kResults / pub.script).string() + "' '" +
                                (kResults / "data" / (pub.data + ".json")).string() + "'";
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    ASSERT_TRUE(pipe) << command;
    std::string out;
    char buffer[4096];
    for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe.get())) > 0;) out.append(buffer, n);
    const std::vector<std::string> expected = tableLines(out);
    ASSERT_FALSE(expected.empty()) << command << " printed no table";
    EXPECT_TRUE(containsBlock(page, expected)) << pub.page << ".md does not show what " << command << " prints:\n"
                                               << out;
  } else {
    for (const json& row : data.at("rows")) {
      const std::string cells = summaryCells(row);
      const bool shown = std::any_of(page.begin(), page.end(),
                                     [&](const std::string& line) { return line.find(cells) != std::string::npos; });
      EXPECT_TRUE(shown) << pub.page << ".md has no table line with the cells\n"
                         << cells << "\n(data/" << pub.data << ".json, row " << row.at("columns").dump() << ")";
    }
  }
}

// The runs re-run per result file: the two that needed the fewest evaluations
// among the first 8 runs of every row (the earlier row and run on ties).
constexpr std::size_t kRerunsPerFile = 2, kFirstRuns = 8;

TEST_P(Results, CheapRecordedRunsRerunIdentically) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  const Prepared p = prepareFor(data);
  ASSERT_EQ(p.rows.size(), data.at("rows").size());
  struct Candidate {
    std::uint64_t evaluations;
    std::size_t row, run;
  };
  std::vector<Candidate> candidates;
  std::vector<std::vector<tasks::RunResult>> recorded;
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    recorded.push_back(recordedRuns(data["rows"][r]));
    for (std::size_t i = 0; i < std::min(kFirstRuns, recorded[r].size()); ++i)
      candidates.push_back({recorded[r][i].evaluations, r, i});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.evaluations < b.evaluations; });
  candidates.resize(std::min(kRerunsPerFile, candidates.size()));
  ASSERT_FALSE(candidates.empty()) << GetParam().data << ".json has no runs";
  for (const Candidate& c : candidates) {
    const tasks::Benchmark& b = p.rows[c.row];
    const tasks::RunResult& was = recorded[c.row][c.run];
    const tasks::RunResult now = tasks::runOnce(*b.task, b.algorithm, was.seed, b.setting.maxEvaluations, 1,
                                                b.setting.taskOptions.fitness == "gruau");
    const std::string where = GetParam().data + ".json row " + std::to_string(c.row) + " run " + std::to_string(c.run);
    EXPECT_EQ(now.solved, was.solved) << where;
    EXPECT_EQ(now.evaluations, was.evaluations) << where;
    EXPECT_EQ(now.generations, was.generations) << where;
    EXPECT_EQ(now.bestFitness, was.bestFitness) << where;
    EXPECT_EQ(now.generalization, was.generalization) << where;
  }
}

// The rows that use a pole task's easing (bias_input, rk4_steps_per_action,
// max_force other than the thesis's task) re-run too: for each easing and
// file, the run with the least recorded CPU time among the first 8 runs of
// the rows that use it gives exactly the recorded result.
TEST_P(Results, EasedRowsRerunIdentically) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  const Prepared p = prepareFor(data);
  ASSERT_EQ(p.rows.size(), data.at("rows").size());
  const tasks::TaskOptions thesis;
  const std::vector<std::pair<std::string, std::function<bool(const tasks::TaskOptions&)>>> easings{
      {"bias_input", [&](const tasks::TaskOptions& o) { return o.biasInput != thesis.biasInput; }},
      {"rk4_steps_per_action",
       [&](const tasks::TaskOptions& o) { return o.rk4StepsPerAction != thesis.rk4StepsPerAction; }},
      {"max_force", [&](const tasks::TaskOptions& o) { return o.maxForce != thesis.maxForce; }}};
  for (const auto& [key, eased] : easings) {
    std::size_t bestRow = p.rows.size(), bestRun = 0;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < p.rows.size(); ++r) {
      if (!eased(p.rows[r].setting.taskOptions)) continue;
      const json& cpu = data["rows"][r].at("timing").at("cpu_seconds");
      for (std::size_t i = 0; i < std::min(kFirstRuns, cpu.size()); ++i)
        if (cpu[i].get<double>() < least) least = cpu[i].get<double>(), bestRow = r, bestRun = i;
    }
    if (bestRow == p.rows.size()) continue;  // no row of this file uses it
    const tasks::Benchmark& b = p.rows[bestRow];
    const tasks::RunResult was = recordedRuns(data["rows"][bestRow])[bestRun];
    const tasks::RunResult now = tasks::runOnce(*b.task, b.algorithm, was.seed, b.setting.maxEvaluations, 1,
                                                b.setting.taskOptions.fitness == "gruau");
    const std::string where =
        GetParam().data + ".json row " + std::to_string(bestRow) + " run " + std::to_string(bestRun) + " (" + key + ")";
    EXPECT_EQ(now.solved, was.solved) << where;
    EXPECT_EQ(now.evaluations, was.evaluations) << where;
    EXPECT_EQ(now.generations, was.generations) << where;
    EXPECT_EQ(now.bestFitness, was.bestFitness) << where;
  }
}

// Every recorded run fits its algorithm's population model (the check
// --reuse makes of every copied run): a stored file that --reuse would refuse
// shows here.
TEST_P(Results, RecordedEvaluationsFitThePopulationModel) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  const Prepared p = prepareFor(data);
  ASSERT_EQ(p.rows.size(), data.at("rows").size());
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const std::unique_ptr<evo::AbstractEvolutionAlgorithm> model = p.rows[r].algorithm.make(1);
    const std::vector<tasks::RunResult> runs = recordedRuns(data["rows"][r]);
    for (const tasks::RunResult& run : runs) {
      const auto [least, most] = tasks::runEvaluationBounds(*model, run.generations, run.solved);
      EXPECT_TRUE(run.evaluations >= least && run.evaluations <= most)
          << GetParam().data << ".json row " << r << " run " << run.run << ": " << run.generations << " generations, "
          << run.evaluations << " evaluations; the model allows " << least << " to " << most;
    }
  }
}

// `annevo experiment FILE --reuse data/NAME.json` copies every stored run:
// the settings match row for row (parameters added since the file was written
// read with their defaults) and every run passes the file checks.
TEST_P(Results, ReuseOfTheStoredFileCopiesEveryRun) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  const Prepared p = prepareFor(data);
  const tasks::ReusedRuns reused((kResults / "data" / (GetParam().data + ".json")).string());
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const std::vector<std::optional<tasks::RunResult>> known = reused.knownRuns(p.rows[r]);
    const auto copied = std::count_if(known.begin(), known.end(), [](const auto& k) { return k.has_value(); });
    EXPECT_EQ(static_cast<std::size_t>(copied), data["rows"][r]["runs"].size())
        << GetParam().data << ".json row " << r << ": " << copied << " of " << known.size() << " runs copied";
  }
}

// docs/results/README.md's index gives every file's solved runs over all rows.
TEST_P(Results, IndexShowsTheSolvedTotal) {
  if (secondShowing(GetParam())) GTEST_SKIP() << "checked with its first showing";
  const json data = loadData(GetParam().data);
  long long solved = 0, runs = 0;
  for (const json& row : data.at("rows")) {
    solved += row.at("summary").at("solved").get<long long>();
    runs += row.at("summary").at("runs").get<long long>();
  }
  const std::string total = " " + withThousands(solved) + "/" + withThousands(runs) + " |";
  const std::string file = "`" + GetParam().data + ".json`";
  const std::vector<std::string> index = tableLines(readFile(kResults / "README.md"));
  const auto line =
      std::find_if(index.begin(), index.end(), [&](const std::string& l) { return l.find(file) != std::string::npos; });
  ASSERT_NE(line, index.end()) << "docs/results/README.md has no table line for " << file;
  EXPECT_NE(line->find(total), std::string::npos) << *line << "\nexpected solved" << total;
}

INSTANTIATE_TEST_SUITE_P(Pages, Results, testing::ValuesIn(published()),
                         [](const testing::TestParamInfo<Published>& info) {
                           // A file shown twice (a table and a script's) is named twice.
                           return info.param.data + (secondShowing(info.param) ? "_unsolved" : "");
                         });

// eant_table_6_5.md prints the medians of table A.1.3's runs: the rows of
// experiments/table_6_5.json must be A.1.3's settings, row for row, and the
// page's lines what A.1.3's runs give against 6.5's references.
TEST(ResultFiles, Table65IsTableA13sMedians) {
  const json data = loadData("table_A_1_3");
  const tasks::Experiment e65 = tasks::readExperiment((kSource / "experiments/table_6_5.json").string());
  const std::vector<tasks::Benchmark> rows = tasks::prepareRows(e65);
  const Prepared a13 = prepareFor(data);  // its settings are the recorded ones (RecordedSetting...)
  ASSERT_EQ(rows.size(), a13.rows.size());
  const std::vector<std::string> page = tableLines(readFile(kResults / "eant_table_6_5.md"));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    json now = rows[r].settingJson(), was = a13.rows[r].settingJson();
    now.erase("runs");
    was.erase("runs");
    EXPECT_EQ(now, was) << "table_6_5.json row " << r << " is not table_A_1_3.json's row " << r;
    const std::vector<tasks::RunResult> runs = recordedRuns(data["rows"][r]);
    const tasks::Summary sum = tasks::summarize(runs);
    const std::optional<double> ref = tasks::referenceValue(e65.rows[r].reference, "median");
    ASSERT_TRUE(sum.medianEvaluations && ref) << "row " << r;
    std::string line = "|";
    for (const std::string& c : e65.columns) line += " " + tasks::columnValue(rows[r], c) + " |";
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.1f", *sum.medianEvaluations / *ref);
    line += " " + std::to_string(sum.solved) + "/" + std::to_string(sum.runs) + " | " +
            annevo::numberText(*sum.medianEvaluations, 6) + " | " + annevo::numberText(*ref, 6) + " | " + ratio + " |";
    EXPECT_NE(std::find(page.begin(), page.end(), line), page.end()) << "eant_table_6_5.md has no line " << line;
  }
}

// The prose of a page with every run of whitespace one space (a phrase may
// break across lines).
std::string proseOf(const std::string& page) {
  std::string prose;
  for (char c : readFile(kResults / (page + ".md"))) {
    const bool space = std::isspace(static_cast<unsigned char>(c));
    if (!space || (!prose.empty() && prose.back() != ' ')) prose += space ? ' ' : c;
  }
  return prose;
}

// "1,802 of 2,100": a result file's solved runs of all its runs.
std::string solvedOfRuns(const std::string& name) {
  long long solved = 0, runs = 0;
  const json data = loadData(name);
  for (const json& row : data.at("rows")) {
    solved += row.at("summary").at("solved").get<long long>();
    runs += row.at("summary").at("runs").get<long long>();
  }
  return withThousands(solved) + " of " + withThousands(runs);
}

// The smallest and largest of a summary figure over a file's rows, rounded.
std::pair<long long, long long> rangeOf(const std::string& name, const char* key) {
  long long lo = std::numeric_limits<long long>::max(), hi = std::numeric_limits<long long>::min();
  const json data = loadData(name);
  for (const json& row : data.at("rows")) {
    const long long v = std::llround(row.at("summary").at(key).get<double>());
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}

std::string rangeText(const std::pair<long long, long long>& r) {
  return withThousands(r.first) + "-" + withThousands(r.second);
}

// A row's summary figure, rounded, as "1,234".
std::string figureOf(const std::string& name, std::size_t row, const char* key) {
  return withThousands(std::llround(loadData(name).at("rows").at(row).at("summary").at(key).get<double>()));
}

void expectProseSays(const std::string& page, const std::vector<std::string>& figures) {
  const std::string prose = proseOf(page);
  for (const std::string& f : figures) EXPECT_NE(prose.find(f), std::string::npos) << page << ".md does not say: " << f;
}

// The figures the prose of docs/results/eant.md and the GNARL pages gives are
// what the stored runs give.
TEST(ResultFiles, EantProseFiguresAreTheStoredRuns) {
  const std::size_t last64 = loadData("table_6_4").at("rows").size() - 1;
  EXPECT_EQ(figureOf("table_6_3", 0, "solved"), std::to_string(rangeOf("table_6_3", "solved").first))
      << "row 0 of table 6.3 (0 hidden nodes) is not the worst";
  const auto solvedA13 = rangeOf("table_A_1_3", "solved");
  expectProseSays(
      "eant",
      {
          "A.1.1 (linear) solves " + solvedOfRuns("table_A_1_1") + " runs",
          "A.1.2 (tanh) solves " + solvedOfRuns("table_A_1_2") + ":",
          "our medians " + rangeText(rangeOf("table_A_1_3", "median")),
          std::to_string(solvedA13.first) + "-" + std::to_string(solvedA13.second) + " of 30 in every row of A.1.3",
          "6.4: " + figureOf("table_6_4", 0, "solved") + "/30 solved at scale 1",
          "the mean falls from " + figureOf("table_6_4", 0, "mean") + " to " + figureOf("table_6_4", last64, "mean"),
          "0 hidden nodes at start is the worst row of table 6.3 (" + figureOf("table_6_3", 0, "solved") + "/30)",
      });
}

TEST(ResultFiles, GnarlProseFiguresAreTheStoredRuns) {
  const auto solvedA21 = rangeOf("table_A_2_1", "solved");
  expectProseSays("gnarl_A_2_1", {
                                     solvedOfRuns("table_A_2_1") + " runs solve",
                                     "(" + std::to_string(solvedA21.first) + "-" + std::to_string(solvedA21.second) +
                                         " of 30 per row)",
                                     "took " + rangeText(rangeOf("table_A_2_1", "max")) + " evaluations",
                                 });
  long long within100k = 0;  // classic runs solved within island's cap
  const json a21 = loadData("table_A_2_1");
  for (const json& row : a21.at("rows"))
    for (const json& run : row.at("runs"))
      within100k += run.at("solved").get<bool>() && run.at("evaluations").get<long long>() <= 100000;
  expectProseSays("gnarl_A_2_2", {
                                     solvedOfRuns("table_A_2_2") + " runs solved",
                                     "Our classic GNARL solves " + solvedOfRuns("table_A_2_1") + " runs",
                                     withThousands(within100k) + " of them within 100,000",
                                     solvedOfRuns("table_A_2_2_keep") + " runs solve",
                                 });
  expectProseSays("gnarl_A_2_3", {
                                     figureOf("table_A_2_3", 0, "solved") + "/30 at population 30",
                                     "Our medians (" + rangeText(rangeOf("table_A_2_3", "median")) + ")",
                                 });
}

// A row's summary figure (key) divided by the thesis's (its reference), or
// NaN where either is missing (an unsolved row).
double ratioOf(const json& row, const char* key) {
  const json &ours = row.at("summary").at(key), &theirs = row.at("reference")[key];
  if (!ours.is_number() || !theirs.is_number()) return std::nan("");
  return ours.get<double>() / theirs.get<double>();
}

// A figure as the prose writes it, with `decimals` places ("1.4", "42").
std::string fixed(double v, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

// A ratio: one decimal below 10, none from 10 on ("1.4x", "42x").
std::string ratioText(double v) { return fixed(v, v < 9.95 ? 1 : 0) + "x"; }

// The smallest and largest of fn(row) over the rows where it is a number and
// keep(index, row) holds.
template <typename Fn, typename Keep>
std::pair<double, double> rangeOver(const json& rows, Fn fn, Keep keep) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double v = fn(rows[r]);
    if (std::isnan(v) || !keep(r, rows[r])) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LE(lo, hi) << "no row gives the figure";
  return {lo, hi};
}

std::string rangeText(const std::pair<double, double>& r) {
  return rangeText(std::pair<long long, long long>{std::llround(r.first), std::llround(r.second)});
}

std::string ratioRange(const std::pair<double, double>& r) { return ratioText(r.first) + "-" + ratioText(r.second); }

// Rounded to `unit` ("29,000").
std::string roundedTo(double v, long long unit) { return withThousands(std::llround(v / unit) * unit); }

double figure(const json& row, const char* key) {
  const json& v = row.at("summary").at(key);
  return v.is_number() ? v.get<double>() : std::nan("");
}
double referenceFigure(const json& row, const char* key) { return row.at("reference").at(key).get<double>(); }
int paramOf(const json& row, const char* name) { return std::stoi(row.at("columns").at(name).get<std::string>()); }

// The ratios (ours against the thesis's) and ranges the GNARL pages' prose
// gives are what the stored runs and the thesis's figures recorded with them
// give.
TEST(ResultFiles, GnarlProseRatiosAreTheStoredRuns) {
  const auto any = [](std::size_t, const json&) { return true; };
  const auto meanRatio = [](const json& row) { return ratioOf(row, "mean"); };
  const auto medianRatio = [](const json& row) { return ratioOf(row, "median"); };
  const auto median = [](const json& row) { return figure(row, "median"); };
  const auto mean = [](const json& row) { return figure(row, "mean"); };
  const auto refMedian = [](const json& row) { return referenceFigure(row, "median"); };
  const auto refMin = [](const json& row) { return referenceFigure(row, "min"); };
  const auto minimum = [](const json& row) { return figure(row, "min"); };

  // A.2.1: all rows but the two far off (ratio above 5) are within 1.4x-3.1x.
  const json a21 = loadData("table_A_2_1").at("rows");
  std::vector<std::size_t> farOff;
  int above2 = 0, justAbove2 = 0;
  for (std::size_t r = 0; r < a21.size(); ++r) {
    const double v = meanRatio(a21[r]);
    if (v > 5) farOff.push_back(r);
    above2 += v > 2;
    justAbove2 += v > 2 && v <= 5;
  }
  ASSERT_EQ(farOff.size(), 2u) << "gnarl_A_2_1.md speaks of two rows far off";
  const auto near = [&](std::size_t r, const json&) {
    return std::find(farOff.begin(), farOff.end(), r) == farOff.end();
  };
  const auto nearAbove2 = [&](std::size_t r, const json& row) { return near(r, row) && meanRatio(row) > 2; };
  const auto ourFarMedians = rangeOver(a21, median, [&](std::size_t r, const json& row) { return !near(r, row); });
  const std::string rowsNear = std::to_string(a21.size() - farOff.size()) + " of " + std::to_string(a21.size());
  expectProseSays(
      "gnarl_A_2_1",
      {
          "Means " + ratioRange(rangeOver(a21, meanRatio, near)) + " the thesis's in " + rowsNear + " rows",
          std::to_string(above2) + " of the " + std::to_string(a21.size()) + " rows differ by more than 2x",
          "nine of them only just",
          "(" + fixed(rangeOver(a21, meanRatio, nearAbove2).first, 2) + "x-" +
              fixed(rangeOver(a21, meanRatio, nearAbove2).second, 2) + "x)",
          "our medians (" + rangeText(rangeOver(a21, median, near)) + ") are " +
              ratioRange(rangeOver(a21, medianRatio, near)) + " the thesis's (" +
              rangeText(rangeOver(a21, refMedian, near)) + ")",
          "links (" + ratioText(meanRatio(a21[farOff[0]])) + ")",
          "links (" + ratioText(meanRatio(a21[farOff[1]])) + ")",
          "the thesis's medians are " + withThousands(std::llround(refMedian(a21[farOff[0]]))) + " and " +
              withThousands(std::llround(refMedian(a21[farOff[1]]))) + " evaluations",
          "its minima " + withThousands(std::llround(refMin(a21[farOff[0]]))) + " and " +
              withThousands(std::llround(refMin(a21[farOff[1]]))),
          "take " + roundedTo(ourFarMedians.first, 1000) + "-" + roundedTo(ourFarMedians.second, 1000) + " (median)",
          "(row means " + roundedTo(rangeOver(a21, mean, any).first, 1000) + "-" +
              roundedTo(rangeOver(a21, mean, any).second, 1000) + ")",
      });
  EXPECT_EQ(justAbove2, 9) << "gnarl_A_2_1.md: 'nine of them only just'";
  // The far-off rows are the largest starting networks.
  EXPECT_EQ(farOff, (std::vector<std::size_t>{a21.size() - 5, a21.size() - 1}));

  // A.2.2: the island runs, with and without KeepEvaluated; the rows whose
  // networks start without links.
  const json a22 = loadData("table_A_2_2").at("rows"), keep = loadData("table_A_2_2_keep").at("rows");
  ASSERT_EQ(a22.size(), a21.size());
  ASSERT_EQ(keep.size(), a21.size());
  const auto linkless = [](std::size_t, const json& row) { return paramOf(row, "MaxLinks") == 0; };
  const auto linked = [&](std::size_t r, const json& row) { return !linkless(r, row); };
  long long linklessRuns = 0, islandLinkless = 0, keepLinkless = 0, classicLinkless = 0;
  std::vector<double> unsolvedBest;
  for (std::size_t r = 0; r < a21.size(); ++r) {
    for (const json& run : a22[r].at("runs"))
      if (!run.at("solved").get<bool>()) unsolvedBest.push_back(run.at("best_fitness").get<double>());
    if (!linkless(r, a21[r])) continue;
    linklessRuns += a21[r].at("summary").at("runs").get<long long>();
    classicLinkless += a21[r].at("summary").at("solved").get<long long>();
    islandLinkless += a22[r].at("summary").at("solved").get<long long>();
    keepLinkless += keep[r].at("summary").at("solved").get<long long>();
  }
  std::sort(unsolvedBest.begin(), unsolvedBest.end());
  const std::size_t n = unsolvedBest.size();
  const double unsolvedMedian = n % 2 ? unsolvedBest[n / 2] : (unsolvedBest[n / 2 - 1] + unsolvedBest[n / 2]) / 2;
  // The three largest KeepEvaluated ratios, and the thesis's medians there.
  std::vector<std::size_t> byRatio(keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r) byRatio[r] = r;
  std::stable_sort(byRatio.begin(), byRatio.end(), [&](std::size_t a, std::size_t b) {
    const double x = meanRatio(keep[a]), y = meanRatio(keep[b]);
    return (std::isnan(y) ? -1 : y) < (std::isnan(x) ? -1 : x);
  });
  byRatio.resize(3);
  const auto top = [&](std::size_t r, const json&) {
    return std::find(byRatio.begin(), byRatio.end(), r) != byRatio.end();
  };
  for (std::size_t r : byRatio)
    EXPECT_GE(paramOf(keep[r], "MinLinks"), 6) << "row " << r << " is not among the most links";
  const auto solvedCount = [](const json& row) { return figure(row, "solved"); };
  const auto solvedLinked = rangeOver(keep, solvedCount, linked);
  const auto linklessRefMeans = rangeOver(
      a22, [](const json& row) { return referenceFigure(row, "mean"); }, linkless);
  expectProseSays(
      "gnarl_A_2_2",
      {
          "a median best of " + withThousands(std::llround(unsolvedMedian)) + " steps",
          "its evaluations are " + ratioRange(rangeOver(a22, meanRatio, any)) + " the thesis's row mean",
          "the means are " + ratioRange(rangeOver(keep, meanRatio, any)) + " the thesis's",
          "0/30 in the five rows whose networks start without links",
          fixed(solvedLinked.first, 0) + "-" + fixed(solvedLinked.second, 0) + "/30 in the others",
          "largest (" + ratioRange(rangeOver(keep, meanRatio, top)) + ") in the rows with the most links",
          "the thesis's medians are " + rangeText(rangeOver(keep, refMedian, top)) + " evaluations",
          std::to_string(islandLinkless) + " of " + std::to_string(linklessRuns) + " runs without the option, " +
              std::to_string(keepLinkless) + " of " + std::to_string(linklessRuns) + " with it",
          "classic GNARL solves " + std::to_string(classicLinkless) + " of " + std::to_string(linklessRuns),
          "island rows need " + rangeText(linklessRefMeans) + " evaluations on average",
      });
  EXPECT_EQ(rangeOver(keep, solvedCount, linkless).second, 0) << "a linkless row of KeepEvaluated solved";

  // A.2.3: population size.
  const json a23 = loadData("table_A_2_3").at("rows");
  int a23Above2 = 0;
  std::vector<std::size_t> notAbove2;
  for (std::size_t r = 0; r < a23.size(); ++r)
    if (meanRatio(a23[r]) > 2)
      ++a23Above2;
    else
      notAbove2.push_back(r);
  const auto population = [](const json& row) { return static_cast<double>(paramOf(row, "PopulationSize")); };
  const auto from = [&](int least) {
    return [&, least](std::size_t, const json& row) { return population(row) >= least; };
  };
  const auto between = [&](int lo, int hi) {
    return [&, lo, hi](std::size_t, const json& row) { return population(row) >= lo && population(row) <= hi; };
  };
  // Generations the thesis's median run took: its median over the population.
  const auto thesisGenerations = [&](const json& row) { return refMedian(row) / population(row); };
  const auto flat = rangeOver(a23, median, from(150));
  const auto largePopulations = rangeOver(a23, thesisGenerations, from(240));
  ASSERT_EQ(notAbove2.size(), 1u);
  expectProseSays(
      "gnarl_A_2_3",
      {
          "our means are " + ratioRange(rangeOver(a23, meanRatio, any)) + " the thesis's",
          std::to_string(a23Above2) + " of the " + std::to_string(a23.size()) +
              " rows differ by more than a factor of two (all but population " +
              fixed(population(a23[notAbove2[0]]), 0) + "; populations 150-210 only just, " +
              ratioRange(rangeOver(a23, meanRatio, between(150, 210))) + ")",
          "Our medians (" + rangeText(rangeOver(a23, median, any)) + ") are " +
              ratioRange(rangeOver(a23, medianRatio, any)) + " the thesis's (" +
              rangeText(rangeOver(a23, refMedian, any)) + ")",
          "the thesis's medians drop to " + rangeText(rangeOver(a23, refMedian, from(240))),
          "within " + fixed(largePopulations.first, 0) + "-" + fixed(largePopulations.second, 0) + " generations",
          "our minima are " + rangeText(rangeOver(a23, minimum, any)),
          "(about " + roundedTo(flat.first, 1000) + "-" + roundedTo(flat.second, 1000) + " from population 150 on)",
          "rising to " + fixed(rangeOver(a23, solvedCount, from(120)).first, 0) + "-30/30 from population 120 on",
      });
}

// The figures docs/results/neat.md's prose gives (ratios to the NEAT paper,
// failures, generalization) are what the stored runs give.
TEST(ResultFiles, NeatProseFiguresAreTheStoredRuns) {
  const json paper = loadData("neat_paper").at("rows"), variants = loadData("neat_paper_variants").at("rows");
  const json netSteps = loadData("dpnv_neat_net_steps").at("rows");
  ASSERT_EQ(paper.size(), 3u);
  ASSERT_EQ(variants.size(), 3u);
  const auto ratio = [](const json& row) {
    const double v = ratioOf(row, "mean");
    return fixed(v, v < 1 ? 2 : 1) + "x";
  };
  const auto failed = [](const json& row) {
    return row.at("summary").at("runs").get<long long>() - row.at("summary").at("solved").get<long long>();
  };
  const long long fewest = std::min(failed(paper[0]), failed(variants[0])),
                  most = std::max(failed(paper[0]), failed(variants[0]));
  // The best Gruau fitness of the latched runs (none solved).
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const json& run : variants[2].at("runs")) {
    EXPECT_FALSE(run.at("solved").get<bool>()) << "a latched Gruau run solved";
    lo = std::min(lo, run.at("best_fitness").get<double>());
    hi = std::max(hi, run.at("best_fitness").get<double>());
  }
  const json& gruau = paper[2].at("summary");
  std::size_t three = netSteps.size();
  for (std::size_t r = 0; r < netSteps.size(); ++r)
    if (paramOf(netSteps[r], "net_steps") == 3) three = r;
  ASSERT_LT(three, netSteps.size()) << "dpnv_neat_net_steps.json has no row with 3 net steps";
  const json& s3 = netSteps[three].at("summary");
  expectProseSays(
      "neat",
      {
          "Ours needs about " + ratio(variants[0]) + " (feed-forward) to " + ratio(paper[0]) + " (recurrent allowed)",
          "fails " + std::to_string(fewest) + "-" + std::to_string(most) + " runs in 100",
          "Ours needs " + ratio(paper[1]) + " the paper's evaluations with the immediate input timing (" +
              ratio(variants[1]) + " with the latched one)",
          "**" + std::to_string(gruau.at("solved").get<int>()) + " of " + std::to_string(gruau.at("runs").get<int>()) +
              " runs solve**, at a mean of " + withThousands(std::llround(gruau.at("mean").get<double>())) +
              " evaluations, " + ratio(paper[2]) + " the paper's 33,184",
          "(mean " + withThousands(std::llround(gruau.at("generalization").at("mean").get<double>())) +
              " of 625 starts against 286)",
          "best Gruau fitness " + fixed(lo, 3) + "-" + fixed(hi, 3),
          "`--net-steps 3` with the latched timing gave " + std::to_string(s3.at("solved").get<int>()) + "/" +
              std::to_string(s3.at("runs").get<int>()) + " at a mean of " +
              withThousands(std::llround(s3.at("mean").get<double>())),
      });
}

// docs/results/dpnv-difficulty.md's figures for NEAT with 1, 2, 3 and 5 net
// steps per action (its short answer, section 1 and its conclusions) are
// what the stored runs give.
TEST(ResultFiles, DpnvDifficultyNetStepsFiguresAreTheStoredRuns) {
  const json rows = loadData("dpnv_neat_net_steps").at("rows");
  std::map<int, json> byStep;
  for (const json& row : rows) byStep[paramOf(row, "net_steps")] = row;
  ASSERT_EQ(byStep.size(), 4u);
  const auto solved = [&](int n) {
    const json& s = byStep.at(n).at("summary");
    return std::to_string(s.at("solved").get<int>()) + "/" + std::to_string(s.at("runs").get<int>());
  };
  const auto mean = [&](int n) { return withThousands(std::llround(figure(byStep.at(n), "mean"))); };
  const auto generalization = [&](int n) {
    return std::llround(byStep.at(n).at("summary").at("generalization").at("mean").get<double>());
  };
  const auto ratio = [&](int n) { return figure(byStep.at(n), "mean") / 33184.0; };
  const double loRatio = std::min(ratio(2), ratio(3)), hiRatio = std::max(ratio(2), ratio(3));
  const long long loGen = std::min(generalization(2), generalization(3)),
                  hiGen = std::max(generalization(2), generalization(3));
  expectProseSays("dpnv-difficulty",
                  {
                      "from " + solved(1) + " solved into " + solved(2) + " resp. " + solved(3) + " solved",
                      "(mean " + mean(2) + " resp. " + mean(3) + " evaluations, generalization " +
                          std::to_string(generalization(2)) + " resp. " + std::to_string(generalization(3)) + " of 625",
                      "5 steps: " + solved(5),
                      std::to_string(generalization(2)) + " at 2 steps, " + std::to_string(generalization(3)) +
                          " at 3, " + std::to_string(generalization(5)) + " at 5",
                      "NEAT lands within " + fixed(loRatio, 1) + "x-" + fixed(hiRatio, 1) + "x of the paper's mean",
                      "(" + std::to_string(loGen) + "-" + std::to_string(hiGen) + " vs 286)",
                      "generalization " + std::to_string(loGen) + "-" + std::to_string(hiGen) + ")",
                  });
}

// The row of a result file whose table columns have the given values.
const json& rowWith(const json& data, const std::map<std::string, std::string>& columns) {
  for (const json& row : data.at("rows")) {
    bool all = true;
    for (const auto& [name, value] : columns) all = all && row.at("columns").value(name, "") == value;
    if (all) return row;
  }
  ADD_FAILURE() << "no row with the columns " << json(columns).dump();
  static const json none = {{"summary", {{"solved", 0}, {"runs", 0}, {"median", nullptr}}}, {"runs", json::array()}};
  return none;
}

// "7/10": a row's solved runs of its runs.
std::string solvedText(const json& row) {
  const json& s = row.at("summary");
  return std::to_string(s.at("solved").get<int>()) + "/" + std::to_string(s.at("runs").get<int>());
}

// "585-2,798": the best fitness of a row's unsolved runs, lowest to highest.
std::string unsolvedBestRange(const json& row) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const json& run : row.at("runs"))
    if (!run.at("solved").get<bool>()) {
      lo = std::min(lo, run.at("best_fitness").get<double>());
      hi = std::max(hi, run.at("best_fitness").get<double>());
    }
  EXPECT_LE(lo, hi) << "a row without unsolved runs";
  return withThousands(std::llround(lo)) + "-" + withThousands(std::llround(hi));
}

// docs/results/dpnv-difficulty.md's figures for the easings (its short
// answer, section 2's thesis-like random nets, section 3 and the 30-run
// section) are what the stored runs give.
TEST(ResultFiles, DpnvDifficultyEasingsFiguresAreTheStoredRuns) {
  const json easings = loadData("dpnv_easings"), random = loadData("dpnv_random_search_easings"),
             thesis = loadData("dpnv_thesis_net_steps");
  const auto row = [&](const std::string& algorithm, const char* netSteps, const char* rk4, const char* angle,
                       const char* force = "10", const char* scale = "4.5") -> const json& {
    return rowWith(easings, {{"algorithm", algorithm},
                             {"net_steps", netSteps},
                             {"rk4_steps_per_action", rk4},
                             {"initial_angle", angle},
                             {"max_force", force},
                             {"output_scale", scale}});
  };
  const auto median = [](const json& r) { return withThousands(std::llround(figure(r, "median"))); };
  // EANT's best median over every easing but the trivial start angle 0.
  double best = std::numeric_limits<double>::infinity();
  long long gnarlSolved = 0;
  for (const json& r : easings.at("rows")) {
    if (r.at("columns").at("algorithm") == "eant" && r.at("columns").at("initial_angle") != "0" &&
        !std::isnan(figure(r, "median")))
      best = std::min(best, figure(r, "median"));
    if (r.at("columns").at("algorithm") == "gnarl-island") gnarlSolved += r.at("summary").at("solved").get<int>();
  }
  EXPECT_EQ(gnarlSolved, 0) << "island GNARL solved a run: the page says it never does";
  const std::string bestMedian = withThousands(std::llround(best));
  const json& ours = row("neat", "1", "2", "0.07");
  EXPECT_EQ(solvedText(row("eant", "1", "2", "0.07")), solvedText(ours));
  const auto randomRow = [&](const char* hidden, const char* netSteps, const char* rk4, const char* angle) -> const json& {
    return rowWith(random,
                   {{"Hidden", hidden}, {"net_steps", netSteps}, {"rk4_steps_per_action", rk4}, {"initial_angle", angle}});
  };
  const json& easiest = randomRow("2", "3", "1", "0.01");
  const json& oneNeat30 = rowWith(thesis, {{"algorithm", "one-neat"}, {"runs", "30"}});
  expectProseSays(
      "dpnv-difficulty",
      {
          "EANT also starts solving with 2 net steps (" + solvedText(row("eant", "2", "2", "0.07")) + ", median " +
              median(row("eant", "2", "2", "0.07")) + ";",
          "EANT's best median is " + bestMedian + ",",
          "(NEAT " + solvedText(row("neat", "1", "2", "0.01")) + ", EANT " + solvedText(row("eant", "1", "2", "0.01")) +
              " instead of " + solvedText(ours) + "; EANT with 2 steps " + solvedText(row("eant", "2", "2", "0.01")) +
              " instead of " + solvedText(row("eant", "2", "2", "0.07")) + " and faster)",
          "median stays at " + median(row("eant", "3", "1", "0.01", "10", "10")) +
              " (best single easing combination " + bestMedian + ")",
          "never solves (best " + unsolvedBestRange(row("gnarl-island", "3", "1", "0.01")) + " steps)",
          "solved " + solvedText(easiest) + " at " + withThousands(std::llround(figure(easiest, "min"))),
          "Best " + unsolvedBestRange(randomRow("1", "1", "2", "0.07")) + " steps (ours), " +
              unsolvedBestRange(randomRow("1", "2", "2", "0.07")) + " (2 net steps), " +
              unsolvedBestRange(randomRow("1", "2", "1", "0.07")) + " (2 steps, act every 0.01 s), " +
              unsolvedBestRange(randomRow("1", "1", "2", "0.01")) + " (angle 0.01), " +
              unsolvedBestRange(randomRow("1", "3", "1", "0.01")) + " (3 steps, act every 0.01 s, angle 0.01)",
          "best of the others " + unsolvedBestRange(easiest) + " steps",
          "(median " + median(oneNeat30) + " vs " +
              withThousands(std::llround(referenceFigure(oneNeat30, "median"))) + ")",
      });
}

TEST(ResultFiles, AllResultFilesAreChecked) {
  for (const auto& entry : fs::directory_iterator(kResults / "data")) {
    const std::string name = entry.path().stem().string();
    // The manifest `annevo experiment --json X.json` writes beside X.json
    // (machine, times, absolute paths) is not a result file and is not shipped.
    if (name.ends_with(".manifest")) continue;
    // swarm.md's stored runs: tests/results/swarm_check.sh.
    if (entry.path().filename() == "swarm.csv.gz") {
      EXPECT_NE(readFile(kResults / "README.md").find("`data/swarm.csv.gz`"), std::string::npos)
          << "docs/results/README.md does not name `data/swarm.csv.gz`";
      continue;
    }
    // simulation.md's stored runs: tests/results/simulation_prefix.sh and
    // simulation_shipped.sh; the index names each.
    if (entry.path().extension() == ".csv") {
      const std::string file = "data/" + entry.path().filename().string();
      EXPECT_TRUE(name == "simulation" || name == "simulation_swarm" || name == "simulation_shipped")
          << file << " is not checked: add it to tests/results/simulation_prefix.sh or simulation_shipped.sh";
      EXPECT_NE(readFile(kResults / "README.md").find("`" + file + "`"), std::string::npos)
          << "docs/results/README.md does not name `" << file << "`";
      continue;
    }
    EXPECT_TRUE(std::any_of(published().begin(), published().end(), [&](const Published& p) { return p.data == name; }))
        << "data/" << entry.path().filename().string() << " is not checked: add it to published()";
  }
  for (const Published& p : published()) EXPECT_TRUE(fs::exists(kResults / (p.page + ".md"))) << p.page;
}

}  // namespace
