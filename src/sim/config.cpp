// swarmsim — GetConfig: scenario files (thesis 5.2.1, figure 5.2;
// docs/scenario-format.md). Strict: unknown elements and attributes, bad
// numbers, duplicate names, missing robots and missing plugin files are
// annevo::UserErrors with file and line.
#include "config.h"

#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/number_text.h"
#include "sim/game_manager.h"

#ifndef SWARMSIM_BUILTIN_PLUGIN_DIRS
#define SWARMSIM_BUILTIN_PLUGIN_DIRS ""
#endif

namespace sim {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

std::vector<std::string> splitColon(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

using annevo::ParamSpec;

std::array<double, 3> rgb(const Color& c) { return {c.r, c.g, c.b}; }
Color color(const std::array<double, 3>& c) { return {c[0], c[1], c[2]}; }

// Attribute tables of the elements (docs/scenario-format.md).
constexpr double kCoordinate = 1e4;  // m, bound of positions
constexpr double kYaw = 1e6;         // degrees
// Physical ranges ODE handles (docs/scenario-format.md, "Physical ranges"):
// found by trying; a movable body of 1e-300 kg aborts inside ODE
// (dxNormalize4: the inertia underflows).
constexpr double kMinSize = 1e-4, kMaxSize = 100;  // m, edges, radii, heights
constexpr double kMinMass = 1e-6, kMaxMass = 1e6;  // kg, a movable body (0 = fixed)

std::vector<ParamSpec> worldSpecs() {
  const WorldSpec d;
  return {ParamSpec::real("timeStep", d.timeStep, 1e-5, 0.1, "fixed physics step (one tick), s"),
          ParamSpec::real("duration", d.duration, 0, 1e9, "default run length, s (--seconds/--steps override)"),
          ParamSpec::seed("seed", d.seed, "run seed (--seed overrides)"),
          ParamSpec::real("gravity", d.gravity, -100, 100, "gravity along z, m/s^2"),
          ParamSpec::integer("solverIterations", d.solverIterations, 1, 1000, "dWorldQuickStep iterations"),
          ParamSpec::real("messageRange", d.messageRange, 0, ParamSpec::kNoLimit,
                          "robot-to-robot messages reach robots at most this far, m; inf: everywhere")
              .withInfinity()};
}

std::vector<ParamSpec> mapSpecs() {
  const MapSpec d;
  return {ParamSpec::real("width", d.width, 0.05, 1000, "floor extent along x, m"),
          ParamSpec::real("length", d.length, 0.05, 1000, "floor extent along y, m"),
          ParamSpec::color("floorColor", rgb(d.floorColor), "floor colour"),
          ParamSpec::boolean("walls", d.walls, "walls around the floor"),
          ParamSpec::real("wallHeight", d.wallHeight, 0.001, 100, "m"),
          ParamSpec::real("wallThickness", d.wallThickness, 0.001, 100, "m"),
          ParamSpec::color("wallColor", rgb(d.wallColor), "wall colour")};
}

std::vector<ParamSpec> objectSpecs(ObjectSpec::Shape shape) {
  const ObjectSpec d;
  std::vector<ParamSpec> s = {ParamSpec::text("name", "", "free text, shown in traces and errors")};
  if (shape == ObjectSpec::Shape::Box) {
    for (const char* edge : {"sx", "sy", "sz"})
      s.push_back(ParamSpec::real(edge, 0.1, kMinSize, kMaxSize, "edge length, m"));
  } else {
    s.push_back(ParamSpec::real("radius", 0.03, kMinSize, kMaxSize, "m"));
    if (shape == ObjectSpec::Shape::Cylinder) s.push_back(ParamSpec::real("height", 0.1, kMinSize, kMaxSize, "m"));
  }
  s.push_back(ParamSpec::real("x", 0, -kCoordinate, kCoordinate, "centre, m"));
  s.push_back(ParamSpec::real("y", 0, -kCoordinate, kCoordinate, "centre, m"));
  s.push_back(ParamSpec::real("z", 0, -kCoordinate, kCoordinate, "centre, m (default: resting on the floor)"));
  s.push_back(ParamSpec::real("yaw", 0, -kYaw, kYaw, "heading, degrees"));
  s.push_back(ParamSpec::color("color", rgb(d.color), "colour"));
  s.push_back(ParamSpec::real("mass", 0, 0, kMaxMass, "kg; 0 = fixed, else at least 1e-6"));
  s.push_back(ParamSpec::boolean("solid", true, "false: seen by the sensors, but robots drive through it"));
  return s;
}

std::vector<ParamSpec> patchSpecs() {
  std::vector<ParamSpec> s;
  for (const char* k : {"minX", "minY", "maxX", "maxY"})
    s.push_back(ParamSpec::real(k, 0, -kCoordinate, kCoordinate, "corner of the rectangle, m"));
  s.push_back(ParamSpec::color("color", {0, 0, 0}, "colour seen by the ground sensors"));
  return s;
}

std::vector<ParamSpec> robotSpecs() {
  return {ParamSpec::choice("type", "epuck", {"epuck", "cubic"}, "robot model (docs/robots.md)"),
          ParamSpec::text("name", "", "unique name").mandatory(),
          ParamSpec::real("x", 0, -kCoordinate, kCoordinate, "start position, m"),
          ParamSpec::real("y", 0, -kCoordinate, kCoordinate, "start position, m"),
          ParamSpec::real("yaw", 0, -kYaw, kYaw, "start heading, degrees"),
          ParamSpec::color("color", {0.5, 0.5, 0.5}, "body colour (default: the model's)"),
          ParamSpec::boolean("external", false, "its controller runs outside (swarmsim --ros, annevo-robot)")};
}

std::vector<ParamSpec> pluginSpecs() {
  return {ParamSpec::text("name", "", "library file name, e.g. libann.so").mandatory(),
          ParamSpec::text("path", "", "folder of the library")};
}

std::vector<ParamSpec> controllerSpecs() {
  return {ParamSpec::text("name", "", "unique name").mandatory(),
          ParamSpec::text("type", "", "Scripted or Plugin:PATH/libX.so").mandatory(),
          ParamSpec::text("class", "", "the controller class the plugin registers"),
          ParamSpec::text("robotToControl", "", "the robot's name").mandatory(),
          ParamSpec::text("parameter", "", "accepted for thesis figure 5.2; unused")};
}

class Parser {
 public:
  Parser(Scenario& s, bool resolvePlugins) : s_(s), resolvePlugins_(resolvePlugins) {}

  annevo::UserError error(const XMLElement* e, const std::string& what) const {
    return annevo::UserError(what, s_.file, e ? e->GetLineNum() : 0);
  }

  // The attributes of `e` parsed by `specs` (unknown ones are errors).
  annevo::ParamSet attributes(const XMLElement* e, const std::vector<ParamSpec>& specs) const {
    annevo::ParamMap given;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) given[a->Name()] = a->Value();
    return annevo::parseParams(specs, given, origin(e));
  }
  annevo::ParamOrigin origin(const XMLElement* e) const {
    return annevo::ParamOrigin{"<" + std::string(e->Name()) + ">", s_.file, e->GetLineNum(), {}, "attribute", {}};
  }
  // A name attribute must not be empty.
  std::string name(const XMLElement* e, const annevo::ParamSet& a) const {
    const std::string n = a.getString("name");
    if (n.empty()) throw error(e, "<" + std::string(e->Name()) + ">: attribute name is empty; expected a name");
    return n;
  }

  // The <Param> children of `parent`, with the line of each.
  void params(const XMLElement* parent, ParamMap& out, std::map<std::string, int>& lines) const {
    for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "Param")
        throw error(c, "<" + std::string(parent->Name()) + ">: unknown element <" + c->Name() +
                           ">; expected <Param name=\"..\" value=\"..\"/>");
      const annevo::ParamSet a =
          attributes(c, {ParamSpec::text("name", "", "").mandatory(), ParamSpec::text("value", "", "").mandatory()});
      const std::string key = a.getString("name");
      if (key.empty()) throw error(c, "<Param>: attribute name is empty; expected a parameter name");
      if (out.count(key))
        throw error(c,
                    "<Param>: parameter '" + key + "' given twice (first on line " + std::to_string(lines[key]) + ")");
      out[key] = a.getString("value");
      lines[key] = c->GetLineNum();
    }
  }

  void world(const XMLElement* e) {
    const annevo::ParamSet a = attributes(e, worldSpecs());
    auto& w = s_.world;
    w.timeStep = a.getDouble("timeStep");
    w.duration = a.getDouble("duration");
    w.seed = a.getSeed("seed");
    w.gravity = a.getDouble("gravity");
    w.solverIterations = static_cast<int>(a.getInt("solverIterations"));
    w.messageRange = a.getDouble("messageRange");
  }

  ObjectSpec object(const XMLElement* e, ObjectSpec::Shape shape) const {
    const annevo::ParamSet a = attributes(e, objectSpecs(shape));
    ObjectSpec o;
    o.shape = shape;
    o.name = a.getString("name");
    if (shape == ObjectSpec::Shape::Box) {
      o.size = {a.getDouble("sx"), a.getDouble("sy"), a.getDouble("sz")};
    } else {
      o.radius = a.getDouble("radius");
      if (shape == ObjectSpec::Shape::Cylinder) o.height = a.getDouble("height");
    }
    const double rest = shape == ObjectSpec::Shape::Box        ? o.size.z / 2
                        : shape == ObjectSpec::Shape::Cylinder ? o.height / 2
                                                               : o.radius;
    o.position = {a.getDouble("x"), a.getDouble("y"), a.wasGiven("z") ? a.getDouble("z") : rest};
    o.yaw = a.getDouble("yaw") * M_PI / 180.0;
    o.color = color(a.getColor("color"));
    o.mass = a.getDouble("mass");
    o.solid = a.getBool("solid");
    if (const std::string problem = physicalProblem(o); !problem.empty())
      throw error(e, "<" + std::string(e->Name()) + ">: " + problem);
    return o;
  }

  void map(const XMLElement* e) {
    const annevo::ParamSet a = attributes(e, mapSpecs());
    auto& m = s_.map;
    m.width = a.getDouble("width");
    m.length = a.getDouble("length");
    m.floorColor = color(a.getColor("floorColor"));
    m.walls = a.getBool("walls");
    m.wallHeight = a.getDouble("wallHeight");
    m.wallThickness = a.getDouble("wallThickness");
    m.wallColor = color(a.getColor("wallColor"));
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (n == "Box") {
        m.objects.push_back({object(c, ObjectSpec::Shape::Box), c->GetLineNum()});
      } else if (n == "Cylinder") {
        m.objects.push_back({object(c, ObjectSpec::Shape::Cylinder), c->GetLineNum()});
      } else if (n == "Sphere") {
        m.objects.push_back({object(c, ObjectSpec::Shape::Sphere), c->GetLineNum()});
      } else if (n == "Patch") {
        const annevo::ParamSet p = attributes(c, patchSpecs());
        FloorPatch patch;
        patch.minX = p.getDouble("minX");
        patch.minY = p.getDouble("minY");
        patch.maxX = p.getDouble("maxX");
        patch.maxY = p.getDouble("maxY");
        if (patch.maxX <= patch.minX || patch.maxY <= patch.minY)
          throw error(c, "<Patch>: expected minX < maxX and minY < maxY");
        patch.color = color(p.getColor("color"));
        m.patches.push_back(patch);
      } else {
        throw error(c, "<Map>: unknown element <" + n + ">; expected <Box>, <Cylinder>, <Sphere> or <Patch>");
      }
    }
  }

  void robot(const XMLElement* e) {
    const annevo::ParamSet a = attributes(e, robotSpecs());
    RobotSpec r;
    r.line = e->GetLineNum();
    r.type = a.getString("type");
    r.name = name(e, a);
    for (const auto& other : s_.robots)
      if (other.name == r.name)
        throw error(e, "<Robot>: robot name '" + r.name + "' already used on line " + std::to_string(other.line));
    if (s_.robots.size() >= kMaxRobots)
      throw error(e, "<Robot>: robot number " + std::to_string(s_.robots.size() + 1) + "; a scenario holds at most " +
                         std::to_string(kMaxRobots) +
                         " robots (1,000 e-pucks step at about 0.16x real time on one core; docs/scenario-format.md)");
    r.pose.x = a.getDouble("x");
    r.pose.y = a.getDouble("y");
    r.pose.yaw = a.getDouble("yaw") * M_PI / 180.0;
    r.external = a.getBool("external");
    if (a.wasGiven("color")) {
      r.hasColor = true;
      r.color = color(a.getColor("color"));
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "Sensor")
        throw error(c, "<Robot>: unknown element <" + std::string(c->Name()) + ">; expected <Sensor>");
      // type and name here; the other attributes are the sensor type's own
      // (parsed by its table when the robot is built, docs/robots.md).
      SensorSpec sensor;
      sensor.line = c->GetLineNum();
      for (const tinyxml2::XMLAttribute* at = c->FirstAttribute(); at; at = at->Next()) {
        const std::string n = at->Name();
        if (n == "type")
          sensor.type = at->Value();
        else if (n == "name")
          sensor.name = at->Value();
        else
          sensor.settings[n] = at->Value();
      }
      if (sensor.type.empty()) throw error(c, "<Sensor>: missing attribute type; expected infrared, camera, ground or range-and-bearing");
      if (sensor.name.empty()) sensor.name = sensor.type;
      r.sensors.push_back(sensor);
    }
    s_.robots.push_back(r);
  }

  void plugin(const XMLElement* e) {
    const annevo::ParamSet a = attributes(e, pluginSpecs());
    PluginSpec p;
    p.line = e->GetLineNum();
    p.name = name(e, a);
    p.path = a.getString("path");
    std::map<std::string, int> lines;
    params(e, p.params, lines);
    const std::string joined = p.path.empty() ? p.name : (fs::path(p.path) / p.name).string();
    if (!resolvePlugins_) return;  // a robot file: the controllers are linked in
    p.resolvedPath = resolvePluginPath(joined, s_.dir, s_.pluginTrust, s_.file, p.line);
    s_.plugins.push_back(p);
  }

  void controller(const XMLElement* e) {
    const annevo::ParamSet a = attributes(e, controllerSpecs());
    ControllerSpec c;
    c.line = e->GetLineNum();
    c.name = name(e, a);
    for (const auto& other : s_.controllers)
      if (other.name == c.name)
        throw error(
            e, "<Controller>: controller name '" + c.name + "' already used on line " + std::to_string(other.line));
    c.type = a.getString("type");
    c.className = a.getString("class");
    c.robotToControl = a.getString("robotToControl");
    params(e, c.params, c.paramLines);
    if (resolvePlugins_) resolveControllerType(c, s_.dir, s_.file, s_.pluginTrust);
    s_.controllers.push_back(c);
  }

  void document(const tinyxml2::XMLDocument& doc) {
    const XMLElement* root = doc.RootElement();
    if (!root) throw annevo::UserError("empty document; expected a <Scenario> element", s_.file, 1);
    if (std::string(root->Name()) != "Scenario")
      throw error(root, "unknown root element <" + std::string(root->Name()) + ">; expected <Scenario>");
    attributes(root, {});
    int worlds = 0, maps = 0;
    for (const XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (n == "World") {
        if (worlds++) throw error(c, "<Scenario>: a second <World>; expected at most one");
        world(c);
      } else if (n == "Map") {
        if (maps++) throw error(c, "<Scenario>: a second <Map>; expected at most one");
        map(c);
      } else if (n == "Robot") {
        robot(c);
      } else if (n == "Plugin") {
        plugin(c);
      } else if (n == "Controller") {
        controller(c);
      } else {
        throw error(
            c, "<Scenario>: unknown element <" + n + ">; expected <World>, <Map>, <Robot>, <Plugin> or <Controller>");
      }
    }
    // Cross-checks once everything is read.
    const Bounds b{-s_.map.width / 2, s_.map.width / 2, -s_.map.length / 2, s_.map.length / 2};
    for (const auto& r : s_.robots)
      if (r.pose.x < b.minX || r.pose.x > b.maxX || r.pose.y < b.minY || r.pose.y > b.maxY)
        throw annevo::UserError("robot '" + r.name + "' at (" + annevo::numberText(r.pose.x) + ", " +
                                    annevo::numberText(r.pose.y) + ") is outside the floor; expected x in [" +
                                    annevo::numberText(b.minX) + ", " + annevo::numberText(b.maxX) + "], y in [" +
                                    annevo::numberText(b.minY) + ", " + annevo::numberText(b.maxY) + "]",
                                s_.file, r.line);
    for (const auto& c : s_.controllers) {
      bool found = false;
      for (const auto& r : s_.robots) found = found || r.name == c.robotToControl;
      if (!found) {
        std::string names;
        for (const auto& r : s_.robots) names += (names.empty() ? "" : ", ") + r.name;
        throw annevo::UserError(
            "<Controller name=\"" + c.name + "\">: robotToControl '" + c.robotToControl +
                "' is not a robot of this scenario; expected one of: " + (names.empty() ? "(no robots)" : names),
            s_.file, c.line);
      }
    }
  }

 private:
  Scenario& s_;
  bool resolvePlugins_;
};

}  // namespace

