// libann.so loaded by swarmsim from a scenario (thesis 5.2.2, 5.3.4): it
// registers RobotController and AnnDriver, adds the food component when the
// <Plugin> element asks for food, and a user plugin can add a fitness function.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "controller_test_util.h"

namespace fs = std::filesystem;

namespace {

const std::string kPluginDir = fs::path(ANN_PLUGIN).parent_path().string();

std::string scenario(const std::string& plugins, const std::string& controllerParams) {
  return "<Scenario><World timeStep=\"0.01\"/><Map width=\"0.6\" length=\"0.6\"/>"
         "<Robot type=\"epuck\" name=\"r0\"/>" +
         plugins + "<Controller name=\"c0\" type=\"Plugin:" + std::string(ANN_PLUGIN) +
         "\" class=\"RobotController\" robotToControl=\"r0\">" + controllerParams + "</Controller></Scenario>";
}

}  // namespace

TEST(AnnPlugin, RegistersTheControllersAndTheFoodComponent) {
  const std::string out = ctest::freshDir("plugin");
  auto s = ctest::simulate(
      scenario("<Plugin name=\"libann.so\" path=\"" + kPluginDir + "\"><Param name=\"food\" value=\"4\"/></Plugin>",
               "<Param name=\"ticksPerDriver\" value=\"50\"/>"
               "<Param name=\"PopulationSize\" value=\"3\"/>"),
      out);
  auto& gm = s->gameManager();
  const auto types = gm.controllerTypes();
  EXPECT_NE(std::find(types.begin(), types.end(), "RobotController"), types.end());
  EXPECT_NE(std::find(types.begin(), types.end(), "AnnDriver"), types.end());
  EXPECT_NE(gm.findComponent("GlobalFoodController"), nullptr);
  EXPECT_NE(gm.findComponent("AnnFitnessFunctions"), nullptr);
  s->run(200);
  s->finish();
  // 4 food balls in the scene; 4 evaluations logged.
  EXPECT_EQ(gm.objects().size(), 4u);
  const std::string evals = ctest::readFile(out + "/c0/evaluations.csv");
  EXPECT_EQ(std::count(evals.begin(), evals.end(), '\n'), 1 + 4);
}

TEST(AnnPlugin, WithoutFoodParamsThereIsNoFood) {
  auto s = ctest::simulate(scenario("", "<Param name=\"ticksPerDriver\" value=\"50\"/>"), "");
  EXPECT_EQ(s->gameManager().findComponent("GlobalFoodController"), nullptr);
  s->run(10);
  EXPECT_TRUE(s->gameManager().objects().empty());
}

// The plugin sees only its parameters; the host adds the scenario's file and
// the <Plugin> element's line to what the plugin rejects.
TEST(AnnPlugin, ABadPluginParameterNamesTheFileTheLineAndTheRange) {
  const std::string xml = scenario(
      "\n<Plugin name=\"libann.so\" path=\"" + kPluginDir + "\"><Param name=\"eatDistance\" value=\"-1\"/></Plugin>",
      "");
  try {
    ctest::simulate(xml, ctest::freshDir("bad_plugin_param"));
    FAIL() << "a negative eatDistance was accepted";
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), "inline.xml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find(
                  "plugin libann.so: parameter eatDistance = \"-1\": expected a finite number in [0, 10]"),
              std::string::npos)
        << e.what();
  }
}

TEST(AnnPlugin, ExportsOnlyTheEntryPoint) {
  // hidden visibility: nothing of rtnn/evo/controllers leaks into the host
  const std::string cmd = "nm -D --defined-only " + std::string(ANN_PLUGIN) + " | grep -c ' T '";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  EXPECT_EQ(std::stoi(buf), 1);
}

TEST(AnnPlugin, AUserPluginAddsAFitnessFunction) {
  const std::string out = ctest::freshDir("userfitness");
  const std::string plugins = "<Plugin name=\"libann.so\" path=\"" + kPluginDir + "\"/><Plugin name=\"" +
                              fs::path(FITNESS_PLUGIN).filename().string() + "\" path=\"" +
                              fs::path(FITNESS_PLUGIN).parent_path().string() + "\"/>";
  auto s = ctest::simulate(scenario(plugins,
                                    "<Param name=\"fitness\" value=\"forward-motion\"/>"
                                    "<Param name=\"fitness.backwardPenalty\" value=\"2\"/>"
                                    "<Param name=\"ticksPerDriver\" value=\"40\"/>"),
                           out);
  s->run(80);
  s->finish();
  const std::string evals = ctest::readFile(out + "/c0/evaluations.csv");
  EXPECT_EQ(std::count(evals.begin(), evals.end(), '\n'), 1 + 2);
  // Without the user plugin the name is unknown, and the message lists the known ones.
  try {
    ctest::simulate(scenario("", "<Param name=\"fitness\" value=\"forward-motion\"/>"), "");
    FAIL();
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle-avoidance"), std::string::npos) << e.what();
  }
}

TEST(AnnPlugin, TheShippedScenariosParseAndStart) {
  for (const char* name : {"food_gathering.xml", "wall_following.xml", "obstacle_avoidance.xml",
                           "swarm_food_gathering.xml", "watch_saved_network.xml", "watch_food_gatherer.xml"}) {
    const std::string file = std::string(ANNEVO_SOURCE_DIR) + "/scenarios/" + name;
    SCOPED_TRACE(file);
    sim::GetConfig config;
    config.parseFile(file);
    const std::string out = ctest::freshDir(std::string("shipped_") + name);
    sim::Simulation s(config.scenario(), sim::RunOptions{out, 1});
    s.run(20);
    s.finish();
  }
}

TEST(AnnPlugin, TheAnnDriverTypeDrivesASavedNetwork) {
  const std::string dir = ctest::freshDir("anndriver");
  ann::RTNN net(9, 2);
  net.addLink(8, 9, 0.5);  // bias -> both wheels at half speed
  net.addLink(8, 10, 0.5);
  ann::NNOutput::outputToFile(net, dir + "/half.dot", "dot");
  const std::string xml =
      "<Scenario><World timeStep=\"0.01\"/><Map width=\"2\" length=\"2\"/>"
      "<Robot type=\"epuck\" name=\"r0\"/>"
      "<Controller name=\"d0\" type=\"Plugin:" +
      std::string(ANN_PLUGIN) + "\" class=\"AnnDriver\" robotToControl=\"r0\"><Param name=\"network\" value=\"" + dir +
      "/half.dot\"/></Controller>"
      "</Scenario>";
  auto s = ctest::simulate(xml, dir, 1, dir);
  s->run(200);
  // Half of the e-puck's 2 pi rad/s on both wheels: straight ahead (+x) at
  // about pi * 0.0205 m/s for ~2 s (minus the motors' start-up).
  const sim::Pose p = s->gameManager().findRobot("r0")->pose();
  EXPECT_NEAR(p.y, 0.0, 0.005);
  const double twoSeconds = 2.0 * (M_PI * 0.0205);  // m at half speed
  EXPECT_GT(p.x, 0.9 * twoSeconds);
  EXPECT_LT(p.x, 1.01 * twoSeconds);
  // A network that does not fit the driver's map is a user error.
  ann::NNOutput::outputToFile(ann::RTNN(3, 2), dir + "/small.dot", "dot");
  std::string bad = xml;
  bad.replace(bad.find("/half.dot"), 9, "/small.dot");
  EXPECT_THROW(ctest::simulate(bad, dir, 1, dir), annevo::UserError);
}
