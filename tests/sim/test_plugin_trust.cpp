// The plugin trust model (docs/plugin.md, "Trust"): a scenario runs only code
// the user chose. Real files and real swarmsim processes: a library placed
// beside a scenario, a library whose constructor writes a marker file, FIFOs,
// devices and folders as plugin paths, --allow-plugin, --plugin-path,
// ANNEVO_PLUGIN_PATH, and the run manifest that records what was loaded.
#include <dlfcn.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../shell_quote.h"
#include "annevo/error.h"
#include "plugin_loader.h"

namespace fs = std::filesystem;
using test_util::shellQuote;

namespace {

struct Result {
  int exitCode = -1;
  std::string output;
};

// Runs swarmsim with `args` (already quoted) under `env` (VAR=value ...),
// stdout and stderr together, bounded by timeout(1) so no case can hang.
Result swarmsim(const std::string& args, const std::string& env = "") {
  const std::string cmd = "env " + env + " timeout 120 " + shellQuote(SWARMSIM_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("annevo_trust_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// sha256sum(1) of a file: an independent check of the manifest's hashes.
std::string sha256sum(const fs::path& file) {
  FILE* p = popen(("sha256sum " + shellQuote(file.string())).c_str(), "r");
  char buf[128] = {0};
  const bool ok = p && std::fgets(buf, sizeof buf, p);
  if (p) pclose(p);
  return ok ? std::string(buf).substr(0, 64) : "";
}

// A one-robot scenario with a plugin element and a scripted controller.
std::string scenarioWith(const std::string& plugin) {
  return "<Scenario>\n<World timeStep=\"0.01\" duration=\"0.1\"/>\n<Map width=\"1\" length=\"1\"/>\n"
         "<Robot name=\"r0\"/>\n" +
         plugin +
         "\n<Controller name=\"c\" type=\"Scripted\" robotToControl=\"r0\"/>\n"
         "</Scenario>\n";
}

fs::path writeScenario(const fs::path& dir, const std::string& plugin) {
  const fs::path file = dir / "scenario.xml";
  std::ofstream(file) << scenarioWith(plugin);
  return file;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(PluginTrust, TheMarkerLibraryRunsItsConstructorWhenLoaded) {
  // The control for the tests below: loading this library does run code.
  const fs::path dir = freshDir("control");
  const fs::path marker = dir / "marker";
  setenv("ANNEVO_TEST_MARKER", marker.c_str(), 1);
  void* h = dlopen(SIM_TEST_MARKER, RTLD_NOW | RTLD_LOCAL);
  unsetenv("ANNEVO_TEST_MARKER");
  ASSERT_NE(h, nullptr) << dlerror();
  EXPECT_TRUE(fs::exists(marker));
}

TEST(PluginTrust, ALibraryWithoutTheEntryPointIsRefusedBeforeAnyOfItsCodeRuns) {
  const fs::path dir = freshDir("marker");
  const fs::path marker = dir / "marker";
  const fs::path lib = dir / "libmarker.so";
  fs::copy_file(SIM_TEST_MARKER, lib);
  const fs::path scenario = writeScenario(dir, "<Plugin name=\"libmarker.so\" path=\"" + dir.string() + "\"/>");
  const Result r = swarmsim(shellQuote(scenario.string()) + " --allow-plugin " + shellQuote(lib.string()) +
                                " --output " + shellQuote((dir / "out").string()),
                            "ANNEVO_TEST_MARKER=" + shellQuote(marker.string()));
  EXPECT_EQ(r.exitCode, 2) << r.output;
  EXPECT_TRUE(has(r.output, "scenario.xml:5:")) << r.output;
  EXPECT_TRUE(has(r.output, "does not export CreatePluginEntryPoint")) << r.output;
  EXPECT_FALSE(fs::exists(marker)) << "the library's constructor ran: it was dlopen()ed before the check";
}

TEST(PluginTrust, ALibraryBesideTheScenarioIsNotLoadedByItsBareName) {
  // A downloaded scenario folder with its own "libann.so" (the marker
  // library): the bare name finds the build's libann.so, never this one.
  const fs::path dir = freshDir("beside");
  const fs::path marker = dir / "marker";
  fs::copy_file(SIM_TEST_MARKER, dir / "libann.so");
  const fs::path scenario = writeScenario(dir, "<Plugin name=\"libann.so\"/>");
  const fs::path out = dir / "out";
  const Result r = swarmsim(shellQuote(scenario.string()) + " --output " + shellQuote(out.string()),
                            "ANNEVO_TEST_MARKER=" + shellQuote(marker.string()));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_FALSE(fs::exists(marker)) << "the library beside the scenario was loaded";
  const std::string ann = fs::canonical(ANN_PLUGIN).string();
  EXPECT_TRUE(has(r.output, "plugin " + ann + " sha256 " + sha256sum(ann))) << r.output;
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  bool listed = false;
  for (const auto& f : m["files"])
    if (f["role"] == "plugin") {
      EXPECT_EQ(f["path"], ann);
      EXPECT_EQ(f["sha256"], sha256sum(ann));
      listed = true;
    }
  EXPECT_TRUE(listed) << m.dump(2);

  // Without a trusted libann.so the bare name is not found at all.
  fs::copy_file(SIM_TEST_MARKER, dir / "libbeside.so");
  const fs::path other = writeScenario(dir, "<Plugin name=\"libbeside.so\"/>");
  const Result r2 = swarmsim(shellQuote(other.string()) + " --output " + shellQuote(out.string()),
                             "ANNEVO_TEST_MARKER=" + shellQuote(marker.string()));
  EXPECT_EQ(r2.exitCode, 2) << r2.output;
  EXPECT_TRUE(has(r2.output, "not found in the trusted plugin folders")) << r2.output;
  EXPECT_FALSE(fs::exists(marker));
}

TEST(PluginTrust, APathOutsideTheTrustedFoldersNeedsAllowPlugin) {
  const fs::path dir = freshDir("outside");
  const fs::path sub = dir / "scenarios";
  fs::create_directories(sub);
  fs::copy_file(SIM_TEST_PLUGIN, dir / "libdrive.so");
  // Every run that loads the plugin writes into the same folder.
  const std::string out = " --force --output " + shellQuote((dir / "out").string());
  for (const std::string& path : {(dir / "libdrive.so").string(), std::string("../libdrive.so")}) {
    SCOPED_TRACE(path);
    const fs::path scenario = writeScenario(sub, "<Plugin name=\"" + path + "\"/>");
    const Result refused = swarmsim(shellQuote(scenario.string()) + out);
    EXPECT_EQ(refused.exitCode, 2) << refused.output;
    EXPECT_TRUE(has(refused.output, "scenario.xml:5:")) << refused.output;
    EXPECT_TRUE(has(refused.output, "is outside the trusted plugin folders")) << refused.output;
    EXPECT_TRUE(has(refused.output, "--allow-plugin " + (dir / "libdrive.so").string())) << refused.output;
    const Result allowed =
        swarmsim(shellQuote(scenario.string()) + " --allow-plugin " + shellQuote((dir / "libdrive.so").string()) + out);
    EXPECT_EQ(allowed.exitCode, 0) << allowed.output;
  }
  // A folder named by --plugin-path or ANNEVO_PLUGIN_PATH is trusted for bare names.
  const fs::path bare = writeScenario(sub, "<Plugin name=\"libdrive.so\"/>");
  EXPECT_EQ(swarmsim(shellQuote(bare.string()) + out).exitCode, 2);
  EXPECT_EQ(swarmsim(shellQuote(bare.string()) + " --plugin-path " + shellQuote(dir.string()) + out).exitCode, 0);
  EXPECT_EQ(swarmsim(shellQuote(bare.string()) + out, "ANNEVO_PLUGIN_PATH=" + shellQuote(dir.string())).exitCode, 0);
  const Result noFolder = swarmsim(shellQuote(bare.string()) + " --plugin-path /nonexistent/plugins" + out);
  EXPECT_EQ(noFolder.exitCode, 2);
  EXPECT_TRUE(has(noFolder.output, "--plugin-path: no such folder")) << noFolder.output;
}

TEST(PluginTrust, AFifoADeviceOrAFolderAsPluginIsNamedAsSuch) {
  const fs::path dir = freshDir("special");
  ASSERT_EQ(mkfifo((dir / "libfifo.so").c_str(), 0600), 0);
  fs::create_directories(dir / "libdir.so");
  const std::string out = " --output " + shellQuote((dir / "out").string());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir / "libfifo.so").string(), "is a FIFO (named pipe)"},
      {"/dev/zero", "is a character device"},
      {(dir / "libdir.so").string(), "is a directory"}};
  for (const auto& [path, what] : cases) {
    SCOPED_TRACE(path);
    const fs::path scenario = writeScenario(dir, "<Plugin name=\"" + path + "\"/>");
    for (const std::string& allow : {std::string(), " --plugin-path " + shellQuote(fs::path(path).parent_path())}) {
      const auto start = std::chrono::steady_clock::now();
      const Result r = swarmsim(shellQuote(scenario.string()) + allow + out);
      EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60)) << "it blocked";
      EXPECT_EQ(r.exitCode, 2) << r.output;
      EXPECT_TRUE(has(r.output, what)) << r.output;
      EXPECT_TRUE(has(r.output, "expected a regular ELF shared library")) << r.output;
      EXPECT_FALSE(has(r.output, "not found")) << r.output;
    }
  }
  // The same through the loader itself (a path that bypassed the resolver).
  try {
    sim::detail::checkPluginFile((dir / "libfifo.so").string(), "s.xml", 3);
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_TRUE(has(e.what(), "s.xml:3:") && has(e.what(), "is a FIFO")) << e.what();
  }
}

