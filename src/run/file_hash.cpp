// SHA-256 of bytes and files (file_hash.h).
#include "file_hash.h"

#include <openssl/evp.h>

#include <cstdint>
#include <memory>
#include <stdexcept>

#include "annevo/error.h"
#include "annevo/files.h"

namespace annevo::run {

namespace {

struct DigestDeleter {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};
using Digest = std::unique_ptr<EVP_MD_CTX, DigestDeleter>;

Digest newDigest() {
  Digest ctx(EVP_MD_CTX_new());
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("SHA-256 unavailable");
  return ctx;
}

std::string finish(EVP_MD_CTX* ctx) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_DigestFinal_ex(ctx, md, &len) != 1) throw std::runtime_error("SHA-256 failed");
  static const char* digits = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex += digits[md[i] >> 4];
    hex += digits[md[i] & 15];
  }
  return hex;
}

}  // namespace

std::string sha256Hex(const void* data, std::size_t size) {
  Digest ctx = newDigest();
  if (EVP_DigestUpdate(ctx.get(), data, size) != 1) throw std::runtime_error("SHA-256 failed");
  return finish(ctx.get());
}

std::string sha256File(const std::string& path) {
  // The one file reader (annevo/files.h): a regular file, checked before it
  // is opened; the largest any input may be (a plugin: 1 GiB).
  const std::string bytes = readFile(path, "a file to hash", std::uintmax_t{1} << 30);
  return sha256Hex(bytes.data(), bytes.size());
}

}  // namespace annevo::run
