// swarmsim host internals — the Scripted controller (scripted_controller.h).
#include "scripted_controller.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "annevo/state_io.h"

namespace sim::detail {

namespace {

constexpr double kSpeed = 1e4;  // rad/s: far beyond any robot (the robot clamps to its own maximum)

class ScriptedController : public ControllerComponentBase {
 public:
  void initialize() override {
    const annevo::ParamSet p = parameters(scriptedControllerSpecs());
    dockAfter_ = p.getDouble("dockAfter");
    left_ = p.getDouble("left");
    right_ = p.getDouble("right");
    if (p.wasGiven("broadcast")) {
      const std::string text = p.getString("broadcast");
      const std::vector<std::uint8_t> bytes(text.begin(), text.end());
      if (robot().rabPayloadBytes() == 0)
        throw paramError("broadcast", "a robot with a range-and-bearing device (<Sensor type=\"range-and-bearing\">)",
                         text);
      if (!robot().setRabData(bytes))
        throw paramError("broadcast",
                         "at most " + std::to_string(robot().rabPayloadBytes()) + " bytes (the device's bytes)", text);
    }
    if (!p.wasGiven("sequence")) return;
    const std::string text = p.getString("sequence");
    const std::string expected = "a sequence \"t:left,right; t:left,right; ...\" of finite numbers, times ascending";
    std::size_t from = 0;
    while (from <= text.size()) {
      const std::size_t end = std::min(text.find(';', from), text.size());
      const std::string entry(annevo::trimmed(std::string_view(text).substr(from, end - from)));
      from = end + 1;
      if (entry.empty()) continue;
      const std::size_t colon = entry.find(':'), comma = entry.find(',', colon == std::string::npos ? 0 : colon);
      if (colon == std::string::npos || comma == std::string::npos) throw paramError("sequence", expected, text);
      const auto t = annevo::parseReal(entry.substr(0, colon));
      const auto l = annevo::parseReal(entry.substr(colon + 1, comma - colon - 1));
      const auto r = annevo::parseReal(entry.substr(comma + 1));
      if (!t || !l || !r || std::abs(*l) > kSpeed || std::abs(*r) > kSpeed ||
          (!steps_.empty() && *t < steps_.back().time))
        throw paramError("sequence", expected, text);
      steps_.push_back({*t, *l, *r});
    }
    if (steps_.empty()) throw paramError("sequence", expected, text);
  }
  // Its parameters are all it keeps (the robot holds the rest).
  void saveState(annevo::StateWriter& out) const override { out.tag("scripted"); }
  void loadState(annevo::StateReader& in) override { in.tag("scripted"); }
  void ProcessMessage(const Message& m) override {
    if (m.type != MessageType::Tick) return;
    if (dockAfter_ >= 0 && m.time + 1e-12 >= dockAfter_)
      for (std::size_t i = 0; i < robot().connectorCount(); ++i)
        if (robot().connectedTo(i).empty()) connect(i);
    if (steps_.empty()) {
      setWheelSpeeds(left_, right_);
      return;
    }
    double l = 0, r = 0;
    for (const auto& s : steps_) {
      if (s.time > m.time + 1e-12) break;
      l = s.left;
      r = s.right;
    }
    setWheelSpeeds(l, r);
  }

 private:
  struct Step {
    double time, left, right;
  };
  double left_ = 0, right_ = 0, dockAfter_ = -1;
  std::vector<Step> steps_;
};

}  // namespace

const std::vector<annevo::ParamSpec>& scriptedControllerSpecs() {
  using annevo::ParamSpec;
  static const std::vector<ParamSpec> table = {
      ParamSpec::real("left", 0.0, -kSpeed, kSpeed, "left wheel speed, rad/s"),
      ParamSpec::real("right", 0.0, -kSpeed, kSpeed, "right wheel speed, rad/s"),
      ParamSpec::text("sequence", "", "timed speeds \"t:left,right; t:left,right; ...\", times ascending"),
      ParamSpec::real("dockAfter", -1.0, -1.0, 1e9, "from this time on, try every free connector (-1 = never)"),
      ParamSpec::text("broadcast", "", "text the robot's range-and-bearing device broadcasts from the first tick on"),
  };
  return table;
}

std::unique_ptr<ControllerComponentBase> makeScriptedController() { return std::make_unique<ScriptedController>(); }

}  // namespace sim::detail
