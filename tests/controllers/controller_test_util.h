// Helpers for the controller tests: worlds with libann.so's components built
// in-process (the plugin's code linked statically) or loaded from the plugin.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "config.h"
#include "sim/arena.h"
#include "simulation.h"
#include "start_plugin.h"

namespace ctest {

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string freshDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("annevo_ctest_" + name)).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::unique_ptr<sim::Simulation> simulate(const std::string& xml, const std::string& outputDir,
                                                 std::uint64_t seed = 1, const std::string& dir = ".") {
  sim::GetConfig config;
#ifdef FITNESS_PLUGIN
  // The example user plugin is built beside the tests, not in a plugin folder.
  config.setPluginTrust(sim::PluginTrust{{}, {FITNESS_PLUGIN}});
#endif
  config.parseString(xml, "inline.xml", dir);
  return std::make_unique<sim::Simulation>(config.scenario(), sim::RunOptions{outputDir, seed});
}

// One e-puck (default outfit) in a walled square arena, no controller.
inline std::string arena(double size = 0.6, const std::string& extra = "") {
  return "<Scenario><World timeStep=\"0.01\"/><Map width=\"" + std::to_string(size) + "\" length=\"" +
         std::to_string(size) + "\"/><Robot type=\"epuck\" name=\"r0\" x=\"0\" y=\"0\" yaw=\"0\"/>" + extra +
         "</Scenario>";
}

// Starts the plugin's code (linked statically) in `s`'s world and adds a
// RobotController for r0 with `params`.
inline sim::ControllerComponentBase& addRobotController(sim::Simulation& s, const sim::ParamMap& params,
                                                        const sim::ParamMap& pluginParams = {},
                                                        const std::string& cls = "RobotController") {
  components::AnnPluginEntryPoint entry;
  entry.StartPlugin(s.gameManager(), pluginParams);
  sim::ControllerSpec spec;
  spec.name = "evolver";
  spec.className = cls;
  spec.robotToControl = "r0";
  spec.params = params;
  spec.line = 3;
  return s.arena().addController(spec);
}

}  // namespace ctest
