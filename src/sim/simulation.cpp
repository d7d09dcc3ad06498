// swarmsim — one simulated world: the GameManager, SimulationArenaComponent,
// the built-in Scripted controller, plugin start-up, the tick (thesis 5.1.1,
// 5.2.1; the tick order is in include/sim/simulation.h).
#include "sim/simulation.h"

#include <cassert>
#include <cmath>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "annevo/error.h"
#include "plugin_loader.h"
#include "robot_body.h"
#include "sim/controller.h"
#include "sim/plugin.h"
#include "world.h"

namespace sim {

using detail::PhysicsWorld;
using detail::RobotBody;

namespace {

// Built-in controller for calibration, tests and demos: constant wheel speeds
// (params left, right in rad/s) or a timed sequence
// "t0:l,r; t1:l,r; ..." (seconds ascending; from time t_i on, speeds i;
// 0, 0 before the first entry). With dockAfter = t (s), from time t on it
// tries every free connector of its robot each tick (cubic robots).
class ScriptedController : public ControllerComponentBase {
 public:
  void initialize() override {
    for (const auto& [key, value] : params())
      if (key != "left" && key != "right" && key != "sequence" && key != "dockAfter")
        throw paramError(key, "one of the Scripted parameters left, right, sequence, dockAfter", value);
    dockAfter_ = paramDouble("dockAfter", -1.0);
    left_ = paramDouble("left", 0.0);
    right_ = paramDouble("right", 0.0);
    if (hasParam("sequence")) {
      const std::string text = paramString("sequence", "");
      std::stringstream ss(text);
      std::string entry;
      const std::string expected = "a sequence \"t:left,right; t:left,right; ...\" with times ascending";
      while (std::getline(ss, entry, ';')) {
        if (entry.find_first_not_of(" \t\n") == std::string::npos) continue;
        double t = 0, l = 0, r = 0;
        char colon = 0, comma = 0;
        std::istringstream es(entry);
        if (!(es >> t >> colon >> l >> comma >> r) || colon != ':' || comma != ',')
          throw paramError("sequence", expected, text);
        std::string rest;
        if (es >> rest) throw paramError("sequence", expected, text);
        if (!steps_.empty() && t < steps_.back().time) throw paramError("sequence", expected, text);
        steps_.push_back({t, l, r});
      }
      if (steps_.empty()) throw paramError("sequence", expected, text);
    }
  }
  void ProcessMessage(const Message& m) override {
    if (m.type != MessageType::Tick) return;
    if (dockAfter_ >= 0 && m.time + 1e-12 >= dockAfter_)
      for (std::size_t i = 0; i < robot().connectorCount(); ++i)
        if (robot().connectedTo(i).empty()) connect(i);
    if (steps_.empty()) {
      setWheelSpeeds(left_, right_);
      return;
    }
    double l = 0, r = 0;
    for (const auto& s : steps_) {
      if (s.time > m.time + 1e-12) break;
      l = s.left;
      r = s.right;
    }
    setWheelSpeeds(l, r);
  }

 private:
  struct Step {
    double time, left, right;
  };
  double left_ = 0, right_ = 0, dockAfter_ = -1;
  std::vector<Step> steps_;
};

void hashBytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
}

}  // namespace

class ArenaImpl;

struct Simulation::Impl : GameManager {
  Scenario scenario;
  RunOptions options;
  std::uint64_t runSeed = 0;
  annevo::Rng noise;  // the world's sensor-noise generator
  std::unique_ptr<PhysicsWorld> world;
  std::vector<std::unique_ptr<RobotBody>> robotBodies;
  int nextSerial = 0;

  std::vector<std::unique_ptr<GMComponent>> components;  // delivery order
  std::vector<ControllerComponentBase*> controllerList;  // also in components
  std::map<std::string, ControllerFactory> factories;
  std::set<std::string> startedLibraries;
  std::map<std::string, std::vector<std::string>> libraryTypes;  // library -> types it registered
  std::string registeringLibrary;
  ArenaImpl* arenaComponent = nullptr;
  GMComponent* arenaBase = nullptr;  // the same object, as a component

  std::deque<Message> queue;
  bool delivering = false;
  std::vector<std::function<void()>> deferred;
  std::uint64_t tickCount = 0;
  bool started = false, finished = false, stop = false, recordRays = false;

