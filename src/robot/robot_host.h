// The robot side — one controller on one robot backend (docs/real-robot.md).
//
// RobotHost is the GameManager of a single robot outside the simulator: it
// holds the robot's controller (RobotController or AnnDriver, the classes the
// simulator runs, linked in rather than loaded from libann.so) and the fitness
// functions, and sends it the Start, Tick and Stop messages. The robot is any
// sim::Robot backend (ROS in annevo-robot). There is no world: objects, the
// arena and poses of other robots do not exist, and asking for them is an
// annevo::UserError naming the controller.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config.h"
#include "sim/controller.h"
#include "sim/game_manager.h"

namespace robot {

// The robot and controller annevo-robot runs, read from a robot file: a
// scenario file (docs/scenario-format.md) of which the <World>, one <Robot>
// and its <Controller> are used.
struct RobotFile {
  sim::Scenario scenario;          // the whole file, as read (plugins not looked for)
  sim::RobotSpec robot;            // the robot chosen
  sim::ControllerSpec controller;  // its controller
};
// Reads `file` and picks robot `robotName` ("" = the file's only robot, or its
// only external one) and its one controller. UserError with file and line.
RobotFile readRobotFile(const std::string& file, const std::string& robotName);

class RobotHost : public sim::GameManager {
 public:
  // Creates and initializes the controller of `file` on `backend`; its seed is
  // derived from `runSeed` and the controller's name as in swarmsim, so the
  // same file and seed evolve the same networks on both.
  RobotHost(sim::Robot& backend, const RobotFile& file, const std::string& outputDir, std::uint64_t runSeed);
  ~RobotHost() override;

  // One control step: the Tick message (the controller reads the sensors and
  // sets the wheel speeds), then the messages it queued.
  void step();
  // The Stop message (once): logs flushed, the best network saved.
  void finish();
  sim::ControllerComponentBase& controller() const { return *controller_; }

  // sim::GameManager
  using sim::GameManager::registerControllerType;
  sim::GMComponent& addComponent(std::unique_ptr<sim::GMComponent> component) override;
  void removeComponent(const std::string& componentName) override;
  sim::GMComponent* findComponent(const std::string& componentName) const override;
  void registerControllerType(const std::string& typeName, ControllerType type) override;
  std::vector<std::string> controllerTypes() const override;
  const ControllerType* controllerType(const std::string& typeName) const override;
  sim::ControllerComponentBase* findController(const std::string& controllerName) const override;
  std::vector<sim::ControllerComponentBase*> controllers() const override;
  std::vector<sim::ControllerComponentBase*> controllersOf(const std::string& robotName) const override;
  sim::Robot* findRobot(const std::string& robotName) const override;
  std::vector<sim::Robot*> robots() const override { return {&robot_}; }
  void sendMessage(const sim::Message& message) override { queue_.push_back(message); }
  std::uint64_t tick() const override { return tick_; }
  double time() const override { return robot_.clock(); }
  double timeStep() const override { return timeStep_; }
  void requestStop() override { stop_ = true; }
  bool stopRequested() const override { return stop_; }
  sim::SimulationArenaComponent& arena() override;
  sim::ObjectId addObject(const sim::ObjectSpec& spec) override;
  bool removeObject(sim::ObjectId) override { return false; }
  bool hasObject(sim::ObjectId) const override { return false; }
  sim::Vec3 objectPosition(sim::ObjectId id) const override;
  std::vector<sim::ObjectId> objects() const override { return {}; }
  sim::Bounds arenaBounds() const override;
  bool floorIsFree(double x, double y, double clearance) const override;
  const std::string& outputDir() const override { return outputDir_; }
  std::uint64_t seed() const override { return seed_; }
  annevo::Rng componentRng(const std::string& componentName) const override;

 private:
  annevo::UserError noWorld(const std::string& what) const;
  void deliver(const sim::Message& message);

  sim::Robot& robot_;
  std::string file_;
  std::string outputDir_;
  std::uint64_t seed_;
  double timeStep_;
  std::uint64_t tick_ = 0;
  bool stop_ = false, started_ = false, finished_ = false;
  std::vector<std::unique_ptr<sim::GMComponent>> components_;
  std::vector<std::pair<std::string, ControllerType>> types_;
  sim::ControllerComponentBase* controller_ = nullptr;
  std::vector<sim::Message> queue_;
};

}  // namespace robot
