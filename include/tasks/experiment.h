// tasks::Setting, Benchmark, Experiment — what `annevo benchmark` and
// `annevo experiment` run, as a model of its own (docs/experiments.md).
//
//  1. A Setting is one benchmark: task, algorithm, runs, seed, cap, task
//     options, and the algorithm's parameters as text. Its keys are ONE table
//     (Setting::specs()): the keys of an experiment file (top level and rows),
//     the flags of `annevo benchmark` (max_evaluations is --max-evaluations),
//     the columns a table may show, and the "setting" of every result file.
//  2. prepare() turns a Setting into a Benchmark: the task built and the
//     algorithm's parameters parsed and checked once (evo::AlgorithmSetup).
//  3. readExperiment() reads an experiment file: JSON syntax, keys (with the
//     line of each), every row's setting; errors name file, line and key.
//  4. ReusedRuns holds an earlier result file's runs (--reuse); the writers
//     below produce the result JSON and the Markdown table.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "annevo/params.h"
#include "evo/factory.h"
#include "tasks/registry.h"
#include "tasks/runner.h"
#include "tasks/task.h"

namespace tasks {

struct Setting {
  std::string task;
  std::string algorithm;
  std::size_t runs = 30;                  // thesis chapter 6: 30 runs
  std::uint64_t seed = 1;                 // run r uses deriveSeed(seed, {r})
  std::uint64_t maxEvaluations = 200000;  // per-run cap
  TaskOptions taskOptions;
  annevo::ParamSet keys;    // every key of specs(), given or default (for columns and files)
  annevo::ParamMap params;  // the algorithm's parameters as text

  // The one table of setting keys. Keys whose default is the task's own
  // (initial_angle, net_steps, input_timing, min_generalization) show as
  // "default" in columns when not given.
  static const std::vector<annevo::ParamSpec>& specs();
  // Reads checked keys (a ParamSet of specs()) into a Setting.
  static Setting from(annevo::ParamSet keys, annevo::ParamMap params);
  // The text of `key` for a table column: integers plainly, reals to 6
  // significant digits, "default" for a task default not given.
  std::string columnText(const std::string& key) const;
};

// A Setting checked and ready to run.
struct Benchmark {
  Setting setting;
  std::shared_ptr<const Task> task;
  evo::AlgorithmSetup algorithm;

  RunConfig runConfig(unsigned threads) const;
  // The setting as recorded in result files: the keys, with every algorithm
  // parameter (defaults filled in) under "params".
  nlohmann::json settingJson() const;
};

// Builds the task and parses the algorithm's parameters (UserError naming
// `where`, e.g. the file and "rows[2]").
Benchmark prepare(Setting setting, const annevo::ParamOrigin& where);

// --- experiment files -----------------------------------------------------------

struct ExperimentRow {
  Setting setting;
  nlohmann::json reference = nlohmann::json::object();  // the thesis's min, max, mean, median, solved
  annevo::ParamOrigin origin;                           // file, "rows[i]", the line of every key
};

struct Experiment {
  std::string file;
  std::string title, source;
  std::vector<std::string> columns;
  std::vector<ExperimentRow> rows;
};

// Reads and checks an experiment file. `overrides` (e.g. --runs from the
// command line) replace the file's keys in every row.
Experiment readExperiment(const std::string& file, const annevo::ParamMap& overrides = {});

// Every row prepared; a column that names neither a setting key nor a
// parameter of some row's algorithm is a UserError (the other rows show "-").
std::vector<Benchmark> prepareRows(const Experiment& experiment);

// The text of a row's column: a setting key or an algorithm parameter.
std::string columnValue(const Benchmark& row, const std::string& column);

// The thesis's value `key` of a row's reference, if given.
std::optional<double> referenceValue(const nlohmann::json& reference, const char* key);

// The evaluations a run of `model`'s configuration can have counted when it
// completed `generations` generations and stopped solved, or unsolved at the
// cap: it stopped in the next generation (solved: after at least one of its
// networks) or, at the cap, right after the last completed one.
struct EvaluationBounds {
  std::uint64_t least = 0, most = 0;
};
EvaluationBounds runEvaluationBounds(const evo::AbstractEvolutionAlgorithm& model, std::size_t generations,
                                     bool solved);

// --reuse: the runs of an earlier `annevo experiment --json` output. A row of
// that file serves a row of this experiment when their settings are equal
// apart from the number of runs and the evaluation cap. A run is copied when
// it has the seed of one of this row's runs and its result cannot depend on
// the cap: same cap, or solved within this row's cap. A copied run's
// evaluations must fit its generations in the algorithm's population model.
//
// The file is checked as far as it can be (docs/experiments.md, "--reuse"):
// every run's seed derives from its row's seed, it evaluated at least one
// network and no more than its cap, completed no more generations than it
// evaluated networks, and an unsolved run used the whole cap. Beyond that,
// verify() re-runs one copied run of every row with this build and requires
// the same result; the output JSON names the file and its SHA-256.
class ReusedRuns {
 public:
  ReusedRuns() = default;
  explicit ReusedRuns(std::string file);