  Impl(const Scenario& s, RunOptions o);
  ~Impl() override;

  // --- GameManager ---
  GMComponent& addComponent(std::unique_ptr<GMComponent> component) override {
    assert(component);
    if (findComponent(component->name()))
      throw annevo::UserError("a component named '" + component->name() + "' exists already; expected unique names");
    components.push_back(std::move(component));
    return *components.back();
  }
  void removeComponent(const std::string& name) override {
    later([this, name] { eraseComponent(name); });
  }
  GMComponent* findComponent(const std::string& name) const override {
    for (const auto& c : components)
      if (c->name() == name) return c.get();
    return nullptr;
  }
  void registerControllerType(const std::string& typeName, ControllerFactory factory) override {
    factories[typeName] = std::move(factory);
    if (!registeringLibrary.empty()) libraryTypes[registeringLibrary].push_back(typeName);
  }
  std::vector<std::string> controllerTypes() const override {
    std::vector<std::string> names;
    for (const auto& [n, f] : factories) names.push_back(n);
    return names;
  }
  ControllerComponentBase* findController(const std::string& name) const override {
    for (auto* c : controllerList)
      if (c->controllerName() == name) return c;
    return nullptr;
  }
  std::vector<ControllerComponentBase*> controllers() const override { return controllerList; }
  std::vector<ControllerComponentBase*> controllersOf(const std::string& robotName) const override {
    std::vector<ControllerComponentBase*> out;
    for (auto* c : controllerList)
      if (c->robotName() == robotName) out.push_back(c);
    return out;
  }
  Robot* findRobot(const std::string& name) const override {
    for (const auto& r : robotBodies)
      if (r->name() == name) return r.get();
    return nullptr;
  }
  std::vector<Robot*> robots() const override {
    std::vector<Robot*> out;
    for (const auto& r : robotBodies) out.push_back(r.get());
    return out;
  }
  void sendMessage(const Message& m) override {
    queue.push_back(m);
    if (!delivering) pump();
  }
  std::uint64_t tick() const override { return tickCount; }
  double time() const override { return static_cast<double>(tickCount) * scenario.world.timeStep; }
  double timeStep() const override { return scenario.world.timeStep; }
  void requestStop() override { stop = true; }
  bool stopRequested() const override { return stop; }
  SimulationArenaComponent& arena() override;
  ObjectId addObject(const ObjectSpec& spec) override { return world->addObject(spec); }
  bool removeObject(ObjectId id) override { return world->removeObject(id); }
  bool hasObject(ObjectId id) const override { return world->hasObject(id); }
  Vec3 objectPosition(ObjectId id) const override { return world->objectPosition(id); }
  std::vector<ObjectId> objects() const override { return world->objectIds(); }
  Bounds arenaBounds() const override { return world->bounds(); }
  bool floorIsFree(double x, double y, double clearance) const override { return world->floorIsFree(x, y, clearance); }
  const std::string& outputDir() const override { return options.outputDir; }
  std::uint64_t seed() const override { return runSeed; }
  annevo::Rng componentRng(const std::string& name) const override {
    return annevo::Rng(annevo::deriveSeed(runSeed, {nameHash("component"), nameHash(name)}));
  }

