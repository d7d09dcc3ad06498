// The run manifest (manifest.h).
#include "manifest.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <thread>
#include <nlohmann/json.hpp>

#include "annevo/error.h"
#include "annevo/files.h"
#include "file_hash.h"

namespace annevo::run {

namespace fs = std::filesystem;

namespace {

std::string absolutePath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

}  // namespace

Manifest::Manifest(std::string program, int argc, const char* const* argv)
    : program_(std::move(program)), start_(utcNow()) {
  for (int i = 0; i < argc; ++i) arguments_.emplace_back(argv[i]);
}

void Manifest::addFile(const std::string& role, const std::string& path) {
  const std::string p = absolutePath(path);
  for (const auto& f : files_)
    if (f.path == p) return;
  files_.push_back({role, p, sha256File(p)});
}

void Manifest::addFile(const std::string& role, const std::string& path, const std::string& sha256) {
  const std::string p = absolutePath(path);
  for (const auto& f : files_)
    if (f.path == p) return;
  files_.push_back({role, p, sha256});
}

void Manifest::write(const std::string& path, const std::string& ended) {
  nlohmann::ordered_json j;
  j["program"] = program_;
  j["command"] = arguments_;
  char cwd[4096];
  j["workingDirectory"] = ::getcwd(cwd, sizeof cwd) ? std::string(cwd) : std::string();
  j["machine"] = machine();
  j["annevoVersion"] = version();
  j["gitCommit"] = gitCommit();
  if (hasSeed_) j["seed"] = seed_;
  if (!seeds_.empty()) j["seeds"] = seeds_;
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const auto& f : files_) files.push_back({{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}});
  j["files"] = files;
  if (checkpointEvery_ >= 0) {
    j["checkpointEvery"] = checkpointEvery_;
    j["checkpoints"] = checkpoints_;
    if (checkpoints_ > 0) j["lastCheckpoint"] = {{"tick", lastTick_}, {"time", lastTime_}, {"at", lastAt_}};
  }
  if (!resumes_.empty()) {
    nlohmann::ordered_json resumes = nlohmann::ordered_json::array();
    for (const auto& r : resumes_)
      resumes.push_back({{"at", r.at}, {"tick", r.tick}, {"time", r.time}, {"forcedOver", r.overridden}});
    j["resumes"] = resumes;
  }
  j["start"] = start_;
  if (ended != "running") j["end"] = utcNow();
  j["ended"] = ended;
  // Paths and arguments may hold any bytes; invalid UTF-8 becomes U+FFFD.
  // The one atomic writer (docs/files.md): a temporary file beside it, then a
  // rename, only over a regular file or nothing; no temporary left on failure.
  annevo::writeFileAtomically(path, j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n",
                              "the run manifest");
}

nlohmann::ordered_json Manifest::machine() {
  nlohmann::ordered_json m;
  char host[256] = {};
  m["hostname"] = ::gethostname(host, sizeof host - 1) == 0 ? std::string(host) : std::string();
  utsname u{};
  if (::uname(&u) == 0) {
    m["system"] = std::string(u.sysname) + " " + u.release;
    m["architecture"] = u.machine;
  }
  m["cpus"] = std::thread::hardware_concurrency();
  m["pid"] = static_cast<long long>(::getpid());
  return m;
}

void Manifest::noteCheckpoint(std::uint64_t tick, double time) {
  ++checkpoints_;
  lastTick_ = tick;
  lastTime_ = time;
  lastAt_ = utcNow();
}

void Manifest::noteResume(std::uint64_t tick, double time, std::vector<std::string> overridden) {
  resumes_.push_back({utcNow(), tick, time, std::move(overridden)});
}

namespace {

nlohmann::json readManifestJson(const std::string& file) {
  const std::string text = annevo::readFile(file, "a run manifest (manifest.json)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw annevo::UserError(std::string("is not JSON (") + e.what() + "); expected the manifest a run wrote", file);
  }
  if (!j.is_object() || !j.contains("program") || !j["program"].is_string() || !j.contains("command") ||
      !j["command"].is_array())
    throw annevo::UserError("has no \"program\" and \"command\"; expected the manifest a run wrote", file);
  return j;
}

}  // namespace

void Manifest::continueFrom(const std::string& file) {
  const nlohmann::json j = readManifestJson(file);
  try {
    if (j.contains("start")) start_ = j["start"].get<std::string>();
    if (j.contains("checkpoints")) checkpoints_ = j["checkpoints"].get<std::uint64_t>();
    if (j.contains("lastCheckpoint")) {
      const auto& c = j["lastCheckpoint"];
      lastTick_ = c.at("tick").get<std::uint64_t>();
      lastTime_ = c.at("time").get<double>();
      lastAt_ = c.at("at").get<std::string>();
    }
    if (j.contains("resumes"))
      for (const auto& r : j["resumes"])
        resumes_.push_back({r.at("at").get<std::string>(), r.at("tick").get<std::uint64_t>(),
                            r.at("time").get<double>(), r.at("forcedOver").get<std::vector<std::string>>()});
  } catch (const nlohmann::json::exception& e) {
    throw annevo::UserError(std::string("has a malformed entry (") + e.what() + "); expected the manifest a run wrote",
                            file);
  }
}

RecordedCommand readRecordedCommand(const std::string& file) {
  const nlohmann::json j = readManifestJson(file);
  RecordedCommand c;
  c.program = j["program"].get<std::string>();
  for (const auto& a : j["command"]) {
    if (!a.is_string()) throw annevo::UserError("has a \"command\" entry that is no string", file);
    c.command.push_back(a.get<std::string>());
  }
  if (j.contains("workingDirectory") && j["workingDirectory"].is_string())
    c.workingDirectory = j["workingDirectory"].get<std::string>();
  return c;
}

std::string Manifest::version() { return ANNEVO_VERSION; }
std::string Manifest::gitCommit() { return ANNEVO_GIT_COMMIT; }

std::string Manifest::utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace annevo::run
