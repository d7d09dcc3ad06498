// Reading and writing the files a user names (include/annevo/files.h,
// docs/files.md).
#include "annevo/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <streambuf>
#include <vector>

#include "annevo/error.h"

namespace annevo {

std::string fileKindText(unsigned mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

namespace {

std::string reason(int err) { return std::strerror(err); }

std::string kindOf(mode_t mode) { return fileKindText(mode); }

std::string expectedText(const std::string& what) {
  return what.empty() ? std::string("expected a regular file") : "expected " + what;
}

// "is a FIFO (named pipe), not a regular file; expected WHAT".
std::string notRegular(mode_t mode, const std::string& what) {
  return "is " + kindOf(mode) + ", not a regular file; " + expectedText(what);
}

std::string labelled(const std::string& what, const std::string& message) {
  return what.empty() ? message : what + ": " + message;
}

// The folder of `path` as written ("." for a bare name).
std::string folderOf(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const std::size_t slash = p.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return p.substr(0, slash);
}

// stat() of a file about to be opened for reading; UserError unless regular.
struct stat statRegular(const std::string& path, const std::string& what) {
  if (path.empty()) throw UserError("empty file name; " + expectedText(what));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw UserError("cannot open: " + reason(err) + "; " + expectedText(what), path);
  }
  if (!S_ISREG(st.st_mode)) throw UserError(notRegular(st.st_mode, what), path);
  return st;
}

void writeAll(int fd, const char* data, std::size_t size, int& error) {
  std::size_t done = 0;
  while (done < size && error == 0) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
    } else {
      done += static_cast<std::size_t>(n);
    }
  }
}

// The file an output at `target` replaces must be a regular file or nothing.
// Returns the mode to give the new file.
mode_t checkReplaceable(const std::string& path, const std::string& target, const std::string& what) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      throw UserError(
          labelled(what, (target == path ? "is " : "is a link to " + target + ", which is ") + kindOf(st.st_mode) +
                             "; expected a regular file or a new file name (only a regular file "
                             "is replaced)"),
          path);
    return st.st_mode & 07777;
  }
  if (errno != ENOENT) {
    const int err = errno;
    throw UserError(labelled(what, "cannot write: " + reason(err)), path);
  }
  return 0644;
}

// A temporary file beside `target` (mkstemps), open for writing.
std::pair<int, std::string> createTemporary(const std::string& path, const std::string& target, const std::string& what,
                                            const std::string& suffix = {}) {
  std::string temp = target + ".tmp.XXXXXX" + suffix;
  const int fd = ::mkstemps(temp.data(), static_cast<int>(suffix.size()));
  if (fd < 0) {
    const int err = errno;
    throw UserError(labelled(what, "cannot create a temporary file in " + folderOf(target) + ": " + reason(err)), path);
  }
  return {fd, temp};
}

// Syncs and closes `fd` (the temporary `temp` of `path`); on any error
// (`error` from earlier writes included) removes `temp` and throws.
void finishTemporary(int fd, const std::string& temp, const std::string& path, const std::string& what, mode_t mode,
                     int error) {
  if (error == 0 && ::fchmod(fd, mode) != 0) error = errno;
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temp.c_str());
    throw UserError(labelled(what, "cannot write: " + reason(error)), path);
  }
}

// Renames `temp` over `target` after checking once more that the target is
// a regular file or nothing (it may have changed since the first check).
void renameOver(const std::string& temp, const std::string& target, const std::string& path, const std::string& what) {
  try {
    checkReplaceable(path, target, what);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw UserError(labelled(what, "cannot replace the file: " + reason(err)), path);
  }
  // The rename itself reaches the disk with the folder.
  const int dir = ::open(folderOf(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

// A streambuf writing to a file descriptor; keeps the first error.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), data_(1 << 16) { setp(data_.data(), data_.data() + data_.size()); }
  int error() const { return error_; }
  bool drain() {
    writeAll(fd_, pbase(), static_cast<std::size_t>(pptr() - pbase()), error_);
    setp(data_.data(), data_.data() + data_.size());
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  std::vector<char> data_;
  int error_ = 0;
};

}  // namespace

std::string byteCountText(std::uintmax_t bytes) {
  constexpr std::uintmax_t kib = 1024, mib = kib * 1024, gib = mib * 1024;
  if (bytes >= gib && bytes % gib == 0) return std::to_string(bytes / gib) + " GiB";
  if (bytes >= mib && bytes % mib == 0) return std::to_string(bytes / mib) + " MiB";
  if (bytes >= kib && bytes % kib == 0) return std::to_string(bytes / kib) + " KiB";
  return std::to_string(bytes) + " bytes";
}

// --- reading ---------------------------------------------------------------------------

void checkRegularFile(const std::string& path, const std::string& what) { statRegular(path, what); }

std::string readFile(const std::string& path, const std::string& what, std::uintmax_t maxBytes) {
  const struct stat before = statRegular(path, what);
  const std::string tooLarge = "is larger than " + byteCountText(maxBytes) + " (" + std::to_string(maxBytes) +
                               " bytes), the most that is read; " + expectedText(what) + " of at most that size";
  if (static_cast<std::uintmax_t>(before.st_size) > maxBytes) throw UserError(tooLarge, path);
  // O_NONBLOCK: should the path have become a FIFO since stat(), open() does
  // not wait for a writer; fstat() below refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    throw UserError("cannot open: " + reason(err) + "; " + expectedText(what), path);
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    throw UserError("cannot read: " + reason(err), path);
  }
  if (!S_ISREG(st.st_mode)) throw UserError(notRegular(st.st_mode, what), path);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      throw UserError("cannot read: " + reason(err), path);
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > maxBytes) throw UserError(tooLarge, path);  // a file that grows while read
  }
  return text;
}