  // --- host side ---
  Message event(MessageType type, const std::string& robot = {}) const {
    Message m;
    m.type = type;
    m.tick = tickCount;
    m.time = time();
    m.robot = robot;
    return m;
  }
  void pump() {
    delivering = true;
    try {
      while (!queue.empty()) {
        const Message m = queue.front();
        queue.pop_front();
        if (m.type == MessageType::RobotMessage) {
          for (auto* c : controllersOf(m.robot)) c->ProcessMessage(m);
        } else {
          // By index: components added during delivery get the next messages.
          const std::size_t n = components.size();
          for (std::size_t i = 0; i < n && i < components.size(); ++i) components[i]->ProcessMessage(m);
        }
      }
    } catch (...) {
      delivering = false;
      queue.clear();
      throw;
    }
    delivering = false;
  }
  // Runs `op` now, or after the current message delivery.
  void later(std::function<void()> op) {
    if (delivering)
      deferred.push_back(std::move(op));
    else
      op();
  }
  void applyDeferred() {
    while (!deferred.empty()) {
      auto ops = std::move(deferred);
      deferred.clear();
      for (auto& op : ops) op();
    }
  }
  void eraseComponent(const std::string& name) {
    for (std::size_t i = 0; i < components.size(); ++i) {
      if (components[i]->name() != name || components[i].get() == arenaBase) continue;  // the arena stays
      const GMComponent* doomed = components[i].get();
      std::erase_if(controllerList, [&](ControllerComponentBase* c) { return static_cast<GMComponent*>(c) == doomed; });
      components.erase(components.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
  void startLibrary(const std::string& path, const ParamMap& params, int line) {
    if (startedLibraries.count(path)) return;
    PluginEntryPointBase* entry = detail::loadPluginLibrary(path, scenario.file, line);
    startedLibraries.insert(path);
    libraryTypes[path];
    registeringLibrary = path;
    try {
      entry->StartPlugin(*this, params);
    } catch (const annevo::UserError& e) {
      registeringLibrary.clear();
      // A plugin sees only its parameters: the host adds where they are.
      if (e.file().empty()) throw annevo::UserError(e.message(), scenario.file, line);
      throw;
    } catch (...) {
      registeringLibrary.clear();
      throw;
    }
    registeringLibrary.clear();
  }

  Robot& addRobot(const RobotSpec& spec) {
    const std::string file = scenario.file;
    const detail::RobotModel* model = detail::robotModel(spec.type);
    if (!model)
      throw annevo::UserError("robot '" + spec.name + "': unknown type '" + spec.type + "'; expected epuck or cubic",
                              file, spec.line);
    if (spec.name.empty()) throw annevo::UserError("a robot needs a name", file, spec.line);
    if (findRobot(spec.name))
      throw annevo::UserError("robot name '" + spec.name + "' is taken; expected a unique name", file, spec.line);
    detail::ensureOdeThread();
    auto body = std::make_unique<RobotBody>(*world, *model, spec, nextSerial++, file);
    body->setPeers(&robotBodies);
    body->setRecordRays(recordRays);
    body->updateSensors(noise, tickCount);
    robotBodies.push_back(std::move(body));
    if (started) sendMessage(event(MessageType::RobotAdded, spec.name));
    return *robotBodies.back();
  }
  void eraseRobot(const std::string& nameRef) {
    // A copy: callers may pass the robot's own name, freed with the robot below.
    const std::string name = nameRef;
    for (auto* c : controllersOf(name)) eraseComponent(c->controllerName());
    auto it = std::find_if(robotBodies.begin(), robotBodies.end(), [&](const auto& r) { return r->name() == name; });
    if (it == robotBodies.end()) return;
    robotBodies.erase(it);
    if (started) sendMessage(event(MessageType::RobotRemoved, name));
  }
  ControllerComponentBase& addController(const ControllerSpec& spec) {
    const std::string& file = scenario.file;
    Robot* robot = findRobot(spec.robotToControl);
    if (!robot)
      throw annevo::UserError(
          "controller '" + spec.name + "': robotToControl '" + spec.robotToControl + "' is not a robot in the scene",
          file, spec.line);
    if (spec.name.empty()) throw annevo::UserError("a controller needs a name", file, spec.line);
    if (findComponent(spec.name))
      throw annevo::UserError("controller name '" + spec.name + "' is taken; expected a unique name", file, spec.line);
    std::string className = spec.className;
    if (spec.type.rfind("Plugin:", 0) == 0) {
      std::string lib = spec.libraryPath;
      if (lib.empty()) lib = resolvePluginPath(spec.type.substr(7), scenario.dir);
      if (lib.empty())
        throw annevo::UserError(
            "controller '" + spec.name + "': plugin library '" + spec.type.substr(7) + "' not found", file, spec.line);
      startLibrary(lib, {}, spec.line);
      if (className.empty()) {
        const auto& types = libraryTypes[lib];
        if (types.size() != 1) {
          std::string list;
          for (const auto& t : types) list += (list.empty() ? "" : ", ") + t;
          throw annevo::UserError("controller '" + spec.name + "': plugin '" + lib + "' registers " +
                                      std::to_string(types.size()) + " controller types (" + list +
                                      "); expected a class=\"...\" attribute naming one",
                                  file, spec.line);
        }
        className = types.front();
      }
    } else if (spec.type.empty()) {
      // A type registered earlier in this world (e.g. by a plugin adding
      // controllers during an experiment): className names it.
      if (className.empty())
        throw annevo::UserError("controller '" + spec.name + "': expected a type or a class name", file, spec.line);
    } else if (spec.type != "Scripted") {
      throw annevo::UserError(
          "controller '" + spec.name + "': unknown type '" + spec.type + "'; expected Scripted or Plugin:PATH", file,
          spec.line);
    } else {
      className = "Scripted";
    }
    auto f = factories.find(className);
    if (f == factories.end()) {
      std::string list;
      for (const auto& [n, fn] : factories) list += (list.empty() ? "" : ", ") + n;
      throw annevo::UserError("controller '" + spec.name + "': no controller class '" + className +
                                  "' is registered; expected one of: " + list,
                              file, spec.line);
    }
    std::unique_ptr<ControllerComponentBase> c = f->second();
    if (!c)
      throw annevo::UserError("controller '" + spec.name + "': the factory of '" + className + "' returned null", file,
                              spec.line);
    ControllerComponentBase::Binding b;
    b.gameManager = this;
    b.robot = robot;
    b.name = spec.name;
    b.params = spec.params;
    b.outputDir = options.outputDir;
    b.seed = annevo::deriveSeed(runSeed, {nameHash("controller"), nameHash(spec.name)});
    b.scenarioFile = file;
    b.line = spec.line;
    c->bind(std::move(b));
    c->initialize();
    ControllerComponentBase* raw = c.get();
    components.push_back(std::move(c));
    controllerList.push_back(raw);
    return *raw;
  }

  void resetScene() {
    for (auto& r : robotBodies) {
      r->setPose(r->startPose());
      r->setWheelSpeeds(0, 0);
    }
    world->resetMapBodies();
    for (auto& r : robotBodies) r->updateSensors(noise, tickCount);
    sendMessage(event(MessageType::Reset));
  }
  void clearScene() {
    while (!controllerList.empty()) eraseComponent(controllerList.back()->controllerName());
    while (!robotBodies.empty()) eraseRobot(robotBodies.back()->name());
  }
  void buildScene() {
    world = std::make_unique<PhysicsWorld>(scenario.world, scenario.map);
    for (const auto& r : scenario.robots) addRobot(r);
    for (const auto& p : scenario.plugins) startLibrary(p.resolvedPath, p.params, p.line);
    for (const auto& c : scenario.controllers) addController(c);
  }
  void loadScene(const std::string& file) {
    GetConfig config;
    config.parseFile(file);
    const double dt = scenario.world.timeStep;
    clearScene();
    world.reset();
    scenario = config.scenario();
    scenario.world.timeStep = dt;  // the clock keeps running at one step size
    buildScene();
  }

  void step() {
    detail::ensureOdeThread();
    if (!started) {
      started = true;
      sendMessage(event(MessageType::Start));
    }
    sendMessage(event(MessageType::Tick));
    applyDeferred();
    for (auto& r : robotBodies) r->applyActuators();
    world->step(scenario.world.timeStep);
    ++tickCount;
    for (auto& r : robotBodies) r->updateSensors(noise, tickCount);
  }
};

class ArenaImpl : public SimulationArenaComponent {
 public:
  explicit ArenaImpl(Simulation::Impl& sim) : sim_(sim) {}
  void ProcessMessage(const Message&) override {}
  std::vector<Robot*> robots() const override { return sim_.robots(); }
  Robot& addRobot(const RobotSpec& spec) override { return sim_.addRobot(spec); }
  void removeRobot(const std::string& name) override {
    sim_.later([this, name] { sim_.eraseRobot(name); });
  }
  ControllerComponentBase& addController(const ControllerSpec& spec) override { return sim_.addController(spec); }
  void removeController(const std::string& name) override {
    sim_.later([this, name] {
      if (sim_.findController(name)) sim_.eraseComponent(name);
    });
  }
  void resetScene() override { sim_.resetScene(); }
  void loadScene(const std::string& file) override {
    // Parse now so a bad file fails at the caller; build after delivery.
    GetConfig check;
    check.parseFile(file);
    sim_.later([this, file] { sim_.loadScene(file); });
  }
  void clear() override {
    sim_.later([this] { sim_.clearScene(); });
  }

 private:
  Simulation::Impl& sim_;
};

Simulation::Impl::Impl(const Scenario& s, RunOptions o) : scenario(s), options(std::move(o)) {
  detail::ensureOdeThread();
  runSeed = options.seed.value_or(scenario.world.seed);
  noise.reseed(annevo::deriveSeed(runSeed, {nameHash("sensor-noise")}));
  auto arena = std::make_unique<ArenaImpl>(*this);
  arenaComponent = arena.get();
  arenaBase = arena.get();
  components.push_back(std::move(arena));
  registerControllerType("Scripted", [] { return std::make_unique<ScriptedController>(); });
  buildScene();
}

Simulation::Impl::~Impl() {
  detail::ensureOdeThread();
  // Controllers first (they hold robot pointers), then robots, then the world.
  controllerList.clear();
  components.clear();
  robotBodies.clear();
  world.reset();
}

SimulationArenaComponent& Simulation::Impl::arena() { return *arenaComponent; }

// --- Simulation ---

Simulation::Simulation(const Scenario& scenario, RunOptions options)
    : impl_(std::make_unique<Impl>(scenario, std::move(options))) {}
Simulation::~Simulation() = default;

void Simulation::step() { impl_->step(); }
void Simulation::run(std::uint64_t ticks) {
  for (std::uint64_t i = 0; i < ticks && !impl_->stop; ++i) impl_->step();
}
void Simulation::finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  impl_->sendMessage(impl_->event(MessageType::Stop));
}
GameManager& Simulation::gameManager() { return *impl_; }
SimulationArenaComponent& Simulation::arena() { return impl_->arena(); }
const Scenario& Simulation::scenario() const { return impl_->scenario; }
std::uint64_t Simulation::tick() const { return impl_->tickCount; }
double Simulation::time() const { return impl_->time(); }
double Simulation::timeStep() const { return impl_->timeStep(); }
std::uint64_t Simulation::seed() const { return impl_->runSeed; }

std::uint64_t Simulation::stateHash() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& r : impl_->robotBodies) {
    hashBytes(h, r->name().data(), r->name().size());
    const dReal* p = dBodyGetPosition(r->chassis());
    const dReal* q = dBodyGetQuaternion(r->chassis());
    hashBytes(h, p, 3 * sizeof(dReal));
    hashBytes(h, q, 4 * sizeof(dReal));
  }
  return h;
}

