// swarmsim against hostile files and flags (docs/files.md): FIFOs and device
// nodes as the scenario, device nodes, symlinks and a full tmpfs as --trace,
// missing output folders, empty names, nan and huge numbers. Every case ends
// quickly with exit code 2 and a message naming the file; no device node is
// replaced, no temporary file is left.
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

using annevo::test::swarmsim;

const std::string kArena = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/epuck_arena.xml";

using annevo::test::contentOf;

}  // namespace

TEST(HostileFiles, AFifoOrADeviceAsTheScenarioIsRefusedAtOnce) {
  Folder dir;
  ASSERT_EQ(::mkfifo(dir.file("scenario.xml").c_str(), 0644), 0);
  EXPECT_EXIT2_WITH(swarmsim(dir.file("scenario.xml") + " --quiet"),
                    dir.file("scenario.xml") +
                        ": is a FIFO (named pipe), not a regular file; expected an XML "
                        "scenario file");
  if (::mknod(dir.file("zero.xml").c_str(), S_IFCHR | 0644, makedev(1, 5)) != 0)
    GTEST_SKIP() << "mknod not permitted: " << std::strerror(errno);
  EXPECT_EXIT2_WITH(swarmsim(dir.file("zero.xml") + " --quiet"), "zero.xml: is a character device");
  EXPECT_EXIT2_WITH(swarmsim("/dev/zero --quiet"), "/dev/zero: is a character device");
  EXPECT_EXIT2_WITH(swarmsim("'' --quiet"), "empty name");
}

