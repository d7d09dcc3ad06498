// swarmsim SDK — ControllerComponentBase (thesis 5.2.1), the base class of every
// robot controller named in a scenario. A controller is a game-manager
// component bound to one robot: it reads and writes the robot's pose, reads its
// sensors, drives its wheels, uses its connectors, sends messages to other
// robots, and reads the <Param> values of its <Controller> element.
//
// Life cycle: the host creates the controller through the factory registered
// for its class name, calls bind() (robot, parameters, run folder, random
// stream), then initialize(), then delivers messages (Start, Tick..., Stop).
//
// Parameters: declare them as a table of annevo::ParamSpec and read them once
// in initialize() with parameters(specs) (docs/parameters.md): unknown names,
// malformed or out-of-range values (nan, "on" for a number, ...) become one
// UserError naming the scenario file, the <Param>'s line, the parameter and
// what was expected. A plugin links the SDK library (annevo_sdk); it needs no
// symbol of the host.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "annevo/params.h"
#include "annevo/rng.h"
#include "sim/game_manager.h"
#include "sim/robot.h"

namespace sim {

class ControllerComponentBase : public GMComponent {
 public:
  ControllerComponentBase() : GMComponent("") {}

  // Everything the host hands a new controller (set once, before initialize()).
  struct Binding {
    GameManager* gameManager = nullptr;
    Robot* robot = nullptr;
    std::string name;                       // the controller's name (the component's name)
    ParamMap params;                        // <Param> values by name (thesis 5.2.1 "hashmap")
    std::map<std::string, int> paramLines;  // the line of each <Param>
    std::string outputDir;                  // the run's output folder (--output)
    std::uint64_t seed = 0;                 // derived from (run seed, controller name)
    std::string scenarioFile;               // for error messages
    int line = 0;                           // line of the <Controller> element
  };
  void bind(Binding binding) {
    binding_ = std::move(binding);
    setName(binding_.name);
    rng_.reseed(binding_.seed);
  }

  // Called once after bind(), before the Start message; read parameters here
  // and throw annevo::UserError (see paramError) for bad ones.
  virtual void initialize() {}
  void ProcessMessage(const Message&) override {}

  const std::string& controllerName() const { return binding_.name; }
  GameManager& gameManager() const { return *binding_.gameManager; }
  Robot& robot() const { return *binding_.robot; }
  const std::string& robotName() const { return binding_.robot->name(); }

  // Pose of the robot in the scene (thesis: read and write position and orientation).
  Pose pose() const { return robot().pose(); }
  void setPose(const Pose& p) { robot().setPose(p); }
  void resetPose() { robot().resetPose(); }

  // Sensors, actuators and connectors.
  const Sensor* sensor(const std::string& sensorName) const { return robot().findSensor(sensorName); }
  void setWheelSpeeds(double left, double right) { robot().setWheelSpeeds(left, right); }
  bool connect(std::size_t connector) { return robot().connect(connector); }
  void disconnect(std::size_t connector) { robot().disconnect(connector); }

  // Communication: delivered to the controllers of robot `receiver` within
  // this tick, when it is at most <World messageRange> away (default 1 m,
  // chassis centre to centre; "inf" = everywhere), else dropped. For packets
  // with line of sight, noise and losses, use a range-and-bearing device
  // (Robot::setRabData, docs/robots.md).
  void sendToRobot(const std::string& receiver, const std::string& topic, const std::string& payload) {
    Message m;
    m.type = MessageType::RobotMessage;
    m.robot = receiver;
    m.sender = robotName();
    m.topic = topic;
    m.payload = payload;
    m.tick = gameManager().tick();
    m.time = gameManager().time();
    gameManager().sendMessage(m);
  }

  // Parameters (thesis figure 5.2 <Param name value>): the text as written,
  // and where it was written.
  const ParamMap& params() const { return binding_.params; }
  annevo::ParamOrigin paramOrigin() const {
    return annevo::ParamOrigin{"controller '" + binding_.name + "'",
                               binding_.scenarioFile,
                               binding_.line,
                               binding_.paramLines,
                               "parameter",
                               {}};
  }
  // The parameters parsed by `specs` (see above): every declared one has a
  // value, given or default; anything undeclared is an error.
  annevo::ParamSet parameters(const std::vector<annevo::ParamSpec>& specs) const {
    return annevo::parseParams(specs, binding_.params, paramOrigin());
  }
  // A UserError at parameter `key` (its <Param>'s line) for what no spec can
  // check alone (a sensor the robot lacks, a combination of values).
  annevo::UserError paramError(const std::string& key, const std::string& expected, const std::string& got) const {
    return paramOrigin().error(key, "parameter " + key + " = \"" + got + "\": expected " + expected);
  }

  // What an evolving controller reports for the host's progress line
  // (swarmsim --progress): evaluations made, the algorithm's completed
  // generations, the best fitness so far and the last evaluation's fitness.
  // Controllers that do not evolve keep the default (nothing to report).
  struct EvolutionStatus {
    std::uint64_t evaluations = 0;
    std::uint64_t generation = 0;
    std::optional<double> best, last;
  };
  virtual std::optional<EvolutionStatus> evolutionStatus() const { return std::nullopt; }

  // The run's output folder and this controller's own seeded generator.
  const std::string& outputDir() const { return binding_.outputDir; }
  annevo::Rng& rng() { return rng_; }

  const Binding& binding() const { return binding_; }

 private:
  Binding binding_;
  annevo::Rng rng_;
};

}  // namespace sim
