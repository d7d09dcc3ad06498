// controllers::AnnDriver (thesis 5.3.3); the algorithm is in the header.
#include "controllers/ann_driver.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <sstream>

#include "controllers/virtual_sensors.h"

namespace controllers {

namespace paramtext {
std::optional<double> number(const std::string& text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || b == e || !std::isfinite(v)) return std::nullopt;
  return v;
}
std::optional<std::pair<double, double>> range(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return std::nullopt;
  auto lo = number(text.substr(0, comma)), hi = number(text.substr(comma + 1));
  if (!lo || !hi || !(*lo < *hi)) return std::nullopt;
  return std::make_pair(*lo, *hi);
}
std::optional<sim::Color> color(const std::string& text) {
  std::istringstream is(text);
  std::string a, b, c, extra;
  if (!(is >> a >> b >> c) || (is >> extra)) return std::nullopt;
  auto r = number(a), g = number(b), bl = number(c);
  if (!r || !g || !bl) return std::nullopt;
  for (double v : {*r, *g, *bl})
    if (v < 0.0 || v > 1.0) return std::nullopt;
  return sim::Color{*r, *g, *bl};
}
std::optional<bool> boolean(const std::string& text) {
  if (text == "true" || text == "1" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "no") return false;
  return std::nullopt;
}
}  // namespace paramtext

std::size_t DriverConfig::inputCount() const {
  std::size_t n = 0;
  for (const InputGroup& g : inputs) n += g.count;
  return n;
}

bool DriverConfig::isDriverParam(const std::string& key) {
  return key == "inputs" || key == "netStepsPerTick" || key == "inputTiming" || key.rfind("input.", 0) == 0 ||
         key.rfind("output.", 0) == 0 || key.rfind("food.", 0) == 0;
}

DriverConfig DriverConfig::fromParams(const sim::ParamMap& params, const sim::Robot& robot,
                                      const ParamErrorFn& error) {
  DriverConfig c;
  auto get = [&](const std::string& key) -> const std::string* {
    auto it = params.find(key);
    return it == params.end() ? nullptr : &it->second;
  };
  auto num = [&](const std::string& key, double fallback) {
    const std::string* v = get(key);
    if (!v) return fallback;
    auto x = paramtext::number(*v);
    if (!x) throw error(key, "a number", *v);
    return *x;
  };

  // The virtual food sensor.
  if (const std::string* v = get("food.camera")) c.food.camera = *v;
  if (const std::string* v = get("food.color")) {
    auto col = paramtext::color(*v);
    if (!col) throw error("food.color", "\"r g b\" with each channel in [0, 1]", *v);
    c.food.color = *col;
  }
  c.food.tolerance = num("food.tolerance", c.food.tolerance);
  if (c.food.tolerance < 0) throw error("food.tolerance", "a number >= 0", *get("food.tolerance"));
  if (const std::string* v = get("food.range")) {
    auto r = paramtext::range(*v);
    if (!r) throw error("food.range", "\"lo,hi\" with lo < hi", *v);
    c.food.lo = r->first, c.food.hi = r->second;
  }
  {
    const double s = num("food.sectors", 1.0);
    if (s < 1 || s > 64 || s != std::floor(s)) throw error("food.sectors", "an integer in 1..64", *get("food.sectors"));
    c.food.sectors = static_cast<std::size_t>(s);
  }

  // Input groups.
  const std::string list = get("inputs") ? *get("inputs") : std::string("ir,bias");
  std::vector<std::string> names;
  {
    std::string item;
    std::istringstream is(list);
    while (std::getline(is, item, ',')) {
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      if (item.empty()) throw error("inputs", "a comma list of sensor names, NAME:K or food", list);
      names.push_back(item);
    }
    if (names.empty()) throw error("inputs", "at least one input group", list);
  }
  for (const std::string& name : names) {
    InputGroup g;
    const auto colon = name.find(':');
    g.source = name.substr(0, colon);
    if (g.source == "bias") {
      if (colon != std::string::npos) throw error("inputs", "bias without an index", name);
      g.count = 1;
    } else if (g.source == "food") {
      if (colon != std::string::npos) throw error("inputs", "food without an index (see food.sectors)", name);
      const sim::Sensor* cam = robot.findSensor(c.food.camera);
      if (!cam || cam->kind() != "camera")
        throw error("inputs", "a camera named '" + c.food.camera + "' on robot '" + robot.name() + "' for food",
                    list);
      g.count = c.food.sectors;
    } else {
      const sim::Sensor* s = robot.findSensor(g.source);
      if (!s) throw error("inputs", "a sensor of robot '" + robot.name() + "'", g.source);
      const std::size_t n = s->values().size();
      if (colon != std::string::npos) {
        auto k = paramtext::number(name.substr(colon + 1));
        if (!k || *k < 0 || *k != std::floor(*k) || *k >= static_cast<double>(n))
          throw error("inputs", "NAME:K with K in 0.." + std::to_string(n ? n - 1 : 0), name);
        g.index = static_cast<std::size_t>(*k);
        g.count = 1;
      } else {
        g.count = n;
      }
      if (s->kind() == "infrared") g.scale = 1.0 / 4095.0;  // raw 0..4095 -> [0, 1]
    }
    const std::string base = "input." + name + ".";
    g.scale = num(base + "scale", g.scale);
    g.shift = num(base + "shift", g.shift);
    if (const std::string* v = get(base + "range")) {
      if (get(base + "scale") || get(base + "shift"))
        throw error(base + "range", "either range or scale/shift", *v);
      auto r = paramtext::range(*v);
      if (!r) throw error(base + "range", "\"lo,hi\" with lo < hi", *v);
      // [lo, hi] -> [-1, 1]
      g.scale = 2.0 / (r->second - r->first);
      g.shift = -1.0 - r->first * g.scale;
    }
    c.inputs.push_back(g);
  }

  // Outputs -> wheels.
  const double max = robot.maxWheelSpeed();
  double scale = num("output.scale", max), shift = num("output.shift", 0.0);
  if (const std::string* v = get("output.range")) {
    if (get("output.scale") || get("output.shift")) throw error("output.range", "either range or scale/shift", *v);
    auto r = paramtext::range(*v);
    if (!r) throw error("output.range", "\"lo,hi\" with lo < hi", *v);
    // [lo, hi] -> [-max, max]
    scale = 2.0 * max / (r->second - r->first);
    shift = -max - r->first * scale;
  }
  for (int k = 0; k < 2; ++k) c.outputScale[k] = scale, c.outputShift[k] = shift;
  {
    const double steps = num("netStepsPerTick", 1.0);
    if (steps < 1 || steps > 100 || steps != std::floor(steps))
      throw error("netStepsPerTick", "an integer in 1..100", *get("netStepsPerTick"));
    c.netStepsPerTick = static_cast<int>(steps);
  }
  if (const std::string* v = get("inputTiming")) {
    const auto t = ann::parseInputTiming(*v);
    if (!t) throw error("inputTiming", "immediate or latched", *v);
    c.inputTiming = *t;
  }

  // Every key under the driver's prefixes must be one of the above.
  for (const auto& [key, value] : params) {
    if (!isDriverParam(key)) continue;
    bool known = key == "inputs" || key == "netStepsPerTick" || key == "inputTiming" || key == "output.scale" ||
                 key == "output.shift" || key == "output.range" || key == "food.camera" || key == "food.color" ||
                 key == "food.tolerance" || key == "food.range" || key == "food.sectors";
    for (const std::string& name : names)
      for (const char* f : {"scale", "shift", "range"})
        if (key == "input." + name + "." + f) known = true;
    if (!known)
      throw error(key,
                  "a driver parameter (inputs, input.GROUP.scale|shift|range, output.scale|shift|range, "
                  "food.camera|color|tolerance|range|sectors, netStepsPerTick, inputTiming)",
                  value);
  }
  return c;
}

