// swarmsim — the host's own API (used by the swarmsim command, the tests and
// the benchmarks; plugins see only the SDK headers). One Simulation is one
// world: ODE physics, the robots, a GameManager with its components. No ODE or
// OSG type appears here (pimpl).
//
// One tick (Simulation::step), in this order (docs/swarmsim.md):
//   1. before the first tick: the Start message;
//   2. the Tick message to every component in order (controllers read the
//      sensors of the previous tick and set wheel speeds), then queued messages;
//   3. deferred scene changes (removals, clear, load);
//   4. actuators: every wheel's target speed into its hinge motor;
//   5. physics: collisions, dWorldQuickStep(timeStep), contacts dropped;
//   6. the clock advances (tick + 1, time + timeStep);
//   7. sensors: every robot in order, every sensor in order, noise drawn from
//      the world's generator in that order.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/arena.h"
#include "config.h"
#include "sim/game_manager.h"
#include "sim/types.h"

namespace sim {

struct RunOptions {
  std::string outputDir;               // handed to plugins; created by the caller
  std::optional<std::uint64_t> seed;   // overrides <World seed>
  bool resuming = false;               // built to continue from a checkpoint (GameManager::resuming)
};

// A body to draw (renderer input), in world coordinates.
struct DrawItem {
  enum class Shape { Box, Cylinder, Sphere };
  std::uint64_t key = 0;  // stable while the body exists
  Shape shape = Shape::Box;
  Vec3 size;              // box: edge lengths; cylinder: (radius, radius, length); sphere: (r, r, r)
  Color color;
  Vec3 position;
  double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, body axes as columns
  // The plugin object id (GameManager::addObject), -1 for other bodies; the
  // serial of the robot it belongs to (chassis first), -1 for world bodies.
  std::int64_t object = -1;
  int robot = -1;
};

// The latest ray of a ray sensor (for drawing sensor rays).
struct SensorRay {
  Vec3 from, to;
  bool hit = false;
  bool link = false;  // a range-and-bearing packet, sender to receiver
};

class Simulation {
 public:
  // Builds the world from the scenario: map, robots, plugins (StartPlugin),
  // controllers (initialize()). Throws annevo::UserError for bad content.
  Simulation(const Scenario& scenario, RunOptions options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void step();                     // one tick (see the order above)
  void run(std::uint64_t ticks);   // step() ticks times, or until a stop request
  void finish();                   // the Stop message (once)

  GameManager& gameManager();
  SimulationArenaComponent& arena();
  const Scenario& scenario() const;
  std::uint64_t tick() const;
  double time() const;
  double timeStep() const;
  std::uint64_t seed() const;
  // Files the run read besides the scenario and the plugins, as (role, path)
  // in reading order (GameManager::noteInputFile: networks, loaded scenes).
  std::vector<std::pair<std::string, std::string>> inputFiles() const;

  // Hash of every robot's chassis position and orientation (bit patterns), in
  // robot order: the determinism check (STYLE.md 4).
  std::uint64_t stateHash() const;

  // Checkpoints (docs/checkpoints.md): the whole state between two ticks as
  // bytes: the clock, the scene (ODE bodies, robots, sensors, objects, the
  // noise generator and ODE's random state) and every component's
  // saveState(), each controller's own generator first. UserError when a
  // component cannot be checkpointed or the scene changed during the run
  // (robots or components added or removed, a scene loaded).
  std::string saveState() const;
  // Restores saveState()'s bytes into a Simulation built from the same
  // scenario with RunOptions::resuming, before its first step; `source`
  // names the bytes in errors (UserError for bytes that do not fit).
  void loadState(std::string_view bytes, const std::string& source);

  std::vector<DrawItem> drawItems() const;
  // Rays are recorded only after recordRays(true) (costs a little).
  void recordRays(bool on);
  std::vector<SensorRay> sensorRays() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Steps every simulation `ticks` times, spreading them over `threads` threads
// (each world stays on one thread). Results equal serial stepping.
void stepInParallel(const std::vector<Simulation*>& simulations, std::uint64_t ticks, int threads);

// Thesis 5.2.1: the first method called; parses the config, registers the
// components and loads the plugins, i.e. returns a ready Simulation.
class SimulationEntryPoint {
 public:
  std::unique_ptr<Simulation> OnStartup(const std::string& scenarioFile, RunOptions options);
  const GetConfig& config() const { return config_; }

 private:
  GetConfig config_;
};

}  // namespace sim