// --- writing ---------------------------------------------------------------------------

std::string checkOutputFile(const std::string& path, const std::string& what) {
  if (path.empty()) throw UserError(labelled(what, "empty file name; expected the name of the file to write"));
  // Follow symbolic links to the file that will be replaced.
  std::string target = path;
  for (int depth = 0;; ++depth) {
    struct stat st {};
    if (::lstat(target.c_str(), &st) != 0) {
      if (errno == ENOENT) break;
      const int err = errno;
      throw UserError(labelled(what, "cannot write: " + reason(err)), path);
    }
    if (!S_ISLNK(st.st_mode)) break;
    if (depth == 40) throw UserError(labelled(what, "cannot write: " + reason(ELOOP)), path);
    std::string link(static_cast<std::size_t>(st.st_size > 0 ? st.st_size : 4096) + 1, '\0');
    const ssize_t n = ::readlink(target.c_str(), link.data(), link.size());
    if (n < 0) {
      const int err = errno;
      throw UserError(labelled(what, "cannot read the symbolic link: " + reason(err)), path);
    }
    link.resize(static_cast<std::size_t>(n));
    target = (link.front() == '/' || folderOf(target) == ".") ? link : folderOf(target) + "/" + link;
  }
  checkReplaceable(path, target, what);
  const std::string folder = folderOf(target);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw UserError(labelled(what, "the folder " + folder +
                                       " does not exist; expected a file in an existing folder (no folder is "
                                       "created)"),
                    path);
  return target;
}

std::recursive_mutex& atomicWriteLock() {
  static std::recursive_mutex lock;
  return lock;
}

void writeFileAtomically(const std::string& path, std::string_view bytes, const std::string& what) {
  const std::lock_guard<std::recursive_mutex> hold(atomicWriteLock());
  const std::string target = checkOutputFile(path, what);
  const mode_t mode = checkReplaceable(path, target, what);
  auto [fd, temp] = createTemporary(path, target, what);
  int error = 0;
  writeAll(fd, bytes.data(), bytes.size(), error);
  finishTemporary(fd, temp, path, what, mode, error);
  renameOver(temp, target, path, what);
}

void writeFilesAtomically(std::span<const std::pair<std::string, std::string_view>> files) {
  const std::lock_guard<std::recursive_mutex> hold(atomicWriteLock());
  struct Pending {
    std::string path, target, temp;
  };
  std::vector<Pending> pending;
  auto removeFrom = [&pending](std::size_t from) {
    for (std::size_t i = from; i < pending.size(); ++i) ::unlink(pending[i].temp.c_str());
  };
  try {
    for (const auto& [path, bytes] : files) {
      const std::string target = checkOutputFile(path);
      const mode_t mode = checkReplaceable(path, target, {});
      auto [fd, temp] = createTemporary(path, target, {});
      int error = 0;
      writeAll(fd, bytes.data(), bytes.size(), error);
      finishTemporary(fd, temp, path, {}, mode, error);
      pending.push_back({path, target, temp});
    }
  } catch (...) {
    removeFrom(0);
    throw;
  }
  for (std::size_t i = 0; i < pending.size(); ++i) {
    try {
      renameOver(pending[i].temp, pending[i].target, pending[i].path, {});
    } catch (...) {
      removeFrom(i + 1);
      throw;
    }
  }
}

