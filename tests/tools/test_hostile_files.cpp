// annevo against hostile files and flags (docs/files.md, docs/experiments.md):
// FIFOs, device nodes (mknod), folders and symlinks as inputs and outputs, a
// full tmpfs, empty names, numbers beyond a double, duplicate keys and
// terminal escapes in experiment files. Every case ends at once with exit
// code 2 and a message naming the file; no device node is replaced.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../files_test_util.h"

namespace fs = std::filesystem;
using annevo::test::Folder;
using annevo::test::namesIn;
using annevo::test::Tmpfs;

namespace {

using Result = annevo::test::CommandResult;

Result runAnnevo(const std::string& args) {
  return annevo::test::runCommand(std::string(ANNEVO_BINARY_DIR) + "/src/tools/annevo" + " " + args);
}

bool isCharDevice(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// A small, quick experiment: 2 runs of random search on the single pole.
const char* kQuick = R"({
  "title": "quick",
  "task": "spv", "algorithm": "random-search", "runs": 2, "seed": 1, "max_evaluations": 20000,
  "columns": ["WeightRange"],
  "rows": [{"params": {"WeightRange": "3"}}]
}
)";

const std::string kBenchmark = "benchmark --task spv --algorithm random-search --runs 2 --max-evaluations 20000 ";

}  // namespace

TEST(HostileFiles, FifosDevicesAndFoldersAsExperimentFilesAreRefusedAtOnce) {
  Folder dir;
  ASSERT_EQ(::mkfifo(dir.file("exp.json").c_str(), 0644), 0);
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.file("exp.json")),
                    dir.file("exp.json") +
                        ": is a FIFO (named pipe), not a regular file; expected a JSON experiment "
                        "file");
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.path()), dir.path() + ": is a directory, not a regular file");
  EXPECT_EXIT2_WITH(runAnnevo("experiment /dev/zero"), "/dev/zero: is a character device, not a regular file");
  EXPECT_EXIT2_WITH(runAnnevo("experiment ''"), "empty name");
  std::ofstream(dir.file("quick.json")) << kQuick;
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.file("quick.json") + " --reuse " + dir.file("exp.json")),
                    "exp.json: is a FIFO (named pipe), not a regular file; expected the --json output of annevo");
  if (::mknod(dir.file("zero.json").c_str(), S_IFCHR | 0644, makedev(1, 5)) != 0)
    GTEST_SKIP() << "mknod not permitted: " << std::strerror(errno);
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.file("zero.json")), "zero.json: is a character device");
}

TEST(HostileFiles, DeviceNodesAndFifosAsOutputsAreRefusedAndKept) {
  Folder dir;
  std::ofstream(dir.file("quick.json")) << kQuick;
  const std::string full = dir.file("full");
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod not permitted: " << std::strerror(errno);
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0644), 0);
  const std::string exp = "experiment " + dir.file("quick.json");
  EXPECT_EXIT2_WITH(runAnnevo(exp + " --json " + full), full + ": --json: is a character device");
  EXPECT_EXIT2_WITH(runAnnevo(exp + " --markdown " + full), "--markdown: is a character device");
  EXPECT_EXIT2_WITH(runAnnevo(exp + " --json " + dir.file("pipe")), "--json: is a FIFO");
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--json " + full), "--json: is a character device");
  EXPECT_EXIT2_WITH(runAnnevo("report " + dir.file("quick.json") + " -o " + full), "-o: is a character device");
  // A symbolic link to a device is refused like the device.
  ASSERT_EQ(::symlink("full", dir.file("link.json").c_str()), 0);
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--json " + dir.file("link.json")),
                    "is a link to " + full + ", which is a character device");
  EXPECT_TRUE(isCharDevice(full)) << "the device node was replaced";
  EXPECT_TRUE(fs::is_fifo(dir.file("pipe")));
  EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"full", "link.json", "pipe", "quick.json"}));
}

