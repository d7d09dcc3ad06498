// robot::RobotHost and readRobotFile (see robot_host.h).
#include "robot_host.h"

#include <algorithm>

#include "annevo/rng.h"
#include "controllers/fitness.h"
#include "controllers/robot_controller.h"

namespace robot {

RobotFile readRobotFile(const std::string& file, const std::string& robotName) {
  sim::GetConfig config;
  config.setResolvePlugins(false);
  config.parseFile(file);
  RobotFile out;
  out.scenario = config.scenario();
  const auto& robots = out.scenario.robots;
  std::string names;
  for (const auto& r : robots) names += (names.empty() ? "" : ", ") + r.name;
  const sim::RobotSpec* chosen = nullptr;
  if (!robotName.empty()) {
    for (const auto& r : robots)
      if (r.name == robotName) chosen = &r;
    if (!chosen)
      throw annevo::UserError(
          "--robot " + robotName + ": no such <Robot>; expected one of: " + (names.empty() ? "(no robots)" : names),
          file);
  } else if (robots.size() == 1) {
    chosen = &robots.front();
  } else {
    const auto external = std::count_if(robots.begin(), robots.end(), [](const auto& r) { return r.external; });
    if (external == 1)
      chosen = &*std::find_if(robots.begin(), robots.end(), [](const auto& r) { return r.external; });
    else
      throw annevo::UserError("the file has " + std::to_string(robots.size()) +
                                  " robots; expected one, one with external=\"true\", or --robot NAME (" + names + ")",
                              file);
  }
  out.robot = *chosen;
  std::vector<const sim::ControllerSpec*> mine;
  for (const auto& c : out.scenario.controllers)
    if (c.robotToControl == chosen->name) mine.push_back(&c);
  if (mine.size() != 1)
    throw annevo::UserError("robot '" + chosen->name + "' has " + std::to_string(mine.size()) +
                                " <Controller> elements; expected exactly one",
                            file, chosen->line);
  out.controller = *mine.front();
  return out;
}

RobotHost::RobotHost(sim::Robot& backend, const RobotFile& file, const std::string& outputDir, std::uint64_t runSeed)
    : robot_(backend),
      file_(file.scenario.file),
      outputDir_(outputDir),
      seed_(runSeed),
      timeStep_(file.scenario.world.timeStep) {
  // What libann.so's StartPlugin does in the simulator: the fitness functions
  // and the two controller types.
  auto registry = std::make_unique<controllers::FitnessRegistry>();
  controllers::registerBuiltinFitnessFunctions(*registry);
  addComponent(std::move(registry));
  registerControllerType("RobotController", [] { return std::make_unique<controllers::RobotController>(); });
  registerControllerType("AnnDriver", [] { return std::make_unique<controllers::AnnDriverController>(); });

  const sim::ControllerSpec& spec = file.controller;
  if (spec.type == "Scripted" || spec.className == "Scripted")
    throw annevo::UserError(
        "controller '" + spec.name +
            "': the Scripted type exists only in swarmsim; expected class RobotController or AnnDriver",
        file_, spec.line);
  const ControllerType* type = controllerType(spec.className);
  if (!type)
    throw annevo::UserError("controller '" + spec.name + "': class '" + spec.className +
                                "' is not a robot-side controller; expected RobotController or AnnDriver",
                            file_, spec.line);
  std::unique_ptr<sim::ControllerComponentBase> c = type->factory();
  sim::ControllerComponentBase::Binding b;
  b.gameManager = this;
  b.robot = &robot_;
  b.name = spec.name;
  b.params = spec.params;
  // annevo-robot links no Graphviz layout library: best.dot, no best.png.
  if (spec.className == "RobotController") b.params.try_emplace("savePng", "false");
  b.paramLines = spec.paramLines;
  b.outputDir = outputDir_;
  b.seed = annevo::deriveSeed(runSeed, {sim::nameHash("controller"), sim::nameHash(spec.name)});
  b.scenarioFile = file_;
  b.line = spec.line;
  c->bind(std::move(b));
  c->initialize();
  if (auto* rc = dynamic_cast<controllers::RobotController*>(c.get()); rc && rc->offline()) {
    const auto line = spec.paramLines.find("mode");
    throw annevo::UserError("controller '" + spec.name +
                                "': mode=offline evaluates networks in fresh simulated worlds (swarmsim), which a "
                                "robot has not; expected <Param name=\"mode\" value=\"online\"/>",
                            file_, line != spec.paramLines.end() ? line->second : spec.line);
  }
  if (auto* rc = dynamic_cast<controllers::RobotController*>(c.get()); rc && rc->config().resetBetweenEvaluations) {
    const auto line = spec.paramLines.find("resetBetweenEvaluations");
    throw annevo::UserError(
        "controller '" + spec.name +
            "': resetBetweenEvaluations is true, but a robot cannot be carried back to its start pose by its "
            "controller; expected <Param name=\"resetBetweenEvaluations\" value=\"false\"/>",
        file_, line != spec.paramLines.end() ? line->second : spec.line);
  }
  controller_ = c.get();
  components_.push_back(std::move(c));
}

RobotHost::~RobotHost() = default;

void RobotHost::deliver(const sim::Message& message) {
  for (std::size_t i = 0; i < components_.size(); ++i) components_[i]->ProcessMessage(message);
  // Messages queued while delivering, in order (a robot message to another
  // robot has no receiver here and is dropped).
  while (!queue_.empty()) {
    std::vector<sim::Message> pending;
    pending.swap(queue_);
    for (const sim::Message& m : pending) {
      if (m.type == sim::MessageType::RobotMessage && m.robot != robot_.name()) continue;
      for (std::size_t i = 0; i < components_.size(); ++i) components_[i]->ProcessMessage(m);
    }
  }
}

void RobotHost::step() {
  sim::Message m;
  m.tick = tick_;
  m.time = robot_.clock();
  if (!started_) {
    started_ = true;
    m.type = sim::MessageType::Start;
    deliver(m);
  }
  m.type = sim::MessageType::Tick;
  deliver(m);
  ++tick_;
}

void RobotHost::finish() {
  if (finished_) return;
  finished_ = true;
  sim::Message m;
  m.type = sim::MessageType::Stop;
  m.tick = tick_;
  m.time = robot_.clock();
  deliver(m);
}

sim::GMComponent& RobotHost::addComponent(std::unique_ptr<sim::GMComponent> component) {
  components_.push_back(std::move(component));
  return *components_.back();
}

void RobotHost::removeComponent(const std::string& componentName) {
  if (controller_ && controller_->name() == componentName) throw noWorld("removing its own controller");
  std::erase_if(components_, [&](const auto& c) { return c->name() == componentName; });
}

sim::GMComponent* RobotHost::findComponent(const std::string& componentName) const {
  for (const auto& c : components_)
    if (c->name() == componentName) return c.get();
  return nullptr;
}

void RobotHost::registerControllerType(const std::string& typeName, ControllerType type) {
  types_.emplace_back(typeName, std::move(type));
}

std::vector<std::string> RobotHost::controllerTypes() const {
  std::vector<std::string> out;
  for (const auto& [n, t] : types_) out.push_back(n);
  return out;
}

const sim::GameManager::ControllerType* RobotHost::controllerType(const std::string& typeName) const {
  for (const auto& [n, t] : types_)
    if (n == typeName) return &t;
  return nullptr;
}

sim::ControllerComponentBase* RobotHost::findController(const std::string& controllerName) const {
  return controller_ && controller_->controllerName() == controllerName ? controller_ : nullptr;
}

std::vector<sim::ControllerComponentBase*> RobotHost::controllers() const {
  if (!controller_) return {};
  return {controller_};
}

std::vector<sim::ControllerComponentBase*> RobotHost::controllersOf(const std::string& robotName) const {
  return robotName == robot_.name() ? controllers() : std::vector<sim::ControllerComponentBase*>{};
}

sim::Robot* RobotHost::findRobot(const std::string& robotName) const {
  return robotName == robot_.name() ? &robot_ : nullptr;
}

annevo::UserError RobotHost::noWorld(const std::string& what) const {
  return annevo::UserError("robot '" + robot_.name() + "': " + what +
                               " needs the simulator's world; on a robot there is none (docs/real-robot.md)",
                           file_);
}

sim::SimulationArenaComponent& RobotHost::arena() { throw noWorld("the arena"); }
sim::ObjectId RobotHost::addObject(const sim::ObjectSpec&) { throw noWorld("adding an object"); }
sim::Vec3 RobotHost::objectPosition(sim::ObjectId) const { throw noWorld("an object's position"); }
sim::Bounds RobotHost::arenaBounds() const { throw noWorld("the arena's bounds"); }
bool RobotHost::floorIsFree(double, double, double) const { throw noWorld("the floor's free space"); }

annevo::Rng RobotHost::componentRng(const std::string& componentName) const {
  return annevo::Rng(annevo::deriveSeed(seed_, {sim::nameHash("component"), sim::nameHash(componentName)}));
}

}  // namespace robot
