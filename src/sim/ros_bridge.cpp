// sim::RosBridge (see ros_bridge.h).
#include "ros_bridge.h"

#include <ros/ros.h>

#include <algorithm>
#include <cstdio>

#include "annevo/error.h"
#include "annevo/number_text.h"
#include "ros_topics.h"

namespace sim {

namespace topics = robot::ros_topics;

// Wall seconds a controller has at least to connect (ROS start-up is slow on
// a loaded machine).
constexpr double kConnectSeconds = 30.0;

struct RosBridge::Impl {
  struct Link {
    Robot* robot = nullptr;
    ros::NodeHandle node;
    std::vector<std::pair<const Sensor*, std::vector<ros::Publisher>>> sensors;
    ros::Subscriber cmd;
    unsigned long commands = 0;
    bool waiting = true;
  };
  std::vector<std::unique_ptr<Link>> links;
  ros::NodeHandle root;
  ros::Publisher clock;
  double timeout;
};

RosBridge::RosBridge(GameManager& gm, const std::vector<std::string>& robots, double timeout, const std::string& file)
    : GMComponent(kName), impl_(std::make_unique<Impl>()) {
  ros::master::setRetryTimeout(ros::WallDuration(1.0));
  if (!ros::master::check())
    throw annevo::UserError("--ros: no ROS master answers at " + ros::master::getURI() +
                            "; expected a running roscore (ROS_MASTER_URI)");
  impl_->timeout = timeout;
  ros::param::set("/use_sim_time", true);
  impl_->clock = impl_->root.advertise<topics::Clock>("/clock", 10);
  for (const std::string& name : robots) {
    auto link = std::make_unique<Impl::Link>();
    link->robot = gm.findRobot(name);
    link->node = ros::NodeHandle(name);
    Robot& r = *link->robot;
    std::vector<std::string> kinds;
    for (std::size_t i = 0; i < r.sensorCount(); ++i) {
      const Sensor& s = r.sensor(i);
      for (const auto& k : kinds)
        if (k == s.kind())
          throw annevo::UserError("--ros: robot '" + name + "' has two " + s.kind() +
                                      " sensors; on ROS a robot has one of each (docs/real-robot.md)",
                                  file);
      kinds.push_back(s.kind());
      if (s.kind() != "infrared" && s.kind() != "camera" && s.kind() != "ground")
        throw annevo::UserError("--ros: robot '" + name + "' has a " + s.kind() +
                                    " sensor; over ROS a robot has infrared, camera and ground sensors only "
                                    "(docs/real-robot.md)",
                                file);
      std::vector<ros::Publisher> pubs;
      if (s.kind() == "infrared") {
        for (std::size_t j = 0; j < s.values().size(); ++j)
          pubs.push_back(link->node.advertise<topics::Range>(topics::proximityTopic(j), 10));
      } else {
        pubs.push_back(
            link->node.advertise<topics::Image>(s.kind() == "camera" ? topics::kCamera : topics::kFloor, 10));
      }
      link->sensors.emplace_back(&s, std::move(pubs));
    }
    Impl::Link* l = link.get();
    link->cmd = link->node.subscribe<topics::Twist>(topics::kCmdVel, 10, [l](const topics::Twist::ConstPtr& m) {
      const auto [left, right] = topics::wheelsOfTwist(*m, l->robot->wheelRadius(), l->robot->axleLength());
      l->robot->setWheelSpeeds(left, right);
      ++l->commands;
      l->waiting = true;
    });
    impl_->links.push_back(std::move(link));
  }
}

RosBridge::~RosBridge() = default;

void RosBridge::waitForControllers() {
  const ros::WallTime start = ros::WallTime::now();
  for (const auto& l : impl_->links) {
    auto connected = [&] {
      if (l->cmd.getNumPublishers() == 0) return std::string(l->cmd.getTopic());
      for (const auto& [s, pubs] : l->sensors)
        for (const auto& p : pubs)
          if (p.getNumSubscribers() == 0) return std::string(p.getTopic());
      return std::string();
    };
    for (std::string missing = connected(); !missing.empty(); missing = connected()) {
      if ((ros::WallTime::now() - start).toSec() > std::max(impl_->timeout, kConnectSeconds))
        throw annevo::UserError("--ros: robot '" + l->robot->name() + "': no controller connected to " + missing +
                                " within " + annevo::numberText(std::max(impl_->timeout, kConnectSeconds)) +
                                " s (start annevo-robot)");
      ros::spinOnce();
      ros::WallDuration(0.002).sleep();
    }
  }
}

void RosBridge::ProcessMessage(const Message& message) {
  if (message.type != MessageType::Tick) return;
  topics::Clock c;
  c.clock = ros::Time(message.time);
  impl_->clock.publish(c);
  std::vector<unsigned long> before;
  for (const auto& l : impl_->links) {
    const std::string& name = l->robot->name();
    for (const auto& [s, pubs] : l->sensors) {
      const ros::Time stamp(s->stamp());
      const std::string frame = name + "/base_" + s->name();
      if (s->kind() == "infrared") {
        for (std::size_t j = 0; j < pubs.size(); ++j)
          pubs[j].publish(topics::rangeMessage(s->values()[j], stamp, frame + std::to_string(j)));
      } else {
        pubs.front().publish(topics::imageMessage(s->values(), s->kind() == "camera" ? 3 : 1, stamp, frame));
      }
    }
    before.push_back(l->commands);
  }
  // One command from every robot that is waited for.
  const ros::WallTime start = ros::WallTime::now();
  while (true) {
    ros::spinOnce();
    bool all = true;
    for (std::size_t i = 0; i < impl_->links.size(); ++i)
      all = all && (!impl_->links[i]->waiting || impl_->links[i]->commands > before[i]);
    if (all) break;
    if ((ros::WallTime::now() - start).toSec() > impl_->timeout) {
      for (std::size_t i = 0; i < impl_->links.size(); ++i) {
        Impl::Link& l = *impl_->links[i];
        if (!l.waiting || l.commands > before[i]) continue;
        std::fprintf(stderr, "swarmsim --ros: robot '%s': no %s within %s s at t = %s s; wheels stopped\n",
                     l.robot->name().c_str(), l.cmd.getTopic().c_str(), annevo::numberText(impl_->timeout).c_str(),
                     annevo::numberText(message.time).c_str());
        l.robot->setWheelSpeeds(0.0, 0.0);
        l.waiting = false;
      }
      break;
    }
    ros::WallDuration(0.00005).sleep();
  }
}

}  // namespace sim
