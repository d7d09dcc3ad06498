// annevo-robot's ROS 1 backend: a sim::Robot whose sensors come in on topics
// and whose wheel speeds go out as a Twist on mobile_base/cmd_vel
// (ros_topics.h, docs/real-robot.md). A controller written against the SDK
// runs on it unchanged.
#pragma once

#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sim/arena.h"
#include "sim/robot.h"

namespace robot {

// The geometry the controller needs of a robot type (the simulator's models,
// docs/robots.md).
struct RobotGeometry {
  double wheelRadius, axleLength, maxWheelSpeed;  // m, m, rad/s
};
// The geometry of `type` ("epuck" | "cubic"); UserError otherwise.
RobotGeometry robotGeometry(const sim::RobotSpec& spec, const std::string& file);

class RosRobot : public sim::Robot {
 public:
  class TopicSensor;

  // Subscribes to the sensors of `spec` (its <Sensor> elements, or the type's
  // default outfit) and advertises cmd_vel, relative to `node`'s namespace.
  RosRobot(ros::NodeHandle& node, const sim::RobotSpec& spec, const std::string& file);
  ~RosRobot() override;

  const std::string& name() const override { return spec_.name; }
  const std::string& type() const override { return spec_.type; }
  double clock() const override { return ros::Time::now().toSec(); }
  // A robot knows no pose of its own: pose() is the robot file's start pose,
  // and setPose() is a UserError (a controller cannot carry a robot back).
  sim::Pose pose() const override { return spec_.pose; }
  void setPose(const sim::Pose& pose) override;
  sim::Pose startPose() const override { return spec_.pose; }
  std::size_t sensorCount() const override;
  const sim::Sensor& sensor(std::size_t index) const override;
  void setWheelSpeeds(double left, double right) override;
  double leftWheelSpeed() const override { return left_; }
  double rightWheelSpeed() const override { return right_; }
  double maxWheelSpeed() const override { return geometry_.maxWheelSpeed; }
  double wheelRadius() const override { return geometry_.wheelRadius; }
  double axleLength() const override { return geometry_.axleLength; }

  // Sends the wheel speeds last set as one Twist.
  void publishCommand();
  // Sets the wheels to 0 and sends that (several times, so it is not lost).
  void stopWheels();

  // The full names of every topic with the type it must have.
  std::vector<std::pair<std::string, std::string>> topics() const;
  // The first problem of a sensor message (wrong size, encoding), or "".
  std::string messageError() const;
  // Every sensor has had at least one message.
  bool allSensorsSeen() const;
  // The oldest stamp of the sensors' latest values (s, ROS time).
  double oldestStamp() const;
  // The name of the sensor with that stamp (for messages).
  std::string oldestSensor() const;

 private:
  sim::RobotSpec spec_;
  RobotGeometry geometry_;
  std::vector<std::unique_ptr<TopicSensor>> sensors_;
  ros::Publisher cmd_;
  double left_ = 0.0, right_ = 0.0;
  std::string file_;
};

}  // namespace robot
