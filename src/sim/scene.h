// swarmsim host internals — the scene of one world: the ODE world with its
// map, the robots in it, and the generator all sensor noise is drawn from.
// One physics tick (advance) is, in this order: every wheel's target speed
// into its hinge motor, dWorldQuickStep, then every robot's sensors in robot
// order, every sensor in order (noise drawn in that order: STYLE.md 3-4).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "annevo/rng.h"
#include "robot_body.h"
#include "simulation.h"
#include "world.h"

namespace sim::detail {

class Scene {
 public:
  explicit Scene(std::uint64_t noiseSeed) : noise_(noiseSeed) {}
  ~Scene() { destroy(); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // A fresh ODE world with the map (after destroy()).
  void build(const WorldSpec& world, const MapSpec& map);
  // The robots, then the world.
  void destroy();
  PhysicsWorld& world() { return *world_; }
  const PhysicsWorld& world() const { return *world_; }

  // A robot at its start pose, its sensors read at `tick`. UserError naming
  // `file` and the spec's line for an unknown type or a name in use.
  RobotBody& addRobot(const RobotSpec& spec, const std::string& file, std::uint64_t tick);
  bool eraseRobot(const std::string& name);
  RobotBody* findRobot(const std::string& name) const;
  std::vector<Robot*> robots() const;
  const std::vector<std::unique_ptr<RobotBody>>& bodies() const { return bodies_; }

  // Every robot back to its start pose at rest, the map's movable bodies
  // back in place, sensors read at `tick`.
  void reset(std::uint64_t tick);
  // One physics tick of length dt; the sensors then read at `newTick`.
  void advance(double dt, std::uint64_t newTick);

  // Checkpoints (docs/checkpoints.md): the noise generator, the world, every
  // robot. load expects the robots of a scene built from the same scenario.
  void saveState(annevo::StateWriter& out) const;
  void loadState(annevo::StateReader& in);

  void recordRays(bool on);
  // Hash of every robot's chassis position and orientation (bit patterns).
  std::uint64_t stateHash() const;
  void appendDrawItems(std::vector<DrawItem>& items) const;
  void appendRays(std::vector<SensorRay>& rays) const;

 private:
  annevo::Rng noise_;
  std::unique_ptr<PhysicsWorld> world_;
  double timeStep_ = 0.01;  // s, of the world built last (the sensors' stamps)
  std::vector<std::unique_ptr<RobotBody>> bodies_;
  int nextSerial_ = 0;
  bool recordRays_ = false;
};

}  // namespace sim::detail
