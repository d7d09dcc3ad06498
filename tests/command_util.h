// What the tests that run a built program share (tests/tools, tests/mpi): a
// shell command's exit code and output, a file's bytes, a fresh directory.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace test_util {

struct Result {
  int exitCode = -1;
  std::string output;  // stdout and stderr
};

// Runs `command` with /bin/sh, stderr into the output.
inline Result runShell(const std::string& command) {
  Result r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef ANNEVO_BINARY_DIR
// The built annevo with `args` (a shell command line).
inline Result runAnnevo(const std::string& args) {
  return runShell(std::string(ANNEVO_BINARY_DIR) + "/src/tools/annevo " + args);
}
#endif

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty directory `prefix` + `name` in the test's temporary folder.
inline std::filesystem::path scratchDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / (prefix + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace test_util
