// Plugins (thesis 5.2.2): a library named by <Plugin> or by a controller's
// type="Plugin:PATH" is loaded, its StartPlugin registers controllers and
// components, and its controller gets ticks and its parameters and drives its
// robot. The plugin (plugin/test_plugin.cpp) is built against the SDK headers
// only.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "annevo/error.h"
#include "sim/controller.h"
#include "sim_test_util.h"

namespace fs = std::filesystem;

namespace {

template <class Fn>
Fn pluginFunction(const char* name) {
  void* handle = dlopen(SIM_TEST_PLUGIN, RTLD_NOW | RTLD_NOLOAD);
  EXPECT_NE(handle, nullptr) << "the scenario loaded the plugin";
  return reinterpret_cast<Fn>(dlsym(handle, name));
}

std::string scenario(const std::string& pluginAttr, const std::string& controllerType, const std::string& cls,
                     const std::string& extraParams = "") {
  return "<Scenario><Map width=\"2\" length=\"2\"/>"
         "<Robot name=\"r0\" x=\"0\" y=\"0\"/>" +
         pluginAttr + "<Controller name=\"driver\" type=\"" + controllerType + "\"" + cls +
         " robotToControl=\"r0\"><Param name=\"speed\" value=\"4\"/>" + extraParams + "</Controller></Scenario>";
}

}  // namespace

TEST(Plugin, AControllerFromAPluginGetsTicksAndParametersAndDrivesItsRobot) {
  const std::string lib = SIM_TEST_PLUGIN;
  auto s = simtest::make(scenario("<Plugin name=\"" + lib + "\"><Param name=\"counter\" value=\"1\"/></Plugin>",
                                  "Plugin:" + lib, " class=\"DriveController\""));
  s->run(100);
  sim::GameManager& gm = s->gameManager();
  sim::ControllerComponentBase* c = gm.findController("driver");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->robotName(), "r0");
  EXPECT_EQ(c->params().at("speed"), "4");
  EXPECT_EQ(pluginFunction<long (*)(sim::ControllerComponentBase*)>("simTestControllerTicks")(c), 100);
  EXPECT_EQ(pluginFunction<long (*)(sim::ControllerComponentBase*)>("simTestControllerEcho")(c), 10)
      << "a message to its own robot came back within the tick";
  EXPECT_GT(gm.findRobot("r0")->pose().x, 0.05) << "the plugin's controller drove the robot forward";
  sim::GMComponent* counter = gm.findComponent("TickCounter");
  ASSERT_NE(counter, nullptr) << "StartPlugin added a component, with the <Plugin>'s params";
  EXPECT_EQ(pluginFunction<long (*)(sim::GMComponent*)>("simTestCounterTicks")(counter), 100);
}

TEST(Plugin, ABareNameResolvesInATrustedFolderAndTheClassMayBeOmitted) {
  const fs::path lib(SIM_TEST_PLUGIN);
  sim::GetConfig config;
  config.setPluginTrust(sim::PluginTrust{{lib.parent_path().string()}, {}});
  config.parseString(scenario("", "Plugin:" + lib.filename().string(), ""), "inline.xml", "/also/nonexistent");
  EXPECT_EQ(config.controllers()[0].libraryPath, fs::absolute(lib).lexically_normal().string());
  sim::Simulation s(config.scenario(), sim::RunOptions{"/tmp", 1});
  s.run(3);
  EXPECT_NE(s.gameManager().findController("driver"), nullptr)
      << "the library registers one controller type, so class is optional";
}

TEST(Plugin, ABareNameIsNotLookedUpInTheScenarioFolder) {
  const fs::path lib(SIM_TEST_PLUGIN);
  sim::GetConfig config;
  try {
    config.parseString(scenario("", "Plugin:" + lib.filename().string(), ""), "inline.xml", lib.parent_path().string());
    FAIL() << "a library beside the scenario was accepted by its bare name";
  } catch (const annevo::UserError& e) {
    EXPECT_NE(std::string(e.what()).find("not found in the trusted plugin folders"), std::string::npos) << e.what();
  }
}

TEST(Plugin, TheSearchPathVariableNamesTrustedFolders) {
  const fs::path lib(SIM_TEST_PLUGIN);
  const std::string name = lib.filename().string();
  setenv("ANNEVO_PLUGIN_PATH", ("/nonexistent:" + lib.parent_path().string()).c_str(), 1);
  EXPECT_EQ(sim::resolvePluginPath(name, "/also/nonexistent", {}, "inline.xml", 1),
            fs::absolute(lib).lexically_normal().string());
  EXPECT_EQ(sim::resolvePluginPath(lib.string(), "/also/nonexistent", {}, "inline.xml", 1),
            fs::absolute(lib).lexically_normal().string())
      << "an absolute path into a trusted folder";
  unsetenv("ANNEVO_PLUGIN_PATH");
  EXPECT_THROW(sim::resolvePluginPath(name, "/also/nonexistent", {}, "inline.xml", 1), annevo::UserError);
  EXPECT_THROW(sim::resolvePluginPath(lib.string(), "/also/nonexistent", {}, "inline.xml", 1), annevo::UserError)
      << "an absolute path outside the trusted folders";
  EXPECT_EQ(
      sim::resolvePluginPath(lib.string(), "/also/nonexistent", sim::PluginTrust{{}, {lib.string()}}, "inline.xml", 1),
      fs::absolute(lib).lexically_normal().string())
      << "an allowed file";
}

TEST(Plugin, AnUnregisteredClassNamesTheRegisteredOnes) {
  const std::string lib = SIM_TEST_PLUGIN;
  try {
    simtest::make(scenario("", "Plugin:" + lib, " class=\"RobotControler\""));
    FAIL() << "expected a UserError";
  } catch (const annevo::UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no controller class 'RobotControler'"), std::string::npos) << m;
    EXPECT_NE(m.find("DriveController"), std::string::npos) << m;
  }
}

TEST(Plugin, ControllersGetTheRunsOutputFolder) {
  const fs::path out = fs::temp_directory_path() / "swarmsim_plugin_output";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string lib = SIM_TEST_PLUGIN;
  sim::Simulation s(simtest::parse(scenario("", "Plugin:" + lib, "", "<Param name=\"mark\" value=\"hello\"/>")),
                    sim::RunOptions{out.string(), 1});
  std::ifstream in(out / "hello.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "driver");
}
