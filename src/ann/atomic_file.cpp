// writeFileAtomically / writeFilesAtomically (nn_io.h): every output of the
// network library is written to a temporary file beside its target, flushed,
// and renamed over it, so a reader never sees half a file.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"

namespace ann {

namespace {

// One file written in full to a temporary file beside `path` (flushed, mode
// 0644), not yet renamed. Returns the temporary file's name.
std::string writeTemporary(const std::string& path, std::string_view bytes) {
  using annevo::UserError;
  if (path.empty()) throw UserError("empty output file name");
  std::string temp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw UserError(std::string("cannot create a temporary file beside it: ") + std::strerror(errno), path);
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw UserError(std::string(what) + ": " + std::strerror(err), path);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw UserError(std::string("cannot write: ") + std::strerror(err), path);
  }
  return temp;
}

}  // namespace

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const std::pair<std::string, std::string_view> file{path, bytes};
  writeFilesAtomically(std::span(&file, 1));
}

void writeFilesAtomically(std::span<const std::pair<std::string, std::string_view>> files) {
  std::vector<std::string> temps;
  auto removeTemps = [&temps](std::size_t from) {
    for (std::size_t i = from; i < temps.size(); ++i) ::unlink(temps[i].c_str());
  };
  try {
    for (const auto& [path, bytes] : files) temps.push_back(writeTemporary(path, bytes));
  } catch (...) {
    removeTemps(0);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      const int err = errno;
      removeTemps(i);
      throw annevo::UserError(std::string("cannot replace the file: ") + std::strerror(err), files[i].first);
    }
  }
}

}  // namespace ann
