// The file reader and the atomic writer (include/annevo/files.h) against
// real FIFOs, device nodes (mknod), sockets, folders, symbolic links and a
// full file system (a small tmpfs mounted by the test).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "../files_test_util.h"
#include "annevo/error.h"
#include "annevo/files.h"

namespace fs = std::filesystem;
using annevo::test::Folder;
using annevo::test::namesIn;
using annevo::test::Tmpfs;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writePlain(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A hang (a FIFO opened for reading) ends the test binary instead of the suite.
struct HangGuard {
  HangGuard() { ::alarm(30); }
  ~HangGuard() { ::alarm(0); }
};

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

// --- reading ---------------------------------------------------------------------------

TEST(ReadFile, ReadsARegularFileAndFollowsSymlinks) {
  Folder dir;
  writePlain(dir.file("a.txt"), "hello\n");
  ASSERT_EQ(::symlink("a.txt", dir.file("link").c_str()), 0);
  EXPECT_EQ(annevo::readFile(dir.file("a.txt"), "a text file"), "hello\n");
  EXPECT_EQ(annevo::readFile(dir.file("link"), "a text file"), "hello\n");
  EXPECT_NO_THROW(annevo::checkRegularFile(dir.file("link"), "a text file"));
}

TEST(ReadFile, AFifoIsRefusedWithoutBlocking) {
  Folder dir;
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0644), 0) << std::strerror(errno);
  ASSERT_EQ(::symlink("pipe", dir.file("link").c_str()), 0);
  HangGuard guard;
  const std::string e = errorOf([&] { annevo::readFile(dir.file("pipe"), "an XML scenario file"); });
  EXPECT_HAS(e, dir.file("pipe") + ": is a FIFO (named pipe), not a regular file; expected an XML scenario file");
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("link"), "x"); }), "is a FIFO");
  EXPECT_HAS(errorOf([&] { annevo::checkRegularFile(dir.file("pipe"), "a plugin library"); }),
             "is a FIFO (named pipe), not a regular file; expected a plugin library");
}

TEST(ReadFile, DeviceNodesAreRefusedBeforeTheyAreOpened) {
  Folder dir;
  // A copy of /dev/zero (1,5): read, it would never end.
  if (::mknod(dir.file("zero").c_str(), S_IFCHR | 0644, makedev(1, 5)) != 0)
    GTEST_SKIP() << "mknod not permitted here: " << std::strerror(errno);
  HangGuard guard;
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("zero"), "a JSON experiment file"); }),
             "zero: is a character device, not a regular file; expected a JSON experiment file");
  EXPECT_HAS(errorOf([&] { annevo::readFile("/dev/zero", "a JSON experiment file"); }), "is a character device");
  // A block device node (loop0's numbers; never opened).
  ASSERT_EQ(::mknod(dir.file("blk").c_str(), S_IFBLK | 0644, makedev(7, 0)), 0);
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("blk"), ""); }),
             "is a block device, not a regular file; expected a regular file");
}

TEST(ReadFile, SocketsFoldersAndMissingFilesAreNamed) {
  Folder dir;
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string sock = dir.file("sock");
  ASSERT_LT(sock.size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, sock.c_str());
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  EXPECT_HAS(errorOf([&] { annevo::readFile(sock, "a .dot network"); }), "is a socket, not a regular file");
  ::close(s);
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.path(), "a JSON experiment file"); }),
             "is a directory, not a regular file; expected a JSON experiment file");
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("missing.json"), "a JSON experiment file"); }),
             "missing.json: cannot open: No such file or directory; expected a JSON experiment file");
  EXPECT_HAS(errorOf([&] { annevo::readFile("", "a JSON experiment file"); }), "empty file name");
}

TEST(ReadFile, SizeIsCappedAndTheCapIsSaid) {
  Folder dir;
  EXPECT_EQ(annevo::kMaxInputBytes, 256u << 20);
  EXPECT_EQ(annevo::byteCountText(annevo::kMaxInputBytes), "256 MiB");
  // A sparse file one byte over the cap: refused by its size, nothing read.
  {
    const int fd = ::open(dir.file("big").c_str(), O_CREAT | O_WRONLY, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(annevo::kMaxInputBytes + 1)), 0);
    ::close(fd);
  }
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("big"), "an XML scenario file"); }),
             "big: is larger than 256 MiB (268435456 bytes), the most that is read");
  writePlain(dir.file("eleven"), "01234567890");
  EXPECT_HAS(errorOf([&] { annevo::readFile(dir.file("eleven"), "", 10); }), "is larger than 10 bytes");
  EXPECT_EQ(annevo::readFile(dir.file("eleven"), "", 11), "01234567890");
}

