// annevo::run::sha256File reads through the one file reader (annevo/files.h):
// a regular file's hash is that of its bytes; a FIFO or a folder is refused
// by what it is, before it is opened (so a FIFO cannot block).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "annevo/error.h"
#include "file_hash.h"

namespace {

namespace fs = std::filesystem;

std::string errorOf(const std::string& path) {
  try {
    annevo::run::sha256File(path);
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FileHash, ARegularFileHashesItsBytesAndAnythingElseIsRefusedByWhatItIs) {
  const fs::path dir = fs::path(testing::TempDir()) / "annevo_file_hash";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "abc") << "abc";
  EXPECT_EQ(annevo::run::sha256File((dir / "abc").string()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2 "abc"
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0644), 0);
  EXPECT_NE(errorOf((dir / "pipe").string())
                .find("pipe: is a FIFO (named pipe), not a regular file; expected a file to hash"),
            std::string::npos)
      << errorOf((dir / "pipe").string());
  EXPECT_NE(errorOf(dir.string()).find("is a directory"), std::string::npos) << errorOf(dir.string());
  EXPECT_NE(errorOf((dir / "none").string()).find("none: cannot open: No such file or directory"), std::string::npos)
      << errorOf((dir / "none").string());
}

}  // namespace
