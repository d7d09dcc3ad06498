// annevo::run — SHA-256 of bytes and of files, as 64 lowercase hex digits
// (OpenSSL libcrypto). A run's manifest and log name every file a run read by
// its hash, so a later reader can tell whether it is the same file.
#pragma once

#include <cstddef>
#include <string>

namespace annevo::run {

std::string sha256Hex(const void* data, std::size_t size);

// The hash of a regular file's content, read by annevo::readFile (at most
// 1 GiB). Throws annevo::UserError naming the file when it cannot be read or
// is not a regular file (nothing that is not a regular file is opened, so a
// FIFO cannot block).
std::string sha256File(const std::string& path);

}  // namespace annevo::run
