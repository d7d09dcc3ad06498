// controllers::AnnDriver — drives a robot with an RTNN (thesis 5.3.3).
//
// Every tick:
//   1. read the robot's sensors named in the input map (and the virtual food
//      sensor), each value x becoming x * scale + shift (a range [lo, hi] is
//      the mapping onto [-1, 1]: scale = 2 / (hi - lo), shift = -1 - lo * scale);
//   2. step the network netStepsPerTick times (thesis RTNN::timestep) with the
//      inputTiming of the pole tasks (default immediate, docs/rtnn.md);
//   3. output k becomes wheel k's speed o * scale + shift, clamped to the
//      robot's [-max, max] (thesis conclusion: outputs must be scaled into the
//      actuators' ranges).
//
// The map sensors/actuators <-> inputs/outputs is set by <Param> values
// (docs/plugin.md):
//   inputs            comma list of groups: a sensor name (all its values, e.g.
//                     "ir"), "NAME:K" (value K of sensor NAME), "food" (the
//                     virtual food sensor, food.sectors values) or "bias" (a
//                     constant 1: without it a network sees all zeros in free
//                     space and cannot move). Default "ir,bias".
//   input.G.scale / input.G.shift / input.G.range = "lo,hi"   per group G
//                     (defaults by sensor kind: infrared 1/4095 -> [0, 1],
//                     ground and camera 1, food 1; shift 0)
//   food.camera (camera), food.color ("0.5 0 0.5"), food.tolerance (0.1),
//   food.range ("0,1"), food.sectors (1: SenseFood over the whole image; k:
//                     k inputs, one per k-th of the image, left to right)
//   output.scale (the robot's max wheel speed), output.shift (0), or
//   output.range = "lo,hi" (network output lo -> -max, hi -> +max)
//   netStepsPerTick   (1)
//   inputTiming       immediate (a direct link answers this tick's sensors) | latched
// Outputs: 2 — left wheel, right wheel.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ann/nn_io.h"
#include "ann/rtnn.h"
#include "annevo/error.h"
#include "sim/robot.h"
#include "sim/types.h"

namespace controllers {

// Builds the UserError for parameter `key` (file and line of the <Controller>).
using ParamErrorFn = std::function<annevo::UserError(const std::string& key, const std::string& expected,
                                                     const std::string& got)>;

// One group of network inputs read from one source.
struct InputGroup {
  std::string source;            // sensor name, "food" or "bias"
  std::optional<std::size_t> index;  // one value of the sensor; nullopt = all
  std::size_t count = 0;         // network inputs this group gives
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

  // Whether `key` is one of the driver's parameters (inputs, input.*, output.*,
  // food.*, netStepsPerTick, inputTiming).
  static bool isDriverParam(const std::string& key);
  // Reads the driver's parameters from `params` for `robot` (the defaults
  // depend on its sensors and maximum wheel speed). Unknown driver keys, bad
  // values and sensors the robot lacks raise the error of `error`.
  static DriverConfig fromParams(const sim::ParamMap& params, const sim::Robot& robot, const ParamErrorFn& error);
};

class AnnDriver {
 public:
  explicit AnnDriver(DriverConfig config) : config_(std::move(config)) {}

  const DriverConfig& config() const { return config_; }
  std::size_t inputCount() const { return config_.inputCount(); }

  // The network to drive with (copied; neuron states reset). It must have
  // inputCount() inputs and 2 outputs (programmer error otherwise).
  void setNetwork(const ann::RTNN& net);
  const ann::RTNN& network() const { return net_; }

  // Step 1: the network inputs for the robot's current sensor readings.
  void readInputs(const sim::Robot& robot, std::vector<double>& inputs) const;
  // Step 3: wheel speeds (rad/s) for network outputs, clamped to +-maxSpeed.
  std::pair<double, double> mapOutputs(double out0, double out1, double maxSpeed) const;
  // One tick: steps 1-3, sets the robot's wheel speeds and returns them.
  std::pair<double, double> tick(sim::Robot& robot);

 private:
  DriverConfig config_;
  ann::RTNN net_;
  std::vector<double> in_, out_;
};

// Helpers for parameter values (also used by RobotController and the food component).
namespace paramtext {
std::optional<double> number(const std::string& text);
// "lo,hi" with lo < hi.
std::optional<std::pair<double, double>> range(const std::string& text);
// "r g b", each in [0, 1].
std::optional<sim::Color> color(const std::string& text);
std::optional<bool> boolean(const std::string& text);
}  // namespace paramtext

}  // namespace controllers