TEST(PluginTrust, TheFileIsCheckedAsAnElfSharedObjectBeforeLoading) {
  const fs::path dir = freshDir("elf");
  std::ofstream(dir / "libtext.so") << "#!/bin/sh\necho not a library\n";
  auto problem = [](const std::string& path) {
    try {
      sim::detail::checkPluginFile(path, "s.xml", 4);
    } catch (const annevo::UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(has(problem((dir / "libtext.so").string()), "is not an ELF file"));
  EXPECT_TRUE(has(problem(SWARMSIM_EXE), "does not export CreatePluginEntryPoint")) << problem(SWARMSIM_EXE);
  EXPECT_TRUE(has(problem(SIM_TEST_NOENTRY), "does not export CreatePluginEntryPoint"));
  EXPECT_EQ(sim::detail::checkPluginFile(SIM_TEST_PLUGIN, "s.xml", 4), sha256sum(SIM_TEST_PLUGIN));
}

TEST(PluginTrust, TheManifestRecordsTheRunAndHowItEnded) {
  const fs::path dir = freshDir("manifest");
  const fs::path out = dir / "out";
  const std::string scenario = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/watch_saved_network.xml";
  const Result r =
      swarmsim(shellQuote(scenario) + " --steps 20 --seed 77 --quiet --output " + shellQuote(out.string()));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  EXPECT_EQ(m["program"], "swarmsim");
  EXPECT_EQ(m["command"].back(), out.string());
  EXPECT_EQ(m["seed"], 77);
  EXPECT_EQ(m["ended"], "finished");
  EXPECT_TRUE(m.contains("start") && m.contains("end"));
  EXPECT_FALSE(m["annevoVersion"].get<std::string>().empty());
  EXPECT_EQ(m["gitCommit"].get<std::string>().size() >= 40, true) << m["gitCommit"];
  std::map<std::string, std::string> byRole;
  for (const auto& f : m["files"]) {
    EXPECT_EQ(f["sha256"], sha256sum(f["path"].get<std::string>())) << f.dump();
    byRole[f["role"]] = f["path"];
  }
  EXPECT_EQ(byRole["scenario"], fs::canonical(scenario).string());
  EXPECT_EQ(byRole["network"],
            fs::canonical(std::string(ANNEVO_SOURCE_DIR) + "/scenarios/nets/wall_follower.dot").string());
  EXPECT_EQ(byRole["plugin"], fs::canonical(ANN_PLUGIN).string());
}

TEST(PluginTrust, AnInterruptedRunSaysSoInItsManifest) {
  const fs::path dir = freshDir("interrupt");
  const fs::path out = dir / "out";
  const std::string scenario = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/epuck_arena.xml";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(SWARMSIM_EXE, SWARMSIM_EXE, scenario.c_str(), "--seconds", "100000", "--output", out.c_str(), nullptr);
    _exit(127);
  }
  // Wait for the manifest of the running run, then interrupt it.
  for (int i = 0; i < 600 && !fs::exists(out / "manifest.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(out / "manifest.json"));
  EXPECT_EQ(nlohmann::json::parse(read(out / "manifest.json"))["ended"], "running");
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  const nlohmann::json m = nlohmann::json::parse(read(out / "manifest.json"));
  EXPECT_EQ(m["ended"], "interrupted");
  EXPECT_TRUE(m.contains("end"));
}
