// report inputs (include/report/inputs.h): CSV logs, scene.jsonl, benchmark
// and experiment JSON, each checked as it is read.
#include "report/inputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "ann/nn_io.h"
#include "annevo/csv.h"
#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/number_text.h"

namespace fs = std::filesystem;
using annevo::UserError;
using nlohmann::json;

namespace report {

namespace {

int lineOf(const std::string& text, std::size_t byte) {
  return 1 + static_cast<int>(std::count(
                 text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min(byte, text.size())), '\n'));
}

json parseJson(const std::string& text, const std::string& file, int lineOffset = 0) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto colon = what.find(": ", what.find("parse error"));
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw UserError("invalid JSON: " + what, file, lineOffset + lineOf(text, e.byte > 0 ? e.byte - 1 : 0));
  }
}

// A string member, or "" when it is missing or not a string.
std::string textAt(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

}  // namespace

std::string readFile(const std::string& path, const std::string& what) { return annevo::readFile(path, what); }

// --- CSV ----------------------------------------------------------------------

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw UserError("no column '" + name + "' in the header (expected the columns of docs/plugin.md \"Logs\")", file, 1);
}

bool CsvTable::has(const std::string& name) const {
  return std::find(header.begin(), header.end(), name) != header.end();
}

double CsvTable::number(std::size_t r, std::size_t c) const {
  const std::string& text = rows.at(r).at(c);
  const auto v = ann::parseFinite(text);
  if (!v) throw UserError("column '" + header[c] + "': '" + text + "' is not a finite number", file, lines[r]);
  return *v;
}

CsvTable parseCsv(const std::string& text, const std::string& file) {
  CsvTable t;
  t.file = file;
  for (annevo::CsvRecord& record : annevo::parseCsvRecords(text, file)) {
    if (t.header.empty()) {
      t.header = std::move(record.fields);
    } else if (record.fields.size() != t.header.size()) {
      throw UserError("a row of " + std::to_string(record.fields.size()) + " fields; expected " +
                          std::to_string(t.header.size()) + " as in the header",
                      file, record.line);
    } else {
      t.rows.push_back(std::move(record.fields));
      t.lines.push_back(record.line);
    }
  }
  if (t.header.empty()) throw UserError("empty file; expected a CSV header line", file);
  return t;
}

// --- run folders ----------------------------------------------------------------

namespace {

constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);

