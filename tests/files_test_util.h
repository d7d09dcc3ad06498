// Test helpers for hostile files: a scratch folder, and a small tmpfs the
// test mounts (as root) to fill up.
#pragma once

#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace annevo::test {

// A fresh folder under the temporary directory, removed with its content.
class Folder {
 public:
  Folder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "annevo-files-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    path_ = pattern;
  }
  ~Folder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  Folder(const Folder&) = delete;
  Folder& operator=(const Folder&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A tmpfs of `options` ("size=64k") mounted on a fresh folder; mounted() is
// false (and why() says why) where mounting is not permitted.
class Tmpfs {
 public:
  explicit Tmpfs(const std::string& options) {
    if (::mount("tmpfs", folder_.path().c_str(), "tmpfs", MS_NOSUID, options.c_str()) == 0)
      mounted_ = true;
    else
      why_ = std::string("cannot mount a tmpfs here: ") + std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(folder_.path().c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::string& path() const { return folder_.path(); }
  std::string file(const std::string& name) const { return folder_.file(name); }

 private:
  Folder folder_;
  bool mounted_ = false;
  std::string why_;
};

// A command's exit code and its stdout and stderr together.
struct CommandResult {
  int code = -1;
  std::string output;
};

// Runs `command` (a shell command line) under `timeout 60`: a hang shows as
// exit code 124 instead of stopping the suite.
inline CommandResult runCommand(const std::string& command) {
  const std::string cmd = "timeout 60 " + command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CommandResult r;
  char buf[4096];
  for (std::size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = p ? pclose(p) : -1;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef SWARMSIM_EXE
// The built swarmsim with `args` (a shell command line), under runCommand.
inline CommandResult swarmsim(const std::string& args) { return runCommand(std::string(SWARMSIM_EXE) + " " + args); }
#endif

// A file's bytes ("" when it cannot be read).
inline std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The names in folder `dir`, sorted (to see that no temporary file is left).
inline std::vector<std::string> namesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace annevo::test

// EXPECT that a CommandResult is exit code 2 with `part` in its output.
#define EXPECT_EXIT2_WITH(result, part)                                                                    \
  do {                                                                                                     \
    const ::annevo::test::CommandResult& r_ = (result);                                                    \
    EXPECT_EQ(r_.code, 2) << r_.output;                                                                    \
    EXPECT_NE(r_.output.find(part), std::string::npos) << "expected '" << (part) << "' in\n" << r_.output; \
  } while (0)
