// annevo algorithms | benchmark | experiment — the evolution commands
// (docs/evolution-framework.md, docs/experiments.md).
//
//   algorithms  every registered algorithm with its parameters (--json too)
//   benchmark   N runs of one (task, algorithm, parameters): min, max, mean,
//               median evaluations to solve, as the tables of thesis chapter 6
//   experiment  an experiment file (one thesis table): every row's benchmark
//               beside the thesis's numbers
//
// The commands are thin: the model (settings, experiment files, --reuse,
// result files) is tasks/experiment.h, the runs tasks::runBenchmarks. Every
// user mistake is an annevo::UserError (main prints it, exit code 2).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/number_text.h"
#include "cli.h"
#include "commands.h"
#include "distributed/runs.h"
#include "evo/factory.h"
#include "interrupt.h"
#include "manifest.h"
#include "progress.h"
#include "tasks/experiment.h"
#include "tasks/resume.h"
#include "tasks/runner.h"

namespace annevo::tool {

namespace {

using annevo::ParamSpec;
using nlohmann::json;

std::string number(double v) { return annevo::numberText(v, 6); }

std::string padded(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}
std::string rightAligned(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

void writeText(const std::string& path, const std::string& text, const std::string& flag) {
  annevo::writeFileAtomically(path, text, flag);
}

// Fails before any run if `path` (an output file) cannot be written
// (docs/files.md): its folder must exist, and it must be a regular file or
// nothing.
void checkOutputPath(const std::string& path, const std::string& flag) {
  if (!path.empty()) annevo::checkOutputFile(path, flag);
}

// Fails if the output file `path` is the input file `input` (the same file
// under another name too): writing it would destroy what the run reads.
void checkNotInput(const std::string& path, const std::string& flag, const std::string& input,
                   const std::string& what) {
  if (path.empty() || input.empty()) return;
  std::error_code ec;
  const bool same = std::filesystem::exists(path, ec)
                        ? std::filesystem::equivalent(path, input, ec)
                        : std::filesystem::weakly_canonical(path, ec) == std::filesystem::weakly_canonical(input, ec);
  if (same) throw annevo::UserError(flag + " would overwrite " + what + "; expected another file name", path);
}

// --threads, as a spec like every other flag.
ParamSpec threadsSpec() {
  return ParamSpec::integer("threads", 0, 0, tasks::kMaxThreads, "threads (0: all cores); results do not depend on it");
}

// --- the run manifest beside the --json output ------------------------------------

struct CommandLine {
  int argc = 0;
  const char* const* argv = nullptr;
};

// OUT.json -> OUT.manifest.json (a name not ending in .json: NAME.manifest.json).
std::string manifestFileOf(const std::string& jsonOut) {
  std::filesystem::path p(jsonOut);
  if (p.extension() == ".json") p.replace_extension();
  return p.string() + ".manifest.json";
}

// The manifest of a benchmark or an experiment with --json
// (docs/experiments.md, "The run manifest"): written whole when the runs
// start ("running") and when the result file is written ("finished"); an
// error on the way leaves "failed", a killed process "running".
class RunManifest {
 public:
  RunManifest(const std::string& jsonOut, const CommandLine& line)
      : file_(jsonOut.empty() ? std::string() : manifestFileOf(jsonOut)), manifest_("annevo", line.argc, line.argv) {
    checkOutputPath(file_, "--json (its manifest " + file_ + ")");
  }
  ~RunManifest() {
    if (!started_ || ended_) return;
    try {
      manifest_.write(file_, "failed");
    } catch (...) {  // the run's own error is the one to report
    }
  }
  RunManifest(const RunManifest&) = delete;
  RunManifest& operator=(const RunManifest&) = delete;

  const std::string& file() const { return file_; }
  annevo::run::Manifest& manifest() { return manifest_; }
  void start() {
    if (file_.empty()) return;
    manifest_.write(file_, "running");
    started_ = true;
  }
  void finish() {
    if (!started_) return;
    manifest_.write(file_, "finished");
    ended_ = true;
  }
  // From now on SIGINT, SIGTERM and SIGHUP end the process at once
  // (annevo::cli::InterruptHandler): the manifest says "interrupted", and
  // stderr says so followed by what `advice` returns then (what was kept,
  // how to go on).
  void endOnSignals(std::function<std::string()> advice) {
    interrupt_.emplace([this, advice = std::move(advice)](int signal) {
      // The message first (stderr is unbuffered): under mpirun a SIGKILL may follow the
      // SIGTERM soon, and the manifest's write (with its fsync) takes longer.
      std::fprintf(stderr, "%sannevo: interrupted by signal %d%s\n", ::isatty(2) ? "\r\x1b[K" : "", signal,
                   advice().c_str());
      // Under mpirun a signal to rank 0 usually means a rank died or the job was cancelled.
      if (distributed::Cluster::current().distributed()) std::fputs(distributed::stoppedMessage(), stderr);
      if (started_ && !ended_) manifest_.write(file_, "interrupted");
      ended_ = true;
    });
  }

 private:
  std::string file_;
  annevo::run::Manifest manifest_;
  bool started_ = false, ended_ = false;
  std::optional<annevo::cli::InterruptHandler> interrupt_;  // last: stops watching first
};

// --- progress on stderr (annevo::cli::Progress: --progress auto|always|never) ---------

class ProgressLine {
 public:
  explicit ProgressLine(annevo::cli::ProgressMode mode)
      : line_(mode, "annevo: "), start_(std::chrono::steady_clock::now()) {}

  tasks::ProgressCallback callback() {
    if (!line_.enabled()) return {};
    return [this](const tasks::Progress& p) {
      const bool end = p.runsDone == p.runs;
      if (!end && !line_.due()) return;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::string text = "runs " + std::to_string(p.runsDone) + "/" + std::to_string(p.runs) + " done, " +
                         std::to_string(p.evaluations) + " evaluations, " + annevo::cli::durationText(elapsed);
      // From the runs done so far: runs differ in length, so this is a rough guide.
      if (p.runsDone > 0 && !end)
        text += ", about " +
                annevo::cli::durationText(elapsed * static_cast<double>(p.runs - p.runsDone) /
                                          static_cast<double>(p.runsDone)) +
                " to go";
      line_.show(text, end);
    };
  }
  void clear() { line_.clear(); }

 private:
  annevo::cli::Progress line_;
  std::chrono::steady_clock::time_point start_;
};

// --- annevo algorithms ----------------------------------------------------------

void listAlgorithms(bool asJson) {
  const auto& all = evo::EvolutionAlgorithmFactory::algorithms();
  if (asJson) {
    json out = json::array();
    for (const evo::AlgorithmInfo& a : all) {
      json params = json::array();
      for (const ParamSpec& p : a.params) {
        json jp = {
            {"name", p.name}, {"type", p.typeName()}, {"default", p.defaultText()}, {"description", p.description}};
        if (p.type == annevo::ParamType::Choice) jp["choices"] = p.choices;
        if (p.type == annevo::ParamType::Int || p.type == annevo::ParamType::Real) {
          if (std::isfinite(p.min) && p.min > -1e299) jp["min"] = p.min;
          if (std::isfinite(p.max) && p.max < 1e299) jp["max"] = p.max;
        }
        params.push_back(jp);
      }
      out.push_back({{"name", a.name}, {"description", a.description}, {"params", params}});
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const evo::AlgorithmInfo& a : all)
    std::cout << a.name << " - " << a.description << "\n" << annevo::describeSpecs(a.params) << "\n";
}

// --- annevo benchmark -----------------------------------------------------------

struct BenchmarkCommand {
  explicit BenchmarkCommand(CLI::App& sub) : settings(sub, tasks::Setting::specs()), threads(sub, {threadsSpec()}) {}
  annevo::cli::Flags settings;
  annevo::cli::Flags threads;
  std::vector<std::string> params;  // NAME=VALUE
  std::string jsonOut;
  std::string winnersDir;
  annevo::cli::ProgressMode progress = annevo::cli::ProgressMode::Auto;
  CommandLine line;
};

void benchmark(const BenchmarkCommand& o) {
  const annevo::ParamOrigin paramFlags{"--param"};
  annevo::ParamMap params;
  for (const std::string& p : o.params) {
    auto [name, value] = annevo::splitAssignment(p, paramFlags);
    if (params.count(name)) throw annevo::UserError("--param " + name + " given twice");
    params[name] = value;
  }
  distributed::Cluster& cluster = distributed::Cluster::current();
  const unsigned threads =
      distributed::threadsPerRank(cluster, static_cast<unsigned>(o.threads.parse().getInt("threads")));
  const tasks::Benchmark b = tasks::prepare(tasks::Setting::from(o.settings.parse(), params), paramFlags);
  checkOutputPath(o.jsonOut, "--json");
  const std::vector<tasks::BenchmarkJob> jobs{{b.task.get(), b.runConfig(threads), {}}};
  if (!cluster.root()) return distributed::serveRuns(cluster, jobs, threads);  // an MPI worker rank
  RunManifest manifest(o.jsonOut, o.line);
  if (!o.winnersDir.empty()) {
    annevo::createOutputFolder(o.winnersDir, "--save-winners");
  }
  manifest.manifest().setSeed(b.setting.seed);
  manifest.start();
  manifest.endOnSignals([&o]() -> std::string {
    if (o.jsonOut.empty()) return {};
    return "; nothing was written to " + o.jsonOut + " (a benchmark writes it at the end)";
  });

  std::vector<tasks::RunResult> results;
  {
    ProgressLine progress(o.progress);
    std::optional<distributed::RunDispatcher> ranks;  // in an MPI job
    if (cluster.distributed()) ranks.emplace(cluster);
    results =
        std::move(tasks::runBenchmarks(jobs, threads, progress.callback(), {}, ranks ? &*ranks : nullptr).front());
  }
  const tasks::Summary sum = tasks::summarize(results);
  const tasks::Setting& s = b.setting;

  std::cout << "task " << s.task << ", algorithm " << s.algorithm << ", " << s.runs << " runs, seed " << s.seed
            << ", at most " << s.maxEvaluations << " evaluations per run, fitness " << s.taskOptions.fitness
            << ", output scale " << number(s.taskOptions.outputScale);
  const tasks::TaskOptions resolved = s.taskOptions.resolved();
  if (resolved.variant != "annevo" || *resolved.longTest != "all")
    std::cout << ", variant " << resolved.variant << ", long test " << *resolved.longTest;
  // The pole-task settings that differ from the thesis's task (all are in the JSON).
  const tasks::TaskOptions thesis;
  if (s.taskOptions.netStepsPerAction != thesis.netStepsPerAction)
    std::cout << ", net steps " << s.taskOptions.netStepsPerAction;
  if (s.taskOptions.inputTiming != thesis.inputTiming)
    std::cout << ", input timing " << ann::toString(s.taskOptions.inputTiming);
  if (s.taskOptions.biasInput != thesis.biasInput) std::cout << ", bias input";
  if (s.taskOptions.rk4StepsPerAction != thesis.rk4StepsPerAction)
    std::cout << ", " << s.taskOptions.rk4StepsPerAction << " RK4 steps per action";
  if (s.taskOptions.maxForce != thesis.maxForce)
    std::cout << ", max force "
              << (s.taskOptions.maxForce == 0.0 ? "unbounded" : number(s.taskOptions.maxForce) + " N");
  std::cout << "\n";
  std::cout << "solved " << sum.solved << "/" << sum.runs << "\n";
  if (sum.solved > 0) {
    std::cout << "evaluations to solve (solved runs): min " << *sum.minEvaluations << "  max " << *sum.maxEvaluations
              << "  mean " << number(*sum.meanEvaluations) << "  median " << number(*sum.medianEvaluations) << "\n";
  } else {
    std::cout << "evaluations to solve: - (no run solved)\n";
  }
  if (sum.cpuSecondsPerSolved)
    std::cout << "CPU seconds: " << number(sum.cpuSeconds) << " in all, " << number(*sum.cpuSecondsPerSolved)
              << " per solved run\n";
  if (s.taskOptions.fitness == "gruau") {
    if (sum.generalized > 0)
      std::cout << "generalization (starts held of " << 625 << ", solved runs): mean "
                << number(*sum.meanGeneralization) << "  min " << *sum.minGeneralization << "  max "
                << *sum.maxGeneralization << "\n";
    else
      std::cout << "generalization: - (no solved run)\n";
  }

  if (!o.winnersDir.empty()) {
    std::size_t saved = 0;
    for (const tasks::RunResult& r : results) {
      if (!r.winner) continue;
      const std::filesystem::path path =
          std::filesystem::path(o.winnersDir) / ("winner-seed-" + std::to_string(r.seed) + ".dot");
      ann::NNOutput::outputToFile(*r.winner, path.string(), "dot", false, b.task->neuronNames());
      ++saved;
    }
    std::cout << "saved " << saved << " winner" << (saved == 1 ? "" : "s") << " to " << o.winnersDir << "\n";
  }
  if (!o.jsonOut.empty()) {
    json j = tasks::benchmarkJson(b, results);
    // Where the winners are, relative to the JSON's folder (annevo report replays one).
    if (!o.winnersDir.empty())
      j["winners"] =
          std::filesystem::proximate(o.winnersDir, std::filesystem::absolute(o.jsonOut).parent_path()).generic_string();
    writeText(o.jsonOut, j.dump(2) + "\n", "--json");
  }
  manifest.finish();
}

// --- annevo experiment ------------------------------------------------------------

struct ExperimentCommand {
  explicit ExperimentCommand(CLI::App& sub)
      : runs(sub, {ParamSpec::integer("runs", 30, 1, 1000000, "runs per row, overriding the file")}),
        threads(sub, {threadsSpec()}) {}
  std::string file;
  annevo::cli::Flags runs;
  annevo::cli::Flags threads;
  std::string jsonOut;
  std::string markdownOut;
  std::string reuseFile;   // --reuse: an earlier --json output whose matching runs are copied
  std::string resumeFile;  // --resume: the --json output of an interrupted run of this experiment
  bool checkOnly = false;  // --check: validate the file, run nothing
  annevo::cli::ProgressMode progress = annevo::cli::ProgressMode::Auto;
  CommandLine line;
};

void experiment(const ExperimentCommand& o) {
  // --resume OUT.json without --json continues into OUT.json.
  const std::string jsonOut = o.jsonOut.empty() ? o.resumeFile : o.jsonOut;
  const annevo::ParamMap overrides = o.runs.given();
  distributed::Cluster& cluster = distributed::Cluster::current();
  const unsigned threads =
      distributed::threadsPerRank(cluster, static_cast<unsigned>(o.threads.parse().getInt("threads")));
  o.runs.parse();  // checks --runs before the file is read
  const tasks::Experiment ex = tasks::readExperiment(o.file, overrides);
  checkOutputPath(jsonOut, "--json");
  checkOutputPath(o.markdownOut, "--markdown");
  for (const auto& [out, flag] : {std::pair{jsonOut, "--json"}, std::pair{o.markdownOut, "--markdown"}}) {
    checkNotInput(out, flag, o.file, "the experiment file");
    checkNotInput(out, flag, o.reuseFile, "the --reuse file (it is rewritten after every row)");
  }
  checkNotInput(o.markdownOut, "--markdown", o.resumeFile, "the --resume file");
  const tasks::ReusedRuns reused = o.reuseFile.empty() ? tasks::ReusedRuns() : tasks::ReusedRuns(o.reuseFile);
  std::optional<RunManifest> manifest;  // rank 0's
  if (cluster.root() && !o.checkOnly) {
    manifest.emplace(jsonOut, o.line);
    checkNotInput(manifest->file(), "--json (its manifest)", o.file, "the experiment file");
    checkNotInput(manifest->file(), "--json (its manifest)", o.reuseFile, "the --reuse file");
    checkNotInput(manifest->file(), "--json (its manifest)", o.resumeFile, "the --resume file");
  }

  const std::vector<tasks::Benchmark> rows = tasks::prepareRows(ex);  // every row checked before any runs
  if (o.checkOnly) {
    if (!cluster.root()) return;
    std::cout << o.file << ": " << ex.rows.size() << " row" << (ex.rows.size() == 1 ? "" : "s") << " OK\n";
    return;
  }

  // All rows' runs go into one pool (tasks::runBenchmarks), so no core idles
  // while a row's last run finishes; a row is printed as soon as it and every
  // row above it are done.
  std::vector<tasks::BenchmarkJob> jobs;
  std::vector<std::size_t> reusedOf(rows.size(), 0);
  std::size_t reusedTotal = 0, runsTotal = 0;
  // Per row, the runs finished so far (by run index): recorded in the --json
  // file after every run (tasks/resume.h), and read back by --resume.
  tasks::FinishedRuns finished(rows.size());
  if (!o.resumeFile.empty() && cluster.root()) finished = tasks::readResume(o.resumeFile, ex, rows);
  std::size_t resumedTotal = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    finished[r].resize(rows[r].setting.runs);
    tasks::BenchmarkJob job{rows[r].task.get(), rows[r].runConfig(threads), {}};
    if (!o.resumeFile.empty()) {
      job.known = finished[r];
      for (const auto& k : job.known) resumedTotal += k ? 1 : 0;
    }
    if (reused.active()) {
      job.known = reused.knownRuns(rows[r]);
      for (std::size_t k = 0; k < job.known.size() && k < finished[r].size(); ++k) finished[r][k] = job.known[k];
      for (const auto& k : job.known) reusedOf[r] += k ? 1 : 0;
    }
    reusedTotal += reusedOf[r];
    runsTotal += rows[r].setting.runs;
    jobs.push_back(std::move(job));
  }
  if (!cluster.root()) return distributed::serveRuns(cluster, jobs, threads);  // an MPI worker rank
  manifest->manifest().addFile("experiment", o.file);
  if (reused.active()) manifest->manifest().addFile("reuse", reused.file(), reused.sha256());
  if (!o.resumeFile.empty()) manifest->manifest().addFile("resume", o.resumeFile);
  std::vector<std::uint64_t> seeds;  // one per row
  for (const tasks::Benchmark& row : rows) seeds.push_back(row.setting.seed);
  manifest->manifest().setSeeds(seeds);
  manifest->start();
  manifest->endOnSignals([&o, &jsonOut]() -> std::string {
    if (jsonOut.empty()) return {};
    if (!std::filesystem::exists(jsonOut)) return "; no run had finished, so " + jsonOut + " was not written";
    return "; every finished run is in " + jsonOut + ": continue with annevo experiment " + o.file + " --resume " +
           jsonOut;
  });

  const std::vector<std::string> header = tasks::tableHeader(ex);
  const std::size_t ours = ex.columns.size();
  std::vector<std::size_t> width;
  for (const std::string& h : header) width.push_back(std::max<std::size_t>(h.size(), 7));

  if (reused.active()) {
    const std::size_t checked = reused.verify(rows, jobs, threads);
    std::cout << "--reuse: " << reusedTotal << " of " << runsTotal << " runs copied from " << reused.file()
              << " (sha256 " << reused.sha256() << "; " << checked << " re-run and matched)\n";
  }
  if (!o.resumeFile.empty())
    std::cout << "--resume: " << resumedTotal << " of " << runsTotal << " runs finished before, copied from "
              << o.resumeFile << "\n";
  if (!ex.title.empty()) std::cout << ex.title << "\n";
  if (!ex.source.empty()) std::cout << "(" << ex.source << ")\n";
  auto printLine = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i)
      std::cout << (i ? "  " : "") << (i < ours ? padded(cells[i], width[i]) : rightAligned(cells[i], width[i]));
    std::cout << "\n";
  };
  printLine(header);
  std::cout.flush();

