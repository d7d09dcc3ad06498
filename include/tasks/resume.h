// tasks: continuing an interrupted `annevo experiment` (--resume,
// docs/experiments.md). While an experiment with --json runs, its result
// file is rewritten after every finished run with "complete": false and a
// "resume" object: every row's setting, the commit of the build, and every
// run finished so far (its result and CPU seconds). A run depends only on its
// setting and seed, so `annevo experiment FILE --resume OUT.json` copies
// those runs, does the others, and writes the bytes an uninterrupted run
// writes (apart from the "timing" objects, which are CPU times). The
// complete file has no "resume" object.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tasks/experiment.h"
#include "tasks/runner.h"

namespace tasks {

// Per row, the finished runs by run index.
using FinishedRuns = std::vector<std::vector<std::optional<RunResult>>>;

// The "resume" object of a partial result file.
nlohmann::json resumeJson(const std::vector<Benchmark>& rows, const FinishedRuns& finished);

// The finished runs of the partial result file `file` of `experiment`
// (prepared as `rows`). UserError naming the file when it cannot be read, is
// complete, was written for another experiment (title, columns or a row's
// setting differ) or by another build, or a run's record is malformed.
FinishedRuns readResume(const std::string& file, const Experiment& experiment, const std::vector<Benchmark>& rows);

}  // namespace tasks
