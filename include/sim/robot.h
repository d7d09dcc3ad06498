// swarmsim SDK — the robot backend: what a controller sees of its robot: pose,
// named sensors with value ranges and read timestamps, actuators (two
// velocity-controlled wheels with a speed limit), a clock and docking
// connectors (thesis 5.2.1 ControllerComponentBase: "read and write the
// robot's position and orientation, access the robot's sensors, actuators and
// connectors"). swarmsim's simulated robots implement it, and so does
// annevo-robot's ROS backend (docs/real-robot.md): a controller written
// against it cannot tell which one it runs on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/types.h"

namespace sim {

// One packet a range-and-bearing device received this tick (docs/robots.md):
// what a robot within the sender's range, in line of sight, broadcast on the
// tick before, with where it came from as the receiver measured it.
struct RabPacket {
  std::string sender;              // the sending robot's name
  double range = 0.0;              // m, device to device, with the configured noise
  double bearing = 0.0;            // rad, of the sender in the receiver's frame: 0 ahead, positive to the left
  std::vector<std::uint8_t> data;  // the sender's payload (its device's bytes per tick)
};

// One sensor group of a robot (a ring of infrared sensors, a linear camera, the
// ground sensors). Readings are those of the latest completed tick.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual const std::string& name() const = 0;  // unique on its robot, e.g. "ir"
  virtual const std::string& kind() const = 0;  // "infrared" | "camera" | "ground" | "range-and-bearing"
  // infrared: one raw reading per sensor (0..4095, larger = nearer);
  // ground: one brightness per sensor (0 = black .. 1 = white);
  // range-and-bearing: per sector around the robot (sector 0 ahead, then
  // counter-clockwise), 1 - range / maximum range of the nearest sender heard
  // in it (0 = none);
  // camera: r, g, b of every pixel, pixel 0 leftmost (3 values a pixel).
  virtual const std::vector<double>& values() const = 0;
  // camera: the pixels, leftmost first; other sensors: empty.
  virtual std::span<const Color> pixels() const { return {}; }
  // range-and-bearing: the packets received this tick, in the order of the
  // senders in the scenario; other sensors: empty.
  virtual std::span<const RabPacket> packets() const { return {}; }
  // The range of every value (infrared [0, 4095], ground and camera [0, 1]).
  virtual ValueRange range() const = 0;
  // When the latest values were measured, in seconds on the robot's clock
  // (Robot::clock(): simulated time in swarmsim, the message stamp on ROS).
  virtual double stamp() const = 0;
};

class Robot {
 public:
  virtual ~Robot() = default;

  virtual const std::string& name() const = 0;  // stable id from the scenario
  virtual const std::string& type() const = 0;  // "epuck" | "cubic"

  // The robot's clock, s: simulated time in swarmsim, ROS time (wall or
  // /clock) on a robot.
  virtual double clock() const = 0;

  // Pose of the chassis; setPose teleports the robot (velocities zeroed). A
  // real robot knows no pose: its backend throws annevo::UserError.
  virtual Pose pose() const = 0;
  virtual void setPose(const Pose& pose) = 0;
  // The pose the scenario (or addRobot) gave; resetPose() = setPose(startPose()).
  virtual Pose startPose() const = 0;
  void resetPose() { setPose(startPose()); }

  // Sensors in the order the scenario lists them.
  virtual std::size_t sensorCount() const = 0;
  virtual const Sensor& sensor(std::size_t index) const = 0;
  // The index of the sensor named `sensorName` (a stable id) in sensor(i), if any.
  std::optional<std::size_t> sensorIndex(const std::string& sensorName) const {
    for (std::size_t i = 0; i < sensorCount(); ++i)
      if (sensor(i).name() == sensorName) return i;
    return std::nullopt;
  }
  const Sensor* findSensor(const std::string& sensorName) const {
    const std::optional<std::size_t> i = sensorIndex(sensorName);
    return i ? &sensor(*i) : nullptr;
  }

  // Differential drive: target angular speeds of the left and right wheel in
  // rad/s (positive drives forward), clamped to +-maxWheelSpeed(). The motors
  // (torque-limited) follow from the next physics step on.
  virtual void setWheelSpeeds(double left, double right) = 0;
  virtual double leftWheelSpeed() const = 0;   // the target last set, rad/s
  virtual double rightWheelSpeed() const = 0;  // the target last set, rad/s
  virtual double maxWheelSpeed() const = 0;    // rad/s
  virtual double wheelRadius() const = 0;      // m
  virtual double axleLength() const = 0;       // m, distance between the wheels

  // Range-and-bearing: the payload the robot's device broadcasts on every
  // tick from the next one on, until set again (as the e-puck's board and
  // ARGoS's actuator do). At most rabPayloadBytes() bytes; shorter data is
  // padded with zeros. Returns false, and sends nothing, when the robot has no
  // such device or the data is too long.
  virtual std::size_t rabPayloadBytes() const { return 0; }
  virtual bool setRabData(std::span<const std::uint8_t> /*data*/) { return false; }

  // Docking connectors (the cubic robot has 4: 0 front, 1 left, 2 back,
  // 3 right). connect(i) attaches connector i to another robot's free
  // connector when both face each other and are close; returns whether it did.
  virtual std::size_t connectorCount() const { return 0; }
  virtual bool connect(std::size_t /*index*/) { return false; }
  virtual void disconnect(std::size_t /*index*/) {}
  // "robot:connector" of the partner, or "" when free.
  virtual std::string connectedTo(std::size_t /*index*/) const { return {}; }
};

}  // namespace sim
