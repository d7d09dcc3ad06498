// A robot with fixed sensor readings, for the driver tests (no physics).
#pragma once

#include <string>
#include <vector>

#include "sim/robot.h"

namespace ctest {

class FakeSensor : public sim::Sensor {
 public:
  FakeSensor(std::string name, std::string kind, std::vector<double> values, std::vector<sim::Color> pixels = {})
      : name_(std::move(name)), kind_(std::move(kind)), values_(std::move(values)), pixels_(std::move(pixels)) {}
  const std::string& name() const override { return name_; }
  const std::string& kind() const override { return kind_; }
  const std::vector<double>& values() const override { return values_; }
  std::span<const sim::Color> pixels() const override { return pixels_; }
  // As the simulator's sensors: raw infrared readings 0..4095, others 0..1.
  sim::ValueRange range() const override {
    return kind_ == "infrared" ? sim::ValueRange{0, 4095} : sim::ValueRange{0, 1};
  }
  double stamp() const override { return 0.0; }

 private:
  std::string name_, kind_;

 public:
  std::vector<double> values_;

 private:
  std::vector<sim::Color> pixels_;
};

class FakeRobot : public sim::Robot {
 public:
  const std::string& name() const override { return name_; }
  const std::string& type() const override { return type_; }
  double clock() const override { return 0.0; }
  sim::Pose pose() const override { return pose_; }
  void setPose(const sim::Pose& p) override { pose_ = p; }
  sim::Pose startPose() const override { return {}; }
  std::size_t sensorCount() const override { return sensors.size(); }
  const sim::Sensor& sensor(std::size_t i) const override { return sensors[i]; }
  void setWheelSpeeds(double l, double r) override { left = l, right = r; }
  double leftWheelSpeed() const override { return left; }
  double rightWheelSpeed() const override { return right; }
  double maxWheelSpeed() const override { return max; }
  double wheelRadius() const override { return 0.0205; }
  double axleLength() const override { return 0.053; }

  std::vector<FakeSensor> sensors;
  double left = 0, right = 0, max = 6.0;

 private:
  std::string name_ = "fake", type_ = "epuck";
  sim::Pose pose_;
};

}  // namespace ctest
