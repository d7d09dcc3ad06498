// swarmsim --seeds (seeds.h).
#include "seeds.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "annevo/error.h"
#include "annevo/files.h"
#include "distributed/dispatch.h"

extern char** environ;

namespace sim {

namespace {

constexpr std::size_t kMaxSeeds = 100000;

std::uint64_t seedNumber(const std::string& text, const std::string& all) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 19)
    throw annevo::UserError("--seeds \"" + all + "\": \"" + text +
                            "\" is not a seed; expected seeds and ranges such as 1-30 or 1,4,10-12");
  return std::stoull(text);
}

// The environment without the MPI launcher's variables: a seed's run is a
// process of its own, not a rank.
std::vector<std::string> childEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string var = *e;
    if (var.rfind("OMPI_", 0) == 0 || var.rfind("PMIX_", 0) == 0 || var.rfind("PMI_", 0) == 0) continue;
    env.push_back(var);
  }
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Starts seed `seed`'s run; returns its pid.
pid_t startSeed(int argc, const char* const* argv, std::uint64_t seed, const std::string& dir) {
  std::vector<std::string> args = seedCommand(argc, argv, seed, dir), env = childEnvironment();
  std::vector<char*> a = pointers(args), e = pointers(env);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, a.data(), e.data());
  if (rc != 0)
    throw std::runtime_error("cannot start the run of seed " + std::to_string(seed) + ": " + std::strerror(rc));
  return pid;
}

// The exit code a process status stands for (128 + signal when killed).
int exitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

int waitFor(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  return exitCode(status);
}

std::string folderOf(const std::string& dir, std::uint64_t seed) {
  return (std::filesystem::path(dir) / ("seed-" + std::to_string(seed))).string();
}

}  // namespace

std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = part.find('-');
    const std::uint64_t lo = seedNumber(part.substr(0, dash), text);
    const std::uint64_t hi = dash == std::string::npos ? lo : seedNumber(part.substr(dash + 1), text);
    if (hi < lo) throw annevo::UserError("--seeds \"" + text + "\": range " + part + " ends before it starts");
    if (hi - lo >= kMaxSeeds || seeds.size() + (hi - lo) >= kMaxSeeds)
      throw annevo::UserError("--seeds \"" + text + "\": more than " + std::to_string(kMaxSeeds) + " seeds");
    for (std::uint64_t s = lo;; ++s) {
      if (!seen.insert(s).second)
        throw annevo::UserError("--seeds \"" + text + "\": seed " + std::to_string(s) + " given twice");
      seeds.push_back(s);
      if (s == hi) break;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return seeds;
}

std::vector<std::string> seedCommand(int argc, const char* const* argv, std::uint64_t seed, const std::string& dir) {
  static const std::set<std::string> dropWithValue = {"--seeds", "--workers", "--output"};
  std::vector<std::string> out{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (dropWithValue.count(arg)) {
      ++i;  // and its value
      continue;
    }
    const std::size_t eq = arg.find('=');
    if (arg == "--quiet" || (eq != std::string::npos && dropWithValue.count(arg.substr(0, eq)))) continue;
    out.push_back(arg);
  }
  for (const std::string& a : {std::string("--seed"), std::to_string(seed), std::string("--output"),
                               folderOf(dir, seed), std::string("--quiet")})
    out.push_back(a);
  return out;
}

void createRunFolder(const std::string& path, const std::string& what, bool force) {
  annevo::createOutputFolder(path, what);
  if (force) return;
  std::error_code ec;
  std::size_t entries = 0;
  std::string first;
  for (auto it = std::filesystem::directory_iterator(path, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (entries++ == 0 || name < first) first = name;
  }
  if (ec) throw annevo::UserError(what + ": cannot list the folder: " + ec.message(), path);
  if (entries > 0)
    throw annevo::UserError(what + ": the folder is not empty (" + std::to_string(entries) +
                                (entries == 1 ? " entry" : " entries") + ", e.g. " + first +
                                ": an earlier run?); expected a new or empty folder, or --force to write into it "
                                "(files of the same names are replaced, the others stay)",
                            path);
}

int runSeeds(int argc, const char* const* argv, const std::string& seedsText, const std::string& dir, unsigned workers,
             bool force) {
  const std::vector<std::uint64_t> seeds = parseSeeds(seedsText);
  distributed::Cluster& cluster = distributed::Cluster::current();
  if (cluster.distributed() && workers > 1)
    throw annevo::UserError("--workers " + std::to_string(workers) +
                            ": in an MPI job every rank runs one seed at a time; expected no --workers (or 1)");
  // Its parent must exist (docs/files.md); with --force the seeds get it too.
  if (cluster.root()) createRunFolder(dir, "--output", force);
  auto runOne = [&](const std::string& seedText) {
    const std::uint64_t seed = std::stoull(seedText);
    return std::to_string(waitFor(startSeed(argc, argv, seed, dir)));
  };
  if (!cluster.root()) {  // an MPI worker rank
    distributed::serve(cluster, runOne);
    return 0;
  }

  std::vector<int> codes(seeds.size(), -1);
  auto finished = [&](std::size_t k, int code) {
    codes[k] = code;
    if (code == 0)
      std::printf("swarmsim: seed %llu finished: %s\n", static_cast<unsigned long long>(seeds[k]),
                  folderOf(dir, seeds[k]).c_str());
    else
      std::printf("swarmsim: seed %llu failed (exit code %d): %s\n", static_cast<unsigned long long>(seeds[k]), code,
                  folderOf(dir, seeds[k]).c_str());
    std::fflush(stdout);
  };
  if (cluster.distributed()) {
    struct Stop {
      distributed::Cluster& c;
      ~Stop() { distributed::stopWorkers(c); }
    } stop{cluster};
    distributed::dispatch(
        cluster, seeds.size(), [&](std::size_t k) { return std::to_string(seeds[k]); }, runOne,
        [&](std::size_t k, const std::string& answer) { finished(k, std::stoi(answer)); });
  } else {
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    while (next < seeds.size() || !running.empty()) {
      while (next < seeds.size() && running.size() < workers) {
        running[startSeed(argc, argv, seeds[next], dir)] = next;
        ++next;
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      finished(it->second, exitCode(status));
      running.erase(it);
    }
  }

  std::size_t failed = 0;
  int first = 0;
  std::string failedSeeds;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (codes[k] == 0) continue;
    if (failed++ == 0) first = codes[k];
    failedSeeds += (failedSeeds.empty() ? "" : ", ") + std::to_string(seeds[k]);
  }
  if (failed == 0) {
    std::printf("swarmsim: %zu seed%s into %s\n", seeds.size(), seeds.size() == 1 ? "" : "s", dir.c_str());
    return 0;
  }
  std::fprintf(stderr,
               "swarmsim: %zu of %zu seeds failed (%s): see their messages above and, where the run started, "
               "%s/seed-K/manifest.json\n",
               failed, seeds.size(), failedSeeds.c_str(), dir.c_str());
  return first;
}

}  // namespace sim
