// controllers::AnnDriver (thesis 5.3.3); the algorithm is in the header.
#include "controllers/ann_driver.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "controllers/virtual_sensors.h"

namespace controllers {

namespace {

using annevo::ParamSpec;

constexpr double kBig = 1e9;  // bound of scales and shifts

bool isDriverKey(const std::string& key) {
  return key == "inputs" || key == "netStepsPerTick" || key == "inputTiming" || key.rfind("input.", 0) == 0 ||
         key.rfind("output.", 0) == 0 || key.rfind("food.", 0) == 0;
}

ParamSpec inputsSpec() {
  return ParamSpec::text("inputs", "ir,bias",
                         "network inputs: comma list of sensor names, NAME:K (value K of sensor NAME), food, bias");
}

// The groups of an `inputs` list, as written ("ir", "ir:3", "food", "bias").
std::vector<std::string> groupNames(const std::string& list, const annevo::ParamOrigin& origin) {
  std::vector<std::string> names;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = list.find(',', from);
    const std::string item(annevo::trimmed(list.substr(from, comma == std::string::npos ? comma : comma - from)));
    if (item.empty())
      throw origin.error(
          "inputs", "parameter inputs = \"" + list + "\": expected a comma list of sensor names, NAME:K, food or bias");
    names.push_back(item);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return names;
}

// The default scale of a sensor's values: its range onto [0, 1].
double defaultScale(const sim::Sensor& s) { return 1.0 / (s.range().hi - s.range().lo); }

}  // namespace

std::size_t DriverConfig::inputCount() const {
  std::size_t n = 0;
  for (const InputGroup& g : inputs) n += g.count;
  return n;
}

std::vector<ParamSpec> DriverConfig::listingSpecs() { return specs(2 * M_PI, {{"G", 1.0}}); }

std::vector<ParamSpec> DriverConfig::specs(double max, const std::vector<std::pair<std::string, double>>& groups) {
  const FoodSensorConfig food;
  std::vector<ParamSpec> s = {
      inputsSpec(),
      ParamSpec::integer("netStepsPerTick", 1, 1, 100, "RTNN timesteps per tick"),
      ParamSpec::choice("inputTiming", "immediate", {"immediate", "latched"},
                        "immediate: a direct link answers this tick's sensors; latched: one timestep later"),
      ParamSpec::real("output.scale", max, -kBig, kBig, "wheel speed = output x scale + shift (default: max speed)"),
      ParamSpec::real("output.shift", 0.0, -kBig, kBig, "wheel speed = output x scale + shift"),
      ParamSpec::range("output.range", {-1.0, 1.0}, -kBig, kBig,
                       "network outputs lo..hi onto -max..max wheel speed (instead of scale/shift)"),
      ParamSpec::text("food.camera", food.camera, "the camera the virtual food sensor reads"),
      ParamSpec::color("food.color", {food.color.r, food.color.g, food.color.b}, "the colour of food"),
      ParamSpec::real("food.tolerance", food.tolerance, 0.0, 1.0, "per-channel colour tolerance of a food pixel"),
      ParamSpec::range("food.range", {food.lo, food.hi}, -kBig, kBig, "the food sensor's value for none..all pixels"),
      ParamSpec::integer("food.sectors", 1, 1, 64, "food inputs: one per k-th of the image, left to right"),
  };
  for (const auto& [g, scale] : groups) {
    s.push_back(ParamSpec::real("input." + g + ".scale", scale, -kBig, kBig,
                                "input = value x scale + shift (default: the sensor's range onto [0, 1])"));
    s.push_back(ParamSpec::real("input." + g + ".shift", 0.0, -kBig, kBig, "input = value x scale + shift"));
    s.push_back(ParamSpec::range("input." + g + ".range", {-1.0, 1.0}, -kBig, kBig,
                                 "sensor values lo..hi onto inputs -1..1 (instead of scale/shift)"));
  }
  return s;
}

DriverConfig DriverConfig::take(annevo::ParamMap& params, const sim::Robot& robot, const annevo::ParamOrigin& origin) {
  annevo::ParamMap text;
  for (auto it = params.begin(); it != params.end();) {
    if (isDriverKey(it->first)) {
      text.insert(*it);
      it = params.erase(it);
    } else {
      ++it;
    }
  }
  // The groups first: the other keys depend on them.
  const auto [groupsSet, rest] = annevo::parseKnown({inputsSpec()}, text, origin);
  const std::string list = groupsSet.getString("inputs");
  const std::vector<std::string> names = groupNames(list, origin);
  std::vector<std::pair<std::string, double>> groups;
  for (const std::string& g : names) {
    const std::string source = g.substr(0, g.find(':'));
    const sim::Sensor* sensor = source == "bias" || source == "food" ? nullptr : robot.findSensor(source);
    groups.emplace_back(g, sensor ? defaultScale(*sensor) : 1.0);
  }
  std::vector<ParamSpec> specs = DriverConfig::specs(robot.maxWheelSpeed(), groups);
  specs.erase(specs.begin());  // inputs, read above
  const annevo::ParamSet p = annevo::parseParams(specs, rest, origin);
  auto either = [&](const std::string& base) {
    if (p.wasGiven(base + "range") && (p.wasGiven(base + "scale") || p.wasGiven(base + "shift")))
      throw origin.error(base + "range", "parameter " + base + "range: expected either " + base + "range or " + base +
                                             "scale/shift, not both");
  };

  DriverConfig c;
  // The virtual food sensor.
  c.food.camera = p.getString("food.camera");
  const auto color = p.getColor("food.color");
  c.food.color = {color[0], color[1], color[2]};
  c.food.tolerance = p.getDouble("food.tolerance");
  std::tie(c.food.lo, c.food.hi) = p.getRange("food.range");
  c.food.sectors = static_cast<std::size_t>(p.getInt("food.sectors"));

  // Input groups, resolved to the robot's sensor indices.
  for (const std::string& name : names) {
    InputGroup g;
    g.name = name;
    const auto colon = name.find(':');
    const std::string source = name.substr(0, colon);
    if (source == "bias") {
      if (colon != std::string::npos)
        throw origin.error("inputs", "input group " + name + ": expected bias without an index");
      g.kind = InputGroup::Kind::Bias;
      g.count = 1;
    } else if (source == "food") {
      if (colon != std::string::npos)
        throw origin.error("inputs", "input group " + name + ": expected food without an index (see food.sectors)");
      const std::optional<std::size_t> cam = robot.sensorIndex(c.food.camera);
      if (!cam || robot.sensor(*cam).kind() != "camera")
        throw origin.error("inputs", "parameter inputs = \"" + list + "\": expected a camera named '" + c.food.camera +
                                         "' on robot '" + robot.name() + "' for food");
      g.kind = InputGroup::Kind::Food;
      g.sensor = *cam;
      g.count = c.food.sectors;
    } else {
      const std::optional<std::size_t> index = robot.sensorIndex(source);
      if (!index)
        throw origin.error("inputs", "parameter inputs = \"" + list + "\": expected a sensor of robot '" +
                                         robot.name() + "', got '" + source + "'");
      g.sensor = *index;
      const std::size_t n = robot.sensor(*index).values().size();
      if (colon != std::string::npos) {
        const std::optional<long long> k = annevo::parseInteger(name.substr(colon + 1));
        if (!k || *k < 0 || *k >= static_cast<long long>(n))
          throw origin.error("inputs",
                             "input group " + name + ": expected NAME:K with K in 0.." + std::to_string(n ? n - 1 : 0));
        g.index = static_cast<std::size_t>(*k);
        g.count = 1;
      } else {
        g.count = n;
      }
    }
    const std::string base = "input." + name + ".";
    either(base);
    g.scale = p.getDouble(base + "scale");
    g.shift = p.getDouble(base + "shift");
    if (p.wasGiven(base + "range")) {
      // [lo, hi] -> [-1, 1]
      const auto [lo, hi] = p.getRange(base + "range");
      g.scale = 2.0 / (hi - lo);
      g.shift = -1.0 - lo * g.scale;
    }
    c.inputs.push_back(g);
  }

  // Outputs -> wheels.
  either("output.");
  const double max = robot.maxWheelSpeed();
  double scale = p.getDouble("output.scale"), shift = p.getDouble("output.shift");
  if (p.wasGiven("output.range")) {
    // [lo, hi] -> [-max, max]
    const auto [lo, hi] = p.getRange("output.range");
    scale = 2.0 * max / (hi - lo);
    shift = -max - lo * scale;
  }
  for (int k = 0; k < 2; ++k) c.outputScale[k] = scale, c.outputShift[k] = shift;
  c.netStepsPerTick = static_cast<int>(p.getInt("netStepsPerTick"));
  c.inputTiming = *ann::parseInputTiming(p.getString("inputTiming"));
  return c;
}

void AnnDriver::setNetwork(const ann::RTNN& net) {
  setNetwork(std::make_shared<const ann::CompiledNet>(ann::compile(net)));
}

void AnnDriver::setNetwork(std::shared_ptr<const ann::CompiledNet> net) {
  assert(net && net->inputs == inputCount() && net->outputs == DriverConfig::kOutputs);
  net_ = std::move(net);
  state_.reset(*net_);
  in_.assign(net_->inputs, 0.0);
  out_.assign(net_->outputs, 0.0);
}

void AnnDriver::readInputs(const sim::Robot& robot, std::vector<double>& inputs) const {
  inputs.clear();
  for (const InputGroup& g : config_.inputs) {
    switch (g.kind) {
      case InputGroup::Kind::Bias:
        inputs.push_back(1.0 * g.scale + g.shift);
        break;
      case InputGroup::Kind::Food: {
        const auto px = robot.sensor(g.sensor).pixels();
        const std::size_t k = config_.food.sectors;
        for (std::size_t s = 0; s < k; ++s) {
          const std::size_t from = px.size() * s / k, to = px.size() * (s + 1) / k;
          const double v = VirtualSensors::SenseFood(px.subspan(from, to - from), config_.food.color,
                                                     config_.food.tolerance, config_.food.lo, config_.food.hi);
          inputs.push_back(v * g.scale + g.shift);
        }
        break;
      }
      case InputGroup::Kind::Sensor: {
        const std::vector<double>& v = robot.sensor(g.sensor).values();
        if (g.index) {
          inputs.push_back(v[*g.index] * g.scale + g.shift);
        } else {
          for (double x : v) inputs.push_back(x * g.scale + g.shift);
        }
        break;
      }
    }
  }
}

std::pair<double, double> AnnDriver::mapOutputs(double out0, double out1, double maxSpeed) const {
  auto wheel = [&](double o, int k) {
    const double w = o * config_.outputScale[k] + config_.outputShift[k];
    if (!std::isfinite(w)) return 0.0;  // a diverged network stands still
    return std::clamp(w, -maxSpeed, maxSpeed);
  };
  return {wheel(out0, 0), wheel(out1, 1)};
}

std::pair<double, double> AnnDriver::tick(sim::Robot& robot) {
  readInputs(robot, in_);
  for (int s = 0; s < config_.netStepsPerTick; ++s) ann::step(*net_, state_, in_, out_, config_.inputTiming);
  const auto speeds = mapOutputs(out_[0], out_[1], robot.maxWheelSpeed());
  robot.setWheelSpeeds(speeds.first, speeds.second);
  return speeds;
}

void AnnDriver::saveState(annevo::StateWriter& out) const {
  out.tag("driver");
  for (const std::vector<double>* v : {&state_.current, &state_.next}) {
    out.count(v->size());
    for (double x : *v) out.f64(x);
  }
}

void AnnDriver::loadState(annevo::StateReader& in) {
  in.tag("driver");
  for (std::vector<double>* v : {&state_.current, &state_.next}) {
    const std::size_t at = in.position();
    const std::size_t n = in.count(v->size());
    if (n != v->size()) in.failAt(at, std::to_string(v->size()) + " neuron states", std::to_string(n));
    for (double& x : *v) x = in.f64();
  }
}

}  // namespace controllers
