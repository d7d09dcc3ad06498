// swarmsim host — GetConfig (thesis 5.2.1): parses a scenario file (XML, TinyXML2)
// into plain structs: world settings, the map, robots with their sensors,
// controllers and plugins. docs/scenario-format.md documents every element.
// Every mistake is an annevo::UserError with file, line and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/arena.h"
#include "sim/game_manager.h"
#include "sim/types.h"

namespace sim {

struct WorldSpec {
  double timeStep = 0.01;     // s, fixed physics step (one tick)
  double duration = 60.0;     // s, default run length (--seconds/--steps override)
  std::uint64_t seed = 1;     // run seed (--seed overrides)
  double gravity = -9.81;     // m/s^2 along z
  int solverIterations = 20;  // dWorldQuickStep iterations
};

// A fixed or movable body of the map (<Box>, <Cylinder>, <Sphere>).
struct MapObjectSpec {
  ObjectSpec object;
  int line = 0;
};

// A coloured rectangle on the floor, seen by the ground sensors (<Patch>).
struct FloorPatch {
  double minX = 0, minY = 0, maxX = 0, maxY = 0;
  Color color;
};

struct MapSpec {
  double width = 1.0;   // m, floor extent along x (centred on the origin)
  double length = 1.0;  // m, floor extent along y
  Color floorColor{0.85, 0.85, 0.85};
  bool walls = true;
  double wallHeight = 0.1;      // m
  double wallThickness = 0.02;  // m
  Color wallColor{0.55, 0.35, 0.2};
  std::vector<FloorPatch> patches;
  std::vector<MapObjectSpec> objects;
};

struct PluginSpec {
  std::string name;          // file name, e.g. "libann.so"
  std::string path;          // folder as written
  std::string resolvedPath;  // absolute file found by the search (see resolvePluginPath)
  ParamMap params;
  int line = 0;
};

struct Scenario {
  std::string file;  // as given (for messages)
  std::string dir;   // folder of the file, for relative paths
  WorldSpec world;
  MapSpec map;
  std::vector<RobotSpec> robots;
  std::vector<ControllerSpec> controllers;
  std::vector<PluginSpec> plugins;
};

class GetConfig {
 public:
  // Parses a scenario file; relative plugin paths resolve against its folder.
  void parseFile(const std::string& file);
  // Parses XML text; `file` names it in messages, `dir` is the folder for
  // relative paths.
  void parseString(const std::string& xml, const std::string& file, const std::string& dir);

  const Scenario& scenario() const { return scenario_; }
  const WorldSpec& world() const { return scenario_.world; }
  const MapSpec& map() const { return scenario_.map; }
  const std::vector<RobotSpec>& robots() const { return scenario_.robots; }
  const std::vector<ControllerSpec>& controllers() const { return scenario_.controllers; }
  const std::vector<PluginSpec>& plugins() const { return scenario_.plugins; }

  // false: <Plugin> and Plugin:PATH are read but no library is looked for
  // (annevo-robot, whose controllers are linked in). Default true.
  void setResolvePlugins(bool on) { resolvePlugins_ = on; }

 private:
  Scenario scenario_;
  bool resolvePlugins_ = true;
};

// Checks a controller's type once (Scripted, Plugin:PATH, or "" with a class
// registered earlier) and finds a plugin's library; sets spec.resolved.
// UserError naming `file` and the spec's line.
void resolveControllerType(ControllerSpec& spec, const std::string& scenarioDir, const std::string& file);

// Finds a plugin library. An absolute path is taken as is. A relative one is
// tried against, in order: the scenario's folder, every folder of the
// environment variable SWARMSIM_PLUGIN_PATH (colon-separated), then the
// folders baked in at build time (the build tree's plugin folders, then the
// install prefix's lib folder); in the search folders both the relative path
// and its file name alone are tried. Returns "" when nothing exists.
std::string resolvePluginPath(const std::string& path, const std::string& scenarioDir);
// The folders tried after the scenario's, in order (for messages and docs).
std::vector<std::string> pluginSearchPath();

}  // namespace sim