std::string physicalProblem(const ObjectSpec& o) {
  using annevo::numberText;
  auto outside = [](double v, double lo, double hi) { return !(v >= lo && v <= hi); };
  const std::string range = "[" + numberText(kMinSize) + ", " + numberText(kMaxSize) + "] m";
  if (o.shape == ObjectSpec::Shape::Box) {
    for (double edge : {o.size.x, o.size.y, o.size.z})
      if (outside(edge, kMinSize, kMaxSize)) return "edge length " + numberText(edge) + " m; expected " + range;
  } else {
    if (outside(o.radius, kMinSize, kMaxSize)) return "radius " + numberText(o.radius) + " m; expected " + range;
    if (o.shape == ObjectSpec::Shape::Cylinder && outside(o.height, kMinSize, kMaxSize))
      return "height " + numberText(o.height) + " m; expected " + range;
  }
  if (o.mass != 0 && outside(o.mass, kMinMass, kMaxMass))
    return "mass " + numberText(o.mass) + " kg; expected 0 (fixed) or a mass in [" + numberText(kMinMass) + ", " +
           numberText(kMaxMass) + "] kg (ODE's rigid-body solver fails on lighter bodies)";
  for (double c : {o.position.x, o.position.y, o.position.z})
    if (outside(c, -kCoordinate, kCoordinate))
      return "position " + numberText(c) + " m; expected [" + numberText(-kCoordinate) + ", " +
             numberText(kCoordinate) + "]";
  if (!std::isfinite(o.yaw)) return "yaw is not a finite number";
  return "";
}

