// report — what `annevo report` reads (docs/report.md): a swarmsim run
// folder, a folder of several runs, or the JSON of `annevo benchmark` /
// `annevo experiment`. Files only: nothing here links the simulator.
//
// A run folder holds one folder per controller (evaluations.csv,
// generations.csv, best.dot), and optionally scene.jsonl (swarmsim
// --scene-every) and manifest.json. Every file is checked as it is read: a
// broken one is an annevo::UserError naming the file, the line and what was
// expected.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ann/nn_io.h"
#include "ann/rtnn.h"

namespace report {

// --- CSV (RFC 4180: quoted fields, "" inside quotes, CRLF or LF) ------------

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // line of each row in the file, for messages

  // Index of column `name`; UserError naming the file when it is missing.
  std::size_t column(const std::string& name) const;
  bool has(const std::string& name) const;
  // Row r's value of column c as a finite number; UserError with the line.
  double number(std::size_t r, std::size_t c) const;
};

// Parses `text` (`file` names it in messages): a header line, then rows with
// as many fields as the header. A trailing newline is optional.
CsvTable parseCsv(const std::string& text, const std::string& file);

// --- a swarmsim run -----------------------------------------------------------

struct Evaluation {
  std::string robot, phase;
  long long evaluation = 0, generation = 0;
  double fitness = 0.0;
  std::optional<double> time;  // simulated s at the end (older logs have none)
};

struct Generation {
  std::string robot;
  long long generation = 0, evaluations = 0;
  double best = 0.0, mean = 0.0, median = 0.0, bestSoFar = 0.0;
  std::optional<double> time;
};

struct ControllerLog {
  std::string name;  // the controller's folder
  std::vector<Evaluation> evaluations;
  std::vector<Generation> generations;
  std::optional<ann::RTNN> best;  // best.dot
  ann::NeuronNames bestNames;
  std::string bestFile;
};

// One body of the replay and where it is at each frame it moved.
struct SceneBody {
  int id = 0;
  std::string kind;   // "world", "object", "robot"
  std::string shape;  // "box", "cylinder", "sphere"
  double size[3] = {0, 0, 0};
  double color[3] = {0, 0, 0};
  double z = 0.0;
  std::string name, type;           // robots
  std::size_t born = 0;             // first frame
  std::optional<std::size_t> died;  // first frame without it
  struct Pose {
    std::size_t frame;
    double x, y, yaw;
  };
  std::vector<Pose> track;  // frame order; the pose holds until the next entry
};

struct Scene {
  std::string file, scenario;
  double timeStep = 0.01, floorWidth = 1.0, floorLength = 1.0;
  std::uint64_t every = 1, seed = 0;
  std::vector<double> times;  // s, one per frame
  std::vector<SceneBody> bodies;
};

// Reads scene.jsonl (docs/report.md); UserError with the line for anything
// it does not expect.
Scene parseScene(const std::string& text, const std::string& file);

struct RunFolder {
  std::string path, name;
  std::vector<ControllerLog> controllers;  // by folder name
  std::optional<Scene> scene;
  std::optional<nlohmann::json> manifest;
};

// Whether `dir` looks like a run folder (a controller folder with an
// evaluations.csv, a scene.jsonl or a manifest.json).
bool isRunFolder(const std::string& dir);
RunFolder readRunFolder(const std::string& dir);

// --- benchmarks and experiments ---------------------------------------------------

struct BenchmarkRun {
  std::uint64_t seed = 0;
  bool solved = false;
  std::uint64_t evaluations = 0;
  double bestFitness = 0.0;
};

struct ReferenceFigures {  // the thesis's numbers for a row, where given
  std::optional<double> min, max, mean, median, solved;
};

struct BenchmarkRow {
  std::string label;  // the row's column values ("PopulationSize=10"), or the task and algorithm
  nlohmann::json setting;
  std::uint64_t maxEvaluations = 0;
  std::vector<BenchmarkRun> runs;
  ReferenceFigures reference;
};

struct BenchmarkFile {
  std::string file, title, source;
  bool experiment = false;  // rows from `annevo experiment`, else one `annevo benchmark`
  bool complete = true;
  std::vector<BenchmarkRow> rows;
};

// The --json output of `annevo benchmark` or `annevo experiment`.
BenchmarkFile readBenchmarkFile(const std::string& path);

// The whole of a file; UserError naming it when it cannot be read.
std::string readFile(const std::string& path, const std::string& what);

}  // namespace report
