// swarmsim host — OUTPUT/checkpoint.bin (docs/checkpoints.md).
//
// The file: the 16 bytes "annevo-ckpt\r\n\x1a\n\0" (a text tool shows it is
// not text; a transfer that alters line ends breaks it visibly), then in the
// annevo/state_io.h encoding: the format version (u64), the annevo version
// and git commit of the build that wrote it, the files the run read (role,
// path, SHA-256 of each: the scenario, plugins, networks), the simulated time
// and tick, the length and the SHA-256 of the body, and then the body: the
// state of the run (swarmsim's own part and Simulation::saveState()).
//
// Written whole and atomically (temporary file in the folder, fsync,
// rename, fsync of the folder): a kill at any moment leaves the previous
// checkpoint or the new one. Read back, every byte is checked: a file that is
// not a checkpoint, of another format version, truncated or altered is a
// UserError naming the file and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "manifest.h"

namespace sim {

inline constexpr std::uint64_t kCheckpointFormat = 1;

struct CheckpointHeader {
  std::uint64_t format = kCheckpointFormat;
  std::string version;  // annevo's (annevo::run::Manifest::version())
  std::string commit;   // the build's git commit
  std::vector<annevo::run::ManifestFile> files;
  double time = 0.0;
  std::uint64_t tick = 0;
};

struct Checkpoint {
  CheckpointHeader header;
  std::string body;
};

void writeCheckpoint(const std::string& file, const CheckpointHeader& header, const std::string& body);
Checkpoint readCheckpoint(const std::string& file);

// What differs between the checkpoint and this build and these files, one
// line each ("annevo version 0.9.0, this swarmsim is 0.9.1"; "PATH changed
// since the checkpoint (SHA-256 ... then, ... now)"; "PATH: cannot read ...");
// empty when nothing does.
std::vector<std::string> checkpointDifferences(const CheckpointHeader& header);

}  // namespace sim
