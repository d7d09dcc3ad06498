// swarmsim host internals — robot models in ODE (docs/robots.md).
//
// A robot is a chassis body (cylinder for the e-puck, box for the cubic robot)
// with two wheels on hinge joints driven as velocity motors (dParamVel, torque
// limited by dParamFMax), two frictionless caster spheres fixed to the
// chassis, its sensors, and (cubic robot) four docking connectors.
#pragma once

#include <ode/ode.h>

#include <memory>
#include <string>
#include <vector>

#include "annevo/rng.h"
#include "sim/arena.h"
#include "sim/robot.h"
#include "simulation.h"
#include "world.h"

namespace sim::detail {

class RobotBody;

// The fixed description of a robot type (STYLE.md 2: the model).
struct RobotModel {
  std::string type;
  bool boxChassis = false;
  double radius = 0.0375;                                              // cylinder chassis, m
  Vec3 boxSize;                                                        // box chassis, m
  double height = 0.045;                                               // chassis height, m
  double clearance = 0.006;                                            // chassis bottom above the floor, m
  double chassisMass = 0.17;                                           // kg
  double wheelRadius = 0.0205, wheelWidth = 0.004, wheelMass = 0.015;  // m, m, kg
  double axleLength = 0.053;                                           // m, between the wheel centres
  double maxWheelSpeed = 6.28;                                         // rad/s
  double motorTorque = 0.05;                                           // N m, dParamFMax of each wheel motor
  double casterRadius = 0.003, casterOffset = 0.025;                   // m; casters at x = +-offset
  Color color{0.2, 0.6, 0.25};
  struct Connector {
    Vec3 position, normal;
  };  // chassis frame
  std::vector<Connector> connectors;
  std::vector<SensorSpec> defaultSensors;
  double chassisZ() const { return clearance + height / 2; }
  double halfExtentX() const { return boxChassis ? boxSize.x / 2 : radius; }
};

// The model of a type name; nullptr when unknown.
const RobotModel* robotModel(const std::string& type);

// A sensor group (sim::Sensor) that updates itself from the world.
class RangeAndBearing;

class SensorImpl : public Sensor {
 public:
  SensorImpl(std::string name, std::string kind) : name_(std::move(name)), kind_(std::move(kind)) {}
  const std::string& name() const override { return name_; }
  const std::string& kind() const override { return kind_; }
  const std::vector<double>& values() const override { return values_; }
  double stamp() const override { return stamp_; }
  void setStamp(double time) { stamp_ = time; }
  virtual void update(PhysicsWorld& world, const RobotBody& robot, annevo::Rng& rng, std::uint64_t tick) = 0;
  virtual void appendRays(std::vector<SensorRay>&) const {}
  bool recordRays = false;
  // Checkpoints: the latest values and their stamp (sensors.cpp).
  virtual void saveState(annevo::StateWriter& out) const;
  virtual void loadState(annevo::StateReader& in);

 protected:
  std::string name_, kind_;
  std::vector<double> values_;
  double stamp_ = 0.0;
};

// Throws annevo::UserError (with spec.line) for a bad sensor type or setting.
std::unique_ptr<SensorImpl> makeSensor(const SensorSpec& spec, const RobotModel& model, const std::string& file);

class RobotBody : public Robot {
 public:
  RobotBody(PhysicsWorld& world, const RobotModel& model, const RobotSpec& spec, int serial, const std::string& file);
  ~RobotBody() override;

  const std::string& name() const override { return name_; }
  const std::string& type() const override { return model_.type; }
  double clock() const override { return clock_; }
  Pose pose() const override;
  void setPose(const Pose& pose) override;
  Pose startPose() const override { return start_; }
  std::size_t sensorCount() const override { return sensors_.size(); }
  const Sensor& sensor(std::size_t index) const override { return *sensors_.at(index); }
  void setWheelSpeeds(double left, double right) override;
  double leftWheelSpeed() const override { return targetLeft_; }
  double rightWheelSpeed() const override { return targetRight_; }
  double maxWheelSpeed() const override { return model_.maxWheelSpeed; }
  double wheelRadius() const override { return model_.wheelRadius; }
  double axleLength() const override { return model_.axleLength; }
  std::size_t connectorCount() const override { return model_.connectors.size(); }
  bool connect(std::size_t index) override;
  void disconnect(std::size_t index) override;
  std::string connectedTo(std::size_t index) const override;
  std::size_t rabPayloadBytes() const override;
  bool setRabData(std::span<const std::uint8_t> data) override;

  // Host side.
  void setPeers(const std::vector<std::unique_ptr<RobotBody>>* peers) { peers_ = peers; }
  void applyActuators();
  // Reads every sensor at `tick`, simulated time `time` (the robot's clock).
  void updateSensors(annevo::Rng& rng, std::uint64_t tick, double time);
  void releaseConnectors();
  int serial() const { return serial_; }
  dBodyID chassis() const { return chassis_; }
  const RobotModel& model() const { return model_; }
  // Chassis-frame point / direction to world.
  void toWorld(const Vec3& local, dVector3 out) const;
  void dirToWorld(const Vec3& local, dVector3 out) const;
  void appendDrawItems(std::vector<DrawItem>& items) const;
  void appendRays(std::vector<SensorRay>& rays) const;
  void setRecordRays(bool on);
  PhysicsWorld& world() const { return world_; }

  // Checkpoints (docs/checkpoints.md): the bodies, wheel targets, clock and
  // sensors. Docking links are saved as partner names and restored by
  // restoreLinks() once every robot of the scene is in place.
  void saveState(annevo::StateWriter& out) const;
  void loadState(annevo::StateReader& in);
  void restoreLinks(annevo::StateReader& in);
  void saveLinks(annevo::StateWriter& out) const;

 private:
  struct Link {
    RobotBody* partner = nullptr;
    std::size_t partnerConnector = 0;
    dJointID joint = nullptr;
  };
  PhysicsWorld& world_;
  RobotModel model_;
  std::string name_;
  Pose start_;
  int serial_;
  Color color_;
  dBodyID chassis_ = nullptr, wheelL_ = nullptr, wheelR_ = nullptr;
  dGeomID chassisGeom_ = nullptr, wheelGeomL_ = nullptr, wheelGeomR_ = nullptr;
  dGeomID casterF_ = nullptr, casterB_ = nullptr;
  dJointID hingeL_ = nullptr, hingeR_ = nullptr;
  double targetLeft_ = 0.0, targetRight_ = 0.0;
  double clock_ = 0.0;
  std::vector<std::unique_ptr<SensorImpl>> sensors_;
  RangeAndBearing* rab_ = nullptr;  // the range-and-bearing device among sensors_, if any
  std::vector<Link> links_;
  const std::vector<std::unique_ptr<RobotBody>>* peers_ = nullptr;
};

}  // namespace sim::detail