TEST(HostileFiles, EmptyNamesAndMissingFoldersAreRefusedBeforeAnyRun) {
  Folder dir;
  std::ofstream(dir.file("quick.json")) << kQuick;
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--json ''"), "--json: empty name");
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.file("quick.json") + " --json ''"), "--json: empty name");
  EXPECT_EXIT2_WITH(runAnnevo("experiment " + dir.file("quick.json") + " --markdown ''"), "--markdown: empty name");
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--save-winners ''"), "--save-winners: empty name");
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--save-winners " + dir.file("a/b/winners")),
                    "--save-winners: the folder " + dir.file("a/b") + " does not exist");
  EXPECT_EXIT2_WITH(runAnnevo(kBenchmark + "--json " + dir.file("a/b/out.json")),
                    "--json: the folder " + dir.file("a/b") + " does not exist");
  EXPECT_FALSE(fs::exists(dir.file("a")));
  // The named folder itself is created.
  const Result ok = runAnnevo(kBenchmark + "--save-winners " + dir.file("winners"));
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(fs::is_directory(dir.file("winners")));
}

TEST(HostileFiles, AJsonOnAFullDiskSaysWhyAndKeepsTheOldFile) {
  Tmpfs disk("size=8k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  std::ofstream(disk.file("out.json")) << "old";
  // 300 runs' records are far more than 8 KiB.
  const Result r = runAnnevo("benchmark --task spv --algorithm random-search --runs 300 --max-evaluations 2 --json " +
                             disk.file("out.json"));
  EXPECT_EXIT2_WITH(r, disk.file("out.json") + ": --json: cannot write: No space left on device");
  // The run manifest beside it (written before the runs; the full disk keeps
  // its "running") does not say "finished".
  EXPECT_EQ(namesIn(disk.path()), (std::vector<std::string>{"out.json", "out.manifest.json"}));
  std::ifstream manifest(disk.file("out.manifest.json"));
  const std::string manifestText((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
  EXPECT_EQ(manifestText.find("\"ended\": \"finished\""), std::string::npos) << manifestText;
  std::ifstream in(disk.file("out.json"));
  std::string old;
  in >> old;
  EXPECT_EQ(old, "old");
}

TEST(HostileFiles, ASymlinkAsJsonOutputReplacesItsTarget) {
  Folder dir;
  std::ofstream(dir.file("target.json")) << "old";
  ASSERT_EQ(::symlink("target.json", dir.file("out.json").c_str()), 0);
  const Result r = runAnnevo(kBenchmark + "--json " + dir.file("out.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir.file("out.json")));
  std::ifstream in(dir.file("target.json"));
  std::string first;
  in >> first;
  EXPECT_EQ(first, "{");
}

TEST(HostileFiles, ExperimentFilesNameDuplicateKeysHugeNumbersAndEscapes) {
  Folder dir;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
  };
  std::string f = write("dup.json",
                        "{\n \"task\": \"spv\",\n \"algorithm\": \"random-search\",\n \"runs\": 2,\n"
                        " \"runs\": 3,\n \"rows\": [{}]\n}\n");
  EXPECT_EXIT2_WITH(runAnnevo("experiment --check " + f), f + ":5: key \"runs\" given twice (lines 4 and 5)");
  f = write("dup_param.json",
            "{\"task\": \"spv\", \"algorithm\": \"random-search\",\n \"rows\": [{\"params\":\n"
            " {\"WeightRange\": \"1\",\n  \"WeightRange\": \"2\"}}]}\n");
  EXPECT_EXIT2_WITH(runAnnevo("experiment --check " + f), f + ":4: key \"rows[0].params.WeightRange\" given twice");
  f = write("huge.json",
            "{\"task\": \"spv\", \"algorithm\": \"random-search\",\n \"runs\": 2,\n"
            " \"max_evaluations\": 1e400,\n \"rows\": [{}]}\n");
  const Result huge = runAnnevo("experiment --check " + f);
  EXPECT_EXIT2_WITH(huge, f + ":3: number 1e400 is outside the range of a double");
  EXPECT_EQ(huge.output.find("internal error"), std::string::npos) << huge.output;
  f = write("tiny.json",
            "{\"task\": \"spv\", \"algorithm\": \"random-search\",\n"
            " \"output_scale\": 1e-400,\n \"rows\": [{}]}\n");
  EXPECT_EXIT2_WITH(runAnnevo("experiment --check " + f), f + ":2:");
  // An ANSI escape in a title is refused; in a name it is shown as \x1b, never sent to the terminal.
  f = write("ansi.json",
            "{\"title\": \"\\u001b[2J\\u001b[31mred\",\n \"task\": \"spv\", \"algorithm\": "
            "\"random-search\", \"rows\": [{}]}\n");
  const Result ansi = runAnnevo("experiment --check " + f);
  EXPECT_EXIT2_WITH(ansi, f + ":1: title: control character 27 in the text; expected printable text");
  EXPECT_EQ(ansi.output.find('\x1b'), std::string::npos);
  f = write("ansi_key.json",
            "{\"task\": \"spv\", \"algorithm\": \"random-search\",\n"
            " \"params\": {\"\\u001b[31mRed\": \"1\"}, \"rows\": [{}]}\n");
  const Result key = runAnnevo("experiment --check " + f);
  EXPECT_EQ(key.code, 2) << key.output;
  EXPECT_EQ(key.output.find('\x1b'), std::string::npos) << "an escape reached the terminal";
  EXPECT_NE(key.output.find("\\x1b[31mRed"), std::string::npos) << key.output;
  // A file name with an escape, in a message.
  const Result name = runAnnevo("experiment \"$(printf '" + dir.path() + "/\\033[31m.json')\"");
  EXPECT_EXIT2_WITH(name, "/\\x1b[31m.json: cannot open: No such file or directory");
  EXPECT_EQ(name.output.find('\x1b'), std::string::npos);
}

TEST(HostileFiles, NetworksAreReadOnlyFromRegularFilesAndWrittenOnlyOverThem) {
  Folder dir;
  const std::string net = std::string(ANNEVO_SOURCE_DIR) + "/examples/nets/xor.dot";
  ASSERT_EQ(::mkfifo(dir.file("net.dot").c_str(), 0644), 0);
  EXPECT_EXIT2_WITH(runAnnevo("net info " + dir.file("net.dot")),
                    dir.file("net.dot") +
                        ": is a FIFO (named pipe), not a regular file; expected a Graphviz .dot "
                        "network");
  EXPECT_EXIT2_WITH(runAnnevo("net info " + dir.path()), "is a directory, not a regular file");
  EXPECT_EXIT2_WITH(runAnnevo("net info /dev/zero"), "/dev/zero: is a character device");
  EXPECT_EXIT2_WITH(runAnnevo("net prune " + net + " -o " + dir.file("net.dot")), "-o: is a FIFO");
  EXPECT_EXIT2_WITH(runAnnevo("net prune " + net + " -o " + dir.file("no/pruned.dot")), "does not exist");
  EXPECT_EXIT2_WITH(runAnnevo("net prune " + net + " -o ''"), "empty name");
  const std::string full = dir.file("full.png");
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod not permitted: " << std::strerror(errno);
  EXPECT_EXIT2_WITH(runAnnevo("net render " + net + " -o " + full), full + ": -o: is a character device");
  EXPECT_EXIT2_WITH(runAnnevo("net prune " + net + " -o " + full), "-o: is a character device");
  EXPECT_TRUE(isCharDevice(full));
  EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"full.png", "net.dot"}));
}

TEST(HostileFiles, NumericFlagsHaveFiniteRanges) {
  Folder dir;
  std::ofstream(dir.file("quick.json")) << kQuick;
  const std::pair<std::string, std::string> cases[] = {
      {kBenchmark + "--seed 18446744073709551616", "--seed = \"18446744073709551616\": too large"},
      {kBenchmark + "--seed 1e3", "--seed = \"1e3\""},
      {"benchmark --task spv --algorithm random-search --max-evaluations nan", "--max-evaluations = \"nan\""},
      {"benchmark --task spv --algorithm random-search --max-evaluations 1e300", "--max-evaluations = \"1e300\""},
      {kBenchmark + "--threads nan", "--threads = \"nan\""},
      {kBenchmark + "--threads -1", "--threads = \"-1\""},
      {kBenchmark + "--net-steps 1000", "--net-steps = \"1000\""},
      {kBenchmark + "--initial-angle inf", "--initial-angle = \"inf\""},
      {"experiment " + dir.file("quick.json") + " --runs 3000000000", "--runs = \"3000000000\": expected an integer"},
      {"experiment " + dir.file("quick.json") + " --runs nan", "--runs = \"nan\""},
      {"experiment " + dir.file("quick.json") + " --threads 1e9", "--threads = \"1e9\""},
      {"report " + dir.file("quick.json") + " -o " + dir.file("r.html") + " --pole-actions 0", "--pole-actions"},
      {"report " + dir.file("quick.json") + " -o " + dir.file("r.html") + " --pole-actions nan", "--pole-actions"},
  };
  for (const auto& [args, needle] : cases) EXPECT_EXIT2_WITH(runAnnevo(args), needle);
  EXPECT_FALSE(fs::exists(dir.file("r.html")));
}
