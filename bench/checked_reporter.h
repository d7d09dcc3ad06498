// bench::CheckedReporter — the console reporter of every bench program, which
// also remembers whether a benchmark reported an error (SkipWithError: a
// controller that no longer balances, a baseline that diverged). main()
// returns exitCode(), so a broken benchmark fails the bench smoke tests of
// tests/CMakeLists.txt instead of printing a figure nobody reads.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <vector>

namespace bench {

class CheckedReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
      if (r.error_occurred) {
        ++errors_;
        std::fprintf(stderr, "benchmark %s failed: %s\n", r.benchmark_name().c_str(), r.error_message.c_str());
      }
  }
  int exitCode() const { return errors_ == 0 ? 0 : 1; }

 private:
  int errors_ = 0;
};

}  // namespace bench
