// swarmsim SDK — SimulationArenaComponent (thesis 5.2.1): controls an
// experiment. It gives access to the robots in the scene, adds or removes
// robots and controllers even during an experiment, resets the scene, loads a
// new scene file, or clears the scene of all robots and controllers.
//
// Changes that destroy something (remove, clear, load) requested while a
// message is being delivered take effect at the end of that tick's message
// delivery, before the physics step, so no component loses its robot or its
// controller in the middle of a message. Outside message delivery they take
// effect at once.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/game_manager.h"
#include "sim/types.h"

namespace sim {

// What addRobot needs: the same fields as a <Robot> element.
struct SensorSpec {
  std::string type;   // "infrared" | "camera" | "ground"
  std::string name;   // unique on the robot; default = type
  ParamMap settings;  // attributes of the <Sensor> element other than type/name
  int line = 0;       // scenario line, for error messages
};

struct RobotSpec {
  std::string type = "epuck";  // "epuck" | "cubic"
  std::string name;
  Pose pose;
  bool hasColor = false;
  Color color;
  // Empty = the robot type's default outfit (docs/robots.md).
  std::vector<SensorSpec> sensors;
  // Its controller runs outside swarmsim (annevo-robot through ROS): with
  // swarmsim --ros the robot's sensors are published and its wheels take
  // cmd_vel, and its <Controller> elements are not run (docs/real-robot.md).
  bool external = false;
  int line = 0;
};

struct ControllerSpec {
  std::string name;            // unique; the component's name
  std::string type;            // "Scripted" | "Plugin:PATH" | "" (className already registered)
  std::string className;       // the registered controller type to create
  std::string robotToControl;  // robot name
  std::string libraryPath;     // resolved plugin file for "Plugin:PATH" (absolute)
  bool resolved = false;       // type checked and libraryPath found (by the scenario parser or addController)
  ParamMap params;
  std::map<std::string, int> paramLines;  // the scenario line of each <Param>, when read from a file
  int line = 0;
};

class SimulationArenaComponent : public GMComponent {
 public:
  static constexpr const char* kName = "SimulationArena";
  SimulationArenaComponent() : GMComponent(kName) {}

  virtual std::vector<Robot*> robots() const = 0;
  // Adds a robot at spec.pose (its start pose); throws annevo::UserError when
  // the name is taken or the type or a sensor setting is unknown.
  virtual Robot& addRobot(const RobotSpec& spec) = 0;
  // Removes the robot and the controllers controlling it.
  virtual void removeRobot(const std::string& robotName) = 0;
  // Creates the controller (built-in or from its plugin), binds it to its robot,
  // calls initialize(). Throws annevo::UserError for an unknown type or robot.
  virtual ControllerComponentBase& addController(const ControllerSpec& spec) = 0;
  virtual void removeController(const std::string& controllerName) = 0;
  // Every robot back to its start pose at rest, connectors released, the
  // scenario's movable boxes back in place; then a Reset message.
  virtual void resetScene() = 0;
  // Replaces map, robots and controllers by those of a scenario file (its
  // plugins are loaded if new); components added by plugins stay.
  virtual void loadScene(const std::string& scenarioFile) = 0;
  // Removes every robot and controller.
  virtual void clear() = 0;
};

}  // namespace sim