std::vector<std::string> pluginSearchPath(const PluginTrust& trust) {
  std::vector<std::string> dirs = trust.folders;
  if (const char* env = std::getenv("ANNEVO_PLUGIN_PATH"))
    for (const auto& d : splitColon(env)) dirs.push_back(d);
  for (const auto& d : splitColon(SWARMSIM_BUILTIN_PLUGIN_DIRS)) dirs.push_back(d);
  return dirs;
}

namespace {

// What `p` is when it is not a regular file (stat follows symlinks; nothing is
// opened, so a FIFO cannot block); "" for a regular file.
std::string notRegular(const fs::path& p) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  switch (st.type()) {
    case fs::file_type::regular:
      return "";
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

// The same folder or file, whatever way it is written (symlinks followed).
std::string sameFile(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal().string() : c.string();
}

std::string folderList(const std::vector<std::string>& dirs) {
  std::string list;
  for (const auto& d : dirs) list += (list.empty() ? "'" : ", '") + d + "'";
  return list.empty() ? "(none)" : list;
}

}  // namespace

std::string resolvePluginPath(const std::string& path, const std::string& scenarioDir, const PluginTrust& trust,
                              const std::string& file, int line) {
  const std::vector<std::string> folders = pluginSearchPath(trust);
  const fs::path p(path);
  auto refuse = [&](const fs::path& found, const std::string& what) {
    return annevo::UserError("plugin library '" + path + "' (" + found.string() + ") is " + what +
                                 "; expected a regular ELF shared library (.so)",
                             file, line);
  };
  std::error_code ec;
  if (p.filename() == p && p != "." && p != "..") {
    // A bare name: the trusted folders only, never the scenario's.
    for (const auto& dir : folders) {
      const fs::path candidate = fs::absolute(fs::path(dir) / p, ec).lexically_normal();
      if (!fs::exists(fs::symlink_status(candidate, ec))) continue;
      if (const std::string what = notRegular(candidate); !what.empty()) throw refuse(candidate, what);
      return candidate.string();
    }
    throw annevo::UserError("plugin library '" + path + "' not found in the trusted plugin folders " +
                                folderList(folders) +
                                " (--plugin-path, ANNEVO_PLUGIN_PATH, the build's and the installed plugin "
                                "folders; a scenario's own folder is not searched: docs/plugin.md)",
                            file, line);
  }
  // A path: absolute, or relative to the scenario's folder.
  const fs::path candidate =
      (p.is_absolute() ? p : fs::absolute(fs::path(scenarioDir.empty() ? "." : scenarioDir) / p, ec))
          .lexically_normal();
  if (!fs::exists(fs::symlink_status(candidate, ec)))
    throw annevo::UserError("plugin library '" + path + "' not found (looked for " + candidate.string() +
                                "); expected an existing shared library",
                            file, line);
  if (const std::string what = notRegular(candidate); !what.empty()) throw refuse(candidate, what);
  const std::string real = sameFile(candidate);
  for (const auto& a : trust.allowed)
    if (sameFile(a) == real) return candidate.string();
  const std::string parent = sameFile(candidate.parent_path());
  for (const auto& dir : folders)
    if (sameFile(dir) == parent) return candidate.string();
  throw annevo::UserError("plugin library '" + path + "' (" + candidate.string() +
                              ") is outside the trusted plugin folders " + folderList(folders) +
                              "; a scenario that names a plugin runs its code, so load it only if you trust it: "
                              "swarmsim --allow-plugin " +
                              candidate.string() + " (or --plugin-path FOLDER; docs/plugin.md)",
                          file, line);
}

void resolveControllerType(ControllerSpec& c, const std::string& scenarioDir, const std::string& file,
                           const PluginTrust& trust) {
  if (c.type.rfind("Plugin:", 0) == 0) {
    const std::string path = c.type.substr(7);
    if (path.empty())
      throw annevo::UserError("<Controller type>: expected \"Plugin:PATH/libX.so\", got '" + c.type + "'", file,
                              c.line);
    c.libraryPath = resolvePluginPath(path, scenarioDir, trust, file, c.line);
  } else if (c.type == "Scripted") {
    if (!c.className.empty() && c.className != "Scripted")
      throw annevo::UserError(
          "<Controller class>: the built-in type Scripted takes no class (got '" + c.className + "')", file, c.line);
    c.className = "Scripted";
  } else if (!c.type.empty()) {
    throw annevo::UserError(
        "<Controller type>: unknown controller type '" + c.type + "'; expected Scripted or Plugin:PATH/libX.so", file,
        c.line);
  } else if (c.className.empty()) {
    throw annevo::UserError("controller '" + c.name + "': expected a type or a class name", file, c.line);
  }
  c.resolved = true;
}

void GetConfig::parseFile(const std::string& file) {
  const std::string xml = annevo::readFile(file, "an XML scenario file (e.g. scenarios/food_gathering.xml)");
  std::string dir = fs::path(file).parent_path().string();
  if (dir.empty()) dir = ".";
  parseString(xml, file, dir);
}

void GetConfig::parseString(const std::string& xml, const std::string& file, const std::string& dir) {
  Scenario s;
  s.file = file;
  s.dir = dir;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    std::string msg = doc.ErrorStr() ? doc.ErrorStr() : "malformed XML";
    throw annevo::UserError("XML syntax error: " + msg + "; expected well-formed XML", file, doc.ErrorLineNum());
  }
  s.pluginTrust = trust_;
  Parser(s, resolvePlugins_).document(doc);
  scenario_ = std::move(s);
}

}  // namespace sim