void AnnDriver::setNetwork(const ann::RTNN& net) {
  assert(net.incount() == inputCount() && net.outcount() == DriverConfig::kOutputs);
  net_ = net;
  net_.resetNeuronStates();
  in_.assign(net_.incount(), 0.0);
  out_.assign(net_.outcount(), 0.0);
}

void AnnDriver::readInputs(const sim::Robot& robot, std::vector<double>& inputs) const {
  inputs.clear();
  for (const InputGroup& g : config_.inputs) {
    if (g.source == "bias") {
      inputs.push_back(1.0 * g.scale + g.shift);
      continue;
    }
    if (g.source == "food") {
      const sim::Sensor* cam = robot.findSensor(config_.food.camera);
      const auto px = cam ? cam->pixels() : std::span<const sim::Color>{};
      const std::size_t k = config_.food.sectors;
      for (std::size_t s = 0; s < k; ++s) {
        const std::size_t from = px.size() * s / k, to = px.size() * (s + 1) / k;
        const double v = VirtualSensors::SenseFood(px.subspan(from, to - from), config_.food.color,
                                                   config_.food.tolerance, config_.food.lo, config_.food.hi);
        inputs.push_back(v * g.scale + g.shift);
      }
      continue;
    }
    const sim::Sensor* s = robot.findSensor(g.source);
    const std::vector<double>& v = s->values();
    if (g.index) {
      inputs.push_back(v[*g.index] * g.scale + g.shift);
    } else {
      for (double x : v) inputs.push_back(x * g.scale + g.shift);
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
  for (int s = 0; s < config_.netStepsPerTick; ++s) net_.timestep(in_, out_, config_.inputTiming);
  const auto speeds = mapOutputs(out_[0], out_[1], robot.maxWheelSpeed());
  robot.setWheelSpeeds(speeds.first, speeds.second);
  return speeds;
}

}  // namespace controllers
