// annevo files — how every file a user names is read and written
// (docs/files.md).
//
// Reading: readFile() checks with stat() that the path names a regular file
// before opening it (a FIFO, a device, a socket or a directory is refused
// with what it is, so nothing blocks on a pipe or reads /dev/zero without
// end), and reads at most kMaxInputBytes (256 MiB). Symbolic links are
// followed. checkRegularFile() is the same check alone (for files another
// library opens, such as a plugin before dlopen()).
//
// Writing: writeFileAtomically() writes a temporary file in the output's own
// folder, fsync()s it and renames it over the output, so a reader sees the
// old file or the new one, never half of one. The rename replaces only a
// regular file (or nothing): a device, FIFO, socket or directory at the
// path is refused before anything is written. A symbolic link is followed:
// its target is replaced and the link stays. A missing folder is an error;
// no folder is created. When a write fails (ENOSPC, EIO) the temporary file
// is removed and the message gives the reason ("No space left on device").
// AtomicOutput does the same for output written piece by piece during a
// run; StreamedOutput writes a log straight into its file (so it can be
// followed while the run goes on) after the same checks.
//
// Every problem is an annevo::UserError naming the path.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace annevo {

// The most bytes readFile() reads by default: 256 MiB.
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{256} << 20;

// "256 MiB" for kMaxInputBytes: a byte count as a user reads it.
std::string byteCountText(std::uintmax_t bytes);

// What a file of st_mode `mode` is, for messages: "a regular file", "a
// directory", "a FIFO (named pipe)", "a character device", "a block
// device", "a socket".
std::string fileKindText(unsigned mode);

// UserError unless `path` (symbolic links followed) is an existing regular
// file: "PATH: is a FIFO; expected WHAT (a regular file)", or "PATH: cannot
// read: No such file or directory; expected WHAT". `what` says what the file
// is for ("an XML scenario file"); it may be empty.
void checkRegularFile(const std::string& path, const std::string& what);

// The whole content of the regular file `path` (checked as above), at most
// `maxBytes` bytes (more is a UserError saying the cap).
std::string readFile(const std::string& path, const std::string& what, std::uintmax_t maxBytes = kMaxInputBytes);

// Checks `path` as an output before anything is written and returns the
// file that will be replaced: `path` itself, or the target of a symbolic
// link (followed, also when it dangles). UserError when the name is empty,
// when it is a directory, device, FIFO or socket, or when its folder does
// not exist. `what` names the output in messages ("--trace", "the JSON").
std::string checkOutputFile(const std::string& path, const std::string& what = {});

// Writes `bytes` to `path` atomically (see above; mode 0644, or the mode of
// the file it replaces).
void writeFileAtomically(const std::string& path, std::string_view bytes, const std::string& what = {});
// Several files, all or nothing as far as the file system allows: every
// file is written to its temporary first; the renames follow only when all
// were written (on a failed rename the remaining temporaries are removed).
void writeFilesAtomically(std::span<const std::pair<std::string, std::string_view>> files);

// Held by writeFileAtomically() and writeFilesAtomically() for their whole
// work (recursive: a holder may write too). A process that must end at once
// (annevo's signal handling, src/cli/interrupt.h) takes it first, so it ends
// between atomic writes and leaves no temporary file and no half-written one.
std::recursive_mutex& atomicWriteLock();

// Creates the folder `path` if it does not exist (only that folder: its
// parent must exist). UserError when the parent is missing, when `path` is
// something other than a folder, or when mkdir fails (with the reason).
void createOutputFolder(const std::string& path, const std::string& what = {});

// An output written piece by piece: stream() writes into a temporary file
// beside `path`, commit() syncs it and renames it over `path`. Destroyed
// without commit() (an error, an interruption), it removes the temporary.
class AtomicOutput {
 public:
  // Checks `path` (checkOutputFile) and creates the temporary file; a
  // non-empty `suffix` ends the temporary's name (".png": for writers that
  // pick the format from the name).
  explicit AtomicOutput(const std::string& path, const std::string& what = {}, const std::string& suffix = {});
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream();
  // The temporary file's name, for a library that writes the file itself.
  const std::string& temporaryPath() const { return temp_; }
  // UserError with the reason (e.g. "No space left on device") when any
  // write failed; the temporary is removed then.
  void commit();
  const std::string& path() const { return path_; }

 private:
  struct Buffer;
  std::string path_, target_, what_, temp_;
  int fd_ = -1;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
  bool committed_ = false;
};

// A log written straight into its file during a run (CSV logs that a user
// may follow): the path is checked like an atomic output's before it is
// opened (truncated); write failures keep their reason for flush()/close().
class StreamedOutput {
 public:
  StreamedOutput();
  ~StreamedOutput();
  StreamedOutput(const StreamedOutput&) = delete;
  StreamedOutput& operator=(const StreamedOutput&) = delete;

  // Checks and opens (creates or truncates) `path`; with `keep`, an
  // existing file keeps its bytes and writing continues at its end (a run
  // continued from a checkpoint).
  void open(const std::string& path, const std::string& what = {}, bool keep = false);
  bool isOpen() const { return fd_ >= 0; }
  // Bytes in the file once what is buffered is written.
  std::uint64_t size();
  // Cuts the file back to `length` bytes (its length at a checkpoint) and
  // writes on from there; UserError naming the file when it is shorter.
  void truncate(std::uint64_t length);
  std::ostream& stream();
  // Writes what is buffered; UserError with the reason when a write failed.
  void flush();
  void close();

 private:
  struct Buffer;
  std::string path_, what_;
  int fd_ = -1;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

}  // namespace annevo
