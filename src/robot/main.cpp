// annevo-robot — a robot file's controller on a robot through ROS 1
// (docs/real-robot.md).
//
//   annevo-robot ROBOT.xml [--robot NAME] [--seconds T] [--seed S] [--output DIR]
//                [--sim-time] [--namespace NS] [--stale-periods N] [--wait S]
//                [ROS remappings NAME:=NEW ...]
//
// Every control period (the file's <World timeStep>, in ROS time) it waits
// for the sensor readings of that instant, steps the controller (a
// RobotController evolving online or driving a saved .dot net, or an
// AnnDriver) and publishes its wheel speeds on mobile_base/cmd_vel. Stale
// sensor data, a dead ROS master, a topic of the wrong type, a clock that
// stopped or a malformed message stop the wheels and end the program with
// exit code 4 and a message saying which; nothing waits without a bound.
// Exit codes: 0 done, 2 a user mistake (file, flag), 3 an internal error,
// 4 the link to the robot failed (wheels stopped).
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/number_text.h"
#include "annevo/params.h"
#include "cli.h"
#include "robot_host.h"
#include "ros_backend.h"

namespace {

constexpr int kExitLinkFault = 4;
std::atomic<bool> interrupted{false};
extern "C" void onSignal(int) { interrupted = true; }

// The robot's link failed: the wheels were stopped.
struct LinkFault {
  std::string message;
};

struct Options {
  std::string file, robot, output, ns;
  double seconds = 0;
  std::uint64_t seed = 0;
  bool haveSeconds = false, haveSeed = false, simTime = false;
  long long stalePeriods = 5;
  double wait = 10;
};

// The checks that run while waiting (bounded by wall time).
class Watchdog {
 public:
  Watchdog(robot::RosRobot& robot) : robot_(robot) {}
  void check() {
    if (interrupted) throw LinkFault{"interrupted"};
    const ros::WallTime now = ros::WallTime::now();
    if (now >= nextMaster_) {
      nextMaster_ = now + ros::WallDuration(0.5);
      if (!ros::master::check()) throw LinkFault{"the ROS master at " + ros::master::getURI() + " does not answer"};
    }
    if (now >= nextTypes_) {
      nextTypes_ = now + ros::WallDuration(1.0);
      checkTypes();
    }
    if (std::string e = robot_.messageError(); !e.empty()) throw LinkFault{e};
  }

