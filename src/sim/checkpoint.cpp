// swarmsim host — checkpoint files (checkpoint.h).
#include "checkpoint.h"

#include <string_view>

#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/state_io.h"
#include "file_hash.h"

namespace sim {

namespace {

constexpr std::string_view kMagic("annevo-ckpt\r\n\x1a\n\0", 16);
// Larger checkpoints are refused on reading (a world of 1,000 robots with
// evolving populations stays far below).
constexpr std::uintmax_t kMaxCheckpointBytes = std::uintmax_t{1} << 30;

}  // namespace

void writeCheckpoint(const std::string& file, const CheckpointHeader& header, const std::string& body) {
  annevo::StateWriter out;
  out.u64(header.format);
  out.str(header.version);
  out.str(header.commit);
  out.count(header.files.size());
  for (const auto& f : header.files) {
    out.str(f.role);
    out.str(f.path);
    out.str(f.sha256);
  }
  out.f64(header.time);
  out.u64(header.tick);
  out.u64(body.size());
  out.str(annevo::run::sha256Hex(body.data(), body.size()));
  std::string bytes;
  bytes.reserve(kMagic.size() + out.bytes().size() + body.size());
  bytes.append(kMagic).append(out.bytes()).append(body);
  annevo::writeFileAtomically(file, bytes, "the checkpoint");
}

Checkpoint readCheckpoint(const std::string& file) {
  const std::string bytes = annevo::readFile(file, "a swarmsim checkpoint", kMaxCheckpointBytes);
  if (bytes.size() < kMagic.size() || std::string_view(bytes).substr(0, kMagic.size()) != kMagic)
    throw annevo::UserError("is not a swarmsim checkpoint: expected the 16 bytes \"annevo-ckpt\\r\\n\\x1a\\n\\0\" first",
                            file);
  annevo::StateReader in(std::string_view(bytes).substr(kMagic.size()), file);
  Checkpoint c;
  c.header.format = in.u64();
  if (c.header.format != kCheckpointFormat)
    throw annevo::UserError("checkpoint format version " + std::to_string(c.header.format) + "; expected " +
                                std::to_string(kCheckpointFormat) + " (the format this swarmsim reads)",
                            file);
  c.header.version = in.str();
  c.header.commit = in.str();
  const std::size_t files = in.count(1u << 16);
  for (std::size_t i = 0; i < files; ++i) {
    annevo::run::ManifestFile f;
    f.role = in.str();
    f.path = in.str();
    f.sha256 = in.str();
    c.header.files.push_back(std::move(f));
  }
  c.header.time = in.f64();
  c.header.tick = in.u64();
  const std::uint64_t length = in.u64();
  const std::string sha = in.str();
  if (in.remaining() != length)
    throw annevo::UserError("checkpoint " + std::string(in.remaining() < length ? "truncated" : "too long") +
                                ": expected " + std::to_string(length) + " bytes of state after the header, found " +
                                std::to_string(in.remaining()),
                            file);
  c.body = bytes.substr(kMagic.size() + in.position());
  if (annevo::run::sha256Hex(c.body.data(), c.body.size()) != sha)
    throw annevo::UserError("checkpoint corrupt: its state does not match the SHA-256 " + sha +
                                " in its header; expected the bytes swarmsim wrote",
                            file);
  return c;
}

std::vector<std::string> checkpointDifferences(const CheckpointHeader& header) {
  std::vector<std::string> out;
  if (header.version != annevo::run::Manifest::version())
    out.push_back("annevo version " + header.version + " wrote it; this swarmsim is " +
                  annevo::run::Manifest::version());
  if (header.commit != annevo::run::Manifest::gitCommit())
    out.push_back("git commit " + header.commit + " built the swarmsim that wrote it; this one is " +
                  annevo::run::Manifest::gitCommit());
  for (const auto& f : header.files) {
    std::string now;
    try {
      now = annevo::run::sha256File(f.path);
    } catch (const annevo::UserError& e) {
      out.push_back(std::string(e.what()) + " (the run's " + f.role + ")");
      continue;
    }
    if (now != f.sha256)
      out.push_back(f.path + " (the run's " + f.role + ") changed since the checkpoint: SHA-256 " + f.sha256 +
                    " then, " + now + " now");
  }
  return out;
}

}  // namespace sim