  // With --json, the rows and runs finished so far are written after every
  // run (the file says "complete": false until the end and holds the
  // "resume" object), so an interrupted experiment continues with --resume.
  std::vector<std::optional<json>> rowsDone(rows.size());
  auto writePartial = [&] {
    if (jsonOut.empty()) return;
    json partial = tasks::experimentJson(ex, rowsDone, false, reused);
    partial["resume"] = tasks::resumeJson(rows, finished);
    writeText(jsonOut, partial.dump(2) + "\n", "--json");
  };
  auto runDone = [&](std::size_t r, const tasks::RunResult& result) {
    finished[r][result.run] = result;
    writePartial();
  };
  std::vector<std::vector<std::string>> table(rows.size());
  ProgressLine progress(o.progress);
  std::size_t printed = 0;
  auto rowDone = [&](std::size_t r, const std::vector<tasks::RunResult>& results) {
    tasks::RowResult done = tasks::rowResult(ex, rows[r], r, results,
                                             reused.active() ? std::optional<std::size_t>(reusedOf[r]) : std::nullopt);
    table[r] = std::move(done.cells);
    rowsDone[r] = std::move(done.json);
    writePartial();
    if (printed < rows.size() && rowsDone[printed]) progress.clear();
    for (; printed < rows.size() && rowsDone[printed]; ++printed) printLine(table[printed]);
    std::cout.flush();
  };
  {
    std::optional<distributed::RunDispatcher> ranks;  // in an MPI job
    if (cluster.distributed()) ranks.emplace(cluster);
    tasks::runBenchmarks(jobs, threads, progress.callback(), rowDone, ranks ? &*ranks : nullptr, runDone);
  }