  bool active() const { return !file_.empty(); }
  const std::string& file() const { return file_; }
  const std::string& sha256() const { return sha256_; }  // of the bytes read
  // Run r's earlier result where one can be copied, by run index.
  std::vector<std::optional<RunResult>> knownRuns(const Benchmark& row) const;
  // Re-runs the first copied run of every row (known[r] from knownRuns) on
  // `threads` threads and compares it with the copy: UserError naming the
  // file, the row and the run when they differ. Returns the runs re-run.
  std::size_t verify(const std::vector<Benchmark>& rows, const std::vector<BenchmarkJob>& jobs, unsigned threads) const;

 private:
  struct PreviousRow {
    nlohmann::json key;
    std::uint64_t maxEvaluations = 0;
    std::vector<RunResult> runs;
  };
  [[noreturn]] void fail(const std::string& where, const std::string& message) const;
  std::uint64_t unsignedAt(const nlohmann::json& j, const char* key, const std::string& where) const;
  PreviousRow readRow(const nlohmann::json& row, std::size_t i) const;
  // UserError unless the copied run's evaluations fit its generations in the
  // population model of `row`'s algorithm (evaluationsAfter).
  void checkEvaluations(const Benchmark& row, const evo::AbstractEvolutionAlgorithm& model, std::size_t fileRow,
                        std::size_t fileRun, const RunResult& run) const;

  std::string file_;
  std::string sha256_;
  std::vector<PreviousRow> rows_;
};

// --- results ------------------------------------------------------------------------

nlohmann::json runsJson(const std::vector<RunResult>& results);
nlohmann::json summaryJson(const Summary& summary);
// CPU time of the runs: kept apart from runs and summary, which are results
// and the same on every machine and thread count; this is not.
nlohmann::json timingJson(const std::vector<RunResult>& results, const Summary& summary);
// A benchmark's result file: the setting, its runs and their summary.
nlohmann::json benchmarkJson(const Benchmark& benchmark, const std::vector<RunResult>& results);

// One finished row of an experiment: its table cells and its JSON.
struct RowResult {
  std::vector<std::string> cells;  // the columns, solved, min, max, mean, median, the references, mean/ref
  nlohmann::json json;
};

// The table's header: the experiment's columns, then ours, the thesis's and the ratio.
std::vector<std::string> tableHeader(const Experiment& experiment);

// Cells and JSON of row `r` with its results; `reused` runs were copied (--reuse).
RowResult rowResult(const Experiment& experiment, const Benchmark& row, std::size_t r,
                    const std::vector<RunResult>& results, std::optional<std::size_t> reused);

// The whole result file with the rows done so far.
nlohmann::json experimentJson(const Experiment& experiment, const std::vector<std::optional<nlohmann::json>>& rows,
                              bool complete, const ReusedRuns& reused);

// The table as Markdown (docs/results pages); `reuseNote` describes copied runs ("" if none).
std::string experimentMarkdown(const Experiment& experiment, const std::vector<std::vector<std::string>>& table,
                               const std::string& reuseNote);

}  // namespace tasks
