// The range-and-bearing device (src/sim/range_and_bearing.h, docs/robots.md):
// what one robot broadcasts reaches the robots within its range, in line of
// sight, on the next tick, with their distance and bearing, noise and losses
// as configured.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "sim_test_util.h"

namespace {

struct Placed {
  std::string name;
  double x, y, yaw;  // m, m, degrees (as in scenario files)
  bool device = true;
};

// Robots standing still (scripted wheels 0) in a 4 m arena; `device` is the
// <Sensor> element of every robot that has one, `extraMap` goes into <Map>.
std::string scenario(const std::vector<Placed>& robots, const std::string& device, const std::string& extraMap = "") {
  std::string xml = "<Scenario><World timeStep=\"0.01\"/><Map width=\"4\" length=\"4\">" + extraMap + "</Map>";
  for (const auto& r : robots)
    xml += "<Robot name=\"" + r.name + "\" x=\"" + std::to_string(r.x) + "\" y=\"" + std::to_string(r.y) + "\" yaw=\"" +
           std::to_string(r.yaw) + "\"><Sensor type=\"infrared\"/>" + (r.device ? device : "") + "</Robot>";
  for (const auto& r : robots)
    xml += "<Controller name=\"c" + r.name + "\" type=\"Scripted\" robotToControl=\"" + r.name +
           "\"><Param name=\"left\" value=\"0\"/><Param name=\"right\" value=\"0\"/></Controller>";
  return xml + "</Scenario>";
}

sim::Robot& robot(sim::Simulation& s, const std::string& name) { return *s.gameManager().findRobot(name); }

const sim::Sensor& device(sim::Simulation& s, const std::string& name) {
  return *robot(s, name).findSensor("range-and-bearing");
}

void send(sim::Simulation& s, const std::string& name, std::vector<std::uint8_t> data) {
  ASSERT_TRUE(robot(s, name).setRabData(data));
}

const std::string kDevice = "<Sensor type=\"range-and-bearing\" range=\"0.8\" bytes=\"4\"/>";

TEST(RangeAndBearing, APacketArrivesOnTheNextTickWithDistanceBearingAndPaddedData) {
  // Both face +x; a stands 0.5 m to b's right, c 0.6 m ahead of b.
  auto s = simtest::make(scenario({{"a", 0, 0, 0}, {"b", 0, 0.5, 0}, {"c", 0.6, 0.5, 180}}, kDevice));
  s->step();
  send(*s, "a", {7, 8});
  send(*s, "c", {9});
  EXPECT_TRUE(device(*s, "b").packets().empty());  // not before the next tick
  s->step();
  const auto packets = device(*s, "b").packets();
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(packets[0].sender, "a");  // senders in scenario order
  EXPECT_NEAR(packets[0].range, 0.5, 1e-3);
  EXPECT_NEAR(packets[0].bearing, -M_PI / 2, 5e-3);
  EXPECT_EQ(packets[0].data, (std::vector<std::uint8_t>{7, 8, 0, 0}));
  EXPECT_EQ(packets[1].sender, "c");
  EXPECT_NEAR(packets[1].range, 0.6, 1e-3);
  EXPECT_NEAR(packets[1].bearing, 0.0, 5e-3);
  // The sensor's values: 8 sectors, 0 ahead, counter-clockwise; 1 - range / 0.8.
  const std::vector<double>& v = device(*s, "b").values();
  ASSERT_EQ(v.size(), 8u);
  EXPECT_NEAR(v[0], 1 - 0.6 / 0.8, 1e-3);
  EXPECT_NEAR(v[6], 1 - 0.5 / 0.8, 1e-3);
  for (int k : {1, 2, 3, 4, 5, 7}) EXPECT_EQ(v[static_cast<std::size_t>(k)], 0.0) << k;
  // c faces -x: b is ahead of it; a, 0.78 m away, is in range too.
  const auto atC = device(*s, "c").packets();
  ASSERT_EQ(atC.size(), 1u);  // b sends nothing
  EXPECT_EQ(atC[0].sender, "a");
  EXPECT_NEAR(atC[0].range, std::hypot(0.6, 0.5), 1e-3);
  // The data stays until set again.
  for (int t = 0; t < 5; ++t) s->step();
  EXPECT_EQ(device(*s, "b").packets().size(), 2u);
}

TEST(RangeAndBearing, OutOfRangeNothingEverArrives) {
  auto s = simtest::make(scenario({{"a", 0, 0, 0}, {"b", 0.81, 0, 0}, {"c", -0.79, 0, 0}}, kDevice));
  s->step();
  send(*s, "a", {1});
  for (int t = 0; t < 200; ++t) {
    s->step();
    ASSERT_TRUE(device(*s, "b").packets().empty()) << "tick " << t;
    ASSERT_EQ(device(*s, "c").packets().size(), 1u) << "tick " << t;
  }
}

TEST(RangeAndBearing, AWallABoxOrAnotherRobotBetweenBlocksTheLink) {
  // a -> b across a box; a -> c with robot d between them; a -> e free.
  const std::string box = "<Box x=\"0.25\" y=\"0\" sx=\"0.05\" sy=\"0.3\" sz=\"0.1\"/>";
  auto s = simtest::make(scenario(
      {{"a", 0, 0, 0}, {"b", 0.5, 0, 0}, {"c", 0, 0.6, 0}, {"d", 0, 0.3, 0, false}, {"e", -0.5, 0, 0}}, kDevice, box));
  s->step();
  send(*s, "a", {1});
  s->step();
  EXPECT_TRUE(device(*s, "b").packets().empty());
  EXPECT_TRUE(device(*s, "c").packets().empty());
  EXPECT_EQ(device(*s, "e").packets().size(), 1u);
}

TEST(RangeAndBearing, NoiseHasTheConfiguredMeanAndStandardDeviation) {
  const std::string noisy =
      "<Sensor type=\"range-and-bearing\" range=\"0.8\" rangeNoise=\"0.02\" bearingNoise=\"0.1\"/>";
  auto s = simtest::make(scenario({{"a", 0, 0, 0}, {"b", 0.4, 0, 90}}, noisy));
  s->step();
  send(*s, "a", {1});
  // Residuals against the true geometry of the tick (robots standing still
  // still rock a little on their casters).
  const int n = 4000;
  double sr = 0, srr = 0, sb = 0, sbb = 0;
  for (int t = 0; t < n; ++t) {
    s->step();
    const auto p = device(*s, "b").packets();
    ASSERT_EQ(p.size(), 1u);
    const sim::Pose a = robot(*s, "a").pose(), b = robot(*s, "b").pose();
    const double dx = a.x - b.x, dy = a.y - b.y;
    const double r = p[0].range - std::hypot(dx, dy);
    const double e = std::remainder(p[0].bearing - (std::atan2(dy, dx) - b.yaw), 2 * M_PI);
    sr += r;
    srr += r * r;
    sb += e;
    sbb += e * e;
  }
  const double mr = sr / n, mb = sb / n;
  EXPECT_NEAR(mr, 0.0, 4 * 0.02 / std::sqrt(n) + 1e-4);
  EXPECT_NEAR(mb, 0.0, 4 * 0.1 / std::sqrt(n) + 1e-3);
  // The sample standard deviation of 4000 normals is within 6 % with
  // probability far above 0.999.
  EXPECT_NEAR(std::sqrt(srr / n - mr * mr), 0.02, 0.02 * 0.06);
  EXPECT_NEAR(std::sqrt(sbb / n - mb * mb), 0.1, 0.1 * 0.06);
}

TEST(RangeAndBearing, LossDropsTheConfiguredFractionOfPackets) {
  const std::string lossy = "<Sensor type=\"range-and-bearing\" loss=\"0.3\"/>";
  auto s = simtest::make(scenario({{"a", 0, 0, 0}, {"b", 0.3, 0, 0}}, lossy));
  s->step();
  send(*s, "a", {1});
  const int n = 4000;
  int received = 0;
  for (int t = 0; t < n; ++t) {
    s->step();
    received += static_cast<int>(device(*s, "b").packets().size());
  }
  // Binomial(4000, 0.7): standard deviation 29.
  EXPECT_NEAR(received, 0.7 * n, 4 * 29);
}

TEST(RangeAndBearing, PayloadLimitsAndRobotsWithoutADevice) {
  auto s = simtest::make(scenario({{"a", 0, 0, 0}, {"b", 0.3, 0, 0, false}}, kDevice));
  EXPECT_EQ(robot(*s, "a").rabPayloadBytes(), 4u);
  EXPECT_FALSE(robot(*s, "a").setRabData(std::vector<std::uint8_t>(5, 1)));  // longer than 4 bytes
  EXPECT_EQ(robot(*s, "b").rabPayloadBytes(), 0u);
  EXPECT_FALSE(robot(*s, "b").setRabData(std::vector<std::uint8_t>{1}));
}

TEST(RangeAndBearing, BadSettingsAndASecondDeviceNameTheLine) {
  for (const std::string bad :
       {"<Sensor type=\"range-and-bearing\" range=\"nan\"/>", "<Sensor type=\"range-and-bearing\" loss=\"1.5\"/>",
        "<Sensor type=\"range-and-bearing\" bytes=\"0\"/>",
        "<Sensor type=\"range-and-bearing\"/><Sensor type=\"range-and-bearing\" name=\"x\"/>"}) {
    try {
      simtest::make(scenario({{"a", 0, 0, 0}}, bad));
      ADD_FAILURE() << bad;
    } catch (const annevo::UserError& e) {
      EXPECT_EQ(e.file(), "inline.xml") << bad;
      EXPECT_GT(e.line(), 0) << bad;
    }
  }
}

TEST(RangeAndBearing, TheScriptedControllerBroadcastsItsText) {
  std::string xml = scenario({{"a", 0, 0, 0}, {"b", 0.3, 0, 0}}, kDevice);
  const std::string param = "<Param name=\"broadcast\" value=\"hi\"/>";
  xml.insert(xml.find("</Controller>"), param);  // a's controller
  auto s = simtest::make(xml);
  s->step();
  s->step();
  const auto p = device(*s, "b").packets();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].data, (std::vector<std::uint8_t>{'h', 'i', 0, 0}));
  // Too long for the device's 4 bytes: an error naming the parameter.
  std::string tooLong = scenario({{"a", 0, 0, 0}}, kDevice);
  tooLong.insert(tooLong.find("</Controller>"), "<Param name=\"broadcast\" value=\"hello\"/>");
  EXPECT_THROW(simtest::make(tooLong), annevo::UserError);
}

}  // namespace
