// sim::SceneRecorder (scene_recorder.h): the replay file of `annevo report`.
#include "scene_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "annevo/error.h"

namespace sim {

namespace {

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) return "0";  // no "-0.00000"
  // Drop trailing zeros: "0.12000" -> "0.12", "3.00000" -> "3".
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

const char* shapeName(DrawItem::Shape s) {
  switch (s) {
    case DrawItem::Shape::Box:
      return "box";
    case DrawItem::Shape::Cylinder:
      return "cylinder";
    case DrawItem::Shape::Sphere:
      return "sphere";
  }
  return "box";
}

// Heading about +z of a row-major rotation (body x axis in world x, y).
double yawOf(const double r[9]) { return std::atan2(r[3], r[0]); }

std::string poseText(double x, double y, double yaw) { return fixed(x, 5) + "," + fixed(y, 5) + "," + fixed(yaw, 4); }

std::string bodyJson(int id, const char* kind, const DrawItem& d, const std::string& pose) {
  std::string j = std::string("{\"id\":") + std::to_string(id) + ",\"kind\":\"" + kind + "\",\"shape\":\"" +
                  shapeName(d.shape) + "\",\"size\":[" + fixed(d.size.x, 5) + "," + fixed(d.size.y, 5) + "," +
                  fixed(d.size.z, 5) + "],\"color\":[" + fixed(d.color.r, 3) + "," + fixed(d.color.g, 3) + "," +
                  fixed(d.color.b, 3) + "],\"z\":" + fixed(d.position.z, 5) + ",\"pose\":[" + pose + "]";
  return j;
}

}  // namespace

SceneRecorder::SceneRecorder(Simulation& simulation, std::string file, std::uint64_t everyTicks)
    : file_(std::move(file)), output_(file_, "the scene file"), out_(output_.stream()), every_(everyTicks) {
  const Scenario& s = simulation.scenario();
  out_ << "{\"format\":\"annevo-scene\",\"version\":1,\"scenario\":"
       << jsonString(std::filesystem::path(s.file).filename().string())
       << ",\"time_step\":" << fixed(simulation.timeStep(), 6) << ",\"every\":" << every_
       << ",\"seed\":" << simulation.seed() << ",\"floor\":{\"width\":" << fixed(s.map.width, 5)
       << ",\"length\":" << fixed(s.map.length, 5) << "}}\n";
  frame(simulation);
}

void SceneRecorder::afterTick(Simulation& simulation) {
  if (simulation.tick() % every_ == 0) frame(simulation);
}

void SceneRecorder::commit(Simulation& simulation) {
  if (simulation.tick() != lastTick_) frame(simulation);
  output_.commit();
}

void SceneRecorder::frame(Simulation& simulation) {
  for (auto& [key, k] : known_) k.seen = false;
  std::string add, move;
  auto visit = [&](const std::string& key, const char* kind, const DrawItem& d, const std::string& pose,
                   const std::string& extra) {
    auto [it, fresh] = known_.try_emplace(key);
    Known& k = it->second;
    k.seen = true;
    if (fresh) {
      k.id = nextId_++;
      k.pose = pose;
      if (!add.empty()) add += ',';
      add += bodyJson(k.id, kind, d, pose);
      add += extra;
      add += '}';
    } else if (k.pose != pose) {
      k.pose = pose;
      move += move.empty() ? "[" : ",[";
      move += std::to_string(k.id);
      move += ',';
      move += pose;
      move += ']';
    }
  };

  // World bodies in draw order; each robot's items follow, chassis first.
  const std::vector<DrawItem> items = simulation.drawItems();
  const std::vector<Robot*> robots = simulation.gameManager().robots();
  std::size_t robot = 0;
  int lastSerial = -1;
  for (const DrawItem& d : items) {
    if (d.robot < 0) {
      // A world body's key is its geom's address: with the shape and size in
      // the key, a new body at a reused address is not taken for the old one.
      const std::string key = d.object >= 0
                                  ? std::string("o") + std::to_string(d.object)
                                  : std::string("k") + std::to_string(d.key) + shapeName(d.shape) + fixed(d.size.x, 5) +
                                        "," + fixed(d.size.y, 5) + "," + fixed(d.size.z, 5);
      visit(key, d.object >= 0 ? "object" : "world", d, poseText(d.position.x, d.position.y, yawOf(d.rotation)), "");
      continue;
    }
    if (d.robot == lastSerial) continue;  // wheels, marker
    lastSerial = d.robot;
    if (robot >= robots.size()) continue;
    const Robot& r = *robots[robot++];
    const Pose p = r.pose();
    visit(std::string("r") + r.name(), "robot", d, poseText(p.x, p.y, p.yaw),
          std::string(",\"name\":") + jsonString(r.name()) + ",\"type\":" + jsonString(r.type()));
  }
  std::vector<int> gone;  // by id: the keys of world bodies are addresses
  for (auto it = known_.begin(); it != known_.end();) {
    if (it->second.seen) {
      ++it;
      continue;
    }
    gone.push_back(it->second.id);
    it = known_.erase(it);
  }
  std::sort(gone.begin(), gone.end());
  std::string remove;
  for (int id : gone) {
    if (!remove.empty()) remove += ',';
    remove += std::to_string(id);
  }

  out_ << "{\"tick\":" << simulation.tick() << ",\"t\":" << fixed(simulation.time(), 4);
  if (!add.empty()) out_ << ",\"add\":[" << add << "]";
  if (!remove.empty()) out_ << ",\"remove\":[" << remove << "]";
  if (!move.empty()) out_ << ",\"move\":[" << move << "]";
  out_ << "}\n";
  lastTick_ = simulation.tick();
}

}  // namespace sim
