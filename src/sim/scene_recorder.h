// swarmsim host — sim::SceneRecorder: what `annevo report` needs to replay a
// run, written as OUTPUT/scene.jsonl (format: docs/report.md "scene.jsonl").
//
//   1. The first line describes the run: scenario, time step, the recording
//      interval, the floor's extent.
//   2. Every `every`-th tick (and the first and the last) one frame line: the
//      bodies that appeared since the last frame ("add": shape, size, colour,
//      pose; robots with their name and type), those that disappeared
//      ("remove": eaten food, a removed robot) and those whose pose changed
//      ("move": id, x, y, yaw). A static wall is written once.
//   3. Bodies are the world's draw items (Simulation::drawItems): floor,
//      patches, walls, map bodies and plugin objects keyed by their object id;
//      a robot is one body (its chassis), keyed by its name, posed by
//      Robot::pose().
// Ids are dense and given in order of appearance, numbers are printed with a
// fixed precision (0.01 mm, 0.0001 rad), so a seeded run writes the same
// bytes every time. The file is written to a temporary file beside it and
// renamed by commit() (annevo::AtomicOutput, docs/files.md).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "annevo/files.h"
#include "simulation.h"

namespace sim {

class SceneRecorder {
 public:
  // Opens `file` (annevo::UserError if it cannot be written) and records the
  // current state as the first frame.
  SceneRecorder(Simulation& simulation, std::string file, std::uint64_t everyTicks);
  SceneRecorder(const SceneRecorder&) = delete;
  SceneRecorder& operator=(const SceneRecorder&) = delete;

  // After every tick: a frame when the tick is a multiple of `every`.
  void afterTick(Simulation& simulation);
  // The last frame (if not yet written), then close and rename.
  void commit(Simulation& simulation);

 private:
  struct Known {
    int id = 0;
    std::string pose;  // last written "x,y,yaw"
    bool seen = false;
  };
  void frame(Simulation& simulation);

  std::string file_;
  annevo::AtomicOutput output_;
  std::ostream& out_;
  std::uint64_t every_;
  std::uint64_t lastTick_ = 0;
  int nextId_ = 0;
  // World bodies by draw key ("k<key>"), plugin objects ("o<id>"), robots ("r<name>").
  std::map<std::string, Known> known_;
};

}  // namespace sim
