// robot::RosRobot (see ros_backend.h).
#include "ros_backend.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "annevo/error.h"
#include "annevo/params.h"
#include "ros_topics.h"

namespace robot {

namespace {

using annevo::ParamSpec;

// The attributes of a <Sensor> that only the simulator uses (its physics and
// noise); accepted in a robot file so one file serves both.
const std::vector<std::string>& simulatorOnly(const std::string& type) {
  static const std::vector<std::string> infrared{"range", "max", "decay", "noise", "noiseFloor", "height"};
  static const std::vector<std::string> camera{"fov", "range", "height", "angle", "every", "noise"};
  static const std::vector<std::string> ground{"forward", "noise"};
  static const std::vector<std::string> none;
  return type == "infrared" ? infrared : type == "camera" ? camera : type == "ground" ? ground : none;
}

std::vector<sim::SensorSpec> defaultSensors(const std::string& type) {
  // The simulator's default outfit (docs/robots.md).
  std::vector<sim::SensorSpec> s{{"infrared", "ir", {}, 0}, {"camera", "camera", {}, 0}, {"ground", "ground", {}, 0}};
  if (type == "cubic") s[0].settings["angles"] = "0,45,90,135,180,-135,-90,-45";
  return s;
}

}  // namespace

RobotGeometry robotGeometry(const sim::RobotSpec& spec, const std::string& file) {
  if (spec.type == "epuck") return {0.0205, 0.053, 2 * M_PI};
  if (spec.type == "cubic") return {0.02, 0.07, 5.0};
  throw annevo::UserError("robot '" + spec.name + "': unknown type '" + spec.type + "'; expected epuck or cubic", file,
                          spec.line);
}

// One sensor group fed by its topics.
class RosRobot::TopicSensor : public sim::Sensor {
 public:
  TopicSensor(ros::NodeHandle& node, const sim::SensorSpec& spec, const std::string& robotName, const std::string& file)
      : name_(spec.name), kind_(spec.type) {
    const annevo::ParamOrigin origin{"<Sensor type=\"" + spec.type + "\">", file, spec.line, {}, "attribute", {}};
    std::vector<ParamSpec> specs;
    if (kind_ == "infrared")
      specs = {ParamSpec::realList("angles", {-17, -49, -90, -150, 150, 90, 49, 17}, -360, 360, "sensor headings")};
    else if (kind_ == "camera")
      specs = {ParamSpec::integer("pixels", 32, 1, 4096, "pixels of the linear image")};
    else if (kind_ == "ground")
      specs = {ParamSpec::realList("offsets", {0.01, 0.0, -0.01}, -1, 1, "sideways offsets of the sensors")};
    else
      throw annevo::UserError("<Sensor>: unknown type '" + kind_ + "'; expected infrared, camera or ground", file,
                              spec.line);
    auto [known, rest] = annevo::parseKnown(specs, spec.settings, origin);
    for (const auto& [key, value] : rest)
      if (std::find(simulatorOnly(kind_).begin(), simulatorOnly(kind_).end(), key) == simulatorOnly(kind_).end())
        throw origin.error(key, "<Sensor type=\"" + kind_ + "\">: unknown attribute '" + key + "'");
    const std::string frame = robotName + "/base_" + name_;
    if (kind_ == "infrared") {
      const std::size_t n = known.getList("angles").size();
      values_.assign(n, 0.0);
      stamps_.assign(n, -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < n; ++i)
        subs_.push_back(node.subscribe<ros_topics::Range>(
            ros_topics::proximityTopic(i), 10, [this, i](const ros_topics::Range::ConstPtr& m) {
              std::lock_guard<std::mutex> lock(mutex_);
              values_[i] = std::min(4095.0, ros_topics::readingOfRange(m->range));
              stamps_[i] = m->header.stamp.toSec();
            }));
      range_ = {0.0, 4095.0};
    } else {
      const int channels = kind_ == "camera" ? 3 : 1;
      const std::size_t n =
          kind_ == "camera" ? static_cast<std::size_t>(known.getInt("pixels")) * 3 : known.getList("offsets").size();
      values_.assign(n, 0.0);
      stamps_.assign(1, -std::numeric_limits<double>::infinity());
      if (kind_ == "camera") pixels_.assign(n / 3, sim::Color{});
      subs_.push_back(
          node.subscribe<ros_topics::Image>(kind_ == "camera" ? ros_topics::kCamera : ros_topics::kFloor, 10,
                                            [this, channels](const ros_topics::Image::ConstPtr& m) {
                                              std::vector<double> v;
                                              std::string error;
                                              std::lock_guard<std::mutex> lock(mutex_);
                                              if (!ros_topics::imageValues(*m, channels, values_.size(), v, error)) {
                                                error_ = subs_.front().getTopic() + ": expected " + error;
                                                return;
                                              }
                                              values_ = v;
                                              for (std::size_t p = 0; p < pixels_.size(); ++p)
                                                pixels_[p] = {v[3 * p], v[3 * p + 1], v[3 * p + 2]};
                                              stamps_[0] = m->header.stamp.toSec();
                                            }));
      range_ = {0.0, 1.0};
    }
    for (const auto& s : subs_) topics_.push_back(s.getTopic());
  }

