// Scenario files (thesis figure 5.2; docs/scenario-format.md): a good file
// gives the robots, controllers, plugins and map it describes; every bad one
// fails with file, line and what was expected, and swarmsim exits non-zero.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "annevo/error.h"
#include "sim_test_util.h"

namespace {

// The UserError message of parsing (and building) `xml`, or "" when it is fine.
std::string failure(const std::string& xml) {
  try {
    auto sim = simtest::make(xml);
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "";
}

std::string runSwarmsim(const std::string& args, int& exitCode) {
  const std::string cmd = std::string(SWARMSIM_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "swarmsim_test_scenarios";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

}  // namespace

TEST(Scenario, AGoodFileDescribesWorldMapRobotsSensorsAndControllers) {
  const auto s = simtest::parse(R"(<?xml version="1.0"?>
<Scenario>
  <World timeStep="0.005" duration="12" seed="42" gravity="-9.81"/>
  <Map width="2" length="1.5" floorColor="white" wallHeight="0.05" wallColor="#ff0000">
    <Box name="b" x="0.1" y="0.2" sx="0.1" sy="0.2" sz="0.3" yaw="90" color="0 0 1" mass="0.5"/>
    <Cylinder x="-0.5" radius="0.05" height="0.1" color="red"/>
    <Sphere y="0.4" radius="0.02" color="purple" solid="false"/>
    <Patch minX="0" minY="0" maxX="0.2" maxY="0.2" color="black"/>
  </Map>
  <Robot type="epuck" name="r0" x="0.5" y="-0.25" yaw="90">
    <Sensor type="infrared" name="ir" range="0.05"/>
    <Sensor type="camera" name="eye" pixels="16"/>
  </Robot>
  <Robot type="cubic" name="r1"/>
  <Controller name="c0" type="Scripted" robotToControl="r0" parameter="">
    <Param name="left" value="1"/>
    <Param name="right" value="2"/>
  </Controller>
</Scenario>)");
  EXPECT_DOUBLE_EQ(s.world.timeStep, 0.005);
  EXPECT_DOUBLE_EQ(s.world.duration, 12);
  EXPECT_EQ(s.world.seed, 42u);
  EXPECT_DOUBLE_EQ(s.map.width, 2);
  EXPECT_EQ(s.map.wallColor, (sim::Color{1, 0, 0}));
  ASSERT_EQ(s.map.objects.size(), 3u);
  EXPECT_DOUBLE_EQ(s.map.objects[0].object.size.z, 0.3);
  EXPECT_DOUBLE_EQ(s.map.objects[0].object.position.z, 0.15) << "bodies rest on the floor by default";
  EXPECT_NEAR(s.map.objects[0].object.yaw, M_PI / 2, 1e-12) << "angles in the file are degrees";
  EXPECT_FALSE(s.map.objects[2].object.solid);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].name, "r0");
  EXPECT_NEAR(s.robots[0].pose.yaw, M_PI / 2, 1e-12);
  ASSERT_EQ(s.robots[0].sensors.size(), 2u);
  EXPECT_EQ(s.robots[0].sensors[1].name, "eye");
  EXPECT_EQ(s.robots[0].sensors[0].settings.at("range"), "0.05");
  EXPECT_EQ(s.robots[1].type, "cubic");
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].robotToControl, "r0");
  EXPECT_EQ(s.controllers[0].params.at("right"), "2");
}

TEST(Scenario, AnXmlSyntaxErrorNamesTheLine) {
  const std::string e = failure("<Scenario>\n<World timeStep=\"0.01\">\n<Robot name=\"r0\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:"), std::string::npos) << e;
  EXPECT_NE(e.find("XML syntax error"), std::string::npos) << e;
}

TEST(Scenario, AnUnknownElementNamesItsLineAndTheExpectedElements) {
  const std::string e = failure("<Scenario>\n<World/>\n<Robbot name=\"r0\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown element <Robbot>"), std::string::npos) << e;
  EXPECT_NE(e.find("expected <World>, <Map>, <Robot>, <Plugin> or <Controller>"), std::string::npos) << e;
}

TEST(Scenario, AnUnknownAttributeNamesItsLineAndTheExpectedAttributes) {
  const std::string e = failure("<Scenario>\n<World/>\n\n<Robot name=\"r0\" heading=\"3\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("<Robot>: unknown attribute heading"), std::string::npos) << e;
  EXPECT_NE(e.find("yaw"), std::string::npos) << e;
}

TEST(Scenario, AnUnknownSensorSettingNamesItsLine) {
  const std::string e =
      failure("<Scenario>\n<Robot name=\"r0\">\n<Sensor type=\"camera\" pixles=\"3\"/>\n</Robot>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown attribute pixles"), std::string::npos) << e;
  EXPECT_NE(e.find("pixels"), std::string::npos) << e;
}

