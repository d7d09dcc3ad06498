// annevo algorithms | benchmark | experiment — the evolution commands
// (docs/evolution-framework.md, docs/experiments.md).
//
//   algorithms  every registered algorithm with its parameters (--json too)
//   benchmark   N runs of one (task, algorithm, parameters): min, max, mean,
//               median evaluations to solve, as the tables of thesis chapter 6
//   experiment  an experiment file (one thesis table): every row's benchmark
//               beside the thesis's numbers
//
// The commands are thin: the runs are tasks::runBenchmark (include/tasks/runner.h).
// Every user mistake is an annevo::UserError (main prints it, exit code 2).
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "commands.h"
#include "evo/factory.h"
#include "tasks/registry.h"
#include "tasks/runner.h"

namespace annevo::tool {

namespace {

using nlohmann::json;

// --- formatting ---------------------------------------------------------------

std::string typeName(const evo::ParamSpec& p) {
  switch (p.type) {
    case evo::ParamType::Int:
      return "int";
    case evo::ParamType::Double:
      return "real";
    case evo::ParamType::Bool:
      return "bool";
    case evo::ParamType::Choice:
      return "choice";
  }
  return "?";
}

std::string number(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Allowed values of a parameter: "[lo, hi]", ">= lo", "a|b|c" or "true|false".
std::string rangeText(const evo::ParamSpec& p) {
  if (p.type == evo::ParamType::Choice) {
    std::string s;
    for (const std::string& c : p.choices) s += (s.empty() ? "" : "|") + c;
    return s;
  }
  if (p.type == evo::ParamType::Bool) return "true|false";
  const bool lo = p.min > -1e299, hi = p.max < 1e299;
  if (lo && hi) return "[" + number(p.min) + ", " + number(p.max) + "]";
  if (lo) return ">= " + number(p.min);
  if (hi) return "<= " + number(p.max);
  return "any";
}

std::string padded(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}
std::string rightAligned(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

std::string optionalNumber(const std::optional<double>& v, bool round = false) {
  if (!v) return "-";
  return number(round ? std::round(*v) : *v);
}

void writeText(const std::string& path, const std::string& text) { ann::writeFileAtomically(path, text); }

// The whole of `path`; a UserError with `cannotOpen` if it cannot be read.
std::string readText(const std::string& path, const std::string& cannotOpen) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw annevo::UserError(cannotOpen, path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Fails before any run if `path` (an output file) cannot be written: its
// directory must exist.
void checkOutputPath(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    throw annevo::UserError(flag + ": directory " + parent.string() + " does not exist", path);
  if (std::filesystem::is_directory(path, ec)) throw annevo::UserError(flag + ": is a directory", path);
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

// CLI11 check: a whole number >= 1 (runs, evaluations).
const CLI::Validator kAtLeastOne(
    [](std::string& text) -> std::string {
      std::uint64_t v = 0;
      auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || v < 1)
        return "expected a whole number >= 1, got \"" + text + "\"";
      return {};
    },
    "INT>=1");

// --- progress on stderr, only when stdout (and stderr) are a terminal --------------

class ProgressLine {
 public:
  explicit ProgressLine(std::string prefix)
      : prefix_(std::move(prefix)), enabled_(isatty(STDOUT_FILENO) && isatty(STDERR_FILENO)) {}
  ~ProgressLine() { clear(); }

  tasks::ProgressCallback callback() {
    if (!enabled_) return {};
    return [this](const tasks::Progress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (p.runsDone != p.runs && now - last_ < std::chrono::milliseconds(200)) return;
      last_ = now;
      std::fprintf(stderr, "\r%sruns %zu/%zu done, %llu evaluations", prefix_.c_str(), p.runsDone, p.runs,
                   static_cast<unsigned long long>(p.evaluations));
      std::fflush(stderr);
      shown_ = true;
    };
  }

  void clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  std::string prefix_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// --- one benchmark setting (shared by benchmark and experiment rows) -------------------

struct Setting {
  std::string task;
  std::string algorithm;
  std::size_t runs = 30;  // thesis chapter 6: 30 runs
  std::uint64_t seed = 1;
  std::uint64_t maxEvaluations = 200000;
  std::string fitness = "steps";
  double outputScale = 1.0;
  std::optional<double> initialAngle;      // radians; task default when absent
  std::optional<int> netSteps;             // RTNN timesteps per action; task default (1) when absent
  std::optional<std::string> inputTiming;  // "immediate" | "latched"; task default (immediate) when absent
  std::optional<int> minGeneralization;    // gruau fitness: starts a winner must hold; task default (200) when absent
  evo::ParamMap params;
  unsigned threads = 0;

  tasks::TaskOptions taskOptions() const {
    tasks::TaskOptions o;
    o.fitness = fitness;
    o.outputScale = outputScale;
    if (initialAngle) o.initialAngleRad = *initialAngle;
    if (netSteps) o.netStepsPerAction = *netSteps;
    if (minGeneralization) o.gruauMinGeneralization = *minGeneralization;
    if (inputTiming) {
      const auto t = ann::parseInputTiming(*inputTiming);
      if (!t) throw annevo::UserError("input timing '" + *inputTiming + "': expected 'immediate' or 'latched'");
      o.inputTiming = *t;
    }
    return o;
  }
};

struct Outcome {
  std::vector<tasks::RunResult> results;
  tasks::Summary summary;
  evo::ParamMap params;  // every parameter, defaults filled in
};

// Checks everything a setting names before any run starts; `context` prefixes
// messages (e.g. "exp.json: rows[2]").
std::unique_ptr<tasks::Task> prepare(const Setting& s, const std::string& context, evo::ParamMap* allParams) {
  auto withContext = [&](const annevo::UserError& e) {
    return annevo::UserError(context.empty() ? e.what() : context + ": " + e.what());
  };
  try {
    std::unique_ptr<tasks::Task> task = tasks::makeTask(s.task, s.taskOptions());
    const evo::AlgorithmInfo& info = evo::EvolutionAlgorithmFactory::info(s.algorithm);
    const evo::ParamSet set = evo::parseParams(info.params, s.params, "algorithm " + s.algorithm);
    info.make(task->problem(), set, 0);  // combinations of parameters are checked when built
    if (s.maxEvaluations == 0) throw annevo::UserError("max evaluations must be at least 1");
    if (s.runs == 0) throw annevo::UserError("runs must be at least 1");
    if (allParams) *allParams = set.values();
    return task;
  } catch (const annevo::UserError& e) {
    throw withContext(e);
  }
}

tasks::RunConfig runConfig(const Setting& s) {
  tasks::RunConfig c;
  c.algorithm = s.algorithm;
  c.params = s.params;
  c.runs = s.runs;
  c.seed = s.seed;
  c.maxEvaluations = s.maxEvaluations;
  c.threads = s.threads;
  c.computeGeneralization = s.fitness == "gruau";
  return c;
}

Outcome run(const Setting& s, const tasks::Task& task, const tasks::ProgressCallback& progress) {
  Outcome o;
  o.results = tasks::runBenchmark(task, runConfig(s), progress);
  o.summary = tasks::summarize(o.results);
  return o;
}

template <class T>
json orNull(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json runsJson(const std::vector<tasks::RunResult>& results) {
  json runs = json::array();
  for (const tasks::RunResult& r : results)
    runs.push_back({{"seed", r.seed},
                    {"solved", r.solved},
                    {"evaluations", r.evaluations},
                    {"generations", r.generations},
                    {"best_fitness", r.bestFitness},
                    {"generalization", orNull(r.generalization)}});
  return runs;
}

json summaryJson(const tasks::Summary& s) {
  json j = {{"solved", s.solved},
            {"runs", s.runs},
            {"min", orNull(s.minEvaluations)},
            {"max", orNull(s.maxEvaluations)},
            {"mean", orNull(s.meanEvaluations)},
            {"median", orNull(s.medianEvaluations)}};
  if (s.generalized > 0)
    j["generalization"] = {{"mean", orNull(s.meanGeneralization)},
                           {"min", orNull(s.minGeneralization)},
                           {"max", orNull(s.maxGeneralization)},
                           {"runs", s.generalized}};
  return j;
}

json settingJson(const Setting& s, const evo::ParamMap& allParams) {
  json j = {{"task", s.task},
            {"algorithm", s.algorithm},
            {"runs", s.runs},
            {"seed", s.seed},
            {"max_evaluations", s.maxEvaluations},
            {"fitness", s.fitness},
            {"output_scale", s.outputScale},
            {"params", allParams}};
  if (s.initialAngle) j["initial_angle"] = *s.initialAngle;
  if (s.netSteps) j["net_steps"] = *s.netSteps;
  j["input_timing"] = ann::toString(s.taskOptions().inputTiming);
  if (s.fitness == "gruau") j["min_generalization"] = s.taskOptions().gruauMinGeneralization;
  return j;
}

// --- annevo algorithms ----------------------------------------------------------

void listAlgorithms(bool asJson) {
  const auto& all = evo::EvolutionAlgorithmFactory::algorithms();
  if (asJson) {
    json out = json::array();
    for (const evo::AlgorithmInfo& a : all) {
      json params = json::array();
      for (const evo::ParamSpec& p : a.params) {
        json jp = {
            {"name", p.name}, {"type", typeName(p)}, {"default", p.defaultValue}, {"description", p.description}};
        if (p.type == evo::ParamType::Choice) jp["choices"] = p.choices;
        if (p.type == evo::ParamType::Int || p.type == evo::ParamType::Double) {
          if (p.min > -1e299) jp["min"] = p.min;
          if (p.max < 1e299) jp["max"] = p.max;
        }
        params.push_back(jp);
      }
      out.push_back({{"name", a.name}, {"description", a.description}, {"params", params}});
    }
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const evo::AlgorithmInfo& a : all) {
    std::cout << a.name << " - " << a.description << "\n";
    std::size_t wName = 4, wType = 4, wDefault = 7, wRange = 5;
    for (const evo::ParamSpec& p : a.params) {
      wName = std::max(wName, p.name.size());
      wType = std::max(wType, typeName(p).size());
      wDefault = std::max(wDefault, p.defaultValue.size());
      wRange = std::max(wRange, rangeText(p).size());
    }
    std::cout << "  " << padded("name", wName) << "  " << padded("type", wType) << "  " << padded("default", wDefault)
              << "  " << padded("range", wRange) << "  description\n";
    for (const evo::ParamSpec& p : a.params)
      std::cout << "  " << padded(p.name, wName) << "  " << padded(typeName(p), wType) << "  "
                << padded(p.defaultValue, wDefault) << "  " << padded(rangeText(p), wRange) << "  " << p.description
                << "\n";
    std::cout << "\n";
  }
}

// --- annevo benchmark -----------------------------------------------------------

struct BenchmarkOptions {
  Setting setting;
  std::vector<std::string> params;  // NAME=VALUE
  std::string jsonOut;
  std::string winnersDir;
};

void benchmark(BenchmarkOptions& o) {
  Setting& s = o.setting;
  for (const std::string& p : o.params) {
    auto [name, value] = evo::splitAssignment(p, "--param");
    if (s.params.count(name)) throw annevo::UserError("--param " + name + " given twice");
    s.params[name] = value;
  }
  evo::ParamMap allParams;
  const std::unique_ptr<tasks::Task> task = prepare(s, "", &allParams);
  checkOutputPath(o.jsonOut, "--json");
  if (!o.winnersDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.winnersDir, ec);
    if (ec || !std::filesystem::is_directory(o.winnersDir))
      throw annevo::UserError("--save-winners: cannot create directory: " + ec.message(), o.winnersDir);
  }

  Outcome out;
  {
    ProgressLine progress("");
    out = run(s, *task, progress.callback());
  }
  const tasks::Summary& sum = out.summary;

  std::cout << "task " << s.task << ", algorithm " << s.algorithm << ", " << s.runs << " runs, seed " << s.seed
            << ", at most " << s.maxEvaluations << " evaluations per run, fitness " << s.fitness << ", output scale "
            << number(s.outputScale) << "\n";
  std::cout << "solved " << sum.solved << "/" << sum.runs << "\n";
  if (sum.solved > 0) {
    std::cout << "evaluations to solve (solved runs): min " << *sum.minEvaluations << "  max " << *sum.maxEvaluations
              << "  mean " << number(*sum.meanEvaluations) << "  median " << number(*sum.medianEvaluations) << "\n";
  } else {
    std::cout << "evaluations to solve: - (no run solved)\n";
  }
  if (s.fitness == "gruau") {
    if (sum.generalized > 0)
      std::cout << "generalization (starts held of " << 625 << ", solved runs): mean "
                << number(*sum.meanGeneralization) << "  min " << *sum.minGeneralization << "  max "
                << *sum.maxGeneralization << "\n";
    else
      std::cout << "generalization: - (no solved run)\n";
  }

  if (!o.winnersDir.empty()) {
    std::size_t saved = 0;
    for (const tasks::RunResult& r : out.results) {
      if (!r.winner) continue;
      const std::filesystem::path path =
          std::filesystem::path(o.winnersDir) / ("winner-seed-" + std::to_string(r.seed) + ".dot");
      ann::NNOutput::outputToFile(*r.winner, path.string(), "dot", false, task->neuronNames());
      ++saved;
    }
    std::cout << "saved " << saved << " winner" << (saved == 1 ? "" : "s") << " to " << o.winnersDir << "\n";
  }
  if (!o.jsonOut.empty()) {
    json j = settingJson(s, allParams);
    j["runs"] = runsJson(out.results);
    j["summary"] = summaryJson(sum);
    // Where the winners are, relative to the JSON's folder (annevo report replays one).
    if (!o.winnersDir.empty())
      j["winners"] =
          std::filesystem::proximate(o.winnersDir, std::filesystem::absolute(o.jsonOut).parent_path()).generic_string();
    writeText(o.jsonOut, j.dump(2) + "\n");
  }
}

// --- annevo experiment ------------------------------------------------------------

struct Row {
  Setting setting;
  json reference = json::object();  // min, max, mean, median, solved
};

struct Experiment {
  std::string file;
  std::string title, source;
  std::vector<std::string> columns;
  std::vector<Row> rows;
};

// Line (from 1) of byte offset `byte` in `text`.
int lineOf(const std::string& text, std::size_t byte) {
  int line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Keys a row may override (docs/experiments.md).
const std::set<std::string> kOverridable = {
    "task",         "algorithm",     "runs",      "seed",         "max_evaluations",   "fitness",
    "output_scale", "initial_angle", "net_steps", "input_timing", "min_generalization"};

class ExperimentReader {
 public:
  explicit ExperimentReader(std::string file) : file_(std::move(file)) {}

  Experiment read() {
    const std::string text = readText(file_, "cannot open experiment file");
    json doc;
    try {
      doc = json::parse(text, nullptr, true, /*ignore_comments=*/true);
    } catch (const json::parse_error& e) {
      std::string what = e.what();
      const auto colon = what.find(": ", what.find("parse error"));
      if (colon != std::string::npos) what = what.substr(colon + 2);
      throw annevo::UserError("invalid JSON: " + what, file_, lineOf(text, e.byte > 0 ? e.byte - 1 : 0));
    }
    if (!doc.is_object()) fail("", "expected a JSON object at the top level");

    Experiment ex;
    ex.file = file_;
    static const std::set<std::string> topKeys = {"title", "source", "notes", "params", "columns", "rows"};
    for (const auto& [key, value] : doc.items())
      if (!topKeys.count(key) && !kOverridable.count(key))
        fail("", "unknown key \"" + key +
                     "\" (expected title, source, notes, task, algorithm, runs, seed, "
                     "max_evaluations, fitness, output_scale, initial_angle, net_steps, input_timing, "
                     "min_generalization, params, columns, rows)");
    ex.title = stringOr(doc, "title", "", "");
    ex.source = stringOr(doc, "source", "", "");
    if (doc.contains("notes")) stringOr(doc, "notes", "", "");

    Setting top;
    applyOverrides(doc, "", top);
    if (doc.contains("params")) mergeParams(doc["params"], "params", top.params);
    if (doc.contains("columns")) {
      if (!doc["columns"].is_array()) fail("columns", "expected an array of strings");
      for (std::size_t i = 0; i < doc["columns"].size(); ++i) {
        if (!doc["columns"][i].is_string()) fail("columns[" + std::to_string(i) + "]", "expected a string");
        ex.columns.push_back(doc["columns"][i]);
      }
    }
    if (!doc.contains("rows") || !doc["rows"].is_array() || doc["rows"].empty())
      fail("rows", "expected a non-empty array of rows");
    for (std::size_t r = 0; r < doc["rows"].size(); ++r) {
      const json& jr = doc["rows"][r];
      const std::string where = "rows[" + std::to_string(r) + "]";
      if (!jr.is_object()) fail(where, "expected an object");
      for (const auto& [key, value] : jr.items())
        if (key != "params" && key != "reference" && !kOverridable.count(key))
          fail(where, "unknown key \"" + key +
                          "\" (expected params, reference or a top-level setting: task, "
                          "algorithm, runs, seed, max_evaluations, fitness, output_scale, initial_angle, net_steps, "
                          "input_timing, min_generalization)");
      Row row;
      row.setting = top;
      applyOverrides(jr, where + ".", row.setting);
      if (jr.contains("params")) mergeParams(jr["params"], where + ".params", row.setting.params);
      if (jr.contains("reference")) {
        const json& ref = jr["reference"];
        if (!ref.is_object()) fail(where + ".reference", "expected an object");
        for (const auto& [key, value] : ref.items()) {
          if (key != "min" && key != "max" && key != "mean" && key != "median" && key != "solved")
            fail(where + ".reference", "unknown key \"" + key + "\" (expected min, max, mean, median, solved)");
          if (!value.is_number() && !value.is_null()) fail(where + ".reference." + key, "expected a number");
        }
        row.reference = ref;
      }
      if (row.setting.task.empty()) fail(where, "no task (set \"task\" at the top level or in the row)");
      if (row.setting.algorithm.empty()) fail(where, "no algorithm (set \"algorithm\" at the top level or in the row)");
      ex.rows.push_back(std::move(row));
    }
    return ex;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw annevo::UserError(where.empty() ? message : where + ": " + message, file_);
  }

  std::string stringOr(const json& j, const std::string& key, const std::string& where, std::string def) const {
    if (!j.contains(key)) return def;
    if (!j[key].is_string()) fail(where + key, "expected a string");
    return j[key];
  }

  std::uint64_t count(const json& j, const std::string& key, const std::string& where) const {
    const json& v = j[key];
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0))
      fail(where + key, "expected a non-negative integer");
    return v.get<std::uint64_t>();
  }

  double real(const json& j, const std::string& key, const std::string& where) const {
    if (!j[key].is_number()) fail(where + key, "expected a number");
    return j[key].get<double>();
  }

  void applyOverrides(const json& j, const std::string& where, Setting& s) const {
    if (j.contains("task")) s.task = stringOr(j, "task", where, "");
    if (j.contains("algorithm")) s.algorithm = stringOr(j, "algorithm", where, "");
    if (j.contains("fitness")) s.fitness = stringOr(j, "fitness", where, "");
    if (j.contains("runs")) s.runs = static_cast<std::size_t>(count(j, "runs", where));
    if (j.contains("seed")) s.seed = count(j, "seed", where);
    if (j.contains("max_evaluations")) s.maxEvaluations = count(j, "max_evaluations", where);
    if (j.contains("output_scale")) s.outputScale = real(j, "output_scale", where);
    if (j.contains("initial_angle")) s.initialAngle = real(j, "initial_angle", where);
    if (j.contains("net_steps"))
      s.netSteps = static_cast<int>(std::min<std::uint64_t>(count(j, "net_steps", where), 1000));
    if (j.contains("min_generalization"))
      s.minGeneralization = static_cast<int>(std::min<std::uint64_t>(count(j, "min_generalization", where), 100000));
    if (j.contains("input_timing")) {
      s.inputTiming = stringOr(j, "input_timing", where, "");
      if (!ann::parseInputTiming(*s.inputTiming))
        fail(where + "input_timing", "'" + *s.inputTiming + "': expected \"immediate\" or \"latched\"");
    }
  }

  // Parameter values are strings as in scenario files; numbers and booleans
  // are accepted and written as text.
  void mergeParams(const json& j, const std::string& where, evo::ParamMap& params) const {
    if (!j.is_object()) fail(where, "expected an object of NAME: \"VALUE\"");
    for (const auto& [key, value] : j.items()) {
      if (value.is_string())
        params[key] = value.get<std::string>();
      else if (value.is_number() || value.is_boolean())
        params[key] = value.dump();
      else
        fail(where + "." + key, "expected a string value");
    }
  }

  std::string file_;
};

// The text of a row's setting named by `column` (a parameter or a setting key).
std::string columnValue(const Row& row, const std::string& column, const evo::ParamMap& allParams) {
  const Setting& s = row.setting;
  if (column == "output_scale") return number(s.outputScale);
  if (column == "fitness") return s.fitness;
  if (column == "task") return s.task;
  if (column == "algorithm") return s.algorithm;
  if (column == "runs") return std::to_string(s.runs);
  if (column == "seed") return std::to_string(s.seed);
  if (column == "max_evaluations") return std::to_string(s.maxEvaluations);
  if (column == "initial_angle") return s.initialAngle ? number(*s.initialAngle) : "default";
  if (column == "net_steps") return s.netSteps ? std::to_string(*s.netSteps) : "default";
  if (column == "input_timing") return s.inputTiming ? *s.inputTiming : "default";
  if (column == "min_generalization") return s.minGeneralization ? std::to_string(*s.minGeneralization) : "default";
  auto it = allParams.find(column);
  return it == allParams.end() ? "-" : it->second;
}

std::optional<double> referenceValue(const Row& row, const char* key) {
  if (!row.reference.contains(key) || row.reference[key].is_null()) return std::nullopt;
  return row.reference[key].get<double>();
}

// --reuse: the runs of an earlier `annevo experiment --json` output. A row of
// that file serves a row of this experiment when their settings (task,
// algorithm, every parameter, seed, fitness, task options) are equal, apart
// from the number of runs and the evaluation cap. A run is copied when it has
// the seed of one of this row's runs and its result cannot depend on the cap:
// same cap, or solved within this row's cap (it stops at the same network).
class ReusedRuns {
 public:
  ReusedRuns() = default;
  explicit ReusedRuns(std::string file) : file_(std::move(file)) {
    const std::string text = readText(file_, "--reuse: cannot open file");
    json doc;
    try {
      doc = json::parse(text);
    } catch (const json::parse_error& e) {
      throw annevo::UserError("--reuse: invalid JSON (expected the --json output of annevo experiment)", file_,
                              lineOf(text, e.byte > 0 ? e.byte - 1 : 0));
    }
    if (!doc.is_object() || !doc.contains("rows") || !doc["rows"].is_array())
      fail("", "expected the --json output of annevo experiment (an object with \"rows\")");
    for (std::size_t i = 0; i < doc["rows"].size(); ++i) rows_.push_back(readRow(doc["rows"][i], i));
  }

  bool active() const { return !file_.empty(); }
  const std::string& file() const { return file_; }

  // Run r's earlier result where one can be copied (see above), by run index.
  std::vector<std::optional<tasks::RunResult>> knownRuns(const json& setting, std::size_t runs, std::uint64_t seed,
                                                         std::uint64_t maxEvaluations) const {
    std::vector<std::optional<tasks::RunResult>> known(runs);
    const json key = withoutRunsAndCap(setting);
    for (const PreviousRow& row : rows_) {
      if (row.key != key) continue;
      for (std::size_t r = 0; r < runs; ++r) {
        const std::uint64_t runSeed = annevo::deriveSeed(seed, {r});
        for (const tasks::RunResult& old : row.runs)
          if (old.seed == runSeed &&
              (row.maxEvaluations == maxEvaluations || (old.solved && old.evaluations <= maxEvaluations))) {
            known[r] = old;
            break;
          }
      }
      break;  // the first matching row
    }
    return known;
  }

 private:
  struct PreviousRow {
    json key;
    std::uint64_t maxEvaluations = 0;
    std::vector<tasks::RunResult> runs;
  };

  static json withoutRunsAndCap(json setting) {
    setting.erase("runs");
    setting.erase("max_evaluations");
    return setting;
  }

  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw annevo::UserError("--reuse: " + (where.empty() ? message : where + ": " + message), file_);
  }

  std::uint64_t unsignedAt(const json& j, const char* key, const std::string& where) const {
    if (!j.contains(key) || !j[key].is_number_unsigned())
      fail(where, std::string("expected \"") + key + "\" (a non-negative integer)");
    return j[key].get<std::uint64_t>();
  }

  PreviousRow readRow(const json& jr, std::size_t i) const {
    const std::string where = "rows[" + std::to_string(i) + "]";
    if (!jr.is_object() || !jr.contains("setting") || !jr["setting"].is_object() || !jr.contains("runs") ||
        !jr["runs"].is_array())
      fail(where, "expected an object with \"setting\" and \"runs\"");
    PreviousRow row;
    row.key = withoutRunsAndCap(jr["setting"]);
    row.maxEvaluations = unsignedAt(jr["setting"], "max_evaluations", where + ".setting");
    for (std::size_t k = 0; k < jr["runs"].size(); ++k) {
      const json& jrun = jr["runs"][k];
      const std::string at = where + ".runs[" + std::to_string(k) + "]";
      if (!jrun.is_object()) fail(at, "expected an object");
      tasks::RunResult r;
      r.seed = unsignedAt(jrun, "seed", at);
      r.evaluations = unsignedAt(jrun, "evaluations", at);
      r.generations = static_cast<std::size_t>(unsignedAt(jrun, "generations", at));
      if (!jrun.contains("solved") || !jrun["solved"].is_boolean()) fail(at, "expected \"solved\" (true or false)");
      r.solved = jrun["solved"].get<bool>();
      if (!jrun.contains("best_fitness") || !jrun["best_fitness"].is_number())
        fail(at, "expected \"best_fitness\" (a number)");
      r.bestFitness = jrun["best_fitness"].get<double>();
      if (jrun.contains("generalization") && !jrun["generalization"].is_null()) {
        if (!jrun["generalization"].is_number_integer()) fail(at, "expected \"generalization\" (an integer or null)");
        r.generalization = jrun["generalization"].get<int>();
      }
      if (r.evaluations > row.maxEvaluations) fail(at, "more evaluations than the row's max_evaluations");
      row.runs.push_back(r);
    }
    return row;
  }

  std::string file_;
  std::vector<PreviousRow> rows_;
};

struct ExperimentOptions {
  std::string file;
  std::size_t runs = 0;  // 0: as the file says
  unsigned threads = 0;
  std::string jsonOut;
  std::string markdownOut;
  std::string reuseFile;   // --reuse: an earlier --json output whose matching runs are copied
  bool checkOnly = false;  // --check: validate the file, run nothing
};

void experiment(const ExperimentOptions& o) {
  Experiment ex = ExperimentReader(o.file).read();
  checkOutputPath(o.jsonOut, "--json");
  checkOutputPath(o.markdownOut, "--markdown");
  for (const auto& [out, flag] : {std::pair{o.jsonOut, "--json"}, std::pair{o.markdownOut, "--markdown"}}) {
    checkNotInput(out, flag, o.file, "the experiment file");
    checkNotInput(out, flag, o.reuseFile, "the --reuse file (it is rewritten after every row)");
  }
  const ReusedRuns reused = o.reuseFile.empty() ? ReusedRuns() : ReusedRuns(o.reuseFile);

  // Check every row before running any.
  std::vector<std::unique_ptr<tasks::Task>> taskOf;
  std::vector<evo::ParamMap> paramsOf;
  for (std::size_t r = 0; r < ex.rows.size(); ++r) {
    Setting& s = ex.rows[r].setting;
    if (o.runs > 0) s.runs = o.runs;
    s.threads = o.threads;
    evo::ParamMap all;
    taskOf.push_back(prepare(s, o.file + ": rows[" + std::to_string(r) + "]", &all));
    for (const std::string& c : ex.columns)
      if (!kOverridable.count(c) && !all.count(c))
        throw annevo::UserError("column \"" + c + "\" is neither a parameter of " + s.algorithm +
                                    " nor a setting (task, algorithm, runs, seed, max_evaluations, fitness, "
                                    "output_scale, initial_angle, net_steps, input_timing, min_generalization)",
                                o.file);
    paramsOf.push_back(std::move(all));
  }
  if (o.checkOnly) {
    std::cout << o.file << ": " << ex.rows.size() << " row" << (ex.rows.size() == 1 ? "" : "s") << " OK\n";
    return;
  }

  // All rows' runs go into one pool (tasks::runBenchmarks), so no core idles
  // while a row's last run finishes; a row is printed as soon as it and every
  // row above it are done.
  std::vector<tasks::BenchmarkJob> jobs;
  std::vector<std::size_t> reusedOf(ex.rows.size(), 0);
  std::size_t reusedTotal = 0, runsTotal = 0;
  for (std::size_t r = 0; r < ex.rows.size(); ++r) {
    const Setting& s = ex.rows[r].setting;
    tasks::BenchmarkJob job{taskOf[r].get(), runConfig(s), {}};
    if (reused.active()) {
      job.known = reused.knownRuns(settingJson(s, paramsOf[r]), s.runs, s.seed, s.maxEvaluations);
      for (const auto& k : job.known) reusedOf[r] += k ? 1 : 0;
    }
    reusedTotal += reusedOf[r];
    runsTotal += s.runs;
    jobs.push_back(std::move(job));
  }

  // Table layout: the row's columns, ours, the thesis's, the ratio of means.
  std::vector<std::string> header = ex.columns;
  const std::size_t ours = header.size();
  for (const char* h :
       {"solved", "min", "max", "mean", "median", "ref min", "ref max", "ref mean", "ref median", "mean/ref"})
    header.push_back(h);
  std::vector<std::size_t> width;
  for (const std::string& h : header) width.push_back(std::max<std::size_t>(h.size(), 7));

  if (reused.active())
    std::cout << "--reuse: " << reusedTotal << " of " << runsTotal << " runs copied from " << reused.file() << "\n";
  if (!ex.title.empty()) std::cout << ex.title << "\n";
  if (!ex.source.empty()) std::cout << "(" << ex.source << ")\n";
  auto printLine = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i)
      std::cout << (i ? "  " : "") << (i < ours ? padded(cells[i], width[i]) : rightAligned(cells[i], width[i]));
    std::cout << "\n";
  };
  printLine(header);
  std::cout.flush();

  // The JSON of one finished row; with --json, the rows finished so far are
  // written after every row (the file says "complete": false until the end),
  // so an interrupted experiment can be continued with --reuse.
  auto ratioOf = [&](std::size_t r, const tasks::Summary& sum) {
    const std::optional<double> refMean = referenceValue(ex.rows[r], "mean");
    std::optional<double> ratio;
    if (refMean && *refMean > 0 && sum.meanEvaluations) ratio = *sum.meanEvaluations / *refMean;
    return ratio;
  };
  auto rowJson = [&](std::size_t r, const std::vector<tasks::RunResult>& results, const tasks::Summary& sum) {
    const Row& row = ex.rows[r];
    json cols = json::object();
    for (const std::string& c : ex.columns) cols[c] = columnValue(row, c, paramsOf[r]);
    json j = {{"columns", cols},
              {"setting", settingJson(row.setting, paramsOf[r])},
              {"summary", summaryJson(sum)},
              {"reference", row.reference},
              {"mean_ratio", orNull(ratioOf(r, sum))},
              {"runs", runsJson(results)}};
    if (reused.active()) j["reused_runs"] = reusedOf[r];
    return j;
  };
  auto experimentJson = [&](const std::vector<std::optional<json>>& rows, bool complete) {
    json all = json::array();
    for (const std::optional<json>& r : rows)
      if (r) all.push_back(*r);
    json j = {{"file", o.file},        {"title", ex.title}, {"source", ex.source},
              {"columns", ex.columns}, {"rows", all},       {"complete", complete}};
    if (reused.active()) j["reused_from"] = reused.file();
    return j;
  };
  std::vector<std::optional<json>> rowsDone(ex.rows.size());  // set when the row is done
  ProgressLine progress("");
  std::vector<std::vector<std::string>> table(ex.rows.size());
  std::size_t printed = 0;
  auto rowDone = [&](std::size_t r, const std::vector<tasks::RunResult>& results) {
    const Row& row = ex.rows[r];
    const tasks::Summary sum = tasks::summarize(results);
    std::vector<std::string> cells;
    for (const std::string& c : ex.columns) cells.push_back(columnValue(row, c, paramsOf[r]));
    cells.push_back(std::to_string(sum.solved) + "/" + std::to_string(sum.runs));
    auto asDouble = [](const std::optional<std::uint64_t>& v) -> std::optional<double> {
      return v ? std::optional<double>(static_cast<double>(*v)) : std::nullopt;
    };
    cells.push_back(optionalNumber(asDouble(sum.minEvaluations)));
    cells.push_back(optionalNumber(asDouble(sum.maxEvaluations)));
    cells.push_back(optionalNumber(sum.meanEvaluations, true));
    cells.push_back(optionalNumber(sum.medianEvaluations));
    for (const char* k : {"min", "max", "mean", "median"}) cells.push_back(optionalNumber(referenceValue(row, k)));
    const std::optional<double> ratio = ratioOf(r, sum);
    char ratioText[32] = "-";
    if (ratio) std::snprintf(ratioText, sizeof ratioText, "%.2f", *ratio);
    cells.push_back(ratioText);
    table[r] = std::move(cells);
    rowsDone[r] = rowJson(r, results, sum);
    if (!o.jsonOut.empty()) writeText(o.jsonOut, experimentJson(rowsDone, false).dump(2) + "\n");
    if (printed < ex.rows.size() && rowsDone[printed]) progress.clear();
    for (; printed < ex.rows.size() && rowsDone[printed]; ++printed) printLine(table[printed]);
    std::cout.flush();
  };
  tasks::runBenchmarks(jobs, o.threads, progress.callback(), rowDone);  // every row reported by rowDone

  if (!o.jsonOut.empty()) writeText(o.jsonOut, experimentJson(rowsDone, true).dump(2) + "\n");
  if (!o.markdownOut.empty()) {
    std::ostringstream md;
    if (!ex.title.empty()) md << "## " << ex.title << "\n\n";
    if (!ex.source.empty()) md << "Source: " << ex.source << (ex.source.back() == '.' ? " " : ". ");
    md << "Experiment file: `" << std::filesystem::path(o.file).filename().string()
       << "`. Evaluations to solve over solved runs; \"ref\" columns are the thesis's numbers.";
    if (reused.active())
      md << " " << reusedTotal << " of the " << runsTotal << " runs were copied from `"
         << std::filesystem::path(reused.file()).filename().string() << "` (`--reuse`).";
    md << "\n\n";
    md << "|";
    for (const std::string& h : header) md << " " << h << " |";
    md << "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md << (i < ours ? " --- |" : " ---: |");
    md << "\n";
    for (const auto& cells : table) {
      md << "|";
      for (const std::string& c : cells) md << " " << c << " |";
      md << "\n";
    }
    writeText(o.markdownOut, md.str());
  }
}

}  // namespace

void registerEvoCommands(CLI::App& app) {
  // annevo algorithms
  {
    auto asJson = std::make_shared<bool>(false);
    CLI::App* sub = app.add_subcommand("algorithms", "List every evolution algorithm with its parameters");
    sub->add_flag("--json", *asJson, "Print the list as JSON");
    sub->callback([asJson] { listAlgorithms(*asJson); });
  }

  // annevo benchmark
  {
    auto o = std::make_shared<BenchmarkOptions>();
    CLI::App* sub = app.add_subcommand(
        "benchmark", "Run an algorithm N times on a task; print min, max, mean, median evaluations to solve");
    sub->add_option("--task", o->setting.task, "Task: spv, spnv, dpv, dpnv or xor")->required();
    sub->add_option("--algorithm", o->setting.algorithm, "Algorithm (see `annevo algorithms`)")->required();
    sub->add_option("--runs", o->setting.runs, "Independent runs (thesis: 30)")
        ->capture_default_str()
        ->check(kAtLeastOne);
    sub->add_option("--seed", o->setting.seed, "Base seed; run r uses deriveSeed(seed, {r})")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--param", o->params, "Algorithm parameter NAME=VALUE (repeatable)");
    sub->add_option("--output-scale", o->setting.outputScale, "Network output x scale = force (thesis 6.1)")
        ->capture_default_str();
    sub->add_option("--fitness", o->setting.fitness, "Pole fitness: steps or gruau")
        ->capture_default_str()
        ->check(CLI::IsMember({"steps", "gruau"}));
    sub->add_option("--initial-angle", o->setting.initialAngle, "Long pole's starting angle in radians");
    sub->add_option("--net-steps", o->setting.netSteps,
                    "Pole tasks: RTNN timesteps per action (default 1, the thesis's timing; "
                    "docs/results/dpnv-difficulty.md)");
    sub->add_option("--input-timing", o->setting.inputTiming,
                    "Pole tasks: immediate (default; a direct link answers the current observation) or latched "
                    "(one timestep later; docs/rtnn.md)")
        ->check(CLI::IsMember({"immediate", "latched"}));
    sub->add_option("--min-generalization", o->setting.minGeneralization,
                    "Gruau fitness: generalization starts (of 625) a winner must hold to count as solved "
                    "(default 200, Stanley & Miikkulainen 2002; 0 = no requirement)");
    sub->add_option("--max-evaluations", o->setting.maxEvaluations, "Evaluations per run before giving up")
        ->capture_default_str()
        ->check(kAtLeastOne);
    sub->add_option("--threads", o->setting.threads, "Threads (0: all cores); results do not depend on it")
        ->capture_default_str()
        ->check(CLI::Range(0u, tasks::kMaxThreads));
    sub->add_option("--json", o->jsonOut, "Write runs and summary as JSON to this file");
    sub->add_option("--save-winners", o->winnersDir, "Write each solved run's winner as DIR/winner-seed-<seed>.dot");
    sub->callback([o] { benchmark(*o); });
  }

  // annevo experiment
  {
    auto o = std::make_shared<ExperimentOptions>();
    CLI::App* sub =
        app.add_subcommand("experiment", "Run an experiment file (a thesis table) and compare with the thesis");
    sub->add_option("file", o->file, "Experiment file (JSON, docs/experiments.md)")->required();
    sub->add_option("--runs", o->runs, "Runs per row, overriding the file")->check(kAtLeastOne);
    sub->add_option("--threads", o->threads, "Threads (0: all cores); results do not depend on it")
        ->capture_default_str()
        ->check(CLI::Range(0u, tasks::kMaxThreads));
    sub->add_option("--json", o->jsonOut, "Write every row's runs and summary as JSON to this file");
    sub->add_option("--markdown", o->markdownOut, "Write the table as Markdown to this file");
    sub->add_option("--reuse", o->reuseFile,
                    "Copy the runs an earlier --json output of this experiment already did (same settings and "
                    "seeds), e.g. to go from 10 to 30 runs or to continue an interrupted experiment");
    sub->add_flag("--check", o->checkOnly, "Only check the file (keys, types, tasks, algorithms, parameters)");
    sub->callback([o] { experiment(*o); });
  }
}

}  // namespace annevo::tool