// --- writing ---------------------------------------------------------------------------

TEST(WriteFile, WritesAndReplacesARegularFileKeepingItsMode) {
  Folder dir;
  const std::string out = dir.file("out.csv");
  annevo::writeFileAtomically(out, "one\n");
  EXPECT_EQ(contentOf(out), "one\n");
  ::chmod(out.c_str(), 0600);
  annevo::writeFileAtomically(out, "two\n");
  EXPECT_EQ(contentOf(out), "two\n");
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"out.csv"});
}

TEST(WriteFile, ADeviceNodeIsNeverReplaced) {
  Folder dir;
  const std::string full = dir.file("full");  // a copy of /dev/full (1,7)
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
    GTEST_SKIP() << "mknod not permitted here: " << std::strerror(errno);
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(full, "time,robot\n", "--trace"); }),
             full + ": --trace: is a character device; expected a regular file or a new file name");
  EXPECT_HAS(errorOf([&] { annevo::AtomicOutput a(full, "--trace"); }), "is a character device");
  annevo::StreamedOutput log;
  EXPECT_HAS(errorOf([&] { log.open(full, "the evaluation log"); }), "is a character device");
  struct stat st {};
  ASSERT_EQ(::lstat(full.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node was replaced";
  EXPECT_EQ(st.st_rdev, makedev(1, 7));
  // Through a symbolic link too.
  ASSERT_EQ(::symlink("full", dir.file("link.csv").c_str()), 0);
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(dir.file("link.csv"), "x"); }),
             "is a link to " + dir.file("full") + ", which is a character device");
  ASSERT_EQ(::lstat(full.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(namesIn(dir.path()), (std::vector<std::string>{"full", "link.csv"}));
}

TEST(WriteFile, FifosSocketsAndFoldersAreRefused) {
  Folder dir;
  ASSERT_EQ(::mkfifo(dir.file("pipe").c_str(), 0644), 0);
  HangGuard guard;
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(dir.file("pipe"), "x", "--json"); }),
             "--json: is a FIFO (named pipe); expected a regular file or a new file name");
  annevo::StreamedOutput log;
  EXPECT_HAS(errorOf([&] { log.open(dir.file("pipe")); }), "is a FIFO");
  EXPECT_TRUE(fs::is_fifo(dir.file("pipe")));
  fs::create_directory(dir.file("sub"));
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(dir.file("sub"), "x", "-o"); }), "-o: is a directory");
  EXPECT_TRUE(fs::is_empty(dir.file("sub")));
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically("", "x", "--json"); }), "--json: empty file name");
}

TEST(WriteFile, SymlinksAreFollowed) {
  Folder dir;
  writePlain(dir.file("target.json"), "old");
  ASSERT_EQ(::symlink("target.json", dir.file("link.json").c_str()), 0);
  annevo::writeFileAtomically(dir.file("link.json"), "new");
  EXPECT_TRUE(fs::is_symlink(dir.file("link.json"))) << "the link became a regular file";
  EXPECT_EQ(contentOf(dir.file("target.json")), "new");
  // A dangling link: its target is created.
  ASSERT_EQ(::symlink("made.json", dir.file("dangling").c_str()), 0);
  annevo::writeFileAtomically(dir.file("dangling"), "made");
  EXPECT_TRUE(fs::is_symlink(dir.file("dangling")));
  EXPECT_EQ(contentOf(dir.file("made.json")), "made");
  // A link into a missing folder: an error, nothing created.
  ASSERT_EQ(::symlink("nowhere/x.json", dir.file("far").c_str()), 0);
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(dir.file("far"), "x"); }), "nowhere does not exist");
  EXPECT_FALSE(fs::exists(dir.file("nowhere")));
}