  if (!jsonOut.empty()) writeText(jsonOut, tasks::experimentJson(ex, rowsDone, true, reused).dump(2) + "\n", "--json");
  if (!o.markdownOut.empty()) {
    std::string note;
    if (reused.active())
      note = std::to_string(reusedTotal) + " of the " + std::to_string(runsTotal) + " runs were copied from `" +
             std::filesystem::path(reused.file()).filename().string() + "` (`--reuse`).";
    writeText(o.markdownOut, tasks::experimentMarkdown(ex, table, note), "--markdown");
  }
  manifest->finish();
}

}  // namespace

void registerEvoCommands(CLI::App& app, int argc, const char* const* argv) {
  // annevo algorithms
  {
    auto asJson = std::make_shared<bool>(false);
    CLI::App* sub = app.add_subcommand("algorithms", "List every evolution algorithm with its parameters");
    sub->add_flag("--json", *asJson, "Print the list as JSON");
    sub->callback([asJson] { listAlgorithms(*asJson); });
  }

  // annevo benchmark: one flag per setting key (tasks::Setting::specs()).
  {
    CLI::App* sub = app.add_subcommand(
        "benchmark", "Run an algorithm N times on a task; print min, max, mean, median evaluations to solve");
    auto o = std::make_shared<BenchmarkCommand>(*sub);
    o->line = {argc, argv};
    sub->add_option("--param", o->params, "Algorithm parameter NAME=VALUE (repeatable)");
    sub->add_option("--json", o->jsonOut, "Write runs and summary as JSON to this file")->check(cli::fileName());
    sub->add_option("--save-winners", o->winnersDir,
                    "Write each solved run's winner as DIR/winner-seed-<seed>.dot (DIR's parent must exist)")
        ->check(cli::fileName());
    annevo::cli::addProgressFlag(*sub, o->progress);
    sub->callback([o] { benchmark(*o); });
  }

  // annevo experiment
  {
    CLI::App* sub =
        app.add_subcommand("experiment", "Run an experiment file (a thesis table) and compare with the thesis");
    auto o = std::make_shared<ExperimentCommand>(*sub);
    o->line = {argc, argv};
    sub->add_option("file", o->file, "Experiment file (JSON, docs/experiments.md)")->required()->check(cli::fileName());
    sub->add_option("--json", o->jsonOut, "Write every row's runs and summary as JSON to this file")
        ->check(cli::fileName());
    sub->add_option("--markdown", o->markdownOut, "Write the table as Markdown to this file")->check(cli::fileName());
    sub->add_option("--reuse", o->reuseFile,
                    "Copy the runs an earlier --json output of this experiment already did (same settings and "
                    "seeds), e.g. to go from 10 to 30 runs")
        ->check(cli::fileName());
    CLI::Option* resume =
        sub->add_option("--resume", o->resumeFile,
                        "Continue an interrupted experiment from its --json output (written after every finished "
                        "run): its runs are copied, the others run; the result is that of an uninterrupted run. "
                        "Writes into that file unless --json names another")
            ->check(cli::fileName());
    resume->excludes(sub->get_option("--reuse"));
    sub->add_flag("--check", o->checkOnly, "Only check the file (keys, types, tasks, algorithms, parameters)");
    annevo::cli::addProgressFlag(*sub, o->progress);
    sub->callback([o] { experiment(*o); });
  }
}

}  // namespace annevo::tool
