// libFuzzer target for the experiment-file reader (tasks::readExperiment and
// tasks::prepareRows, docs/experiments.md): any bytes must either read or
// raise annevo::UserError — no crash, leak, hang, undefined behaviour or other
// exception. Reading only: nothing is evolved. The reader takes a path, so
// every input is written to a file in /dev/shm (memory) first.
// Built with -DANNEVO_FUZZ=ON (docs/fuzzing.md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "annevo/error.h"
#include "tasks/experiment.h"

namespace {

std::string inputPath() {
  const char* shm = "/dev/shm";
  std::error_code ec;
  const std::string dir =
      std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path().string();
  return dir + "/annevo-fuzz-experiment-" + std::to_string(::getpid()) + ".json";
}

const std::string& path() {
  static const std::string p = [] {
    std::string name = inputPath();
    std::atexit([] { std::remove(inputPath().c_str()); });
    return name;
  }();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path().c_str(), "wb");
  if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
  try {
    const tasks::Experiment experiment = tasks::readExperiment(path());
    const std::vector<tasks::Benchmark> rows = tasks::prepareRows(experiment);
    for (const tasks::Benchmark& row : rows)
      for (const std::string& column : experiment.columns) (void)tasks::columnValue(row, column);
  } catch (const annevo::UserError& e) {
    // The expected outcome for a broken file.
    if (e.message().empty()) __builtin_trap();
  }
  return 0;
}