TEST(WriteFile, AMissingFolderIsAnErrorAndIsNotCreated) {
  Folder dir;
  const std::string out = dir.file("no/such/folder/out.json");
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(out, "x", "--json"); }),
             "--json: the folder " + dir.file("no/such/folder") + " does not exist");
  EXPECT_FALSE(fs::exists(dir.file("no")));
  EXPECT_HAS(errorOf([&] { annevo::AtomicOutput a(out); }), "does not exist");
  EXPECT_FALSE(fs::exists(dir.file("no")));
}

TEST(WriteFile, AFullDiskLeavesNoTemporaryAndSaysWhy) {
  Tmpfs disk("size=64k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const std::string out = disk.file("out.json");
  writePlain(out, "old");
  const std::string big(1 << 20, 'x');
  EXPECT_HAS(errorOf([&] { annevo::writeFileAtomically(out, big, "--json"); }),
             "--json: cannot write: No space left on device");
  EXPECT_EQ(contentOf(out), "old") << "the old file was damaged";
  EXPECT_EQ(namesIn(disk.path()), std::vector<std::string>{"out.json"});
  // Several files: none is replaced.
  const std::pair<std::string, std::string_view> files[] = {{disk.file("a.h"), "small"}, {disk.file("a.c"), big}};
  EXPECT_HAS(errorOf([&] { annevo::writeFilesAtomically(files); }), "No space left on device");
  EXPECT_EQ(namesIn(disk.path()), std::vector<std::string>{"out.json"});
  // Written piece by piece.
  {
    annevo::AtomicOutput trace(disk.file("trace.csv"), "--trace");
    for (int i = 0; i < 4096; ++i) trace.stream() << "0.01,r0,1.234567,2.345678,0.0123,0.5\n";
    EXPECT_HAS(errorOf([&] { trace.commit(); }), "--trace: cannot write: No space left on device");
  }
  EXPECT_EQ(namesIn(disk.path()), std::vector<std::string>{"out.json"});
  // A log written straight into its file.
  annevo::StreamedOutput log;
  log.open(disk.file("evaluations.csv"), "the evaluation log");
  log.stream() << big;
  EXPECT_HAS(errorOf([&] { log.flush(); }), "the evaluation log: cannot write: No space left on device");
}

TEST(WriteFile, AnUncommittedOutputLeavesNothing) {
  Folder dir;
  writePlain(dir.file("trace.csv"), "old");
  {
    annevo::AtomicOutput trace(dir.file("trace.csv"));
    trace.stream() << "partial";
  }
  EXPECT_EQ(contentOf(dir.file("trace.csv")), "old");
  EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"trace.csv"});
  {
    annevo::AtomicOutput trace(dir.file("trace.csv"), "", ".png");
    EXPECT_TRUE(trace.temporaryPath().ends_with(".png"));
    trace.stream() << "complete";
    trace.commit();
  }
  EXPECT_EQ(contentOf(dir.file("trace.csv")), "complete");
  EXPECT_EQ(namesIn(dir.path()), std::vector<std::string>{"trace.csv"});
}

TEST(WriteFile, StreamedLogsTruncateARegularFile) {
  Folder dir;
  writePlain(dir.file("log.csv"), "a much longer old content\n");
  annevo::StreamedOutput log;
  log.open(dir.file("log.csv"));
  log.stream() << "new\n";
  log.flush();
  EXPECT_EQ(contentOf(dir.file("log.csv")), "new\n");
  log.close();
  EXPECT_FALSE(log.isOpen());
}

TEST(OutputFolder, OnlyTheNamedFolderIsCreated) {
  Folder dir;
  annevo::createOutputFolder(dir.file("run"), "--output");
  EXPECT_TRUE(fs::is_directory(dir.file("run")));
  annevo::createOutputFolder(dir.file("run"), "--output");  // exists: fine
  EXPECT_HAS(errorOf([&] { annevo::createOutputFolder(dir.file("a/b/c"), "--output"); }),
             "--output: the folder " + dir.file("a/b") + " does not exist");
  EXPECT_FALSE(fs::exists(dir.file("a")));
  writePlain(dir.file("file"), "x");
  EXPECT_HAS(errorOf([&] { annevo::createOutputFolder(dir.file("file"), "--output"); }),
             "--output: is a regular file; expected a folder");
  EXPECT_HAS(errorOf([&] { annevo::createOutputFolder("", "--output"); }), "empty folder name");
}