std::vector<DrawItem> Simulation::drawItems() const {
  std::vector<DrawItem> items;
  impl_->world->appendDrawItems(items);
  for (const auto& r : impl_->robotBodies) r->appendDrawItems(items);
  return items;
}

void Simulation::recordRays(bool on) {
  impl_->recordRays = on;
  for (auto& r : impl_->robotBodies) r->setRecordRays(on);
}

std::vector<SensorRay> Simulation::sensorRays() const {
  std::vector<SensorRay> rays;
  for (const auto& r : impl_->robotBodies) r->appendRays(rays);
  return rays;
}

void stepInParallel(const std::vector<Simulation*>& simulations, std::uint64_t ticks, int threads) {
  const std::size_t n = simulations.size();
  const std::size_t t =
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), n));
  if (t <= 1) {
    for (auto* s : simulations) s->run(ticks);
    return;
  }
  std::vector<std::exception_ptr> errors(t);
  std::vector<std::thread> pool;
  for (std::size_t k = 0; k < t; ++k) {
    pool.emplace_back([&, k] {
      try {
        detail::ensureOdeThread();
        for (std::size_t i = k; i < n; i += t) simulations[i]->run(ticks);
      } catch (...) {
        errors[k] = std::current_exception();
      }
      dCleanupODEAllDataForThread();
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

std::unique_ptr<Simulation> SimulationEntryPoint::OnStartup(const std::string& scenarioFile, RunOptions options) {
  config_.parseFile(scenarioFile);
  return std::make_unique<Simulation>(config_.scenario(), std::move(options));
}

}  // namespace sim
