// swarmsim host — GetConfig (thesis 5.2.1): parses a scenario file (XML, TinyXML2)
// into plain structs: world settings, the map, robots with their sensors,
// controllers and plugins. docs/scenario-format.md documents every element.
// Every mistake is an annevo::UserError with file, line and what was expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/arena.h"
#include "sim/game_manager.h"
#include "sim/types.h"

namespace sim {

// The most robots a world holds (docs/scenario-format.md, "<Robot>"): a
// world of 1,000 e-pucks steps about 16 times per wall second on one core
// (0.16x real time at the default 10 ms step).
inline constexpr std::size_t kMaxRobots = 1000;

struct WorldSpec {
  double timeStep = 0.01;     // s, fixed physics step (one tick)
  double duration = 60.0;     // s, default run length (--seconds/--steps override)
  std::uint64_t seed = 1;     // run seed (--seed overrides)
  double gravity = -9.81;     // m/s^2 along z
  int solverIterations = 20;  // dWorldQuickStep iterations
  // Robot-to-robot messages (sendToRobot) reach robots at most this far, m
  // (chassis centre to centre); infinity: everywhere.
  double messageRange = 1.0;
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

// Which plugin libraries a scenario may load (docs/plugin.md, "Trust"). A
// scenario that names a plugin runs its code, so only files the user chose are
// loaded: a bare file name (libann.so) is looked up in the trusted folders
// only; any other path must lie directly in a trusted folder or be named in
// `allowed`. The trusted folders, in search order: `folders`
// (--plugin-path), the environment variable ANNEVO_PLUGIN_PATH
// (colon-separated), the build tree's plugin folders, the install prefix's
// lib folder. Never the scenario's folder.
struct PluginTrust {
  std::vector<std::string> folders;  // --plugin-path DIR, in order
  std::vector<std::string> allowed;  // --allow-plugin PATH: files trusted wherever they are
};

struct Scenario {
  std::string file;  // as given (for messages)
  std::string dir;   // folder of the file, for relative paths
  WorldSpec world;
  MapSpec map;
  std::vector<RobotSpec> robots;
  std::vector<ControllerSpec> controllers;
  std::vector<PluginSpec> plugins;
  PluginTrust pluginTrust;  // what it was parsed with; also for plugins named at run time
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
  // The plugin libraries this scenario may load (default: the trusted
  // folders only, nothing allowed outside them).
  void setPluginTrust(PluginTrust trust) { trust_ = std::move(trust); }

 private:
  Scenario scenario_;
  bool resolvePlugins_ = true;
  PluginTrust trust_;
};

// Checks a controller's type once (Scripted, Plugin:PATH, or "" with a class
// registered earlier) and finds a plugin's library under `trust`; sets
// spec.resolved. UserError naming `file` and the spec's line.
void resolveControllerType(ControllerSpec& spec, const std::string& scenarioDir, const std::string& file,
                           const PluginTrust& trust = {});

// Finds a plugin library under `trust` (see PluginTrust): a bare file name in
// the trusted folders, in order; any other path (absolute, or relative to
// `scenarioDir`) must exist and lie directly in a trusted folder or be one of
// trust.allowed. Returns the absolute, normalised path of a regular file.
// Throws annevo::UserError naming `file`:`line` when nothing is found, when
// the path is not a regular file (a FIFO, a device, a folder) or when it is
// not trusted.
std::string resolvePluginPath(const std::string& path, const std::string& scenarioDir, const PluginTrust& trust,
                              const std::string& file, int line);
// What is wrong with a body's physical values for ODE (sizes, mass,
// position; docs/scenario-format.md, "Physical ranges"), or "" when nothing.
// The scenario parser and GameManager::addObject check every body with it.
std::string physicalProblem(const ObjectSpec& object);

// The trusted plugin folders in search order (see PluginTrust).
std::vector<std::string> pluginSearchPath(const PluginTrust& trust = {});

}  // namespace sim
