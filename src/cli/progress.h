// annevo::cli::Progress — the progress output of both programs (annevo
// benchmark/experiment, swarmsim), by --progress auto|always|never:
//  - on a terminal (stderr, whatever stdout is) one line, rewritten at most
//    5 times a second and erased at the end; auto and always;
//  - elsewhere (a log file, a pipe) a whole line at most every 5 s, with
//    always only; auto and never print nothing there.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <string>

namespace annevo::cli {

enum class ProgressMode { Auto, Always, Never };

// Adds --progress MODE to `app`, stored in `mode`.
CLI::Option* addProgressFlag(CLI::App& app, ProgressMode& mode);

// "45s", "3m05s", "2h10m": a duration as a progress line shows it.
std::string durationText(double seconds);

class Progress {
 public:
  Progress(ProgressMode mode, std::string prefix);
  ~Progress() { clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool enabled() const { return enabled_; }
  // Whether show() would print now (to skip building the text).
  bool due() const;
  // Shows `text` (without prefix and newline) if due() or `force`.
  void show(const std::string& text, bool force = false);
  // Erases the terminal line (before other output, and at the end).
  void clear();

 private:
  std::string prefix_;
  bool enabled_ = false, terminal_ = false, shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace annevo::cli
