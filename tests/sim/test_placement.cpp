// Where robots may stand (docs/scenario-format.md, "<Robot>"): not overlapping
// another robot, a wall or a solid map body (they would be thrown through
// walls at the first step), and not more than kMaxRobots of them. Every
// refusal names the file and the robot's line; every shipped scenario loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "annevo/error.h"
#include "sim_test_util.h"

namespace fs = std::filesystem;

namespace {

using simtest::failure;

// The map, then robot r0 at the origin and robot r1 as given (line 6).
std::string twoRobots(const std::string& second, const std::string& bodies = "") {
  return "<Scenario>\n<Map width=\"1\" length=\"1\">\n" + bodies +
         "\n</Map>\n<Robot name=\"r0\" x=\"0\" y=\"0\"/>\n<Robot name=\"r1\" " + second + "/>\n</Scenario>";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Placement, RobotsMayTouchButNotOverlap) {
  // e-pucks have a radius of 0.0375 m: 0.075 apart they touch.
  EXPECT_EQ(failure(twoRobots("x=\"0.075\"")), "");
  const std::string e = failure(twoRobots("x=\"0.07\""));
  EXPECT_TRUE(has(e, "inline.xml:6: robot 'r1' at (0.07, 0) overlaps robot 'r0' at (0, 0)")) << e;
  // A cubic robot (a box chassis) turned 45 degrees, its corner into r0.
  EXPECT_EQ(failure(twoRobots("type=\"cubic\" x=\"0.2\"")), "");
  EXPECT_TRUE(has(failure(twoRobots("type=\"cubic\" x=\"0.08\" yaw=\"45\"")), "overlaps robot 'r0'"));
}

TEST(Placement, ARobotInsideAWallOrASolidBodyIsRefused) {
  const std::string block = "<Box name=\"block\" x=\"0.3\" y=\"0.3\" sx=\"0.2\" sy=\"0.1\" sz=\"0.06\" yaw=\"30\"/>";
  std::string e = failure(twoRobots("x=\"0.3\" y=\"0.3\"", block));
  EXPECT_TRUE(has(e, "inline.xml:6:")) << e;
  EXPECT_TRUE(has(e, "overlaps the <Box name=\"block\"> of line 3")) << e;
  e = failure(twoRobots("x=\"0.4\" y=\"0.36\"", block));  // partly, at the box's corner
  EXPECT_TRUE(has(e, "overlaps the <Box name=\"block\">")) << e;
  e = failure(twoRobots("x=\"0.49\""));
  EXPECT_TRUE(has(e, "overlaps a wall")) << e;
  EXPECT_EQ(failure(twoRobots("x=\"0.46\"")), "") << "0.0375 m from the wall at 0.5";
  // A cylinder under the robot, a sphere resting on the floor beside it.
  EXPECT_TRUE(has(failure(twoRobots("x=\"-0.3\"", "<Cylinder name=\"post\" x=\"-0.3\" radius=\"0.005\"/>")),
                  "overlaps the <Cylinder name=\"post\"> of line 3"));
  EXPECT_TRUE(has(failure(twoRobots("x=\"-0.3\"", "<Sphere x=\"-0.26\" radius=\"0.02\" mass=\"0.01\"/>")),
                  "overlaps the <Sphere> of line 3"));
  // What a robot does not touch: a body above it, a non-solid body.
  EXPECT_EQ(failure(twoRobots("x=\"-0.3\"", "<Sphere x=\"-0.3\" z=\"0.5\" radius=\"0.02\"/>")), "");
  EXPECT_EQ(failure(twoRobots("x=\"-0.3\"", "<Box x=\"-0.3\" sx=\"0.2\" sy=\"0.2\" sz=\"0.2\" solid=\"false\"/>")), "");
}

TEST(Placement, AScenarioHoldsAtMostTheRobotLimit) {
  auto robots = [](std::size_t n) {
    std::ostringstream xml;
    xml << "<Scenario>\n<Map width=\"9\" length=\"9\" walls=\"false\"/>\n";
    for (std::size_t i = 0; i < n; ++i)
      xml << "<Robot name=\"r" << i << "\" x=\"" << -4.4 + 0.2 * (i % 40) << "\" y=\"" << -4.4 + 0.2 * (i / 40)
          << "\"/>\n";
    return xml.str() + "</Scenario>";
  };
  EXPECT_EQ(simtest::parse(robots(sim::kMaxRobots)).robots.size(), sim::kMaxRobots);
  try {
    simtest::parse(robots(sim::kMaxRobots + 1));
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.line(), static_cast<int>(sim::kMaxRobots) + 3) << e.what();
    EXPECT_TRUE(has(e.what(), "robot number 1001; a scenario holds at most 1000 robots")) << e.what();
  }
}

TEST(Placement, EveryShippedScenarioLoadsAndSteps) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(ANNEVO_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".xml") continue;
    SCOPED_TRACE(entry.path().string());
    sim::GetConfig config;
    config.parseFile(entry.path().string());
    const fs::path out = fs::temp_directory_path() / ("annevo_placement_" + entry.path().stem().string());
    fs::create_directories(out);
    sim::Simulation s(config.scenario(), sim::RunOptions{out.string(), 1});
    s.run(5);
    s.finish();
    ++count;
  }
  EXPECT_GE(count, 7);
}
