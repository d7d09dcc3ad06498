// annevo::run::Manifest — OUTPUT/manifest.json, what a run folder says about
// itself (docs/swarmsim.md, "The run manifest"): the program and its command
// line, every file the run read (scenario, plugins, networks) with its
// SHA-256, the seed, the annevo version and git commit of the build, start and
// end time (UTC, ISO 8601) and how the run ended.
//
// A run writes it when it starts (ended = "running") and again when it ends,
// each time whole (temporary file, then rename), so a killed run leaves a
// manifest that says it never ended.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace annevo::run {

struct ManifestFile {
  std::string role;    // "scenario", "plugin", "network", ...
  std::string path;    // absolute, normalised
  std::string sha256;  // 64 hex digits
};

class Manifest {
 public:
  // Records the command line and the start time.
  Manifest(std::string program, int argc, const char* const* argv);

  void setSeed(std::uint64_t seed) {
    seed_ = seed;
    hasSeed_ = true;
  }
  // Several seeds (e.g. one per row of an experiment), written as "seeds".
  void setSeeds(std::vector<std::uint64_t> seeds) { seeds_ = std::move(seeds); }
  // Adds a file the run read, hashing it now (UserError when unreadable); a
  // file already listed is not added again.
  void addFile(const std::string& role, const std::string& path);
  // The same with a hash computed by the caller (of the bytes it checked).
  void addFile(const std::string& role, const std::string& path, const std::string& sha256);
  const std::vector<ManifestFile>& files() const { return files_; }

  // Writes `path` whole: ended is "running", "finished", "stopped"
  // (a stopping rule ended it), "interrupted" (a signal) or "failed"; the end
  // time is written unless ended is "running". UserError naming the file
  // when it cannot be written or is not a regular file.
  void write(const std::string& path, const std::string& ended);

  // The machine the run ran on: hostname, system ("Linux 6.1.0"),
  // architecture, cpus (hardware threads) and the process id, so a
  // manifest that still says "running" can be told from a killed run.
  static nlohmann::ordered_json machine();
  // Checkpoints (docs/checkpoints.md): the interval in simulated seconds
  // (part of the run's definition; 0 = none), the checkpoints written so far
  // and the latest one, and every resume (its tick and time, and what
  // --force overrode).
  void setCheckpointEvery(double seconds) { checkpointEvery_ = seconds; }
  void noteCheckpoint(std::uint64_t tick, double time);
  void noteResume(std::uint64_t tick, double time, std::vector<std::string> overridden);
  // A run continued from a checkpoint keeps the start time, checkpoints and
  // resumes of its manifest `file` (UserError naming it when unreadable).
  void continueFrom(const std::string& file);

  static std::string version();    // annevo's version (CMake project version)
  static std::string gitCommit();  // commit of the source tree at configure time
  static std::string utcNow();     // e.g. 2026-12-21T22:00:00Z

 private:
  std::string program_;
  std::vector<std::string> arguments_;
  std::string start_;
  std::uint64_t seed_ = 0;
  bool hasSeed_ = false;
  std::vector<std::uint64_t> seeds_;
  std::vector<ManifestFile> files_;
  double checkpointEvery_ = -1;  // < 0: not written
  std::uint64_t checkpoints_ = 0, lastTick_ = 0;
  double lastTime_ = 0;
  std::string lastAt_;
  struct Resume {
    std::string at;
    std::uint64_t tick = 0;
    double time = 0;
    std::vector<std::string> overridden;
  };
  std::vector<Resume> resumes_;
};

// What a run folder's manifest says about the command that made it (for
// swarmsim --resume): the program, its arguments (argv), the working folder.
struct RecordedCommand {
  std::string program;
  std::vector<std::string> command;
  std::string workingDirectory;
};
// UserError naming `file` when it is missing or not such a manifest.
RecordedCommand readRecordedCommand(const std::string& file);

}  // namespace annevo::run
