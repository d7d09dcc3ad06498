// controllers::AnnDriver — drives a robot with an RTNN (thesis 5.3.3).
//
// Every tick:
//   1. read the robot's sensors named in the input map (and the virtual food
//      sensor), each value x becoming x * scale + shift (a range [lo, hi] is
//      the mapping onto [-1, 1]: scale = 2 / (hi - lo), shift = -1 - lo * scale);
//   2. step the network netStepsPerTick times (ann::step on the shared
//      compiled net with the driver's own state) with the inputTiming of the
//      pole tasks (default immediate, docs/rtnn.md);
//   3. output k becomes wheel k's speed o * scale + shift, clamped to the
//      robot's [-max, max] (thesis conclusion: outputs must be scaled into the
//      actuators' ranges).
//
// The map sensors/actuators <-> inputs/outputs is set by <Param> values
// (docs/plugin.md), declared in DriverConfig::specs():
//   inputs            comma list of groups: a sensor name (all its values, e.g.
//                     "ir"), "NAME:K" (value K of sensor NAME), "food" (the
//                     virtual food sensor, food.sectors values) or "bias" (a
//                     constant 1: without it a network sees all zeros in free
//                     space and cannot move). Default "ir,bias".
//   input.G.scale / input.G.shift / input.G.range = "lo,hi"   per group G
//                     (default: the sensor's value range onto [0, 1]:
//                     infrared 1/4095, ground and camera 1; food 1; shift 0)
//   food.camera (camera), food.color ("0.5 0 0.5"), food.tolerance (0.1),
//   food.range ("0,1"), food.sectors (1: SenseFood over the whole image; k:
//                     k inputs, one per k-th of the image, left to right)
//   output.scale (the robot's max wheel speed), output.shift (0), or
//   output.range = "lo,hi" (network output lo -> -max, hi -> +max)
//   netStepsPerTick   (1)
//   inputTiming       immediate (a direct link answers this tick's sensors) | latched
// Outputs: 2 — left wheel, right wheel.
// Sensors are resolved to indices when the driver is configured; a tick looks
// nothing up by name.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ann/nn_io.h"
#include "ann/rtnn.h"
#include "annevo/params.h"
#include "annevo/state_io.h"
#include "sim/robot.h"
#include "sim/types.h"

namespace controllers {

// One group of network inputs read from one source.
struct InputGroup {
  enum class Kind { Sensor, Food, Bias };
  std::string name;  // as written in `inputs`: "ir", "ir:3", "food", "bias"
  Kind kind = Kind::Sensor;
  std::size_t sensor = 0;            // Sensor: the robot's sensor index; Food: its camera's
  std::optional<std::size_t> index;  // one value of the sensor; nullopt = all
  std::size_t count = 0;             // network inputs this group gives
  double scale = 1.0, shift = 0.0;
};

struct FoodSensorConfig {
  std::string camera = "camera";
  sim::Color color{0.5, 0.0, 0.5};
  double tolerance = 0.1;
  double lo = 0.0, hi = 1.0;
  std::size_t sectors = 1;
};

struct DriverConfig {
  std::vector<InputGroup> inputs;
  FoodSensorConfig food;
  double outputScale[2] = {1.0, 1.0};
  double outputShift[2] = {0.0, 0.0};
  int netStepsPerTick = 1;
  ann::InputTiming inputTiming = ann::InputTiming::Immediate;

  std::size_t inputCount() const;
  static constexpr std::size_t kOutputs = 2;

  // What each network input and output stands for, in order: "ir0".."ir7"
  // for a whole sensor, "ir3" for NAME:3, "bias", "food" (one sector) or
  // "food.left", "food.centre", "food.right" (food0.. beyond three sectors);
  // "wheel.left", "wheel.right". The names saved in .dot files and drawn in
  // pictures (driver_names.cpp; each unique and a valid ann neuron name).
  ann::NeuronNames neuronNames() const;

  // The driver's parameters for a robot whose wheels turn at most
  // `maxWheelSpeed` (output.scale's default), with input groups (name, default
  // scale) for input.G.scale|shift|range.
  static std::vector<annevo::ParamSpec> specs(double maxWheelSpeed,
                                              const std::vector<std::pair<std::string, double>>& groups);
  // The same for listings: an e-puck's wheels, one input group "G".
  static std::vector<annevo::ParamSpec> listingSpecs();
  // Takes the driver's parameters out of `params` (the rest is left for
  // others) and reads them for `robot`: bad values, sensors the robot lacks
  // and unknown input.* / output.* / food.* keys are UserErrors at `origin`.
  static DriverConfig take(annevo::ParamMap& params, const sim::Robot& robot, const annevo::ParamOrigin& origin);
};

class AnnDriver {
 public:
  explicit AnnDriver(DriverConfig config) : config_(std::move(config)) {}

  const DriverConfig& config() const { return config_; }
  std::size_t inputCount() const { return config_.inputCount(); }

  // The network to drive with, compiled once (or shared), neuron states reset.
  // It must have inputCount() inputs and 2 outputs (programmer error otherwise).
  void setNetwork(const ann::RTNN& net);
  void setNetwork(std::shared_ptr<const ann::CompiledNet> net);
  const ann::CompiledNet& network() const { return *net_; }

  // Step 1: the network inputs for the robot's current sensor readings.
  void readInputs(const sim::Robot& robot, std::vector<double>& inputs) const;
  // Step 3: wheel speeds (rad/s) for network outputs, clamped to +-maxSpeed.
  std::pair<double, double> mapOutputs(double out0, double out1, double maxSpeed) const;
  // One tick: steps 1-3, sets the robot's wheel speeds and returns them.
  std::pair<double, double> tick(sim::Robot& robot);

  // Checkpoints: the neuron states of the network set last (restored after
  // setNetwork() with the same network; UserError for states of another size).
  void saveState(annevo::StateWriter& out) const;
  void loadState(annevo::StateReader& in);

 private:
  DriverConfig config_;
  std::shared_ptr<const ann::CompiledNet> net_;
  ann::NetState state_;
  std::vector<double> in_, out_;
};

}  // namespace controllers