std::vector<Evaluation> readEvaluations(const std::string& path) {
  const CsvTable t = parseCsv(readFile(path, "the evaluation log (CSV)"), path);
  const std::size_t robot = t.column("robot"), evaluation = t.column("evaluation"), generation = t.column("generation"),
                    phase = t.column("phase"), fitness = t.column("fitness");
  const std::size_t time = t.has("time") ? t.column("time") : kNoColumn;  // older logs have none
  std::vector<Evaluation> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Evaluation e;
    e.robot = t.rows[r][robot];
    e.phase = t.rows[r][phase];
    e.evaluation = static_cast<long long>(t.number(r, evaluation));
    e.generation = static_cast<long long>(t.number(r, generation));
    e.fitness = t.number(r, fitness);
    if (time != kNoColumn) e.time = t.number(r, time);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<Generation> readGenerations(const std::string& path) {
  const CsvTable t = parseCsv(readFile(path, "the generation log (CSV)"), path);
  const std::size_t robot = t.column("robot"), generation = t.column("generation"),
                    evaluations = t.column("evaluations"), best = t.column("best"), mean = t.column("mean"),
                    median = t.column("median"), bestSoFar = t.column("bestSoFar");
  const std::size_t time = t.has("time") ? t.column("time") : kNoColumn;  // older logs have none
  std::vector<Generation> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Generation g;
    g.robot = t.rows[r][robot];
    g.generation = static_cast<long long>(t.number(r, generation));
    g.evaluations = static_cast<long long>(t.number(r, evaluations));
    g.best = t.number(r, best);
    g.mean = t.number(r, mean);
    g.median = t.number(r, median);
    g.bestSoFar = t.number(r, bestSoFar);
    if (time != kNoColumn) g.time = t.number(r, time);
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<fs::path> sortedSubfolders(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_directory(ec)) out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

bool isRunFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (fs::exists(fs::path(dir) / "scene.jsonl", ec) || fs::exists(fs::path(dir) / "manifest.json", ec)) return true;
  for (const fs::path& sub : sortedSubfolders(dir))
    if (fs::exists(sub / "evaluations.csv", ec)) return true;
  return false;
}

RunFolder readRunFolder(const std::string& dir) {
  RunFolder run;
  run.path = dir;
  run.name = fs::path(dir).lexically_normal().filename().string();
  if (run.name.empty() || run.name == ".")
    run.name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::error_code ec;
  for (const fs::path& sub : sortedSubfolders(dir)) {
    if (!fs::exists(sub / "evaluations.csv", ec)) continue;
    ControllerLog c;
    c.name = sub.filename().string();
    c.evaluations = readEvaluations((sub / "evaluations.csv").string());
    if (fs::exists(sub / "generations.csv", ec)) c.generations = readGenerations((sub / "generations.csv").string());
    if (fs::exists(sub / "best.dot", ec)) {
      c.bestFile = (sub / "best.dot").string();
      c.best = ann::NNInput::readFromFile(c.bestFile, &c.bestNames);
    }
    run.controllers.push_back(std::move(c));
  }
  const fs::path scene = fs::path(dir) / "scene.jsonl";
  if (fs::exists(scene, ec)) run.scene = parseScene(readFile(scene.string(), "the scene file"), scene.string());
  const fs::path manifest = fs::path(dir) / "manifest.json";
  if (fs::exists(manifest, ec)) {
    run.manifest = parseJson(readFile(manifest.string(), "the run's manifest"), manifest.string());
    if (!run.manifest->is_object()) throw UserError("expected a JSON object (the run's manifest)", manifest.string());
  }
  if (run.controllers.empty() && !run.scene)
    throw UserError("no controller folder with an evaluations.csv and no scene.jsonl: not a swarmsim run folder", dir);
  return run;
}

// --- scene.jsonl ------------------------------------------------------------------

Scene parseScene(const std::string& text, const std::string& file) {
  Scene scene;
  scene.file = file;
  std::map<int, std::size_t> alive;  // id -> index in bodies
  std::size_t start = 0;
  int line = 0;
  auto fail = [&](const std::string& what) -> void { throw UserError(what, file, line); };
  auto number = [&](const json& j, const char* what) {
    if (!j.is_number()) fail(std::string("expected a number for ") + what);
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(std::string("expected a finite number for ") + what);
    return v;
  };
  auto triple = [&](const json& j, const char* what, double out[3]) {
    if (!j.is_array() || j.size() != 3) fail(std::string("expected \"") + what + "\": [a, b, c]");
    for (int k = 0; k < 3; ++k) out[k] = number(j[static_cast<std::size_t>(k)], what);
  };
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (item.find_first_not_of(" \t\r") == std::string::npos) continue;
    const json j = parseJson(item, file, line - 1);
    if (!j.is_object()) fail("expected a JSON object on every line");
    if (line == 1) {
      if (textAt(j, "format") != "annevo-scene" || !j.contains("version") || j["version"] != 1)
        fail("expected the header {\"format\":\"annevo-scene\",\"version\":1,...} (swarmsim --scene-every)");
      scene.scenario = textAt(j, "scenario");
      scene.timeStep = number(j.value("time_step", json()), "time_step");
      if (!j.contains("every") || !j["every"].is_number_unsigned() || j["every"] == 0) fail("expected \"every\" >= 1");
      scene.every = j["every"].get<std::uint64_t>();
      if (j.contains("seed") && j["seed"].is_number_unsigned()) scene.seed = j["seed"].get<std::uint64_t>();
      if (!j.contains("floor") || !j["floor"].is_object()) fail("expected \"floor\": {\"width\":..,\"length\":..}");
      scene.floorWidth = number(j["floor"].value("width", json()), "floor.width");
      scene.floorLength = number(j["floor"].value("length", json()), "floor.length");
      continue;
    }
    const std::size_t frame = scene.times.size();
    const double t = number(j.value("t", json()), "t");
    if (!scene.times.empty() && t < scene.times.back())
      fail("frame time " + annevo::numberText(t) + " s comes before the previous frame's (" +
           annevo::numberText(scene.times.back()) + " s)");
    scene.times.push_back(t);
    if (j.contains("remove")) {
      if (!j["remove"].is_array()) fail("expected \"remove\": [ids]");
      for (const json& id : j["remove"]) {
        if (!id.is_number_integer() || !alive.count(id.get<int>())) fail("\"remove\" names a body that is not there");
        scene.bodies[alive[id.get<int>()]].died = frame;
        alive.erase(id.get<int>());
      }
    }
    if (j.contains("add")) {
      if (!j["add"].is_array()) fail("expected \"add\": [bodies]");
      for (const json& b : j["add"]) {
        if (!b.is_object() || !b.contains("id") || !b["id"].is_number_integer()) fail("expected a body with an \"id\"");
        SceneBody body;
        body.id = b["id"].get<int>();
        if (alive.count(body.id)) fail("body " + std::to_string(body.id) + " added twice");
        body.kind = textAt(b, "kind");
        body.shape = textAt(b, "shape");
        if (body.kind != "world" && body.kind != "object" && body.kind != "robot")
          fail("body kind '" + body.kind + "' (expected world, object or robot)");
        if (body.shape != "box" && body.shape != "cylinder" && body.shape != "sphere")
          fail("body shape '" + body.shape + "' (expected box, cylinder or sphere)");
        triple(b.value("size", json()), "size", body.size);
        triple(b.value("color", json()), "color", body.color);
        body.z = number(b.value("z", json()), "z");
        double pose[3];
        triple(b.value("pose", json()), "pose", pose);
        body.track.push_back({frame, pose[0], pose[1], pose[2]});
        body.name = textAt(b, "name");
        body.type = textAt(b, "type");
        body.born = frame;
        alive[body.id] = scene.bodies.size();
        scene.bodies.push_back(std::move(body));
      }
    }
    if (j.contains("move")) {
      if (!j["move"].is_array()) fail("expected \"move\": [[id, x, y, yaw], ...]");
      for (const json& m : j["move"]) {
        if (!m.is_array() || m.size() != 4 || !m[0].is_number_integer() || !alive.count(m[0].get<int>()))
          fail("expected [id, x, y, yaw] of a body that is there in \"move\"");
        scene.bodies[alive[m[0].get<int>()]].track.push_back(
            {frame, number(m[1], "x"), number(m[2], "y"), number(m[3], "yaw")});
      }
    }
  }
  if (line == 0) throw UserError("empty file; expected the scene of swarmsim --scene-every", file);
  if (scene.times.empty()) throw UserError("no frame after the header", file);
  return scene;
}

