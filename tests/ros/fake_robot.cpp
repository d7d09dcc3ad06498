// A stand-in robot driver for the fault tests of annevo-robot (ctest label
// ros): it publishes /clock and a robot's eight proximity topics like the
// e-puck2 driver, and can misbehave on purpose.
//
//   fake_robot NAMESPACE SECONDS [--stale-after T] [--wrong-type]
//
// Every 2 ms of wall time the clock advances 10 ms. --stale-after T stops
// the proximity messages at simulated time T while the clock goes on;
// --wrong-type publishes proximity3 as std_msgs/String. At the end it prints
// "commands N nonzero Z last L R": the number of cmd_vel messages received,
// how many moved the wheels, and the last one's linear.x and angular.z.
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ros_topics.h"

namespace topics = robot::ros_topics;
using String = std_msgs::String_<topics::MsgAllocator<void>>;

int main(int argc, char** argv) {
  ros::init(argc, argv, "fake_robot", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  if (argc < 3) {
    std::fprintf(stderr, "usage: fake_robot NAMESPACE SECONDS [--stale-after T] [--wrong-type]\n");
    return 2;
  }
  const std::string ns = argv[1];
  const double seconds = std::stod(argv[2]);
  double staleAfter = 1e9;
  bool wrongType = false;
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--stale-after") == 0 && i + 1 < argc) staleAfter = std::stod(argv[++i]);
    if (std::strcmp(argv[i], "--wrong-type") == 0) wrongType = true;
  }
  ros::NodeHandle node(ns), root;
  ros::Publisher clock = root.advertise<topics::Clock>("/clock", 10);
  std::vector<ros::Publisher> prox;
  ros::Publisher wrong;
  for (std::size_t i = 0; i < 8; ++i) {
    if (wrongType && i == 3)
      wrong = node.advertise<String>(topics::proximityTopic(i), 10);
    else
      prox.push_back(node.advertise<topics::Range>(topics::proximityTopic(i), 10));
  }
  long commands = 0, nonzero = 0;
  topics::Twist last;
  ros::Subscriber cmd = node.subscribe<topics::Twist>(topics::kCmdVel, 10, [&](const topics::Twist::ConstPtr& m) {
    ++commands;
    if (m->linear.x != 0 || m->angular.z != 0) ++nonzero;
    last = *m;
  });
  for (double t = 0; t < seconds; t += 0.01) {
    topics::Clock c;
    c.clock = ros::Time(t);
    clock.publish(c);
    if (t < staleAfter)
      for (auto& p : prox) p.publish(topics::rangeMessage(1000.0, ros::Time(t), ns + "/base_prox"));
    if (wrongType) {
      String s;
      s.data = "not a range";
      wrong.publish(s);
    }
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
  }
  ros::spinOnce();
  std::printf("commands %ld nonzero %ld last %.17g %.17g\n", commands, nonzero, last.linear.x, last.angular.z);
  return 0;
}
