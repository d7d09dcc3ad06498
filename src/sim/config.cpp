// swarmsim — GetConfig: scenario files (thesis 5.2.1, figure 5.2;
// docs/scenario-format.md). Strict: unknown elements and attributes, bad
// numbers, duplicate names, missing robots and missing plugin files are
// annevo::UserErrors with file and line.
#include "sim/config.h"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "annevo/error.h"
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

class Parser {
 public:
  Parser(Scenario& s) : s_(s) {}

  annevo::UserError error(const XMLElement* e, const std::string& what) const {
    return annevo::UserError(what, s_.file, e ? e->GetLineNum() : 0);
  }

  // Rejects attributes not in `allowed`.
  void checkAttributes(const XMLElement* e, std::initializer_list<const char*> allowed) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      bool ok = false;
      for (const char* name : allowed) ok = ok || std::string(a->Name()) == name;
      if (!ok) {
        std::string list;
        for (const char* name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
        throw error(e, "<" + std::string(e->Name()) + ">: unknown attribute '" + a->Name() +
                           "'; expected one of: " + (list.empty() ? "(none)" : list));
      }
    }
  }

  std::string text(const XMLElement* e, const char* name, const std::string& fallback) const {
    const char* v = e->Attribute(name);
    return v ? std::string(v) : fallback;
  }
  std::string required(const XMLElement* e, const char* name) const {
    const char* v = e->Attribute(name);
    if (!v || !*v) throw error(e, "<" + std::string(e->Name()) + ">: missing attribute '" + name + "'");
    return v;
  }

  double number(const XMLElement* e, const char* name, double fallback, double lo, double hi) const {
    const char* v = e->Attribute(name);
    if (!v) return fallback;
    return parseNumber(e, name, v, lo, hi);
  }
  double parseNumber(const XMLElement* e, const std::string& name, std::string t, double lo, double hi) const {
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(t.begin());
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
    double x = 0;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size() || !std::isfinite(x))
      throw error(e, "<" + std::string(e->Name()) + " " + name + ">: expected a number, got '" + t + "'");
    if (x < lo || x > hi) {
      std::ostringstream os;
      os << "<" << e->Name() << " " << name << ">: expected a value in [" << lo << ", " << hi << "], got " << t;
      throw error(e, os.str());
    }
    return x;
  }
  bool boolean(const XMLElement* e, const char* name, bool fallback) const {
    const char* v = e->Attribute(name);
    if (!v) return fallback;
    const std::string t = v;
    if (t == "true" || t == "1" || t == "yes") return true;
    if (t == "false" || t == "0" || t == "no") return false;
    throw error(e, "<" + std::string(e->Name()) + " " + name + ">: expected true or false, got '" + t + "'");
  }
  Color color(const XMLElement* e, const char* name, const Color& fallback) const {
    const char* v = e->Attribute(name);
    if (!v) return fallback;
    const std::string t = v;
    static const std::pair<const char*, Color> named[] = {
        {"red", {0.85, 0.1, 0.1}},     {"green", {0.1, 0.7, 0.1}},    {"blue", {0.1, 0.2, 0.85}},
        {"yellow", {0.95, 0.85, 0.1}}, {"purple", {0.55, 0.1, 0.75}}, {"violet", {0.55, 0.1, 0.75}},
        {"orange", {0.95, 0.5, 0.05}}, {"white", {1, 1, 1}},          {"black", {0, 0, 0}},
        {"grey", {0.5, 0.5, 0.5}},     {"gray", {0.5, 0.5, 0.5}},     {"brown", {0.55, 0.35, 0.2}},
        {"cyan", {0.1, 0.8, 0.85}}};
    for (const auto& [n, c] : named)
      if (t == n) return c;
    if (t.size() == 7 && t[0] == '#') {
      unsigned value = 0;
      auto [p, ec] = std::from_chars(t.data() + 1, t.data() + 7, value, 16);
      if (ec == std::errc() && p == t.data() + 7)
        return {((value >> 16) & 255) / 255.0, ((value >> 8) & 255) / 255.0, (value & 255) / 255.0};
    }
    std::stringstream ss(t);
    std::string part;
    std::vector<std::string> parts;
    while (ss >> part) parts.push_back(part);
    const std::string expected = "<" + std::string(e->Name()) + " " + name +
                                 ">: expected a colour as \"r g b\" (each 0..1), #rrggbb or a name "
                                 "(red, green, blue, yellow, purple, orange, white, black, grey, brown, cyan), got '" +
                                 t + "'";
    if (parts.size() != 3) throw error(e, expected);
    Color c;
    double* ch[3] = {&c.r, &c.g, &c.b};
    for (int i = 0; i < 3; ++i) {
      double x = 0;
      auto [p, ec] = std::from_chars(parts[i].data(), parts[i].data() + parts[i].size(), x);
      if (ec != std::errc() || p != parts[i].data() + parts[i].size() || x < 0 || x > 1) throw error(e, expected);
      *ch[i] = x;
    }
    return c;
  }

  ParamMap params(const XMLElement* parent) const {
    ParamMap out;
    for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "Param")
        throw error(c, "<" + std::string(parent->Name()) + ">: unknown element <" + c->Name() +
                           ">; expected <Param name=\"..\" value=\"..\"/>");
      checkAttributes(c, {"name", "value"});
      const std::string key = required(c, "name");
      if (!c->Attribute("value")) throw error(c, "<Param name=\"" + key + "\">: missing attribute 'value'");
      if (out.count(key)) throw error(c, "<Param>: parameter '" + key + "' given twice");
      out[key] = c->Attribute("value");
    }
    return out;
  }

  void world(const XMLElement* e) {
    checkAttributes(e, {"timeStep", "duration", "seed", "gravity", "solverIterations"});
    auto& w = s_.world;
    w.timeStep = number(e, "timeStep", w.timeStep, 1e-5, 0.1);
    w.duration = number(e, "duration", w.duration, 0, 1e9);
    if (const char* v = e->Attribute("seed")) {
      const std::string t = v;
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), w.seed);
      if (t.empty() || ec != std::errc() || p != t.data() + t.size())
        throw error(e, "<World seed>: expected a non-negative integer, got '" + t + "'");
    }
    w.gravity = number(e, "gravity", w.gravity, -100, 100);
    w.solverIterations = static_cast<int>(number(e, "solverIterations", w.solverIterations, 1, 1000));
  }

  ObjectSpec object(const XMLElement* e, ObjectSpec::Shape shape) const {
    ObjectSpec o;
    o.shape = shape;
    o.name = text(e, "name", "");
    if (shape == ObjectSpec::Shape::Box) {
      checkAttributes(e, {"name", "x", "y", "z", "yaw", "sx", "sy", "sz", "color", "mass", "solid"});
      o.size = {number(e, "sx", 0.1, 1e-4, 100), number(e, "sy", 0.1, 1e-4, 100), number(e, "sz", 0.1, 1e-4, 100)};
    } else {
      checkAttributes(e, {"name", "x", "y", "z", "yaw", "radius", "height", "color", "mass", "solid"});
      o.radius = number(e, "radius", 0.03, 1e-4, 100);
      if (shape == ObjectSpec::Shape::Cylinder)
        o.height = number(e, "height", 0.1, 1e-4, 100);
      else if (e->Attribute("height"))
        throw error(e, "<Sphere>: unknown attribute 'height'; a sphere has a radius");
    }
    const double rest = shape == ObjectSpec::Shape::Box        ? o.size.z / 2
                        : shape == ObjectSpec::Shape::Cylinder ? o.height / 2
                                                               : o.radius;
    o.position = {number(e, "x", 0, -1e4, 1e4), number(e, "y", 0, -1e4, 1e4), number(e, "z", rest, -1e4, 1e4)};
    o.yaw = number(e, "yaw", 0, -1e6, 1e6) * M_PI / 180.0;
    o.color = color(e, "color", o.color);
    o.mass = number(e, "mass", 0, 0, 1e6);
    o.solid = boolean(e, "solid", true);
    return o;
  }

  void map(const XMLElement* e) {
    checkAttributes(e, {"width", "length", "floorColor", "walls", "wallHeight", "wallThickness", "wallColor"});
    auto& m = s_.map;
    m.width = number(e, "width", m.width, 0.05, 1000);
    m.length = number(e, "length", m.length, 0.05, 1000);
    m.floorColor = color(e, "floorColor", m.floorColor);
    m.walls = boolean(e, "walls", m.walls);
    m.wallHeight = number(e, "wallHeight", m.wallHeight, 0.001, 100);
    m.wallThickness = number(e, "wallThickness", m.wallThickness, 0.001, 100);
    m.wallColor = color(e, "wallColor", m.wallColor);
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (n == "Box")
        m.objects.push_back({object(c, ObjectSpec::Shape::Box), c->GetLineNum()});
      else if (n == "Cylinder")
        m.objects.push_back({object(c, ObjectSpec::Shape::Cylinder), c->GetLineNum()});
      else if (n == "Sphere")
        m.objects.push_back({object(c, ObjectSpec::Shape::Sphere), c->GetLineNum()});
      else if (n == "Patch") {
        checkAttributes(c, {"minX", "minY", "maxX", "maxY", "color"});
        FloorPatch p;
        p.minX = number(c, "minX", 0, -1e4, 1e4);
        p.minY = number(c, "minY", 0, -1e4, 1e4);
        p.maxX = number(c, "maxX", 0, -1e4, 1e4);
        p.maxY = number(c, "maxY", 0, -1e4, 1e4);
        if (p.maxX <= p.minX || p.maxY <= p.minY) throw error(c, "<Patch>: expected minX < maxX and minY < maxY");
        p.color = color(c, "color", {0, 0, 0});
        m.patches.push_back(p);
      } else {
        throw error(c, "<Map>: unknown element <" + n + ">; expected <Box>, <Cylinder>, <Sphere> or <Patch>");
      }
    }
  }

  void robot(const XMLElement* e) {
    checkAttributes(e, {"type", "name", "x", "y", "yaw", "color"});
    RobotSpec r;
    r.line = e->GetLineNum();
    r.type = text(e, "type", "epuck");
    if (r.type != "epuck" && r.type != "cubic")
      throw error(e, "<Robot type>: unknown robot type '" + r.type + "'; expected epuck or cubic");
    r.name = required(e, "name");
    for (const auto& other : s_.robots)
      if (other.name == r.name)
        throw error(e, "<Robot>: robot name '" + r.name + "' already used on line " + std::to_string(other.line));
    r.pose.x = number(e, "x", 0, -1e4, 1e4);
    r.pose.y = number(e, "y", 0, -1e4, 1e4);
    r.pose.yaw = number(e, "yaw", 0, -1e6, 1e6) * M_PI / 180.0;
    if (e->Attribute("color")) {
      r.hasColor = true;
      r.color = color(e, "color", {});
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) != "Sensor")
        throw error(c, "<Robot>: unknown element <" + std::string(c->Name()) + ">; expected <Sensor>");
      SensorSpec sensor;
      sensor.line = c->GetLineNum();
      sensor.type = required(c, "type");
      sensor.name = text(c, "name", sensor.type);
      for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) {
        const std::string n = a->Name();
        if (n != "type" && n != "name") sensor.settings[n] = a->Value();
      }
      r.sensors.push_back(sensor);
    }
    s_.robots.push_back(r);
  }

  void plugin(const XMLElement* e) {
    checkAttributes(e, {"name", "path"});
    PluginSpec p;
    p.line = e->GetLineNum();
    p.name = required(e, "name");
    p.path = text(e, "path", "");
    p.params = params(e);
    const std::string joined = p.path.empty() ? p.name : (fs::path(p.path) / p.name).string();
    p.resolvedPath = resolvePluginPath(joined, s_.dir);
    if (p.resolvedPath.empty()) throw missingPlugin(e, joined);
    s_.plugins.push_back(p);
  }

  annevo::UserError missingPlugin(const XMLElement* e, const std::string& path) const {
    std::string where = "'" + s_.dir + "'";
    for (const auto& d : pluginSearchPath()) where += ", '" + d + "'";
    return error(e, "plugin library '" + path + "' not found; searched the scenario folder and " +
                        "SWARMSIM_PLUGIN_PATH, then the built-in folders: " + where);
  }

  void controller(const XMLElement* e) {
    checkAttributes(e, {"name", "type", "class", "robotToControl", "parameter"});
    ControllerSpec c;
    c.line = e->GetLineNum();
    c.name = required(e, "name");
    for (const auto& other : s_.controllers)
      if (other.name == c.name)
        throw error(
            e, "<Controller>: controller name '" + c.name + "' already used on line " + std::to_string(other.line));
    c.type = required(e, "type");
    c.className = text(e, "class", "");
    c.robotToControl = required(e, "robotToControl");
    c.params = params(e);
    if (c.type.rfind("Plugin:", 0) == 0) {
      const std::string path = c.type.substr(7);
      if (path.empty()) throw error(e, "<Controller type>: expected \"Plugin:PATH/libX.so\", got '" + c.type + "'");
      c.libraryPath = resolvePluginPath(path, s_.dir);
      if (c.libraryPath.empty()) throw missingPlugin(e, path);
    } else if (c.type == "Scripted") {
      if (!c.className.empty() && c.className != "Scripted")
        throw error(e, "<Controller class>: the built-in type Scripted takes no class (got '" + c.className + "')");
      c.className = "Scripted";
    } else {
      throw error(
          e, "<Controller type>: unknown controller type '" + c.type + "'; expected Scripted or Plugin:PATH/libX.so");
    }
    s_.controllers.push_back(c);
  }

  void document(const tinyxml2::XMLDocument& doc) {
    const XMLElement* root = doc.RootElement();
    if (!root) throw annevo::UserError("empty document; expected a <Scenario> element", s_.file, 1);
    if (std::string(root->Name()) != "Scenario")
      throw error(root, "unknown root element <" + std::string(root->Name()) + ">; expected <Scenario>");
    checkAttributes(root, {});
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
};

}  // namespace