  const std::string& name() const override { return name_; }
  const std::string& kind() const override { return kind_; }
  const std::vector<double>& values() const override { return values_; }
  std::span<const sim::Color> pixels() const override { return pixels_; }
  sim::ValueRange range() const override { return range_; }
  double stamp() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return *std::min_element(stamps_.begin(), stamps_.end());
  }
  const std::vector<std::string>& topics() const { return topics_; }
  std::string error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  std::string name_, kind_;
  std::vector<double> values_;
  std::vector<double> stamps_;  // one per topic
  std::vector<sim::Color> pixels_;
  sim::ValueRange range_;
  std::vector<ros::Subscriber> subs_;
  std::vector<std::string> topics_;
  std::string error_;
  mutable std::mutex mutex_;
};

RosRobot::RosRobot(ros::NodeHandle& node, const sim::RobotSpec& spec, const std::string& file)
    : spec_(spec), geometry_(robotGeometry(spec, file)), file_(file) {
  const std::vector<sim::SensorSpec> list = spec.sensors.empty() ? defaultSensors(spec.type) : spec.sensors;
  for (const auto& s : list) {
    for (const auto& other : sensors_)
      if (other->kind() == s.type)
        throw annevo::UserError("<Sensor type=\"" + s.type + "\" name=\"" + s.name +
                                    "\">: a second sensor of this type; on ROS a robot has one of each "
                                    "(its topics are fixed: docs/real-robot.md)",
                                file, s.line);
    sensors_.push_back(std::make_unique<TopicSensor>(node, s, spec.name, file));
  }
  cmd_ = node.advertise<ros_topics::Twist>(ros_topics::kCmdVel, 10);
}

RosRobot::~RosRobot() = default;

void RosRobot::setPose(const sim::Pose&) {
  throw annevo::UserError("robot '" + spec_.name +
                              "': a controller cannot move a robot to a pose (no simulator); expected "
                              "resetBetweenEvaluations=false",
                          file_, spec_.line);
}

std::size_t RosRobot::sensorCount() const { return sensors_.size(); }
const sim::Sensor& RosRobot::sensor(std::size_t index) const { return *sensors_.at(index); }

void RosRobot::setWheelSpeeds(double left, double right) {
  const double m = geometry_.maxWheelSpeed;
  left_ = std::clamp(std::isfinite(left) ? left : 0.0, -m, m);
  right_ = std::clamp(std::isfinite(right) ? right : 0.0, -m, m);
}

void RosRobot::publishCommand() {
  cmd_.publish(ros_topics::twistOfWheels(left_, right_, geometry_.wheelRadius, geometry_.axleLength));
}

void RosRobot::stopWheels() {
  setWheelSpeeds(0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    publishCommand();
    ros::WallDuration(0.02).sleep();
  }
}

std::vector<std::pair<std::string, std::string>> RosRobot::topics() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : sensors_)
    for (const auto& t : s->topics())
      out.emplace_back(t, s->kind() == "infrared" ? ros_topics::kRangeType : ros_topics::kImageType);
  out.emplace_back(cmd_.getTopic(), ros_topics::kTwistType);
  return out;
}

std::string RosRobot::messageError() const {
  for (const auto& s : sensors_)
    if (std::string e = s->error(); !e.empty()) return e;
  return {};
}

bool RosRobot::allSensorsSeen() const {
  return std::all_of(sensors_.begin(), sensors_.end(), [](const auto& s) { return std::isfinite(s->stamp()); });
}

double RosRobot::oldestStamp() const {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& s : sensors_) t = std::min(t, s->stamp());
  return t;
}

std::string RosRobot::oldestSensor() const {
  const TopicSensor* oldest = nullptr;
  for (const auto& s : sensors_)
    if (!oldest || s->stamp() < oldest->stamp()) oldest = s.get();
  return oldest ? oldest->name() : std::string();
}

}  // namespace robot