TEST(Scenario, ABadNumberNamesTheAttributeAndWhatWasExpected) {
  std::string e = failure("<Scenario>\n<World timeStep=\"fast\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("<World>: attribute timeStep = \"fast\": expected a finite number in [1e-05, 0.1]"),
            std::string::npos)
      << e;
  e = failure("<Scenario>\n<Robot name=\"r0\" x=\"0.1m\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("attribute x = \"0.1m\": expected a finite number"), std::string::npos) << e;
  e = failure("<Scenario>\n<World timeStep=\"-1\"/>\n</Scenario>");
  EXPECT_NE(e.find("[1e-05, 0.1]"), std::string::npos) << e;
}

// One syntax for every attribute (docs/parameters.md): nan is no number,
// booleans have one set of spellings, out-of-range values name the range.
TEST(Scenario, EveryNumericAttributeRejectsNanAndEveryBooleanTheSameSpellings) {
  const std::pair<std::string, std::string> nan[] = {
      {"<World gravity=\"nan\"/>", "attribute gravity = \"nan\""},
      {"<Map width=\"nan\"/>", "attribute width = \"nan\""},
      {"<Map><Box mass=\"nan\"/></Map>", "attribute mass = \"nan\""},
      {"<Map><Cylinder radius=\"inf\"/></Map>", "attribute radius = \"inf\""},
      {"<Robot name=\"r\" yaw=\"nan\"/>", "attribute yaw = \"nan\""},
      {"<Robot name=\"r\"><Sensor type=\"infrared\" range=\"nan\"/></Robot>", "attribute range = \"nan\""},
      {"<Robot name=\"r\"><Sensor type=\"infrared\" angles=\"0,nan\"/></Robot>", "attribute angles = \"0,nan\""},
      {"<Robot name=\"r\"/><Controller name=\"c\" type=\"Scripted\" robotToControl=\"r\"><Param name=\"left\" "
       "value=\"nan\"/></Controller>",
       "parameter left = \"nan\""},
      {"<World seed=\"18446744073709551616\"/>", "attribute seed = \"18446744073709551616\": too large"},
  };
  for (const auto& [element, needle] : nan) {
    const std::string e = failure("<Scenario>\n" + element + "\n</Scenario>");
    EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << element << ": " << e;
    EXPECT_NE(e.find(needle), std::string::npos) << element << ": " << e;
  }
  for (const char* yes : {"true", "True", "yes", "on", "1"})
    EXPECT_TRUE(simtest::parse("<Scenario><Map walls=\"" + std::string(yes) + "\"/></Scenario>").map.walls) << yes;
  for (const char* no : {"false", "NO", "off", "0"})
    EXPECT_FALSE(simtest::parse("<Scenario><Map walls=\"" + std::string(no) + "\"/></Scenario>").map.walls) << no;
  const std::string e = failure("<Scenario>\n<Map walls=\"maybe\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:2: <Map>: attribute walls = \"maybe\": expected true or false"), std::string::npos) << e;
}

