// Helpers for the swarmsim tests: scenarios from inline XML.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "annevo/error.h"
#include "config.h"
#include "simulation.h"

namespace simtest {

// The tests' plugin libraries (the folder of sim_test_plugin) are trusted.
inline sim::PluginTrust testTrust() {
  sim::PluginTrust trust;
#ifdef SIM_TEST_PLUGIN
  trust.folders.push_back(std::filesystem::path(SIM_TEST_PLUGIN).parent_path().string());
#endif
  return trust;
}

inline sim::Scenario parse(const std::string& xml, const std::string& dir = ".",
                           const sim::PluginTrust& trust = testTrust()) {
  sim::GetConfig config;
  config.setPluginTrust(trust);
  config.parseString(xml, "inline.xml", dir);
  return config.scenario();
}

inline std::unique_ptr<sim::Simulation> make(const std::string& xml, std::uint64_t seed = 1) {
  return std::make_unique<sim::Simulation>(parse(xml), sim::RunOptions{"/tmp", seed});
}

// The UserError message of building `xml` (parse and world), "" when it is fine.
inline std::string failure(const std::string& xml) {
  try {
    make(xml);
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "";
}

// One e-puck in an empty walled arena, with a scripted controller.
inline std::string oneEpuck(double left, double right, const std::string& sensors = "", double size = 3.0,
                            const std::string& extraMap = "") {
  return "<Scenario><World timeStep=\"0.01\"/><Map width=\"" + std::to_string(size) + "\" length=\"" +
         std::to_string(size) + "\">" + extraMap +
         "</Map>"
         "<Robot type=\"epuck\" name=\"r0\" x=\"0\" y=\"0\" yaw=\"0\">" +
         sensors +
         "</Robot>"
         "<Controller name=\"c0\" type=\"Scripted\" robotToControl=\"r0\">"
         "<Param name=\"left\" value=\"" +
         std::to_string(left) + "\"/><Param name=\"right\" value=\"" + std::to_string(right) +
         "\"/></Controller></Scenario>";
}

}  // namespace simtest
