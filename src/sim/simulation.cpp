// swarmsim — one simulated world (thesis 5.1.1, 5.2.1): the GameManager a
// plugin sees, put together from its parts (the tick order is in
// simulation.h):
//   Scene        the ODE world, the robots, the sensor noise (scene.h)
//   MessageBus   message delivery and deferred scene changes (message_bus.h)
//   PluginHost   plugin libraries and controller types (plugin_host.h)
//   components   the game manager's components in delivery order, the
//                arena first, then controllers and plugin components (here)
#include "simulation.h"

#include <cassert>
#include <cmath>
#include <exception>
#include <thread>

#include "annevo/error.h"
#include "annevo/state_io.h"
#include "message_bus.h"
#include "plugin_host.h"
#include "scene.h"
#include "scripted_controller.h"
#include "sim/controller.h"

namespace sim {

using detail::MessageBus;
using detail::PluginHost;
using detail::Scene;

class ArenaImpl;

struct Simulation::Impl : GameManager {
  Scenario scenario;
  RunOptions options;
  std::uint64_t runSeed = 0;
  Scene scene;
  PluginHost plugins;
  MessageBus bus;

  std::vector<std::unique_ptr<GMComponent>> components;  // delivery order
  std::vector<ControllerComponentBase*> controllerList;  // also in components
  ArenaImpl* arenaComponent = nullptr;
  GMComponent* arenaBase = nullptr;  // the same object, as a component

  std::uint64_t tickCount = 0;
  bool started = false, finished = false, stop = false;
  // Checkpoints: the world was built (the constructor returned); after
  // that, an added or removed robot or component, or a loaded scene, makes
  // the scene differ from the scenario's and the run unfit for checkpoints.
  bool built = false;
  std::string sceneChange;  // what changed first ("" = nothing)
  void noteChange(const std::string& what) {
    if (built && sceneChange.empty()) sceneChange = what;
  }

  Impl(const Scenario& s, RunOptions o);
  ~Impl() override;

  // --- GameManager: components and controllers ---
  GMComponent& addComponent(std::unique_ptr<GMComponent> component) override {
    assert(component);
    if (findComponent(component->name()))
      throw annevo::UserError("a component named '" + component->name() + "' exists already; expected unique names");
    noteChange("component '" + component->name() + "' was added");
    components.push_back(std::move(component));
    return *components.back();
  }
  void removeComponent(const std::string& name) override {
    noteChange("component '" + name + "' was removed");
    bus.later([this, name] { eraseComponent(name); });
  }
  GMComponent* findComponent(const std::string& name) const override {
    for (const auto& c : components)
      if (c->name() == name) return c.get();
    return nullptr;
  }
  void registerControllerType(const std::string& typeName, ControllerType type) override {
    plugins.registerType(typeName, std::move(type));
  }
  std::vector<std::string> controllerTypes() const override { return plugins.typeNames(); }
  const ControllerType* controllerType(const std::string& typeName) const override { return plugins.type(typeName); }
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

  // --- GameManager: the scene ---
  Robot* findRobot(const std::string& name) const override { return scene.findRobot(name); }
  std::vector<Robot*> robots() const override { return scene.robots(); }
  void sendMessage(const Message& m) override { bus.send(m); }
  std::uint64_t tick() const override { return tickCount; }
  double time() const override { return static_cast<double>(tickCount) * scenario.world.timeStep; }
  double timeStep() const override { return scenario.world.timeStep; }
  void requestStop() override { stop = true; }
  bool stopRequested() const override { return stop; }
  SimulationArenaComponent& arena() override;
  ObjectId addObject(const ObjectSpec& spec) override { return scene.world().addObject(spec); }
  bool removeObject(ObjectId id) override { return scene.world().removeObject(id); }
  bool hasObject(ObjectId id) const override { return scene.world().hasObject(id); }
  Vec3 objectPosition(ObjectId id) const override { return scene.world().objectPosition(id); }
  std::vector<ObjectId> objects() const override { return scene.world().objectIds(); }
  Bounds arenaBounds() const override { return scene.world().bounds(); }
  bool floorIsFree(double x, double y, double clearance) const override {
    return scene.world().floorIsFree(x, y, clearance);
  }
  const std::string& outputDir() const override { return options.outputDir; }
  std::uint64_t seed() const override { return runSeed; }
  bool resuming() const override { return options.resuming; }
  annevo::Rng componentRng(const std::string& name) const override {
    return annevo::Rng(annevo::deriveSeed(runSeed, {nameHash("component"), nameHash(name)}));
  }
  void noteInputFile(const std::string& role, const std::string& path) override {
    for (const auto& f : inputFiles)
      if (f.second == path) return;
    inputFiles.emplace_back(role, path);
  }
  std::vector<std::pair<std::string, std::string>> inputFiles;  // (role, path) in reading order

