// Continuing an interrupted experiment (tasks/resume.h).
#include "tasks/resume.h"

#include <cstdint>

#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/rng.h"
#include "manifest.h"

namespace tasks {

using nlohmann::json;

json resumeJson(const std::vector<Benchmark>& rows, const FinishedRuns& finished) {
  json settings = json::array(), runs = json::array();
  for (const Benchmark& row : rows) settings.push_back(row.settingJson());
  for (std::size_t r = 0; r < finished.size(); ++r)
    for (const std::optional<RunResult>& run : finished[r]) {
      if (!run) continue;
      runs.push_back({{"row", r},
                      {"run", run->run},
                      {"seed", run->seed},
                      {"solved", run->solved},
                      {"evaluations", run->evaluations},
                      {"generations", run->generations},
                      {"best_fitness", run->bestFitness},
                      {"generalization", run->generalization ? json(*run->generalization) : json(nullptr)},
                      {"cpu_seconds", run->cpuSeconds}});
    }
  return {{"git_commit", annevo::run::Manifest::gitCommit()}, {"settings", settings}, {"runs", runs}};
}

namespace {

std::uint64_t unsignedAt(const json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number_unsigned())
    throw annevo::UserError("--resume: " + where + ": expected \"" + key + "\" (a non-negative integer)", file);
  return j[key].get<std::uint64_t>();
}

}  // namespace

FinishedRuns readResume(const std::string& file, const Experiment& experiment, const std::vector<Benchmark>& rows) {
  const std::string text = annevo::readFile(file, "the --json output of an interrupted annevo experiment (--resume)");
  auto fail = [&](const std::string& message) -> annevo::UserError {
    return annevo::UserError("--resume: " + message, file);
  };
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception&) {
    throw fail("invalid JSON; expected the --json output of an interrupted annevo experiment");
  }
  if (!doc.is_object() || !doc.contains("complete") || !doc["complete"].is_boolean())
    throw fail("expected the --json output of annevo experiment (an object with \"complete\")");
  if (doc["complete"].get<bool>()) throw fail("the experiment is complete (\"complete\": true); nothing to resume");
  if (!doc.contains("resume") || !doc["resume"].is_object())
    throw fail("no \"resume\" object; expected the --json output of an interrupted annevo experiment");
  for (const auto& [key, ours] : {std::pair<const char*, json>{"title", experiment.title},
                                  {"source", experiment.source},
                                  {"columns", experiment.columns}})
    if (!doc.contains(key) || doc[key] != ours)
      throw fail(std::string("was written for another experiment: its \"") + key + "\" is " +
                 (doc.contains(key) ? doc[key].dump() : "missing") + ", this experiment's " + ours.dump());
  const json& resume = doc["resume"];
  const std::string commit = resume.value("git_commit", std::string());
  if (commit != annevo::run::Manifest::gitCommit())
    throw fail("was written by the build of commit " + commit + ", this build is " +
               annevo::run::Manifest::gitCommit() +
               "; expected the same build (a resumed run copies runs as recorded)");
  if (!resume.contains("settings") || !resume["settings"].is_array() || resume["settings"].size() != rows.size())
    throw fail("was written for another experiment: " +
               std::to_string(resume.contains("settings") ? resume["settings"].size() : 0) + " rows, this one has " +
               std::to_string(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (resume["settings"][r] != rows[r].settingJson())
      throw fail("was written for another experiment: row " + std::to_string(r) + "'s setting differs (" +
                 resume["settings"][r].dump() + ", this experiment's " + rows[r].settingJson().dump() +
                 "); expected the same file and flags (--runs too)");

  FinishedRuns finished(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) finished[r].resize(rows[r].setting.runs);
  if (!resume.contains("runs") || !resume["runs"].is_array()) throw fail("\"resume\": expected \"runs\" (an array)");
  for (std::size_t i = 0; i < resume["runs"].size(); ++i) {
    const json& j = resume["runs"][i];
    const std::string at = "resume.runs[" + std::to_string(i) + "]";
    if (!j.is_object()) throw fail(at + ": expected an object");
    const std::uint64_t row = unsignedAt(j, "row", file, at), run = unsignedAt(j, "run", file, at);
    if (row >= rows.size() || run >= rows[row].setting.runs)
      throw fail(at + ": row " + std::to_string(row) + " run " + std::to_string(run) +
                 " is not a run of this experiment");
    if (finished[row][run]) throw fail(at + ": row " + std::to_string(row) + " run " + std::to_string(run) + " twice");
    RunResult result;
    result.run = run;
    result.seed = unsignedAt(j, "seed", file, at);
    if (result.seed != annevo::deriveSeed(rows[row].setting.seed, {run}))
      throw fail(at + ": seed " + std::to_string(result.seed) + " is not the seed of row " + std::to_string(row) +
                 " run " + std::to_string(run));
    if (!j.contains("solved") || !j["solved"].is_boolean()) throw fail(at + ": expected \"solved\" (true or false)");
    result.solved = j["solved"].get<bool>();
    result.evaluations = unsignedAt(j, "evaluations", file, at);
    result.generations = unsignedAt(j, "generations", file, at);
    if (!j.contains("best_fitness") || !j["best_fitness"].is_number())
      throw fail(at + ": expected \"best_fitness\" (a number)");
    result.bestFitness = j["best_fitness"].get<double>();
    if (j.contains("generalization") && !j["generalization"].is_null()) {
      if (!j["generalization"].is_number_integer())
        throw fail(at + ": expected \"generalization\" (an integer or null)");
      result.generalization = j["generalization"].get<int>();
    }
    if (j.contains("cpu_seconds") && j["cpu_seconds"].is_number()) result.cpuSeconds = j["cpu_seconds"].get<double>();
    finished[row][run] = std::move(result);
  }
  return finished;
}

}  // namespace tasks
