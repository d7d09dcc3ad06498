// annevo-robot's host refuses a RobotController in offline mode (a robot has
// no fresh worlds to evaluate in) and names the <Param>'s line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "annevo/error.h"
#include "controller_test_util.h"
#include "fake_robot.h"
#include "robot_host.h"

namespace {

std::string robotFile(const std::string& dir, const std::string& mode) {
  const std::string file = dir + "/robot.xml";
  std::ofstream(file)
      << "<Scenario>\n"
         "  <World timeStep=\"0.01\"/>\n"
         "  <Robot type=\"epuck\" name=\"r0\"><Sensor type=\"infrared\" name=\"ir\"/></Robot>\n"
         "  <Controller name=\"c\" type=\"Plugin:libann.so\" class=\"RobotController\" robotToControl=\"r0\">\n"
         "    <Param name=\"resetBetweenEvaluations\" value=\"false\"/>\n"
         "    <Param name=\"stopEvolutionGeneration\" value=\"2\"/>\n"
         "    <Param name=\"mode\" value=\"" +
             mode +
             "\"/>\n"
             "  </Controller>\n"
             "</Scenario>\n";
  return file;
}

}  // namespace

TEST(RobotHost, RefusesOfflineModeNamingItsLine) {
  const std::string dir = ctest::freshDir("robot_offline");
  ctest::FakeRobot fake;
  fake.sensors.emplace_back("ir", "infrared", std::vector<double>(8, 0.0));
  // Online, the same file runs on a robot.
  const std::string online = robotFile(dir, "online");
  EXPECT_NO_THROW(robot::RobotHost(fake, robot::readRobotFile(online, ""), dir, 1));
  const std::string offline = robotFile(dir, "offline");
  try {
    robot::RobotHost host(fake, robot::readRobotFile(offline, ""), dir, 1);
    ADD_FAILURE() << "offline mode accepted on a robot";
  } catch (const annevo::UserError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mode=offline evaluates networks in fresh simulated worlds"), std::string::npos) << what;
    EXPECT_NE(what.find("robot.xml:7"), std::string::npos) << what;
  }
}