std::vector<std::string> pluginSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SWARMSIM_PLUGIN_PATH")) dirs = splitColon(env);
  for (const auto& d : splitColon(SWARMSIM_BUILTIN_PLUGIN_DIRS)) dirs.push_back(d);
  return dirs;
}

std::string resolvePluginPath(const std::string& path, const std::string& scenarioDir) {
  auto existing = [](const fs::path& p) -> std::string {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return fs::absolute(p, ec).lexically_normal().string();
    return {};
  };
  const fs::path p(path);
  if (p.is_absolute()) return existing(p);
  if (auto r = existing(fs::path(scenarioDir.empty() ? "." : scenarioDir) / p); !r.empty()) return r;
  for (const auto& dir : pluginSearchPath()) {
    if (auto r = existing(fs::path(dir) / p); !r.empty()) return r;
    if (auto r = existing(fs::path(dir) / p.filename()); !r.empty()) return r;
  }
  return {};
}

void GetConfig::parseFile(const std::string& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw annevo::UserError("is a directory; expected an XML scenario file (e.g. scenarios/food_gathering.xml)", file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw annevo::UserError("cannot open the scenario file; expected a readable XML file", file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string dir = fs::path(file).parent_path().string();
  if (dir.empty()) dir = ".";
  parseString(ss.str(), file, dir);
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
  Parser(s).document(doc);
  scenario_ = std::move(s);
}

}  // namespace sim