  // --- host side ---
  Message event(MessageType type, const std::string& robot = {}) const {
    Message m;
    m.type = type;
    m.tick = tickCount;
    m.time = time();
    m.robot = robot;
    return m;
  }
  // MessageBus delivery: a robot message to its robot's controllers when the
  // sender is within <World messageRange> (or is no robot), any other to every
  // component (by index: components added during delivery get the next
  // messages).
  void deliver(const Message& m) {
    if (m.type == MessageType::RobotMessage) {
      if (!inMessageRange(m.sender, m.robot)) return;
      for (auto* c : controllersOf(m.robot)) c->ProcessMessage(m);
      return;
    }
    const std::size_t n = components.size();
    for (std::size_t i = 0; i < n && i < components.size(); ++i) components[i]->ProcessMessage(m);
  }
  bool inMessageRange(const std::string& sender, const std::string& receiver) const {
    const double range = scenario.world.messageRange;
    if (std::isinf(range)) return true;
    const Robot* from = scene.findRobot(sender);
    const Robot* to = scene.findRobot(receiver);
    if (!from || !to) return from == nullptr;  // a component that is no robot reaches every robot
    const Pose a = from->pose(), b = to->pose();
    return std::hypot(a.x - b.x, a.y - b.y) <= range;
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

  Robot& addRobot(const RobotSpec& spec) {
    noteChange("robot '" + spec.name + "' was added");
    Robot& robot = scene.addRobot(spec, scenario.file, tickCount);
    if (started) sendMessage(event(MessageType::RobotAdded, spec.name));
    return robot;
  }
  void eraseRobot(const std::string& nameRef) {
    // A copy: callers may pass the robot's own name, freed with the robot below.
    const std::string name = nameRef;
    noteChange("robot '" + name + "' was removed");
    for (auto* c : controllersOf(name)) eraseComponent(c->controllerName());
    if (scene.eraseRobot(name) && started) sendMessage(event(MessageType::RobotRemoved, name));
  }
  ControllerComponentBase& addController(const ControllerSpec& spec);

  void resetScene() {
    scene.reset(tickCount);
    sendMessage(event(MessageType::Reset));
  }
  void clearScene() {
    while (!controllerList.empty()) eraseComponent(controllerList.back()->controllerName());
    while (!scene.bodies().empty()) eraseRobot(scene.bodies().back()->name());
  }
  void buildScene() {
    scene.build(scenario.world, scenario.map);
    for (const auto& r : scenario.robots) addRobot(r);
    for (const auto& p : scenario.plugins) plugins.start(p.resolvedPath, p.params, p.line, *this, scenario.file);
    for (const auto& c : scenario.controllers) addController(c);
  }
  void loadScene(const Scenario& next) {
    noteChange("scene " + next.file + " was loaded");
    const double dt = scenario.world.timeStep;
    clearScene();
    scenario = next;
    scenario.world.timeStep = dt;  // the clock keeps running at one step size
    buildScene();
  }

  void step() {
    detail::ensureOdeThread();
    const detail::OdeFileScope odeScope(scenario.file);
    if (!started) {
      started = true;
      sendMessage(event(MessageType::Start));
    }
    sendMessage(event(MessageType::Tick));
    bus.applyDeferred();
    ++tickCount;
    scene.advance(scenario.world.timeStep, tickCount);
  }
};

ControllerComponentBase& Simulation::Impl::addController(const ControllerSpec& spec) {
  const std::string& file = scenario.file;
  noteChange("controller '" + spec.name + "' was added");
  Robot* robot = findRobot(spec.robotToControl);
  if (!robot)
    throw annevo::UserError(
        "controller '" + spec.name + "': robotToControl '" + spec.robotToControl + "' is not a robot in the scene",
        file, spec.line);
  if (spec.name.empty()) throw annevo::UserError("a controller needs a name", file, spec.line);
  if (findComponent(spec.name))
    throw annevo::UserError("controller name '" + spec.name + "' is taken; expected a unique name", file, spec.line);
  // The type is resolved once: by the scenario parser, or here for a spec a
  // plugin built.
  ControllerSpec resolved = spec;
  if (!resolved.resolved) resolveControllerType(resolved, scenario.dir, file, scenario.pluginTrust);
  std::string className = resolved.className;
  if (!resolved.libraryPath.empty()) {
    const std::string& lib = resolved.libraryPath;
    plugins.start(lib, {}, spec.line, *this, file);
    if (className.empty()) {
      const std::vector<std::string>& types = plugins.typesOf(lib);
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
  }
  const ControllerType* type = plugins.type(className);
  if (!type) {
    std::string list;
    for (const auto& n : plugins.typeNames()) list += (list.empty() ? "" : ", ") + n;
    throw annevo::UserError("controller '" + spec.name + "': no controller class '" + className +
                                "' is registered; expected one of: " + list,
                            file, spec.line);
  }
  std::unique_ptr<ControllerComponentBase> c = type->factory();
  if (!c)
    throw annevo::UserError("controller '" + spec.name + "': the factory of '" + className + "' returned null", file,
                            spec.line);
  ControllerComponentBase::Binding b;
  b.gameManager = this;
  b.robot = robot;
  b.name = spec.name;
  b.params = spec.params;
  b.paramLines = spec.paramLines;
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

class ArenaImpl : public SimulationArenaComponent {
 public:
  explicit ArenaImpl(Simulation::Impl& sim) : sim_(sim) {}
  void ProcessMessage(const Message&) override {}
  void saveState(annevo::StateWriter& out) const override { out.tag("arena"); }  // the scene is saved by the host
  void loadState(annevo::StateReader& in) override { in.tag("arena"); }
  std::vector<Robot*> robots() const override { return sim_.robots(); }
  Robot& addRobot(const RobotSpec& spec) override { return sim_.addRobot(spec); }
  void removeRobot(const std::string& name) override {
    sim_.bus.later([this, name] { sim_.eraseRobot(name); });
  }
  ControllerComponentBase& addController(const ControllerSpec& spec) override { return sim_.addController(spec); }
  void removeController(const std::string& name) override {
    sim_.bus.later([this, name] {
      if (sim_.findController(name)) sim_.eraseComponent(name);
    });
  }
  void resetScene() override { sim_.resetScene(); }
  void loadScene(const std::string& file) override {
    // Parsed once, now, so a bad file fails at the caller; built after delivery.
    GetConfig config;
    config.setPluginTrust(sim_.scenario.pluginTrust);
    config.parseFile(file);
    sim_.noteInputFile("scenario", file);
    sim_.bus.later([this, next = config.scenario()] { sim_.loadScene(next); });
  }
  void clear() override {
    sim_.bus.later([this] { sim_.clearScene(); });
  }

 private:
  Simulation::Impl& sim_;
};

Simulation::Impl::Impl(const Scenario& s, RunOptions o)
    : scenario(s),
      options(std::move(o)),
      runSeed(options.seed.value_or(scenario.world.seed)),
      scene(annevo::deriveSeed(runSeed, {nameHash("sensor-noise")})),
      bus([this](const Message& m) { deliver(m); }) {
  detail::ensureOdeThread();
  const detail::OdeFileScope odeScope(scenario.file);
  auto arena = std::make_unique<ArenaImpl>(*this);
  arenaComponent = arena.get();
  arenaBase = arena.get();
  components.push_back(std::move(arena));
  registerControllerType(
      "Scripted", ControllerType{detail::makeScriptedController, "constant wheel speeds or a timed sequence (built in)",
                                 detail::scriptedControllerSpecs()});
  buildScene();
  built = true;
}

Simulation::Impl::~Impl() {
  detail::ensureOdeThread();
  // Controllers first (they hold robot pointers), then robots, then the world.
  controllerList.clear();
  components.clear();
  scene.destroy();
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
std::string Simulation::saveState() const {
  const Impl& s = *impl_;
  if (!s.sceneChange.empty())
    throw annevo::UserError("this run cannot be checkpointed: " + s.sceneChange +
                                " during the run, so the scene is no longer the scenario's (docs/checkpoints.md); "
                                "expected --checkpoint-every 0",
                            s.scenario.file);
  assert(!s.bus.delivering());
  annevo::StateWriter out;
  out.tag("simulation");
  out.u64(s.tickCount);
  out.boolean(s.started);
  out.boolean(s.stop);
  s.scene.saveState(out);
  out.count(s.components.size());
  for (const auto& c : s.components) {
    out.str(c->name());
    if (auto* controller = dynamic_cast<ControllerComponentBase*>(c.get())) out.rng(controller->rng());
    c->saveState(out);
  }
  out.tag("end");
  return out.bytes();
}

void Simulation::loadState(std::string_view bytes, const std::string& source) {
  Impl& s = *impl_;
  detail::ensureOdeThread();
  const detail::OdeFileScope odeScope(s.scenario.file);
  annevo::StateReader in(bytes, source);
  in.tag("simulation");
  s.tickCount = in.u64();
  s.started = in.boolean();
  s.stop = in.boolean();
  s.scene.loadState(in);
  std::size_t at = in.position();
  const std::size_t n = in.count(1u << 20);
  if (n != s.components.size())
    in.failAt(at, std::to_string(s.components.size()) + " components (those the scenario builds)", std::to_string(n));
  for (const auto& c : s.components) {
    at = in.position();
    if (const std::string name = in.str(); name != c->name())
      in.failAt(at, "component '" + c->name() + "' (the scenario's order)", "'" + name + "'");
    if (auto* controller = dynamic_cast<ControllerComponentBase*>(c.get())) in.rng(controller->rng());
    c->loadState(in);
  }
  in.tag("end");
  in.expectEnd();
}

GameManager& Simulation::gameManager() { return *impl_; }
std::vector<std::pair<std::string, std::string>> Simulation::inputFiles() const { return impl_->inputFiles; }
SimulationArenaComponent& Simulation::arena() { return impl_->arena(); }
const Scenario& Simulation::scenario() const { return impl_->scenario; }
std::uint64_t Simulation::tick() const { return impl_->tickCount; }
double Simulation::time() const { return impl_->time(); }
double Simulation::timeStep() const { return impl_->timeStep(); }
std::uint64_t Simulation::seed() const { return impl_->runSeed; }
std::uint64_t Simulation::stateHash() const { return impl_->scene.stateHash(); }

std::vector<DrawItem> Simulation::drawItems() const {
  std::vector<DrawItem> items;
  impl_->scene.appendDrawItems(items);
  return items;
}

void Simulation::recordRays(bool on) { impl_->scene.recordRays(on); }

std::vector<SensorRay> Simulation::sensorRays() const {
  std::vector<SensorRay> rays;
  impl_->scene.appendRays(rays);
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
