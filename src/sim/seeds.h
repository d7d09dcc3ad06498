// swarmsim SCENARIO.xml --seeds 1-30 --output DIR [--workers N]: every seed
// into DIR/seed-K/, a full run folder each (docs/swarmsim.md, "Many seeds").
//
// Each seed is its own process: this swarmsim again, with this command line
// but --seed K --output DIR/seed-K --quiet instead of --seeds, --workers and
// --output (ODE keeps process-wide state, so runs do not share a process).
// The same seed therefore writes the same files whichever way it ran. On one
// machine up to N seeds run at once; in an MPI job (distributed::Cluster)
// every rank runs one seed at a time, rank 0 handing out the next seed to
// whichever rank is free (distributed::dispatch). Rank 0 prints one line per
// seed and a summary; the exit code is 0 when every seed's run succeeded,
// else the first failed seed's (in seed order).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sim {

// "1-30", "7", "1,4,10-12": the seeds in the order written (UserError on
// anything else, a seed twice, or more than 100,000 seeds).
std::vector<std::uint64_t> parseSeeds(const std::string& text);

// The command line of seed `seed`'s run (see above).
std::vector<std::string> seedCommand(int argc, const char* const* argv, std::uint64_t seed, const std::string& dir);

// annevo::createOutputFolder for the folder of a new run: an existing folder
// must also be empty unless `force`; UserError naming the folder, one of its
// entries and --force otherwise.
void createRunFolder(const std::string& path, const std::string& what, bool force);

// `dir` must be new or empty unless `force` (--force, which the seeds' own
// command lines keep).
int runSeeds(int argc, const char* const* argv, const std::string& seeds, const std::string& dir, unsigned workers,
             bool force);

}  // namespace sim