void createOutputFolder(const std::string& path, const std::string& what) {
  if (path.empty()) throw UserError(labelled(what, "empty folder name; expected the name of a folder"));
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return;
    throw UserError(labelled(what, "is " + kindOf(st.st_mode) + "; expected a folder"), path);
  }
  const std::string parent = folderOf(path);
  if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw UserError(labelled(what, "the folder " + parent +
                                       " does not exist; expected a folder in an existing folder (only the named "
                                       "folder is created, not its parents)"),
                    path);
  if (::mkdir(path.c_str(), 0777) != 0 && errno != EEXIST) {
    const int err = errno;
    throw UserError(labelled(what, "cannot create the folder: " + reason(err)), path);
  }
}

// --- AtomicOutput ----------------------------------------------------------------------

struct AtomicOutput::Buffer : FdBuffer {
  using FdBuffer::FdBuffer;
};

AtomicOutput::AtomicOutput(const std::string& path, const std::string& what, const std::string& suffix)
    : path_(path), target_(checkOutputFile(path, what)), what_(what) {
  std::tie(fd_, temp_) = createTemporary(path_, target_, what_, suffix);
  buffer_ = std::make_unique<Buffer>(fd_);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

AtomicOutput::~AtomicOutput() {
  if (committed_) return;
  ::close(fd_);
  ::unlink(temp_.c_str());
}

std::ostream& AtomicOutput::stream() { return *stream_; }

void AtomicOutput::commit() {
  if (committed_) return;
  committed_ = true;
  buffer_->drain();
  const mode_t mode = [&] {
    try {
      return checkReplaceable(path_, target_, what_);
    } catch (...) {
      ::close(fd_);
      ::unlink(temp_.c_str());
      throw;
    }
  }();
  finishTemporary(fd_, temp_, path_, what_, mode, buffer_->error());
  renameOver(temp_, target_, path_, what_);
}

// --- StreamedOutput --------------------------------------------------------------------

struct StreamedOutput::Buffer : FdBuffer {
  using FdBuffer::FdBuffer;
};

StreamedOutput::StreamedOutput() = default;

StreamedOutput::~StreamedOutput() {
  if (fd_ >= 0) {
    buffer_->drain();
    ::close(fd_);
  }
}

void StreamedOutput::open(const std::string& path, const std::string& what, bool keep) {
  close();
  const std::string target = checkOutputFile(path, what);
  // No O_TRUNC: the file is checked (fstat) before it is changed.
  const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0644);
  if (fd < 0) {
    const int err = errno;
    throw UserError(labelled(what, "cannot write: " + reason(err)), path);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw UserError(labelled(what, "is not a regular file; expected a regular file or a new file name"), path);
  }
  if ((keep ? ::lseek(fd, 0, SEEK_END) < 0 : ::ftruncate(fd, 0) != 0) || ::fcntl(fd, F_SETFL, 0) != 0) {
    const int err = errno;
    ::close(fd);
    throw UserError(labelled(what, "cannot write: " + reason(err)), path);
  }
  path_ = path;
  what_ = what;
  fd_ = fd;
  buffer_ = std::make_unique<Buffer>(fd_);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

std::ostream& StreamedOutput::stream() { return *stream_; }

std::uint64_t StreamedOutput::size() {
  flush();
  struct stat st {};
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) throw UserError(labelled(what_, "cannot read its length"), path_);
  return static_cast<std::uint64_t>(st.st_size);
}

void StreamedOutput::truncate(std::uint64_t length) {
  const std::uint64_t now = size();
  if (now < length)
    throw UserError(labelled(what_, "has " + std::to_string(now) + " bytes, fewer than the " + std::to_string(length) +
                                        " it had at the checkpoint; expected the file the run wrote"),
                    path_);
  if (::ftruncate(fd_, static_cast<off_t>(length)) != 0 || ::lseek(fd_, static_cast<off_t>(length), SEEK_SET) < 0) {
    const int err = errno;
    throw UserError(labelled(what_, "cannot write: " + reason(err)), path_);
  }
}

void StreamedOutput::flush() {
  if (fd_ < 0) return;
  if (!buffer_->drain()) throw UserError(labelled(what_, "cannot write: " + reason(buffer_->error())), path_);
}

void StreamedOutput::close() {
  if (fd_ < 0) return;
  const bool written = buffer_->drain();
  const int closed = ::close(fd_);
  const int closeError = errno;
  fd_ = -1;
  if (!written) throw UserError(labelled(what_, "cannot write: " + reason(buffer_->error())), path_);
  if (closed != 0) throw UserError(labelled(what_, "cannot write: " + reason(closeError)), path_);
}

}  // namespace annevo