TEST(HostileFiles, ADeviceNodeAsTraceIsRefusedBeforeTheRunAndKept) {
  Folder dir;
  const std::string full = dir.file("full");  // a copy of /dev/full
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod not permitted: " << std::strerror(errno);
  ASSERT_EQ(::mkfifo(dir.file("pipe.csv").c_str(), 0644), 0);
  const std::string run = kArena + " --steps 5 --quiet --output " + dir.file("run");
  EXPECT_EXIT2_WITH(swarmsim(run + " --trace " + full), full + ": --trace: is a character device");
  EXPECT_EXIT2_WITH(swarmsim(run + " --trace " + dir.file("pipe.csv")), "--trace: is a FIFO");
  EXPECT_EXIT2_WITH(swarmsim(run + " --screenshot " + full), "--screenshot: is a character device");
  struct stat st {};
  ASSERT_EQ(::lstat(full.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
  EXPECT_TRUE(fs::is_fifo(dir.file("pipe.csv")));
  for (const std::string& name : namesIn(dir.path())) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
}

TEST(HostileFiles, ATraceThroughASymlinkReplacesTheTargetAndKeepsTheLink) {
  Folder dir;
  std::ofstream(dir.file("target.csv")) << "old\n";
  ASSERT_EQ(::symlink("target.csv", dir.file("trace.csv").c_str()), 0);
  const Result r =
      swarmsim(kArena + " --steps 3 --quiet --output " + dir.file("run") + " --trace " + dir.file("trace.csv"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(dir.file("trace.csv")));
  EXPECT_EQ(contentOf(dir.file("target.csv")).rfind("time,robot,x,y,z,yaw\n", 0), 0u);
}

TEST(HostileFiles, ATraceOnAFullDiskSaysWhyAndLeavesNoTemporary) {
  Tmpfs disk("size=16k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  Folder run;
  // 3 robots x 2000 ticks of about 50 bytes: far more than 16 KiB.
  const Result r =
      swarmsim(kArena + " --steps 2000 --quiet --output " + run.file("out") + " --trace " + disk.file("trace.csv"));
  EXPECT_EXIT2_WITH(r, disk.file("trace.csv") + ": --trace: cannot write: No space left on device");
  EXPECT_TRUE(namesIn(disk.path()).empty()) << namesIn(disk.path()).front();
}

TEST(HostileFiles, OutputFoldersAreCreatedOnlyWhereNamed) {
  Folder dir;
  EXPECT_EXIT2_WITH(swarmsim(kArena + " --steps 2 --quiet --output " + dir.file("a/b/run")),
                    "--output: the folder " + dir.file("a/b") + " does not exist");
  EXPECT_FALSE(fs::exists(dir.file("a")));
  EXPECT_EXIT2_WITH(
      swarmsim(kArena + " --steps 2 --quiet --output " + dir.file("run") + " --trace " + dir.file("missing/trace.csv")),
      "--trace: the folder " + dir.file("missing") + " does not exist");
  EXPECT_FALSE(fs::exists(dir.file("missing")));
  const Result ok = swarmsim(kArena + " --steps 2 --quiet --output " + dir.file("run2"));
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(fs::is_directory(dir.file("run2")));
  EXPECT_EXIT2_WITH(swarmsim(kArena + " --steps 2 --quiet --output ''"), "--output: empty name");
  EXPECT_EXIT2_WITH(swarmsim(kArena + " --steps 2 --quiet --trace ''"), "--trace: empty name");
}

TEST(HostileFiles, EveryNumericFlagHasAFiniteRange) {
  Folder dir;
  const std::string run = kArena + " --quiet --output " + dir.file("run") + " ";
  const std::pair<std::string, std::string> cases[] = {
      {"--seconds nan", "--seconds = \"nan\": expected"},
      {"--seconds inf", "--seconds = \"inf\": expected"},
      {"--seconds 1e300", "--seconds = \"1e300\": expected"},
      // Within the range of --seconds, but more ticks than --steps allows.
      {"--steps 1e3", "--steps = \"1e3\": expected an integer"},
      {"--steps 100000000001", "--steps = \"100000000001\": expected"},
      {"--seed 18446744073709551616", "--seed = \"18446744073709551616\": too large"},
      {"--seed 99999999999999999999999", "too large"},
      {"--scene-every 0", "--scene-every = \"0\": expected"},
      {"--ros-timeout nan", "--ros-timeout = \"nan\": expected"},
      {"--screenshot-every nan " + dir.path(), "--screenshot-every K DIR: K = \"nan\": expected an integer"},
      {"--screenshot-every 0 " + dir.path(), "K = \"0\": expected an integer in [1, "},
  };
  for (const auto& [flags, needle] : cases) EXPECT_EXIT2_WITH(swarmsim(run + flags), needle);
  // Within the range of --seconds, but more ticks than --steps allows.
  std::ofstream(dir.file("fine.xml")) << "<Scenario><World timeStep=\"0.0001\"/></Scenario>\n";
  EXPECT_EXIT2_WITH(swarmsim(dir.file("fine.xml") + " --quiet --seconds 1e9 --output " + dir.file("run")),
                    "--seconds 1000000000 at a time step of 1e-04 s is more than 100000000000 ticks");
  // The largest seed is accepted as it is.
  const Result max = swarmsim(run + "--steps 1 --seed 18446744073709551615");
  EXPECT_EQ(max.code, 0) << max.output;
}

// nan / inf wheel speeds of the scripted controller: refused with file and line.
TEST(HostileFiles, NanOrInfiniteWheelSpeedsAreRefusedWithTheLine) {
  Folder dir;
  for (const char* bad : {"0:nan,1", "0:1,inf", "0:1,1; nan:2,2", "0:1e400,1"}) {
    const std::string file = dir.file("speeds.xml");
    std::ofstream(file) << "<Scenario>\n<Robot name=\"r0\"/>\n"
                        << "<Controller name=\"c\" type=\"Scripted\" robotToControl=\"r0\">\n"
                        << "<Param name=\"sequence\" value=\"" << bad << "\"/>\n</Controller>\n</Scenario>\n";
    EXPECT_EXIT2_WITH(swarmsim(file + " --steps 1 --quiet --output " + dir.file("run")), file + ":4:");
    EXPECT_EXIT2_WITH(swarmsim(file + " --steps 1 --quiet --output " + dir.file("run")),
                      "parameter sequence = \"" + std::string(bad) + "\"");
  }
  for (const char* bad : {"nan", "inf", "-inf", "1e400"}) {
    const std::string file = dir.file("right.xml");
    std::ofstream(file) << "<Scenario>\n<Robot name=\"r0\"/>\n"
                        << "<Controller name=\"c\" type=\"Scripted\" robotToControl=\"r0\">\n"
                        << "<Param name=\"right\" value=\"" << bad << "\"/>\n</Controller>\n</Scenario>\n";
    EXPECT_EXIT2_WITH(swarmsim(file + " --steps 1 --quiet --output " + dir.file("run")),
                      file + ":4: controller 'c': parameter right = \"" + std::string(bad) + "\": ");
  }
}