 private:
  void checkTypes() {
    ros::master::V_TopicInfo topics;
    if (!ros::master::getTopics(topics))
      throw LinkFault{"the ROS master at " + ros::master::getURI() + " does not answer"};
    for (const auto& [name, type] : robot_.topics())
      for (const auto& t : topics)
        if (t.name == name && t.datatype != type && t.datatype != "*")
          throw LinkFault{"topic " + name + " has type " + t.datatype + "; expected " + type};
  }
  robot::RosRobot& robot_;
  ros::WallTime nextMaster_, nextTypes_;
};

void spinFor(double wallSeconds) {
  ros::spinOnce();
  ros::WallDuration(wallSeconds).sleep();
}

int run(const Options& o) {
  const robot::RobotFile file = robot::readRobotFile(o.file, o.robot);
  const double dt = file.scenario.world.timeStep;
  const double seconds = o.haveSeconds ? o.seconds : file.scenario.world.duration;
  const std::uint64_t seed = o.haveSeed ? o.seed : file.scenario.world.seed;
  if (!o.output.empty()) annevo::createOutputFolder(o.output, "--output");

  ros::master::setRetryTimeout(ros::WallDuration(1.0));
  if (!ros::master::check())
    throw annevo::UserError("no ROS master answers at " + ros::master::getURI() +
                            "; expected a running roscore (ROS_MASTER_URI)");
  if (o.simTime) ros::param::set("/use_sim_time", true);
  ros::NodeHandle node(o.ns.empty() ? file.robot.name : o.ns);
  robot::RosRobot backend(node, file.robot, file.scenario.file);
  robot::RobotHost host(backend, file, o.output, seed);
  Watchdog watchdog(backend);
  const double eps = dt * 1e-3;

  try {
    // The first readings of every sensor (simulated time may start at 0, so
    // the clock is waited for at the next step).
    const ros::WallTime start = ros::WallTime::now();
    while (!backend.allSensorsSeen()) {
      watchdog.check();
      if ((ros::WallTime::now() - start).toSec() > o.wait)
        throw LinkFault{"no reading of every sensor within " + annevo::numberText(o.wait) +
                        " s (topics: " + backend.topics().front().first + " ...)"};
      spinFor(0.001);
    }
    const double t0 = backend.oldestStamp();
    const auto steps = static_cast<std::uint64_t>(std::llround(seconds / dt));
    for (std::uint64_t k = 0; k < steps && !host.stopRequested(); ++k) {
      const double due = t0 + static_cast<double>(k) * dt;
      // Wait for the clock to reach `due` and for the readings of that instant.
      const ros::WallTime waitStart = ros::WallTime::now();
      std::optional<ros::WallTime> reached;
      while (true) {
        ros::spinOnce();
        watchdog.check();
        const double now = ros::Time::now().toSec();
        if (now >= due - eps) {
          if (!reached) reached = ros::WallTime::now();
          if (backend.oldestStamp() >= due - eps) break;
          // Readings late: wait at most one period of wall time (a real robot's
          // driver publishes at its own rate), then go on with the latest.
          if ((ros::WallTime::now() - *reached).toSec() > std::max(dt, 0.05)) break;
        } else if ((ros::WallTime::now() - waitStart).toSec() > o.wait) {
          throw LinkFault{"the ROS clock stopped at " + annevo::numberText(now) + " s (waited " +
                          annevo::numberText(o.wait) + " s for " + annevo::numberText(due) + " s)"};
        }
        ros::WallDuration(0.0002).sleep();
      }
      const double age = due - backend.oldestStamp();
      if (age > static_cast<double>(o.stalePeriods) * dt + eps)
        throw LinkFault{"sensor '" + backend.oldestSensor() + "': its latest reading is " + annevo::numberText(age) +
                        " s old at " + annevo::numberText(due) + " s, more than " + std::to_string(o.stalePeriods) +
                        " control periods of " + annevo::numberText(dt) + " s (stale data)"};
      host.step();
      backend.publishCommand();
    }
  } catch (const LinkFault& fault) {
    backend.stopWheels();
    host.finish();
    std::fprintf(stderr, "annevo-robot: robot '%s': %s; wheels stopped\n", file.robot.name.c_str(),
                 fault.message.c_str());
    return kExitLinkFault;
  } catch (...) {
    backend.stopWheels();
    throw;
  }
  backend.stopWheels();
  host.finish();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // ROS first: it takes its NAME:=NEW remappings (and __ns, __master) out of argv.
  ros::init(argc, argv, "annevo_robot", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  using annevo::ParamSpec;
  CLI::App app{"annevo-robot: a robot file's controller on a robot through ROS 1 (docs/real-robot.md)"};
  Options o;
  app.add_option("robotfile", o.file, "Robot file: a scenario file's <World>, <Robot> and <Controller>")
      ->required()
      ->check(annevo::cli::fileName());
  app.add_option("--robot", o.robot, "The <Robot> to run (default: the file's only one, or its only external one)");
  app.add_option("--output", o.output,
                 "Folder of the controller's logs and best networks; its parent must exist (default: none)")
      ->check(annevo::cli::fileName());
  app.add_option("--namespace", o.ns, "ROS namespace of the robot's topics (default: the robot's name)");
  app.add_flag("--sim-time", o.simTime, "Run on simulated time (/clock, sets /use_sim_time), e.g. with swarmsim --ros");
  annevo::cli::Flags numbers(
      app, {ParamSpec::real("seconds", 60, 0, 1e9, "seconds to run (default: <World duration>)"),
            ParamSpec::seed("seed", 1, "run seed (default: <World seed>)"),
            ParamSpec::integer("stale_periods", 5, 1, 1000000, "control periods after which a reading is stale"),
            ParamSpec::real("wait", 10, 0.1, 3600, "wall seconds to wait for first data or a moving clock")});
  return annevo::cli::runMain("annevo-robot", app, argc, argv, [&] {
    const annevo::ParamSet n = numbers.parse();
    o.haveSeconds = n.wasGiven("seconds");
    o.seconds = n.getDouble("seconds");
    o.haveSeed = n.wasGiven("seed");
    o.seed = n.getSeed("seed");
    o.stalePeriods = n.getInt("stale_periods");
    o.wait = n.getDouble("wait");
    return run(o);
  });
}