// --- benchmark and experiment JSON ------------------------------------------------------

BenchmarkFile readBenchmarkFile(const std::string& path) {
  const std::string text = readFile(path, "a benchmark or experiment JSON file");
  const json doc = parseJson(text, path);
  BenchmarkFile out;
  out.file = path;
  auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw UserError((where.empty() ? "" : where + ": ") + what, path);
  };
  if (!doc.is_object()) fail("", "expected a JSON object (the --json output of annevo benchmark or experiment)");
  auto readRuns = [&](const json& runs, const std::string& where, BenchmarkRow& row) {
    if (!runs.is_array()) fail(where, "expected \"runs\": an array of runs");
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json& r = runs[k];
      const std::string at = where + ".runs[" + std::to_string(k) + "]";
      if (!r.is_object() || !r.contains("solved") || !r["solved"].is_boolean() || !r.contains("evaluations") ||
          !r["evaluations"].is_number_unsigned())
        fail(at, "expected {\"seed\", \"solved\": true|false, \"evaluations\": N, ...}");
      BenchmarkRun run;
      if (r.contains("seed") && r["seed"].is_number_unsigned()) run.seed = r["seed"].get<std::uint64_t>();
      run.solved = r["solved"].get<bool>();
      run.evaluations = r["evaluations"].get<std::uint64_t>();
      if (r.contains("best_fitness") && r["best_fitness"].is_number())
        run.bestFitness = r["best_fitness"].get<double>();
      row.runs.push_back(run);
    }
  };
  auto maxEvaluations = [&](const json& setting, const std::string& where) {
    if (!setting.contains("max_evaluations") || !setting["max_evaluations"].is_number_unsigned())
      fail(where, "expected \"max_evaluations\" (a non-negative integer)");
    return setting["max_evaluations"].get<std::uint64_t>();
  };
  if (doc.contains("rows")) {
    out.experiment = true;
    out.title = textAt(doc, "title");
    out.source = textAt(doc, "source");
    out.complete = !doc.contains("complete") || doc["complete"] != false;
    if (!doc["rows"].is_array()) fail("rows", "expected an array of rows");
    for (std::size_t i = 0; i < doc["rows"].size(); ++i) {
      const json& jr = doc["rows"][i];
      const std::string where = "rows[" + std::to_string(i) + "]";
      if (!jr.is_object() || !jr.contains("setting") || !jr["setting"].is_object())
        fail(where, "expected an object with \"setting\" and \"runs\"");
      BenchmarkRow row;
      row.setting = jr["setting"];
      row.maxEvaluations = maxEvaluations(row.setting, where + ".setting");
      readRuns(jr.value("runs", json()), where, row);
      std::string label;
      if (jr.contains("columns") && jr["columns"].is_object())
        for (const auto& [key, value] : jr["columns"].items())
          label +=
              (label.empty() ? "" : ", ") + key + "=" + (value.is_string() ? value.get<std::string>() : value.dump());
      row.label = label.empty() ? "row " + std::to_string(i + 1) : label;
      if (jr.contains("reference") && jr["reference"].is_object()) {
        const json& ref = jr["reference"];
        auto get = [&](const char* k) -> std::optional<double> {
          if (!ref.contains(k) || !ref[k].is_number()) return std::nullopt;
          return ref[k].get<double>();
        };
        row.reference = {get("min"), get("max"), get("mean"), get("median"), get("solved")};
      }
      out.rows.push_back(std::move(row));
    }
    if (out.rows.empty()) fail("rows", "no finished row yet (nothing to report)");
    return out;
  }
  if (!doc.contains("task") || !doc.contains("algorithm") || !doc.contains("runs"))
    fail("", "expected the --json output of annevo benchmark (task, algorithm, runs) or of annevo experiment (rows)");
  BenchmarkRow row;
  row.setting = doc;
  row.setting.erase("runs");
  row.setting.erase("summary");
  row.maxEvaluations = maxEvaluations(doc, "");
  readRuns(doc["runs"], "", row);
  row.label = textAt(doc, "task") + " / " + textAt(doc, "algorithm");
  out.title = "annevo benchmark: " + row.label;
  out.rows.push_back(std::move(row));
  return out;
}

}  // namespace report