TEST(Scenario, AControllerForAMissingRobotNamesTheRobotsThereAre) {
  const std::string e = failure(
      "<Scenario>\n<Robot name=\"r0\"/>\n<Controller name=\"c\" type=\"Scripted\" "
      "robotToControl=\"r9\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("robotToControl 'r9'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected one of: r0"), std::string::npos) << e;
}

TEST(Scenario, AMissingPluginLibraryNamesTheSearchedFolders) {
  std::string e = failure("<Scenario>\n\n<Plugin name=\"libnothere.so\" path=\"lib/\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("plugin library 'lib/libnothere.so' not found"), std::string::npos) << e;
  e = failure(
      "<Scenario><Robot name=\"r0\"/>\n<Controller name=\"c\" type=\"Plugin:libnothere.so\" "
      "robotToControl=\"r0\"/></Scenario>");
  EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
}

TEST(Scenario, ALibraryWithoutTheEntrySymbolIsRejected) {
  const std::string e = failure("<Scenario>\n<Plugin name=\"" + std::string(SIM_TEST_NOENTRY) + "\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("does not export CreatePluginEntryPoint"), std::string::npos) << e;
}

TEST(Scenario, DuplicateNamesAndRobotsOutsideTheFloorAreRejected) {
  std::string e = failure("<Scenario>\n<Robot name=\"r0\"/>\n<Robot name=\"r0\" x=\"0.2\"/>\n</Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("already used on line 2"), std::string::npos) << e;
  e = failure("<Scenario><Map width=\"1\" length=\"1\"/>\n<Robot name=\"r0\" x=\"3\"/></Scenario>");
  EXPECT_NE(e.find("inline.xml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the floor"), std::string::npos) << e;
}

TEST(Scenario, BadScriptedParametersNameTheControllerLine) {
  const std::string e = failure(
      "<Scenario><Robot name=\"r0\"/>\n<Controller name=\"c\" type=\"Scripted\" robotToControl=\"r0\">\n"
      "<Param name=\"sequence\" value=\"0:1;2\"/></Controller></Scenario>");
  EXPECT_NE(e.find("inline.xml:3:"), std::string::npos) << e;  // the <Param>'s own line
  EXPECT_NE(e.find("parameter sequence = \"0:1;2\""), std::string::npos) << e;
}

TEST(Scenario, SwarmsimExitsNonZeroWithFileAndLineForABadScenario) {
  const std::string file = writeTemp("bad.xml", "<Scenario>\n<World seed=\"x\"/>\n</Scenario>\n");
  int code = 0;
  const std::string out = runSwarmsim(file + " --quiet", code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find(file + ":2:"), std::string::npos) << out;
  EXPECT_NE(out.find("attribute seed = \"x\": expected an integer"), std::string::npos) << out;
  const std::string missing = runSwarmsim("/nonexistent/scenario.xml --quiet", code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
}

// Bad flags are rejected before the run starts, with exit code 2 and the flag
// named: a run of hours must not end in "cannot write the trace".
TEST(Scenario, SwarmsimRejectsBadFlagsBeforeRunning) {
  const std::string arena = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/epuck_arena.xml --steps 5 --quiet ";
  const std::string tmp = std::filesystem::temp_directory_path().string();
  const std::pair<std::string, std::string> cases[] = {
      {arena + "--trace " + tmp, "--trace: is a directory"},
      {arena + "--trace /nonexistent/folder/trace.csv", "--trace: the folder /nonexistent/folder does not exist"},
      {arena + "--screenshot /nonexistent/folder/x.png", "--screenshot"},  // no folder, or no display
      {arena + "--seed -5", "--seed"},
      {arena + "--steps -1", "--steps"},
      {arena.substr(0, arena.find(" --steps")) + " --seconds nan --quiet", "--seconds = \"nan\""},
      {arena.substr(0, arena.find(" --steps")) + " --seconds 1e300 --quiet", "--seconds = \"1e300\": expected"},
      {arena + "--seed 18446744073709551616", "--seed"},
      {arena + "--no-such-flag", "--no-such-flag"},
      {std::string(ANNEVO_SOURCE_DIR) + "/scenarios --quiet",
       "is a directory, not a regular file; expected an XML scenario file"},
  };
  for (const auto& [args, needle] : cases) {
    int code = 0;
    const std::string out = runSwarmsim(args, code);
    EXPECT_EQ(code, 2) << args << "\n" << out;
    EXPECT_NE(out.find(needle), std::string::npos) << args << "\n" << out;
  }
}

TEST(Scenario, TheShippedArenaRunsHeadlessAndWritesATrace) {
  const auto dir = std::filesystem::temp_directory_path() / "swarmsim_test_run";
  std::filesystem::remove_all(dir);
  const std::string trace = (dir / "trace.csv").string();
  int code = -1;
  const std::string out =
      runSwarmsim(std::string(ANNEVO_SOURCE_DIR) + "/scenarios/epuck_arena.xml --steps 50 --output " + dir.string() +
                      " --trace " + trace + " --quiet",
                  code);
  EXPECT_EQ(code, 0) << out;
  std::ifstream in(trace);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "time,robot,x,y,z,yaw");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 3 * 51) << "three robots, the start and 50 ticks";
  EXPECT_TRUE(std::filesystem::is_directory(dir));
}

TEST(Scenario, ListControllersPrintsEveryTypeWithItsParameterTable) {
  int code = -1;
  const std::string out =
      runSwarmsim("--list-controllers " + std::string(ANNEVO_SOURCE_DIR) + "/scenarios/food_gathering.xml", code);
  EXPECT_EQ(code, 0) << out;
  for (const char* needle : {"Scripted - ", "RobotController - ", "AnnDriver - ", "ticksPerDriver", "[1, ",
                             "stopEvolutionFitness", "netStepsPerTick", "dockAfter"})
    EXPECT_NE(out.find(needle), std::string::npos) << needle << "\n" << out;
}
